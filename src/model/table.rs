//! A tabulated section polar (`[airfoil] table = "..."`): cl and cd on one alpha x Mach
//! grid, interpolated linearly in alpha and linearly in Mach (clamped at the table's
//! Mach ends). The evaluation is `cpu::polar::table_polar` (WGSL twin `section_polar` in
//! `shaders/common/section_table.wgsl`); the readers of the file formats are in
//! `sweep::table`.
//!
//! Building the grid from the curves of a file:
//! - every curve (one coefficient at one Mach number) that does not cover -180..180 deg
//!   is extended to the full circle: past its last (first) angle it blends to the flat
//!   plate `cl = sin 2a`, `cd = cd_min + 2 sin^2 a` (`cd_min` the curve's least drag) with
//!   a smoothstep weight over `EXTENSION_BLEND_DEG` (or the gap to +-180 deg when that is
//!   shorter), sampled every degree or finer. The extended curve is continuous and
//!   equals the flat plate at +-180 deg;
//! - the grid is the union of every curve's angles and Mach numbers; each curve is
//!   linear between its own nodes, so resampling it onto the union grid loses nothing:
//!   the interpolation is exactly linear in alpha on each curve and linear in Mach
//!   between the curves.
//!
//! Reynolds number: a file's curves come as [`PolarCurves`], a set of [`ReynoldsCurves`]
//! (lift and drag at one Reynolds number, one or several Mach numbers each), so a polar
//! is a set of curves over (Re, Mach). The evaluated grid (`PolarTable`) is built from a
//! single Reynolds number's curves (one Re, or none given: the table as it always was);
//! [`PolarCurves::table`] refuses curves at several Reynolds numbers until the
//! interpolation in Re is built on both paths.

use std::f64::consts::PI;
use std::path::PathBuf;

/// Width of the blend from a table's last angle to the flat plate [deg].
pub const EXTENSION_BLEND_DEG: f64 = 20.0;
/// Largest node spacing of the extension [deg].
pub const EXTENSION_STEP_DEG: f64 = 1.0;
/// Half-width of the window around the zero-lift angle where the stall angles (the
/// angles of the table's cl maximum and minimum) are searched [deg].
pub const STALL_WINDOW_DEG: f64 = 30.0;
/// Largest number of Mach numbers of a table.
pub const MAX_TABLE_MACHS: usize = 64;
/// Largest Mach number of a table.
pub const TABLE_MACH_MAX: f64 = 10.0;
/// Largest |cl| of a table.
pub const TABLE_CL_MAX: f64 = 10.0;
/// Largest cd of a table (cd >= 0: negative drag is refused, `cd_offset` included).
pub const TABLE_CD_MAX: f64 = 10.0;
/// Largest number of grid values (alpha nodes times Mach numbers) of a table.
pub const MAX_TABLE_VALUES: usize = 1 << 20;
/// Largest Reynolds number of a table (a Reynolds number of 0 in a file means none
/// given).
pub const TABLE_RE_MAX: f64 = 1e10;

/// Which coefficient a curve holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coefficient {
    /// Lift.
    Lift,
    /// Drag.
    Drag,
}

/// One coefficient against alpha at one Mach number, as read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Mach number of the curve.
    pub mach: f64,
    /// Angles of attack [deg], strictly increasing, within -180..180.
    pub alpha_deg: Vec<f64>,
    /// The coefficient at each angle.
    pub values: Vec<f64>,
}

impl Curve {
    /// Linear interpolation at `a` [deg] (clamped to the curve's ends).
    pub fn at(&self, a: f64) -> f64 {
        let x = &self.alpha_deg;
        let n = x.len();
        if a <= x[0] {
            return self.values[0];
        }
        if a >= x[n - 1] {
            return self.values[n - 1];
        }
        let i = x.partition_point(|&v| v <= a).clamp(1, n - 1) - 1;
        let t = (a - x[i]) / (x[i + 1] - x[i]);
        self.values[i] + t * (self.values[i + 1] - self.values[i])
    }

    /// Whether the curve covers -180..180 deg.
    pub fn is_full_circle(&self) -> bool {
        self.alpha_deg[0] <= -180.0 && *self.alpha_deg.last().expect("a curve has nodes") >= 180.0
    }

    /// The curve extended to -180..180 deg (see the module docs); unchanged when it
    /// covers the full circle already.
    pub fn extended(&self, kind: Coefficient) -> Curve {
        let cd_min = self.values.iter().copied().fold(f64::INFINITY, f64::min);
        let plate = |a_deg: f64| {
            let a = a_deg.to_radians();
            match kind {
                Coefficient::Lift => (2.0 * a).sin(),
                Coefficient::Drag => cd_min + 2.0 * a.sin().powi(2),
            }
        };
        // Nodes from the end `a_e` (value `v_e`) outward to `edge` (+-180).
        let side = |a_e: f64, v_e: f64, edge: f64| -> Vec<(f64, f64)> {
            let gap = (edge - a_e).abs();
            if gap <= 0.0 {
                return Vec::new();
            }
            let width = EXTENSION_BLEND_DEG.min(gap);
            let n = (gap / EXTENSION_STEP_DEG).ceil().max(1.0) as usize;
            (1..=n)
                .map(|k| {
                    let s = gap * k as f64 / n as f64;
                    let a = if k == n { edge } else { a_e + (edge - a_e).signum() * s };
                    let t = (s / width).clamp(0.0, 1.0);
                    let w = t * t * (3.0 - 2.0 * t);
                    (a, (1.0 - w) * v_e + w * plate(a))
                })
                .collect()
        };
        let n = self.alpha_deg.len();
        let mut lo = side(self.alpha_deg[0], self.values[0], -180.0);
        lo.reverse();
        let hi = side(self.alpha_deg[n - 1], self.values[n - 1], 180.0);
        let mut alpha_deg: Vec<f64> = lo.iter().map(|p| p.0).collect();
        let mut values: Vec<f64> = lo.iter().map(|p| p.1).collect();
        alpha_deg.extend_from_slice(&self.alpha_deg);
        values.extend_from_slice(&self.values);
        alpha_deg.extend(hi.iter().map(|p| p.0));
        values.extend(hi.iter().map(|p| p.1));
        Curve { mach: self.mach, alpha_deg, values }
    }
}

/// Nominal attached-flow values of a table, for the closed-form starting guesses of the
/// solvers (`lift_slope`, `alpha0_deg`, `cl_max`, `cl_min` take these values).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nominal {
    /// Lift slope at the zero-lift angle [1/rad] (over +-2 deg), at the lowest Mach.
    pub lift_slope: f64,
    /// Zero-lift angle [rad] at the lowest Mach.
    pub alpha0: f64,
    /// cl at the positive stall angle, at the lowest Mach.
    pub cl_max: f64,
    /// cl at the negative stall angle, at the lowest Mach.
    pub cl_min: f64,
}

/// A tabulated polar on its alpha x Mach grid.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarTable {
    /// The file it was read from.
    pub file: PathBuf,
    /// The file's format, in words.
    pub format: &'static str,
    /// Mach numbers, strictly increasing (one: the table does not depend on Mach).
    pub mach: Vec<f64>,
    /// Angles of attack [rad], strictly increasing from -pi to pi.
    pub alpha: Vec<f64>,
    /// Lift coefficient, `cl[m * alpha.len() + i]`.
    pub cl: Vec<f64>,
    /// Drag coefficient, same layout.
    pub cd: Vec<f64>,
    /// Negative stall angle [rad] per Mach number.
    pub stall_lo: Vec<f64>,
    /// Positive stall angle [rad] per Mach number.
    pub stall_hi: Vec<f64>,
    /// Some curve was extended to the full circle.
    pub extended: bool,
    /// Nominal values for the starting guesses.
    pub nominal: Nominal,
    /// The Reynolds number of the curves, where the file gives one (not used by the
    /// evaluation yet).
    pub re: Option<f64>,
}

fn union(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Linear interpolation in Mach between the curves (sorted by Mach), clamped.
fn across_mach(curves: &[Curve], mach: f64, a_deg: f64) -> f64 {
    let n = curves.len();
    if n == 1 || mach <= curves[0].mach {
        return curves[0].at(a_deg);
    }
    if mach >= curves[n - 1].mach {
        return curves[n - 1].at(a_deg);
    }
    let j = curves.partition_point(|c| c.mach <= mach).clamp(1, n - 1) - 1;
    let u = (mach - curves[j].mach) / (curves[j + 1].mach - curves[j].mach);
    let (a, b) = (curves[j].at(a_deg), curves[j + 1].at(a_deg));
    a + u * (b - a)
}

impl PolarTable {
    /// Builds the grid from lift and drag curves (each non-empty, with at least two
    /// strictly increasing angles within -180..180 deg, finite values, distinct Mach
    /// numbers per coefficient). `cd_offset` is added to every drag value after the
    /// extension. Errors are phrased for the user (the caller adds the file name).
    pub fn build(
        file: PathBuf,
        format: &'static str,
        mut lift: Vec<Curve>,
        mut drag: Vec<Curve>,
        cd_offset: f64,
    ) -> Result<PolarTable, String> {
        lift.sort_by(|a, b| a.mach.total_cmp(&b.mach));
        drag.sort_by(|a, b| a.mach.total_cmp(&b.mach));
        let extended = lift.iter().chain(&drag).any(|c| !c.is_full_circle());
        let lift: Vec<Curve> = lift.iter().map(|c| c.extended(Coefficient::Lift)).collect();
        let drag: Vec<Curve> = drag.iter().map(|c| c.extended(Coefficient::Drag)).collect();
        let mach = union(lift.iter().chain(&drag).map(|c| c.mach).collect());
        let alpha_deg = union(lift.iter().chain(&drag).flat_map(|c| c.alpha_deg.iter().copied()).collect());
        let na = alpha_deg.len();
        if mach.len() > MAX_TABLE_MACHS {
            return Err(format!("the table holds {} Mach numbers; at most {MAX_TABLE_MACHS}", mach.len()));
        }
        if na.saturating_mul(mach.len()) > MAX_TABLE_VALUES {
            return Err(format!("the table holds more than {MAX_TABLE_VALUES} values"));
        }
        let mut cl = Vec::with_capacity(na * mach.len());
        let mut cd = Vec::with_capacity(na * mach.len());
        for &m in &mach {
            cl.extend(alpha_deg.iter().map(|&a| across_mach(&lift, m, a)));
            cd.extend(alpha_deg.iter().map(|&a| across_mach(&drag, m, a) + cd_offset));
        }
        let mut alpha: Vec<f64> = alpha_deg.iter().map(|a| a.to_radians()).collect();
        alpha[0] = -PI;
        alpha[na - 1] = PI;
        let mut t = PolarTable {
            file,
            format,
            mach,
            alpha,
            cl,
            cd,
            stall_lo: Vec::new(),
            stall_hi: Vec::new(),
            extended,
            nominal: Nominal { lift_slope: 0.0, alpha0: 0.0, cl_max: 0.0, cl_min: 0.0 },
            re: None,
        };
        let mut nominal = None;
        for m in 0..t.mach.len() {
            let (alpha0, lo, hi) = t.attached_range(m);
            t.stall_lo.push(lo);
            t.stall_hi.push(hi);
            if m == 0 {
                let row = &t.cl[..na];
                let at = |a: f64| {
                    let a = a.clamp(-PI, PI);
                    let i = t.alpha.partition_point(|&v| v <= a).clamp(1, na - 1) - 1;
                    let s = (a - t.alpha[i]) / (t.alpha[i + 1] - t.alpha[i]);
                    row[i] + s * (row[i + 1] - row[i])
                };
                let h = 2f64.to_radians();
                let slope = (at(alpha0 + h) - at(alpha0 - h)) / (2.0 * h);
                nominal = Some(Nominal {
                    // Bounded so that the closed-form guesses stay finite on odd tables.
                    lift_slope: slope.clamp(0.5, 20.0),
                    alpha0,
                    cl_max: at(hi).max(0.1),
                    cl_min: at(lo).min(-0.1),
                });
            }
        }
        t.nominal = nominal.expect("a table has a Mach number");
        Ok(t)
    }

    /// Zero-lift angle and stall angles (lo, hi) [rad] of Mach row `m`: the rising zero
    /// crossing of cl nearest 0 deg within +-`STALL_WINDOW_DEG` (0 when there is none),
    /// and the angles of the largest and smallest cl node within `STALL_WINDOW_DEG` above
    /// and below it.
    fn attached_range(&self, m: usize) -> (f64, f64, f64) {
        let na = self.alpha.len();
        let row = &self.cl[m * na..(m + 1) * na];
        let w = STALL_WINDOW_DEG.to_radians();
        let mut alpha0 = None::<f64>;
        for i in 0..na - 1 {
            if row[i] <= 0.0 && row[i + 1] > 0.0 {
                let a =
                    self.alpha[i] + (self.alpha[i + 1] - self.alpha[i]) * (-row[i]) / (row[i + 1] - row[i]);
                if a.abs() <= w && alpha0.is_none_or(|b| a.abs() < b.abs()) {
                    alpha0 = Some(a);
                }
            }
        }
        let alpha0 = alpha0.unwrap_or(0.0);
        let (mut hi, mut cl_hi) = (alpha0, f64::NEG_INFINITY);
        let (mut lo, mut cl_lo) = (alpha0, f64::INFINITY);
        for (&a, &c) in self.alpha.iter().zip(row) {
            if a >= alpha0 && a <= alpha0 + w && c > cl_hi {
                (hi, cl_hi) = (a, c);
            }
            if a <= alpha0 && a >= alpha0 - w && c < cl_lo {
                (lo, cl_lo) = (a, c);
            }
        }
        (alpha0, lo, hi)
    }

    /// One line for stderr when the table was extended.
    pub fn extension_notice(&self) -> Option<String> {
        self.extended.then(|| {
            format!(
                "notice: polar table {} does not cover -180..180 deg; extended to the full circle by a {EXTENSION_BLEND_DEG} deg blend to the flat plate",
                self.file.display()
            )
        })
    }
}

/// The lift and drag curves of a polar at one Reynolds number.
#[derive(Clone, Debug, PartialEq)]
pub struct ReynoldsCurves {
    /// The Reynolds number, where the file gives one.
    pub re: Option<f64>,
    /// The line of the file where these curves begin (1-based), for messages.
    pub line: usize,
    /// Lift curves, one per Mach number (distinct Mach numbers).
    pub lift: Vec<Curve>,
    /// Drag curves, one per Mach number (distinct Mach numbers; not necessarily those
    /// of the lift curves, as in C81 files).
    pub drag: Vec<Curve>,
}

/// A polar as read from a file: curves over (Reynolds number, Mach number).
#[derive(Clone, Debug, PartialEq)]
pub struct PolarCurves {
    /// The file it was read from.
    pub file: PathBuf,
    /// The file's format, in words.
    pub format: &'static str,
    /// The curves at each Reynolds number, in the file's order (distinct Reynolds
    /// numbers; at least one set).
    pub sets: Vec<ReynoldsCurves>,
}

impl PolarCurves {
    /// The evaluated table of a single Reynolds number's curves: exactly
    /// [`PolarTable::build`] of them, with their Reynolds number. Curves at several
    /// Reynolds numbers are refused (one line) until the interpolation in Re is built;
    /// errors are phrased for the user (the caller adds the file and line).
    pub fn table(&self, cd_offset: f64) -> Result<PolarTable, String> {
        match self.sets.as_slice() {
            [] => Err("the table holds no curves".into()),
            [one] => {
                let mut t = PolarTable::build(
                    self.file.clone(),
                    self.format,
                    one.lift.clone(),
                    one.drag.clone(),
                    cd_offset,
                )?;
                t.re = one.re;
                Ok(t)
            }
            sets => {
                let res: Vec<String> =
                    sets.iter().map(|s| s.re.map_or("none given".into(), |re| format!("{re:e}"))).collect();
                Err(format!(
                    "this table holds {} Reynolds numbers ({}); Reynolds-number interpolation is not built yet: give the curves of one Reynolds number",
                    sets.len(),
                    res.join(", ")
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(alpha: &[f64], values: &[f64]) -> Curve {
        Curve { mach: 0.0, alpha_deg: alpha.to_vec(), values: values.to_vec() }
    }

    #[test]
    fn extension_is_continuous_and_meets_the_flat_plate() {
        let c = curve(&[-10.0, 0.0, 10.0], &[-1.0, 0.0, 1.0]).extended(Coefficient::Lift);
        assert_eq!(c.alpha_deg[0], -180.0);
        assert_eq!(*c.alpha_deg.last().unwrap(), 180.0);
        assert!(c.alpha_deg.windows(2).all(|w| w[1] > w[0]));
        // Continuous at the junction: the first extension node is within one step's change.
        let i = c.alpha_deg.iter().position(|&a| a == 10.0).unwrap();
        assert_eq!(c.values[i], 1.0);
        assert!((c.values[i + 1] - 1.0).abs() < 0.01, "{}", c.values[i + 1]);
        // Past the blend: the flat plate.
        let at40 = c.at(40.0);
        assert!((at40 - 80f64.to_radians().sin()).abs() < 1e-3, "{at40}");
        assert!(c.at(180.0).abs() < 1e-12 && c.at(-180.0).abs() < 1e-12);
        // Sampled continuity over the whole circle.
        let mut prev = c.at(-180.0);
        for k in 1..=36000 {
            let v = c.at(-180.0 + k as f64 * 0.01);
            assert!((v - prev).abs() < 2e-3, "jump at {}", -180.0 + k as f64 * 0.01);
            prev = v;
        }
        let d = curve(&[-10.0, 0.0, 10.0], &[0.02, 0.01, 0.02]).extended(Coefficient::Drag);
        assert!((d.at(90.0) - 2.01).abs() < 1e-9);
        assert!((d.at(-180.0) - 0.01).abs() < 1e-9);
    }

    #[test]
    fn nominal_values_and_stall_angles() {
        let a: Vec<f64> = (-20..=20).map(f64::from).collect();
        let cl: Vec<f64> = a
            .iter()
            .map(|&x| if x.abs() <= 12.0 { 0.1 * (x + 1.0) } else { 1.3 * x.signum() - 0.02 * x })
            .collect();
        let cd = vec![0.01; a.len()];
        let t = PolarTable::build(
            "t.csv".into(),
            "csv",
            vec![Curve { mach: 0.0, alpha_deg: a.clone(), values: cl }],
            vec![Curve { mach: 0.0, alpha_deg: a, values: cd }],
            0.0,
        )
        .unwrap();
        assert!((t.nominal.alpha0 - (-1f64).to_radians()).abs() < 1e-12);
        assert!((t.nominal.lift_slope - 0.1 * 180.0 / PI).abs() < 1e-9);
        assert!((t.stall_hi[0] - 12f64.to_radians()).abs() < 1e-12);
        assert!((t.stall_lo[0] - (-12f64).to_radians()).abs() < 1e-12);
        assert!((t.nominal.cl_max - 1.3).abs() < 1e-12);
        assert!(t.extended);
    }

    #[test]
    fn curves_at_one_reynolds_number_build_the_table_others_are_refused() {
        let a = [-10.0, 0.0, 10.0];
        let set = |re: Option<f64>| ReynoldsCurves {
            re,
            line: 3,
            lift: vec![curve(&a, &[-1.0, 0.0, 1.0])],
            drag: vec![curve(&a, &[0.02, 0.01, 0.02])],
        };
        let one = PolarCurves { file: "t.dat".into(), format: "AeroDyn", sets: vec![set(Some(2e5))] };
        let t = one.table(0.001).unwrap();
        let built = PolarTable::build(
            "t.dat".into(),
            "AeroDyn",
            one.sets[0].lift.clone(),
            one.sets[0].drag.clone(),
            0.001,
        )
        .unwrap();
        assert_eq!(t, PolarTable { re: Some(2e5), ..built });
        let three = PolarCurves { sets: vec![set(Some(5e4)), set(Some(1e5)), set(None)], ..one };
        let e = three.table(0.0).unwrap_err();
        assert!(e.starts_with("this table holds 3 Reynolds numbers (5e4, 1e5, none given)"), "{e}");
        assert!(e.contains("not built yet"), "{e}");
        assert!(PolarCurves { sets: Vec::new(), ..three }.table(0.0).is_err());
    }
}
