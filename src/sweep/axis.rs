//! Axis values: a list, or `{ from, to, steps[, spacing] }` computed as
//! `from + i step`, `step = (to - from) / (steps - 1)` (never by repeated addition), ends exact.

use crate::model::params::Param;

/// One swept parameter and its values, in sweep order.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The parameter swept.
    pub param: Param,
    /// Its values.
    pub values: Vec<f64>,
}

/// Spacing of a `{ from, to, steps }` range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    /// Equal steps.
    Linear,
    /// Equal ratios (`from`, `to` > 0).
    Log,
}

/// The `steps` values of a range, both ends included exactly.
pub fn range_values(from: f64, to: f64, steps: usize, spacing: Spacing) -> Vec<f64> {
    if steps == 1 {
        return vec![from];
    }
    let last = (steps - 1) as f64;
    let step = (to - from) / last;
    let log_step = (to.ln() - from.ln()) / last;
    (0..steps)
        .map(|i| {
            if i == steps - 1 {
                return to;
            }
            match spacing {
                Spacing::Linear => from + i as f64 * step,
                Spacing::Log => (from.ln() + i as f64 * log_step).exp(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ends_exact() {
        let v = range_values(-24.0, 0.0, 25, Spacing::Linear);
        assert_eq!(v.len(), 25);
        assert_eq!(v[0], -24.0);
        assert_eq!(v[24], 0.0);
        assert!((v[12] + 12.0).abs() < 1e-12);
    }

    #[test]
    fn log_ratios_equal() {
        let v = range_values(1.0, 1000.0, 4, Spacing::Log);
        assert!((v[1] - 10.0).abs() < 1e-9 && (v[2] - 100.0).abs() < 1e-9);
        assert_eq!(v[3], 1000.0);
    }
}
