//! Axis scales and their ticks: values at 1-2-5 steps (or decades on a log axis) within
//! the range shown, labelled with as many decimals as the step needs, and thinned until
//! their labels do not touch.

use super::text::font;

/// A map from data values to positions along one axis (logical units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Value at `p0`.
    pub lo: f64,
    /// Value at `p1`.
    pub hi: f64,
    /// Position of `lo`.
    pub p0: f32,
    /// Position of `hi`.
    pub p1: f32,
    /// Logarithmic (`lo`, `hi` > 0) rather than linear.
    pub log: bool,
}

/// One tick: value, position and label.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    /// The value.
    pub value: f64,
    /// Its position along the axis.
    pub pos: f32,
    /// Its label.
    pub label: String,
}

impl Scale {
    /// A linear scale.
    pub fn linear(lo: f64, hi: f64, p0: f32, p1: f32) -> Self {
        Scale { lo, hi, p0, p1, log: false }
    }

    /// Position of value `v`.
    pub fn pos(&self, v: f64) -> f32 {
        let t = if self.log {
            (v / self.lo).ln() / (self.hi / self.lo).ln()
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        let t = if t.is_finite() { t } else { 0.5 };
        self.p0 + (self.p1 - self.p0) * t as f32
    }

    /// At most `max` ticks within the scale's range.
    pub fn ticks(&self, max: usize) -> Vec<Tick> {
        let (lo, hi) = (self.lo.min(self.hi), self.lo.max(self.hi));
        let values = if self.log && lo > 0.0 { log_ticks(lo, hi, max) } else { nice_ticks(lo, hi, max) };
        values.into_iter().map(|(value, label)| Tick { value, pos: self.pos(value), label }).collect()
    }

    /// Positions of the minor ticks of a log scale (every 1 to 9 times a power of ten;
    /// only the powers of ten when that would be more than 60); none on a linear scale.
    pub fn minor_ticks(&self) -> Vec<f32> {
        let (lo, hi) = (self.lo.min(self.hi), self.lo.max(self.hi));
        if !self.log || lo <= 0.0 {
            return Vec::new();
        }
        let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let within = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
        let all = |ms: &[i64]| -> Vec<f64> {
            (e0..=e1).flat_map(|e| ms.iter().map(move |&m| multiple(1, m, e))).filter(within).collect()
        };
        let mut values = all(&[1, 2, 3, 4, 5, 6, 7, 8, 9]);
        if values.len() > 60 {
            values = all(&[1]);
        }
        values.into_iter().map(|v| self.pos(v)).collect()
    }

    /// The most ticks (up to `max`) whose labels at font size `size` keep a gap of
    /// half their size between them: laid along the axis (`along`, e.g. an x axis)
    /// or stacked across it (e.g. a y axis, where only their height counts).
    pub fn fitted_ticks(&self, max: usize, size: f32, along: bool) -> Vec<Tick> {
        let f = font();
        let extent = |t: &Tick| if along { f.width(&t.label, size) } else { f.cap_height(size) };
        for n in (2..=max.max(2)).rev() {
            let ticks = self.ticks(n);
            let fits = ticks.windows(2).all(|w| {
                let gap = (w[1].pos - w[0].pos).abs() - (extent(&w[0]) + extent(&w[1])) / 2.0;
                gap >= 0.5 * size
            });
            if fits {
                return ticks;
            }
        }
        self.ticks(1)
    }
}

/// The power of ten and mantissa (1, 2 or 5) of each candidate step, smallest first,
/// starting three decades below `span`.
fn steps(span: f64) -> impl Iterator<Item = (i32, i64)> {
    let start = span.log10().floor() as i32 - 3;
    (start..start + 8).flat_map(|e| [1, 2, 5].map(|m| (e, m)))
}

/// `k` steps of `m * 10^e`, computed to avoid binary noise (`3 * 0.1` is `0.3`).
fn multiple(k: i64, m: i64, e: i32) -> f64 {
    if e < 0 {
        (k * m) as f64 / 10f64.powi(-e)
    } else {
        (k * m) as f64 * 10f64.powi(e)
    }
}

/// At most `max` values at the finest 1-2-5 step within `lo..=hi`, with their labels.
/// A degenerate range gives its one value.
pub fn nice_ticks(lo: f64, hi: f64, max: usize) -> Vec<(f64, String)> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    if hi <= lo {
        return vec![(lo, format_value(lo))];
    }
    let tol = 1e-9 * (hi - lo);
    for (e, m) in steps(hi - lo) {
        let step = multiple(1, m, e);
        let (first, last) = (((lo - tol) / step).ceil() as i64, ((hi + tol) / step).floor() as i64);
        if last - first < max.max(1) as i64 {
            return (first..=last)
                .map(|k| {
                    let v = multiple(k, m, e);
                    (v, format_tick(v, e))
                })
                .collect();
        }
    }
    vec![(lo, format_value(lo)), (hi, format_value(hi))]
}

/// At most `max` ticks of a log axis over `lo..=hi` (> 0): 1, 2 and 5 times the
/// powers of ten, or the powers of ten alone (every one, second, third... decade);
/// linear nice ticks when the range spans too little for two of those.
pub fn log_ticks(lo: f64, hi: f64, max: usize) -> Vec<(f64, String)> {
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let within = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let tick = |m: i64, e: i32| (multiple(1, m, e), format_tick(multiple(1, m, e), e));
    let dense: Vec<(f64, String)> = (e0..=e1)
        .flat_map(|e| [1, 2, 5].map(move |m| (m, e)))
        .map(|(m, e)| tick(m, e))
        .filter(|t| within(t.0))
        .collect();
    if dense.len() < 2 {
        return nice_ticks(lo, hi, max);
    }
    if dense.len() <= max {
        return dense;
    }
    for every in 1..=(e1 - e0 + 1) {
        let decades: Vec<(f64, String)> =
            (e0..=e1).filter(|e| (e - e0) % every == 0).map(|e| tick(1, e)).filter(|t| within(t.0)).collect();
        if decades.len() <= max {
            return decades;
        }
    }
    nice_ticks(lo, hi, max)
}

/// A tick label: `v` (a multiple of a step of `10^e`) with the decimals the step
/// needs, a true minus sign, and powers of ten for very large or small values.
pub fn format_tick(v: f64, e: i32) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if v.abs() >= 1e6 || v.abs() < 1e-5 {
        return format_value(v);
    }
    minus(&format!("{v:.*}", (-e).max(0) as usize))
}

/// `v` with four significant digits (trailing zeros dropped), scientific notation
/// outside [1e-4, 1e6), and a true minus sign.
pub fn format_value(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-4..1e6).contains(&a) {
        let s = format!("{v:.3e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        return minus(&format!("{}e{exponent}", trim_zeros(mantissa)));
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    minus(trim_zeros(&format!("{v:.decimals$}")))
}

/// Drops trailing zeros (and a trailing point) after a decimal point.
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Writes minus signs as U+2212, the typographic minus; "-0" as "0".
fn minus(s: &str) -> String {
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        return "0".to_string();
    }
    s.replace('-', "\u{2212}")
}

/// `lo..hi` widened by `frac` of its span on each side (a single value by `frac` of its
/// magnitude, or by 1 when it is zero).
pub fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    let pad = if hi > lo {
        frac * (hi - lo)
    } else if lo != 0.0 {
        frac * lo.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The values of `nice_ticks`.
    fn values(lo: f64, hi: f64, max: usize) -> Vec<f64> {
        nice_ticks(lo, hi, max).into_iter().map(|t| t.0).collect()
    }

    /// Whether the steps between `v` are equal and 1, 2 or 5 times a power of ten.
    fn is_125(v: &[f64]) -> bool {
        let step = v[1] - v[0];
        let m = step / 10f64.powf(step.log10().floor());
        let nice = [1.0, 2.0, 5.0, 10.0].iter().any(|n| (m - n).abs() < 1e-6);
        nice && v.windows(2).all(|w| ((w[1] - w[0]) - step).abs() < 1e-9 * step.abs().max(1.0))
    }

    #[test]
    fn ticks_step_by_1_2_5_and_cover_the_range() {
        for (lo, hi) in
            [(-24.5, 0.5), (0.0475, 0.1225), (734.6, 1164.0), (0.6297, 0.7567), (-3.0, 17.0), (1e-5, 3e-5)]
        {
            for max in [3, 5, 8, 12] {
                let v = values(lo, hi, max);
                assert!(v.len() >= 2 && v.len() <= max, "{lo}..{hi} max {max}: {v:?}");
                assert!(is_125(&v), "{lo}..{hi}: {v:?}");
                assert!(v.iter().all(|&t| t >= lo - 1e-12 && t <= hi + 1e-12), "{v:?} outside {lo}..{hi}");
                let step = v[1] - v[0];
                // Covering: no room for another tick of the same step at either end.
                assert!(v[0] - step < lo && v[v.len() - 1] + step > hi, "{lo}..{hi}: {v:?}");
            }
        }
        assert_eq!(values(-24.5, 0.5, 6), [-20.0, -15.0, -10.0, -5.0, 0.0]);
        assert_eq!(values(0.0475, 0.1225, 8), [0.05, 0.06, 0.07, 0.08, 0.09, 0.1, 0.11, 0.12]);
        assert_eq!(values(5.0, 5.0, 5), [5.0]);
    }

    #[test]
    fn labels_have_the_decimals_of_the_step() {
        let labels: Vec<String> = nice_ticks(0.0475, 0.1225, 8).into_iter().map(|t| t.1).collect();
        assert_eq!(labels, ["0.05", "0.06", "0.07", "0.08", "0.09", "0.10", "0.11", "0.12"]);
        let labels: Vec<String> = nice_ticks(-24.5, 0.5, 6).into_iter().map(|t| t.1).collect();
        assert_eq!(labels, ["\u{2212}20", "\u{2212}15", "\u{2212}10", "\u{2212}5", "0"]);
        assert_eq!(format_tick(0.3000000000000001, -1), "0.3");
        assert_eq!(format_tick(2e6, 6), "2e6");
        assert_eq!(format_value(0.75374), "0.7537");
        assert_eq!(format_value(-0.00001234), "\u{2212}1.234e\u{2212}5");
        assert_eq!(format_value(1164.04), "1164");
    }

    #[test]
    fn log_ticks_use_decades() {
        let v: Vec<f64> = log_ticks(0.02, 0.2, 8).into_iter().map(|t| t.0).collect();
        assert_eq!(v, [0.02, 0.05, 0.1, 0.2]);
        let v: Vec<f64> = log_ticks(1e-4, 1.0, 6).into_iter().map(|t| t.0).collect();
        assert_eq!(v, [1e-4, 1e-3, 1e-2, 1e-1, 1.0]);
        let narrow: Vec<f64> = log_ticks(1.1, 1.9, 5).into_iter().map(|t| t.0).collect();
        assert!(narrow.len() >= 2 && is_125(&narrow), "{narrow:?}");
    }

    #[test]
    fn scales_place_ticks_at_their_values() {
        let s = Scale::linear(-24.5, 0.5, 100.0, 600.0);
        for t in s.ticks(6) {
            assert!((t.pos - (100.0 + 500.0 * ((t.value + 24.5) / 25.0) as f32)).abs() < 1e-3);
        }
        let log = Scale { lo: 0.01, hi: 1.0, p0: 0.0, p1: 200.0, log: true };
        assert!((log.pos(0.1) - 100.0).abs() < 1e-3);
        assert_eq!(log.minor_ticks().len(), 19, "1..9 x 0.01, 1..9 x 0.1, and 1");
        assert!(Scale::linear(0.0, 1.0, 0.0, 1.0).minor_ticks().is_empty());
        // Fitting thins long labels on a short axis.
        let short = Scale::linear(1000.0, 1010.0, 0.0, 60.0);
        let fitted = short.fitted_ticks(10, 10.0, true);
        assert!(fitted.len() < short.ticks(10).len() && !fitted.is_empty(), "{fitted:?}");
    }
}
