//! The section polar: parametric, or a tabulated one. Twin of `shaders/common/polar.wgsl`.

use crate::model::blade::FoilBlend;
use crate::model::design::{Design, PolarCoeffs};
use crate::model::table::PolarTable;
use std::f64::consts::PI;

/// Width of the blend from attached flow to the flat plate past each stall angle [rad].
pub const STALL_BLEND: f64 = 5.0 * PI / 180.0;
/// Mach number at which Prandtl-Glauert is capped.
pub const PG_MACH_CAP: f64 = 0.95;

/// Lift and drag of a section at one angle of attack, with their slopes along the angle
/// of attack (at constant Mach number) and along the Mach number (at constant angle):
/// what the Newton solves differentiate (the local Mach number of an annulus moves with
/// its inflow angle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionLoads {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// `d cl / d alpha` [1/rad].
    pub dcl: f64,
    /// `d cd / d alpha` [1/rad].
    pub dcd: f64,
    /// `d cl / d M`.
    pub dcl_dmach: f64,
    /// `d cd / d M`.
    pub dcd_dmach: f64,
    /// Distance along the angle of attack (at this Mach number) to the nearest angle
    /// where the slopes jump [rad]: within it the loads are smooth.
    pub smooth_alpha: f64,
    /// Distance along the Mach number (at this angle) to the nearest Mach number where
    /// the slopes jump.
    pub smooth_mach: f64,
    /// `d cl / d Re` (at constant angle and Mach number; 0 where the polar does not
    /// depend on the Reynolds number).
    pub dcl_dre: f64,
    /// `d cd / d Re`.
    pub dcd_dre: f64,
    /// Distance along the Reynolds number to the nearest one where the slopes jump (a
    /// table's Re rows and its clamped ends); infinite where nothing depends on Re.
    pub smooth_re: f64,
    /// Whether the angle is beyond a stall angle.
    pub stalled: bool,
}

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(alpha: f64) -> f64 {
    if alpha > -PI && alpha <= PI {
        return alpha;
    }
    let mut a = alpha % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// Compressible lift slope a_M (Prandtl-Glauert when compressibility is on).
pub fn lift_slope_at(p: &PolarCoeffs, mach: f64) -> f64 {
    if p.compressibility {
        let m = mach.min(PG_MACH_CAP);
        p.lift_slope / (1.0 - m * m).sqrt()
    } else {
        p.lift_slope
    }
}

/// `d a_M / d M` at lift slope `a_m`: `a_M M / (1 - M^2)` below the cap, 0 above it.
fn lift_slope_dmach(p: &PolarCoeffs, a_m: f64, mach: f64) -> f64 {
    if p.compressibility && mach < PG_MACH_CAP {
        a_m * mach / (1.0 - mach * mach)
    } else {
        0.0
    }
}

/// Drag-divergence increment `20 (M - M_crit)^4` above `M_crit` (compressibility on).
pub fn drag_rise(p: &PolarCoeffs, mach: f64) -> f64 {
    if p.compressibility && mach > p.mach_crit {
        20.0 * (mach - p.mach_crit).powi(4)
    } else {
        0.0
    }
}

/// `d/dM` of [`drag_rise`]: `80 (M - M_crit)^3` above `M_crit`.
fn drag_rise_dmach(p: &PolarCoeffs, mach: f64) -> f64 {
    if p.compressibility && mach > p.mach_crit {
        80.0 * (mach - p.mach_crit).powi(3)
    } else {
        0.0
    }
}

/// Stall angles (alpha_lo, alpha_hi) [rad] at lift slope `a_m`.
pub fn stall_angles(p: &PolarCoeffs, a_m: f64) -> (f64, f64) {
    (p.alpha0 + p.cl_min / a_m, p.alpha0 + p.cl_max / a_m)
}

/// Section lift and drag at angle of attack `alpha` [rad] and local Mach `mach`, with
/// their slopes. Along the Mach number the lift slope moves (Prandtl-Glauert), and with
/// it the stall angles `alpha0 + cl_max / a_M`, so the blend weight moves too.
#[inline(always)]
pub fn polar(p: &PolarCoeffs, alpha: f64, mach: f64) -> SectionLoads {
    let a_m = lift_slope_at(p, mach);
    let da_m = lift_slope_dmach(p, a_m, mach);
    let rise = drag_rise(p, mach);
    let drise = drag_rise_dmach(p, mach);
    if p.small_angle {
        // Textbook mode: linear lift, no stall, attached drag polar.
        let cl = a_m * (alpha - p.alpha0);
        let cd = p.cd0 + p.cd1 * alpha + p.cd2 * alpha * alpha + rise;
        let dcd = p.cd1 + 2.0 * p.cd2 * alpha;
        let dcl_dmach = da_m * (alpha - p.alpha0);
        let (smooth_alpha, smooth_mach) = (f64::INFINITY, mach_kink_distance(p, mach));
        return SectionLoads {
            cl,
            cd,
            dcl: a_m,
            dcd,
            dcl_dmach,
            dcd_dmach: drise,
            smooth_alpha,
            smooth_mach,
            dcl_dre: 0.0,
            dcd_dre: 0.0,
            smooth_re: f64::INFINITY,
            stalled: false,
        };
    }
    let alpha = wrap_angle(alpha);
    let cl_a = a_m * (alpha - p.alpha0);
    let cd_a = p.cd0 + p.cd1 * alpha + p.cd2 * alpha * alpha;
    let dcd_a = p.cd1 + 2.0 * p.cd2 * alpha;
    let (alpha_lo, alpha_hi) = stall_angles(p, a_m);
    // The lift clamp binds, and the blend starts, at the stall angles (the blend's end is
    // smooth: dw = 0 there); along the Mach number only the Prandtl-Glauert cap is a kink.
    let smooth_alpha = (alpha - alpha_hi).abs().min((alpha - alpha_lo).abs());
    let smooth_mach = mach_kink_distance(p, mach);
    // `past` grows away from the stall angle: d past / d alpha is `side`; along the Mach
    // number the stall angle `alpha0 + cl / a_M` moves by `-cl da_M / a_M^2`.
    let (past, side, dpast_dmach) = if alpha > alpha_hi {
        (alpha - alpha_hi, 1.0, p.cl_max * da_m / (a_m * a_m))
    } else if alpha < alpha_lo {
        (alpha_lo - alpha, -1.0, -p.cl_min * da_m / (a_m * a_m))
    } else {
        (0.0, 0.0, 0.0)
    };
    // The clamp of the attached lift: flat (no slope) where it binds.
    let (cl_c, dcl_c, dcl_c_dmach) = if cl_a > p.cl_max {
        (p.cl_max, 0.0, 0.0)
    } else if cl_a < p.cl_min {
        (p.cl_min, 0.0, 0.0)
    } else {
        (cl_a, a_m, da_m * (alpha - p.alpha0))
    };
    if past == 0.0 {
        // Attached flow: the blend weight is zero (and the flat plate is not needed).
        return SectionLoads {
            cl: cl_c,
            cd: cd_a + rise,
            dcl: dcl_c,
            dcd: dcd_a,
            dcl_dmach: dcl_c_dmach,
            dcd_dmach: drise,
            smooth_alpha,
            smooth_mach,
            dcl_dre: 0.0,
            dcd_dre: 0.0,
            smooth_re: f64::INFINITY,
            stalled: false,
        };
    }
    let t = (past / STALL_BLEND).clamp(0.0, 1.0);
    let w = t * t * (3.0 - 2.0 * t);
    // dw / d past, zero where the blend is complete.
    let dw_dpast = if t < 1.0 { 6.0 * t * (1.0 - t) / STALL_BLEND } else { 0.0 };
    let dw = dw_dpast * side;
    let dw_dmach = dw_dpast * dpast_dmach;
    let (sin_a, cos_a) = alpha.sin_cos();
    let cl_f = 2.0 * sin_a * cos_a;
    let cd_f = p.cd0 + 2.0 * sin_a * sin_a;
    // d(sin 2a)/da = 2 cos 2a; d(2 sin^2 a)/da = 2 sin 2a.
    let dcl_f = 2.0 * (cos_a * cos_a - sin_a * sin_a);
    let dcd_f = 2.0 * cl_f;
    let cl = (1.0 - w) * cl_c + w * cl_f;
    let cd = (1.0 - w) * cd_a + w * cd_f + rise;
    let dcl = (1.0 - w) * dcl_c + w * dcl_f + dw * (cl_f - cl_c);
    let dcd = (1.0 - w) * dcd_a + w * dcd_f + dw * (cd_f - cd_a);
    let dcl_dmach = (1.0 - w) * dcl_c_dmach + dw_dmach * (cl_f - cl_c);
    let dcd_dmach = dw_dmach * (cd_f - cd_a) + drise;
    SectionLoads {
        cl,
        cd,
        dcl,
        dcd,
        dcl_dmach,
        dcd_dmach,
        smooth_alpha,
        smooth_mach,
        dcl_dre: 0.0,
        dcd_dre: 0.0,
        smooth_re: f64::INFINITY,
        stalled: true,
    }
}

/// Distance of `mach` from the Prandtl-Glauert cap, where the lift slope stops changing
/// (the drag rise at `M_crit` is smooth to its third derivative); none without
/// compressibility.
fn mach_kink_distance(p: &PolarCoeffs, mach: f64) -> f64 {
    if p.compressibility {
        (mach - PG_MACH_CAP).abs()
    } else {
        f64::INFINITY
    }
}

/// Section loads of design `d` at local Mach `mach` and Reynolds number `re`, for the
/// airfoils `foil` of its station: its table when it has one, else the parametric polar
/// (which depends on neither `re` nor `foil`).
#[inline(always)]
pub fn section(d: &Design, foil: FoilBlend, alpha: f64, mach: f64, re: f64) -> SectionLoads {
    match d.table {
        Some(t) => table_polar_blend(t, foil, alpha, mach, re),
        None => polar(&d.polar, alpha, mach),
    }
}

/// Stall angles (alpha_lo, alpha_hi) [rad] of design `d` at local Mach `mach` and
/// Reynolds number `re`, for the airfoils `foil`.
pub fn section_stall_angles(d: &Design, foil: FoilBlend, mach: f64, re: f64) -> (f64, f64) {
    match d.table {
        Some(t) => {
            let (j, u) = mach_interval(t, mach);
            let k = (j + 1).min(t.mach.len() - 1);
            let nm = t.mach.len();
            let lerp = |v: &[f64], q: usize| v[q * nm + j] + u * (v[q * nm + k] - v[q * nm + j]);
            let (q, v, _) = re_interval(t, re);
            let of_foil = |s: &[f64], f: u32| {
                let q = f as usize * t.re_rows() + q;
                let a = lerp(s, q);
                if t.re.len() < 2 {
                    a
                } else {
                    a + v * (lerp(s, q + 1) - a)
                }
            };
            let both = |s: &[f64]| {
                let a = of_foil(s, foil.a);
                if foil.w == 0.0 {
                    a
                } else {
                    a + foil.w * (of_foil(s, foil.b) - a)
                }
            };
            (both(&t.stall_lo), both(&t.stall_hi))
        }
        None => stall_angles(&d.polar, lift_slope_at(&d.polar, mach)),
    }
}

/// Index `i` of the interval `alpha[i]..alpha[i + 1]` holding `a` (binary search; the
/// WGSL twin runs the same loop) and the fraction along it.
pub fn alpha_interval(t: &PolarTable, a: f64) -> (usize, f64) {
    let n = t.alpha.len();
    let a = a.clamp(t.alpha[0], t.alpha[n - 1]);
    let (mut lo, mut hi) = (0usize, n - 1);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if t.alpha[mid] <= a {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let width = t.alpha[hi] - t.alpha[lo];
    let f = if width > 0.0 { ((a - t.alpha[lo]) / width).clamp(0.0, 1.0) } else { 0.0 };
    (lo, f)
}

/// Mach interval `j` (the row below) and fraction `u`, clamped at the table's ends
/// (`u = 0` on a single-Mach table).
pub fn mach_interval(t: &PolarTable, mach: f64) -> (usize, f64) {
    let (j, u, _) = mach_interval_slope(t, mach);
    (j, u)
}

/// [`mach_interval`] with `du / dM`: `1 / (M[j+1] - M[j])` inside the table's Mach range,
/// 0 where the fraction is clamped (beyond its ends, or a single-Mach table).
fn mach_interval_slope(t: &PolarTable, mach: f64) -> (usize, f64, f64) {
    let m = &t.mach;
    let n = m.len();
    if n == 1 || mach <= m[0] {
        return (0, 0.0, 0.0);
    }
    if mach >= m[n - 1] {
        return (n - 2, 1.0, 0.0);
    }
    let mut j = 0;
    while j + 2 < n && m[j + 1] <= mach {
        j += 1;
    }
    let inv = 1.0 / (m[j + 1] - m[j]);
    (j, ((mach - m[j]) * inv).clamp(0.0, 1.0), inv)
}

/// Distance of `mach` from the nearest Mach number of the table (of the interval `j`
/// holding it, or the end it is clamped to); none on a single-Mach table.
fn mach_node_distance(t: &PolarTable, j: usize, mach: f64) -> f64 {
    let m = &t.mach;
    if m.len() == 1 {
        return f64::INFINITY;
    }
    (mach - m[j]).abs().min((m[j + 1] - mach).abs())
}

/// Re row `q` (the row below), the fraction `v` along `ln Re` to row `q + 1`, and
/// `dv / dRe`: clamped at the table's Reynolds numbers (`v` 0 or 1, slope 0 beyond its
/// ends; `(0, 0, 0)` on a table of one Re row).
pub fn re_interval(t: &PolarTable, re: f64) -> (usize, f64, f64) {
    let r = &t.re;
    let n = r.len();
    if n < 2 || re <= r[0] {
        return (0, 0.0, 0.0);
    }
    if re >= r[n - 1] {
        return (n - 2, 1.0, 0.0);
    }
    let mut q = 0;
    while q + 2 < n && r[q + 1] <= re {
        q += 1;
    }
    let (lo, hi) = (r[q].ln(), r[q + 1].ln());
    let inv = 1.0 / (hi - lo);
    (q, ((re.ln() - lo) * inv).clamp(0.0, 1.0), inv / re)
}

/// Distance of `re` from the nearest Reynolds number of the table (of the interval `q`
/// holding it, or the end it is clamped to); infinite on a table of one Re row.
fn re_node_distance(t: &PolarTable, q: usize, re: f64) -> f64 {
    if t.re.len() < 2 {
        return f64::INFINITY;
    }
    (re - t.re[q]).abs().min((t.re[q + 1] - re).abs())
}

/// The loads of one row of a table (at angle interval `i`, fraction `f`, Mach row `j`,
/// fraction `u`, slope `du`), or of a blend of rows (in Re, between airfoils), with its
/// stall angles.
struct RowLoads {
    cl: f64,
    cd: f64,
    dcl: f64,
    dcd: f64,
    dcl_dmach: f64,
    dcd_dmach: f64,
    dcl_dre: f64,
    dcd_dre: f64,
    lo: f64,
    hi: f64,
}

impl RowLoads {
    /// `self + w (b - self)`, every value and slope.
    fn mix(&self, b: &RowLoads, w: f64) -> RowLoads {
        let mix = |x: f64, y: f64| x + w * (y - x);
        RowLoads {
            cl: mix(self.cl, b.cl),
            cd: mix(self.cd, b.cd),
            dcl: mix(self.dcl, b.dcl),
            dcd: mix(self.dcd, b.dcd),
            dcl_dmach: mix(self.dcl_dmach, b.dcl_dmach),
            dcd_dmach: mix(self.dcd_dmach, b.dcd_dmach),
            dcl_dre: mix(self.dcl_dre, b.dcl_dre),
            dcd_dre: mix(self.dcd_dre, b.dcd_dre),
            lo: mix(self.lo, b.lo),
            hi: mix(self.hi, b.hi),
        }
    }
}

fn row_loads(t: &PolarTable, q: usize, (i, f): (usize, f64), (j, u, du): (usize, f64, f64)) -> RowLoads {
    let na = t.alpha.len();
    let nm = t.mach.len();
    let (j, k) = (q * nm + j, q * nm + (j + 1).min(nm - 1));
    let at = |v: &[f64], row: usize| v[row * na + i] + f * (v[row * na + i + 1] - v[row * na + i]);
    // The slope of the interval (piecewise linear in alpha), interpolated in Mach.
    let width = t.alpha[i + 1] - t.alpha[i];
    let slope = |v: &[f64], row: usize| {
        if width > 0.0 {
            (v[row * na + i + 1] - v[row * na + i]) / width
        } else {
            0.0
        }
    };
    let (cl_j, cl_k) = (at(&t.cl, j), at(&t.cl, k));
    let (cd_j, cd_k) = (at(&t.cd, j), at(&t.cd, k));
    RowLoads {
        cl: cl_j + u * (cl_k - cl_j),
        cd: cd_j + u * (cd_k - cd_j),
        dcl: slope(&t.cl, j) + u * (slope(&t.cl, k) - slope(&t.cl, j)),
        dcd: slope(&t.cd, j) + u * (slope(&t.cd, k) - slope(&t.cd, j)),
        dcl_dmach: du * (cl_k - cl_j),
        dcd_dmach: du * (cd_k - cd_j),
        dcl_dre: 0.0,
        dcd_dre: 0.0,
        lo: t.stall_lo[j] + u * (t.stall_lo[k] - t.stall_lo[j]),
        hi: t.stall_hi[j] + u * (t.stall_hi[k] - t.stall_hi[j]),
    }
}

/// Lift and drag of a one-airfoil table at angle `alpha` [rad] within -pi..pi (not
/// wrapped: the angles -pi and pi are both its own), Mach `mach` and Reynolds number
/// `re`, without drag scaling: the values `PolarTable::merge` samples.
pub fn table_point(t: &PolarTable, alpha: f64, mach: f64, re: f64) -> (f64, f64) {
    let ai = alpha_interval(t, alpha);
    let mi = mach_interval_slope(t, mach);
    let l = foil_loads(t, 0, ai, mi, re_interval(t, re));
    (l.cl, l.cd)
}

/// Tabulated section loads of the table's first airfoil (see [`table_polar_blend`]).
pub fn table_polar(t: &PolarTable, alpha: f64, mach: f64, re: f64) -> SectionLoads {
    table_polar_blend(t, FoilBlend::default(), alpha, mach, re)
}

/// Tabulated section loads: linear in alpha (wrapped to (-pi, pi]), in Mach (clamped at
/// the table's Mach ends) and in `ln Re` between its Re rows (clamped to the nearest row
/// outside its Reynolds numbers), then blended linearly between the airfoils `foil`,
/// with `re_scaling` applied to the drag. Stalled beyond the table's stall angles (its
/// cl maximum and minimum around the zero-lift angle), interpolated in Mach, Re and
/// airfoil the same way.
pub fn table_polar_blend(t: &PolarTable, foil: FoilBlend, alpha: f64, mach: f64, re: f64) -> SectionLoads {
    let alpha = wrap_angle(alpha);
    let ai = alpha_interval(t, alpha);
    let mi = mach_interval_slope(t, mach);
    let (i, j) = (ai.0, mi.0);
    // Piecewise linear: the slopes jump at every node, in angle and in Mach number.
    let smooth_alpha = (alpha - t.alpha[i]).abs().min((t.alpha[i + 1] - alpha).abs());
    let smooth_mach = mach_node_distance(t, j, mach);
    let re_i = re_interval(t, re);
    let a = foil_loads(t, foil.a, ai, mi, re_i);
    let l = if foil.w == 0.0 { a } else { a.mix(&foil_loads(t, foil.b, ai, mi, re_i), foil.w) };
    let mut s = SectionLoads {
        cl: l.cl,
        cd: l.cd,
        dcl: l.dcl,
        dcd: l.dcd,
        dcl_dmach: l.dcl_dmach,
        dcd_dmach: l.dcd_dmach,
        smooth_alpha,
        smooth_mach,
        dcl_dre: l.dcl_dre,
        dcd_dre: l.dcd_dre,
        smooth_re: if t.re.len() >= 2 { re_node_distance(t, re_i.0, re) } else { f64::INFINITY },
        stalled: alpha > l.hi || alpha < l.lo,
    };
    if let Some(sc) = t.re_scaling {
        let (k, dk) = sc.factor(re);
        s.dcd_dre = dk * s.cd;
        s.cd *= k;
        s.dcd *= k;
        s.dcd_dmach *= k;
        // The factor is held below the floor: its slope jumps there.
        s.smooth_re = (re - crate::model::table::RE_SCALING_FLOOR).abs();
    }
    s
}

/// The loads of airfoil `foil` of a table (angle interval `ai`, Mach interval `mi`, Re
/// interval `re_i`: `(q, v, dv)`), interpolated in `ln Re`, with its stall angles.
fn foil_loads(
    t: &PolarTable,
    foil: u32,
    ai: (usize, f64),
    mi: (usize, f64, f64),
    (q, v, dv): (usize, f64, f64),
) -> RowLoads {
    let row0 = foil as usize * t.re_rows();
    let a = row_loads(t, row0 + q, ai, mi);
    if t.re.len() < 2 {
        return a;
    }
    let b = row_loads(t, row0 + q + 1, ai, mi);
    RowLoads { dcl_dre: dv * (b.cl - a.cl), dcd_dre: dv * (b.cd - a.cd), ..a.mix(&b, v) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coeffs() -> PolarCoeffs {
        PolarCoeffs {
            lift_slope: 5.73,
            alpha0: 0.0,
            cd0: 0.011,
            cd1: -0.025,
            cd2: 0.65,
            cl_max: 1.4,
            cl_min: -1.2,
            mach_crit: 0.72,
            compressibility: false,
            small_angle: false,
        }
    }

    #[test]
    fn attached_flow_is_linear() {
        let p = coeffs();
        let s = polar(&p, 0.1, 0.3);
        assert!((s.cl - 0.573).abs() < 1e-12);
        assert!((s.cd - (0.011 - 0.0025 + 0.0065)).abs() < 1e-12);
        assert!(!s.stalled);
    }

    #[test]
    fn continuous_over_the_full_circle() {
        let p = coeffs();
        let n = 200_000;
        let mut prev = polar(&p, -PI + 1e-9, 0.0);
        for i in 1..=n {
            let a = -PI + 2.0 * PI * i as f64 / n as f64;
            let s = polar(&p, a, 0.0);
            assert!(s.cl.is_finite() && s.cd.is_finite());
            assert!((s.cl - prev.cl).abs() < 2e-3, "cl jumps at {a}");
            assert!((s.cd - prev.cd).abs() < 2e-3, "cd jumps at {a}");
            prev = s;
        }
    }

    #[test]
    fn flat_plate_far_past_stall_and_reverse_flow_lift_sign() {
        let p = coeffs();
        let s = polar(&p, 60f64.to_radians(), 0.0);
        assert!((s.cl - (120f64.to_radians()).sin()).abs() < 1e-12);
        assert!(s.stalled);
        // Reverse flow at small positive pitch: alpha near 180 deg - small: cl = sin(2 alpha) < 0.
        let s = polar(&p, PI - 0.1, 0.0);
        assert!(s.cl < 0.0);
    }

    /// The slopes against central differences of the values, over the full circle, in
    /// attached flow, through both blends and on the flat plate (away from the kinks of
    /// the lift clamp and the blend ends, where the slope jumps).
    #[test]
    fn slopes_are_the_derivatives_of_the_values() {
        let mut p = coeffs();
        p.compressibility = true;
        let h = 1e-6;
        let (lo, hi) = stall_angles(&p, lift_slope_at(&p, 0.4));
        let kinks = [lo, hi, lo - STALL_BLEND, hi + STALL_BLEND, PI, -PI];
        let n = 20_000;
        for i in 0..n {
            let a = -PI + 2.0 * PI * (i as f64 + 0.5) / n as f64;
            if kinks.iter().any(|k| (a - k).abs() < 1e-4) {
                continue;
            }
            let s = polar(&p, a, 0.4);
            let (up, down) = (polar(&p, a + h, 0.4), polar(&p, a - h, 0.4));
            let (dcl, dcd) = ((up.cl - down.cl) / (2.0 * h), (up.cd - down.cd) / (2.0 * h));
            assert!((s.dcl - dcl).abs() < 1e-6 * (1.0 + dcl.abs()), "dcl at {a}: {} vs {dcl}", s.dcl);
            assert!((s.dcd - dcd).abs() < 1e-6 * (1.0 + dcd.abs()), "dcd at {a}: {} vs {dcd}", s.dcd);
        }
        p.small_angle = true;
        let s = polar(&p, 0.1, 0.4);
        assert_eq!(s.dcl, lift_slope_at(&p, 0.4));
        assert!((s.dcd - (p.cd1 + 0.2 * p.cd2)).abs() < 1e-15);
    }

    /// A tabulated polar's slopes are each interval's slope, interpolated in Mach like
    /// the values: the central difference inside an interval.
    #[test]
    fn table_slopes_are_the_interval_slopes() {
        use crate::model::table::Curve;
        let a: Vec<f64> = (-20..=20).map(|x| f64::from(x) * 1.5).collect();
        let curve = |mach: f64, f: &dyn Fn(f64) -> f64| Curve {
            mach,
            alpha_deg: a.clone(),
            values: a.iter().map(|&x| f(x)).collect(),
        };
        let t = PolarTable::build(
            "t.csv".into(),
            "csv",
            vec![curve(0.2, &|x| 0.1 * x - 0.001 * x * x), curve(0.6, &|x| 0.12 * x)],
            vec![curve(0.2, &|x| 0.01 + 1e-4 * x * x), curve(0.6, &|x| 0.012 + 2e-4 * x * x)],
            0.0,
        )
        .unwrap();
        let h = 1e-7;
        for deg in [-25.3, -7.1, 0.4, 3.3, 11.9, 26.0] {
            let x = f64::to_radians(deg);
            let s = table_polar(&t, x, 0.45, 0.0);
            let (up, down) = (table_polar(&t, x + h, 0.45, 0.0), table_polar(&t, x - h, 0.45, 0.0));
            assert!((s.dcl - (up.cl - down.cl) / (2.0 * h)).abs() < 1e-6, "dcl at {deg} deg");
            assert!((s.dcd - (up.cd - down.cd) / (2.0 * h)).abs() < 1e-6, "dcd at {deg} deg");
        }
    }

    /// The Mach slopes against central differences in Mach, attached, through the stall
    /// blend (where the stall angles move with the Mach number) and above M_crit.
    #[test]
    fn mach_slopes_are_the_derivatives_of_the_values() {
        let mut p = coeffs();
        p.compressibility = true;
        let h = 1e-6;
        for &(alpha, mach) in &[(0.05, 0.4), (-0.1, 0.6), (0.27, 0.5), (-0.25, 0.3), (0.6, 0.8), (0.1, 0.85)]
        {
            let s = polar(&p, alpha, mach);
            let (up, down) = (polar(&p, alpha, mach + h), polar(&p, alpha, mach - h));
            let (dcl, dcd) = ((up.cl - down.cl) / (2.0 * h), (up.cd - down.cd) / (2.0 * h));
            assert!(
                (s.dcl_dmach - dcl).abs() < 1e-6 * (1.0 + dcl.abs()),
                "at {alpha}, {mach}: {} vs {dcl}",
                s.dcl_dmach
            );
            assert!(
                (s.dcd_dmach - dcd).abs() < 1e-6 * (1.0 + dcd.abs()),
                "at {alpha}, {mach}: {} vs {dcd}",
                s.dcd_dmach
            );
        }
    }

    #[test]
    fn compressibility_raises_slope_and_drag() {
        let mut p = coeffs();
        p.compressibility = true;
        assert!((lift_slope_at(&p, 0.6) - 5.73 / 0.8).abs() < 1e-12);
        assert_eq!(drag_rise(&p, 0.7), 0.0);
        assert!((drag_rise(&p, 0.82) - 20.0 * 0.1f64.powi(4)).abs() < 1e-15);
    }
}
