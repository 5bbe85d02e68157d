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
//! is a set of curves over (Re, Mach). The evaluated grid (`PolarTable`) has one Re row
//! per Reynolds number (each an alpha x Mach grid as above, on the union of every set's
//! angles and Mach numbers, so that resampling loses nothing) and is interpolated
//! linearly in `ln Re` between the rows, clamped to the nearest row outside the table's
//! Reynolds numbers. A single Reynolds number's curves (one Re, or none given) make one
//! row: the table as it always was, independent of Re unless [`ReScaling`] is given.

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
/// Largest number of Reynolds numbers of a table (its Re rows).
pub const MAX_TABLE_RES: usize = 32;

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
    /// Lift coefficient, `cl[(q * mach.len() + m) * alpha.len() + i]` (Re row `q`, Mach
    /// row `m`, angle `i`).
    pub cl: Vec<f64>,
    /// Drag coefficient, same layout.
    pub cd: Vec<f64>,
    /// Negative stall angle [rad] per Re row and Mach number (`q * mach.len() + m`).
    pub stall_lo: Vec<f64>,
    /// Positive stall angle [rad], same layout.
    pub stall_hi: Vec<f64>,
    /// Nominal values for the starting guesses (of the first Re row).
    pub nominal: Nominal,
    /// The Reynolds numbers of the Re rows, strictly increasing: several (the table is
    /// interpolated in `ln Re`), one (a single-Re file that gives its Reynolds number),
    /// or none (a single row without one). One row either way below two.
    pub re: Vec<f64>,
    /// The drag scaling of a single-Re table (`[airfoil] re_scaling`).
    pub re_scaling: Option<ReScaling>,
    /// Airfoils: the tables of a blade table's `[airfoil.NAME]`s on one grid (1 for the
    /// one polar of `[airfoil] table`), outermost in the layout of `cl`, `cd` and the
    /// stall angles: row `foil * re_rows() + q`.
    pub foils: usize,
    /// The files whose curves were extended to the full circle.
    pub extended_files: Vec<PathBuf>,
}

/// `[airfoil] re_scaling = { re_ref, exponent }`: a single-Re table's drag scaled with
/// the station's Reynolds number as CCBlade.jl's `SkinFriction(Re0, p)` does it,
/// `cd *= (re_ref / Re)^exponent` (lift unchanged; exponent 0.5 laminar, about 0.2
/// turbulent flat-plate friction).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReScaling {
    /// Reynolds number where the table's drag holds unscaled.
    pub re_ref: f64,
    /// Exponent of `re_ref / Re`.
    pub exponent: f64,
}

/// Relative gap below which two tables' nodes are one node of the grid they are merged on.
pub const MERGE_GAP: f64 = 1e-12;

/// Reynolds number below which [`ReScaling`] holds its factor (a station at rest,
/// `Re = 0`, gets the factor of `Re = 1`, finite).
pub const RE_SCALING_FLOOR: f64 = 1.0;

impl ReScaling {
    /// The factor `(re_ref / Re)^exponent` and its derivative along `Re` (zero below
    /// [`RE_SCALING_FLOOR`], where the factor is held).
    pub fn factor(&self, re: f64) -> (f64, f64) {
        let r = re.max(RE_SCALING_FLOOR);
        let k = (self.re_ref / r).powf(self.exponent);
        let dk = if re > RE_SCALING_FLOOR { -self.exponent * k / r } else { 0.0 };
        (k, dk)
    }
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
        lift: Vec<Curve>,
        drag: Vec<Curve>,
        cd_offset: f64,
    ) -> Result<PolarTable, String> {
        PolarTable::build_rows(file, format, vec![(lift, drag)], Vec::new(), cd_offset)
    }

    /// [`PolarTable::build`] of several Re rows: `rows[q]` the lift and drag curves at
    /// Reynolds number `re[q]` (`re` strictly increasing, or empty with one row). Every
    /// row is sampled on the union of all rows' angles and Mach numbers.
    pub fn build_rows(
        file: PathBuf,
        format: &'static str,
        rows: Vec<(Vec<Curve>, Vec<Curve>)>,
        re: Vec<f64>,
        cd_offset: f64,
    ) -> Result<PolarTable, String> {
        let mut extended = false;
        let mut sets = Vec::with_capacity(rows.len());
        for (mut lift, mut drag) in rows {
            lift.sort_by(|a, b| a.mach.total_cmp(&b.mach));
            drag.sort_by(|a, b| a.mach.total_cmp(&b.mach));
            extended |= lift.iter().chain(&drag).any(|c| !c.is_full_circle());
            let lift: Vec<Curve> = lift.iter().map(|c| c.extended(Coefficient::Lift)).collect();
            let drag: Vec<Curve> = drag.iter().map(|c| c.extended(Coefficient::Drag)).collect();
            sets.push((lift, drag));
        }
        let curves = || sets.iter().flat_map(|(l, d)| l.iter().chain(d));
        let mach = union(curves().map(|c| c.mach).collect());
        let alpha_deg = union(curves().flat_map(|c| c.alpha_deg.iter().copied()).collect());
        let na = alpha_deg.len();
        if mach.len() > MAX_TABLE_MACHS {
            return Err(format!("the table holds {} Mach numbers; at most {MAX_TABLE_MACHS}", mach.len()));
        }
        if na.saturating_mul(mach.len()).saturating_mul(sets.len()) > MAX_TABLE_VALUES {
            return Err(format!("the table holds more than {MAX_TABLE_VALUES} values"));
        }
        let mut cl = Vec::with_capacity(na * mach.len() * sets.len());
        let mut cd = Vec::with_capacity(na * mach.len() * sets.len());
        for (lift, drag) in &sets {
            for &m in &mach {
                cl.extend(alpha_deg.iter().map(|&a| across_mach(lift, m, a)));
                cd.extend(alpha_deg.iter().map(|&a| across_mach(drag, m, a) + cd_offset));
            }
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
            nominal: Nominal { lift_slope: 0.0, alpha0: 0.0, cl_max: 0.0, cl_min: 0.0 },
            re,
            re_scaling: None,
            foils: 1,
            extended_files: Vec::new(),
        };
        if extended {
            t.extended_files.push(t.file.clone());
        }
        t.find_stall_angles();
        Ok(t)
    }

    /// The stall angles of every row and the nominal values of the first.
    fn find_stall_angles(&mut self) {
        let t = self;
        let na = t.alpha.len();
        t.stall_lo.clear();
        t.stall_hi.clear();
        let mut nominal = None;
        for m in 0..t.mach.len() * t.re_rows() * t.foils {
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
    }

    /// The tables `tables` (one per airfoil, each of one airfoil, all with the same drag
    /// scaling or none) on one grid: every table sampled at the union of their angles, Mach
    /// numbers and Reynolds numbers by its own interpolation, which the union grid
    /// reproduces exactly (each of its cells lies within one cell of every table, where
    /// that table is multilinear). The stall angles are found again on the union grid's
    /// rows. Errors are phrased for the user.
    pub fn merge(tables: &[PolarTable]) -> Result<PolarTable, String> {
        let first = &tables[0];
        if tables.len() == 1 {
            return Ok(first.clone());
        }
        if tables.iter().any(|t| t.re_scaling != first.re_scaling) {
            return Err("the airfoils' tables scale their drag differently: give every [airfoil.NAME] the same re_scaling, or none".into());
        }
        // Values within `MERGE_GAP` of each other (one angle in degrees converted by two
        // files' readers) are one node.
        let all = |f: fn(&PolarTable) -> &Vec<f64>| {
            let mut v = union(tables.iter().flat_map(|t| f(t).iter().copied()).collect());
            v.dedup_by(|b, a| *b - *a <= MERGE_GAP * a.abs().max(1.0));
            v
        };
        let (alpha, mach, re) = (all(|t| &t.alpha), all(|t| &t.mach), all(|t| &t.re));
        let rows = mach.len() * re.len().max(1) * tables.len();
        if mach.len() > MAX_TABLE_MACHS || re.len() > MAX_TABLE_RES {
            return Err(format!(
                "the airfoils' tables hold {} Mach numbers and {} Reynolds numbers together; at most {MAX_TABLE_MACHS} and {MAX_TABLE_RES}",
                mach.len(),
                re.len()
            ));
        }
        if alpha.len().saturating_mul(rows) > MAX_TABLE_VALUES {
            return Err(format!("the airfoils' tables hold more than {MAX_TABLE_VALUES} values on one grid"));
        }
        let (mut cl, mut cd) =
            (Vec::with_capacity(alpha.len() * rows), Vec::with_capacity(alpha.len() * rows));
        let res: Vec<f64> = if re.is_empty() { vec![0.0] } else { re.clone() };
        for t in tables {
            for &r in &res {
                for &m in &mach {
                    for &a in &alpha {
                        let (l, d) = crate::cpu::polar::table_point(t, a, m, r);
                        cl.push(l);
                        cd.push(d);
                    }
                }
            }
        }
        let mut t = PolarTable {
            file: first.file.clone(),
            format: first.format,
            mach,
            alpha,
            cl,
            cd,
            stall_lo: Vec::new(),
            stall_hi: Vec::new(),
            nominal: first.nominal,
            re,
            re_scaling: first.re_scaling,
            foils: tables.len(),
            extended_files: tables.iter().flat_map(|t| t.extended_files.iter().cloned()).collect(),
        };
        t.find_stall_angles();
        Ok(t)
    }

    /// Number of Re rows (one below two Reynolds numbers).
    pub fn re_rows(&self) -> usize {
        self.re.len().max(1)
    }

    /// Whether the table's loads depend on the Reynolds number (several Re rows, or a
    /// drag scaling).
    pub fn depends_on_re(&self) -> bool {
        self.re.len() > 1 || self.re_scaling.is_some()
    }

    /// Zero-lift angle and stall angles (lo, hi) [rad] of row `m` (Re row times Mach
    /// rows plus Mach row): the rising zero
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

    /// Whether some curve was extended to the full circle.
    pub fn extended(&self) -> bool {
        !self.extended_files.is_empty()
    }

    /// One line for stderr when the table was extended.
    pub fn extension_notice(&self) -> Option<String> {
        self.extended().then(|| {
            let files: Vec<String> = self.extended_files.iter().map(|f| f.display().to_string()).collect();
            let (what, verb) = if files.len() > 1 { ("polar tables", "do") } else { ("polar table", "does") };
            format!(
                "notice: {what} {} {verb} not cover -180..180 deg; extended to the full circle by a {EXTENSION_BLEND_DEG} deg blend to the flat plate",
                files.join(", ")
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
    /// The evaluated table of the curves: one Reynolds number's curves give exactly
    /// [`PolarTable::build`] of them, with their Reynolds number; curves at several
    /// Reynolds numbers (each given, distinct, at most [`MAX_TABLE_RES`]) give one Re
    /// row each, in increasing Re. Errors are phrased for the user (the caller adds the
    /// file and line).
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
                t.re = one.re.into_iter().collect();
                Ok(t)
            }
            sets => {
                if sets.len() > MAX_TABLE_RES {
                    return Err(format!(
                        "the table holds {} Reynolds numbers; at most {MAX_TABLE_RES}",
                        sets.len()
                    ));
                }
                let mut rows: Vec<(f64, &ReynoldsCurves)> = Vec::with_capacity(sets.len());
                for (k, s) in sets.iter().enumerate() {
                    let re = s.re.ok_or_else(|| {
                        format!(
                            "table {} (line {}) gives no Reynolds number: a table of several Reynolds numbers needs one for each",
                            k + 1,
                            s.line
                        )
                    })?;
                    rows.push((re, s));
                }
                rows.sort_by(|a, b| a.0.total_cmp(&b.0));
                if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
                    return Err(format!(
                        "two tables (lines {} and {}) have the same Reynolds number {:e}",
                        w[0].1.line, w[1].1.line, w[0].0
                    ));
                }
                let re = rows.iter().map(|r| r.0).collect();
                let curves = rows.iter().map(|(_, s)| (s.lift.clone(), s.drag.clone())).collect();
                PolarTable::build_rows(self.file.clone(), self.format, curves, re, cd_offset)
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
        assert!(t.extended());
    }

    #[test]
    fn curves_at_one_reynolds_number_build_the_table_as_before() {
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
        assert_eq!(t, PolarTable { re: vec![2e5], ..built });
        let three = PolarCurves { sets: vec![set(Some(5e4)), set(Some(1e5)), set(None)], ..one.clone() };
        let e = three.table(0.0).unwrap_err();
        assert!(e.starts_with("table 3 (line 3) gives no Reynolds number"), "{e}");
        let twice = PolarCurves { sets: vec![set(Some(5e4)), set(Some(5e4))], ..one.clone() };
        assert!(twice.table(0.0).unwrap_err().contains("the same Reynolds number 5e4"));
        assert!(PolarCurves { sets: Vec::new(), ..three }.table(0.0).is_err());
    }

    /// Several Reynolds numbers: one row each in increasing Re, on the union of the
    /// rows' angles, each row exactly its own curves (linear between its nodes).
    #[test]
    fn curves_at_several_reynolds_numbers_make_one_row_each() {
        let set = |re: f64, line: usize, a: &[f64], cl: &[f64]| ReynoldsCurves {
            re: Some(re),
            line,
            lift: vec![curve(a, cl)],
            drag: vec![curve(a, &vec![0.01; a.len()])],
        };
        let c = PolarCurves {
            file: "t.dat".into(),
            format: "AeroDyn",
            sets: vec![
                set(2e5, 20, &[-10.0, 0.0, 10.0], &[-1.0, 0.0, 1.0]),
                set(5e4, 3, &[-10.0, 5.0, 10.0], &[-0.8, 0.4, 0.8]),
            ],
        };
        let t = c.table(0.0).unwrap();
        assert_eq!(t.re, vec![5e4, 2e5]);
        assert_eq!((t.re_rows(), t.mach.len()), (2, 1));
        let na = t.alpha.len();
        assert_eq!(t.cl.len(), 2 * na);
        assert_eq!(t.stall_hi.len(), 2);
        let at = |q: usize, deg: f64| {
            let i = t.alpha.iter().position(|&x| (x - deg.to_radians()).abs() < 1e-12).unwrap();
            t.cl[q * na + i]
        };
        // Row 0 is the 5e4 set: 0.4 at 5 deg, and -0.8 + 0.8 * 10/15 at 0 deg.
        assert!((at(0, 5.0) - 0.4).abs() < 1e-15 && (at(0, 0.0) - (-0.8 + 0.08 * 10.0)).abs() < 1e-15);
        // Row 1 is the 2e5 set, sampled at the other set's 5 deg node: 0.5.
        assert!((at(1, 5.0) - 0.5).abs() < 1e-15 && at(1, 0.0) == 0.0);
        assert!(t.depends_on_re());
    }
}
