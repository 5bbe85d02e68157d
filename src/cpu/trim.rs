//! Trim of the collective to a thrust target. Twin of `trim` in `shaders/hover.wgsl`.
//!
//! CT rises with collective until stall. The search starts from the uniform-inflow
//! closed form, brackets the target by secant steps (never past `THETA_MAX`), and
//! refines with Brent. When CT stops rising before the target is reached, a
//! golden-section search finds the maximum thrust: a target above it is
//! `thrust_unreachable`, reported at the collective of maximum thrust.

use crate::cpu::annulus::Station;
use crate::cpu::brent::brent;
use crate::cpu::inflow::ideal_induced_inflow;
use crate::cpu::polar::lift_slope_at;
use crate::cpu::rotor::{rotor_loads, RotorLoads};
use crate::model::design::Design;

/// Highest collective the trim searches [rad] (60 deg).
pub const THETA_MAX: f64 = 60.0 * std::f64::consts::PI / 180.0;
/// Lowest collective the trim searches [rad] (-30 deg).
pub const THETA_MIN: f64 = -30.0 * std::f64::consts::PI / 180.0;
/// Collective tolerance of the Brent refinement [rad].
pub const THETA_TOL: f64 = 1e-12;
/// Largest collective step while searching upward [rad] (3 deg): small enough never to
/// step over the stall peak of CT onto the rising flat-plate branch beyond it.
pub const MAX_UP_STEP: f64 = 3.0 * std::f64::consts::PI / 180.0;
/// Relative tolerance on CT at the trimmed collective.
pub const CT_REL_TOL: f64 = 1e-10;
/// Bound on secant steps while bracketing (30 steps of 3 deg span the whole range).
pub const MAX_BRACKET_STEPS: u32 = 40;
/// Golden-section iterations of the maximum-thrust search.
pub const GOLDEN_ITER: u32 = 60;

/// The trimmed state.
#[derive(Clone, Copy, Debug)]
pub struct TrimOutcome {
    /// Collective theta_75 [rad].
    pub theta_75: f64,
    /// Loads at that collective.
    pub loads: RotorLoads,
    /// The trim met its tolerance.
    pub converged: bool,
    /// The target exceeds the maximum thrust (or lies below the thrust at `THETA_MIN`).
    pub unreachable: bool,
}

/// Closed-form starting collective and dCT/dtheta_75 (uniform inflow, linear lift), the
/// angle of attack part capped below stall so that the search starts on the attached
/// branch of CT(theta_75).
fn initial_estimate(d: &Design, ct: f64) -> (f64, f64) {
    let a = lift_slope_at(&d.polar, 0.75 * d.tip_mach());
    let sa = d.solidity * a;
    // A mean lift coefficient 6 CT / sigma beyond 0.9 cl_max is past the stall peak.
    let ct = ct.min(0.15 * d.solidity * d.polar.cl_max);
    let li = ideal_induced_inflow(ct, d.lambda_c).max(1e-4);
    let alpha = 6.0 * ct / sa;
    let theta = alpha + 1.5 * (d.lambda_c + li) + d.polar.alpha0;
    let slope = (sa / 6.0) / (1.0 + sa / (16.0 * li));
    (theta.clamp(THETA_MIN, THETA_MAX), slope)
}

/// Solves `CT(theta_75) = ct_target`. Converged means the collective bracket closed
/// and CT meets the target to `CT_REL_TOL`.
pub fn trim(d: &Design, stations: &[Station], ct_target: f64) -> TrimOutcome {
    let eval = |theta: f64| {
        let loads = rotor_loads(d, stations, theta);
        (loads.ct - ct_target, loads)
    };
    let met = |root: &crate::cpu::brent::Root<RotorLoads>| {
        root.converged && root.aux.converged && root.fx.abs() <= CT_REL_TOL * ct_target
    };
    let (theta0, slope) = initial_estimate(d, ct_target);
    let (f0, l0) = eval(theta0);
    // (theta, f, loads) of the two latest points, `lo` below `hi` in theta.
    let theta1 = (theta0 - f0 / slope).clamp(THETA_MIN, (theta0 + MAX_UP_STEP).min(THETA_MAX));
    let (f1, l1) = if theta1 != theta0 { eval(theta1) } else { (f0, l0) };
    let mut lo = (theta0, f0, l0);
    let mut hi = (theta1, f1, l1);
    if lo.0 > hi.0 {
        std::mem::swap(&mut lo, &mut hi);
    }
    let mut steps = 0;
    while (lo.1 > 0.0) == (hi.1 > 0.0) && lo.1 != 0.0 && hi.1 != 0.0 {
        steps += 1;
        let rising = hi.1 > lo.1;
        if lo.1 < 0.0 {
            // Below target: go up, unless CT stopped rising (a maximum lies near).
            if !rising && hi.0 > lo.0 {
                return max_thrust(eval, lo, hi, ct_target);
            }
            if hi.0 >= THETA_MAX || steps > MAX_BRACKET_STEPS {
                return TrimOutcome { theta_75: hi.0, loads: hi.2, converged: true, unreachable: true };
            }
            let secant = if rising { -hi.1 * (hi.0 - lo.0) / (hi.1 - lo.1) } else { 0.0 };
            let step = (1.5 * secant).max(1f64.to_radians()).min(MAX_UP_STEP);
            let theta = (hi.0 + step).min(THETA_MAX);
            let (f, l) = eval(theta);
            lo = hi;
            hi = (theta, f, l);
        } else {
            // Above target: go down.
            if lo.0 <= THETA_MIN || steps > MAX_BRACKET_STEPS {
                return TrimOutcome { theta_75: lo.0, loads: lo.2, converged: true, unreachable: true };
            }
            let secant = if rising { lo.1 * (hi.0 - lo.0) / (hi.1 - lo.1) } else { 0.0 };
            let step = (1.5 * secant).max(1f64.to_radians()).max(hi.0 - lo.0);
            let theta = (lo.0 - step).max(THETA_MIN);
            let (f, l) = eval(theta);
            hi = lo;
            lo = (theta, f, l);
        }
    }
    let root = brent(eval, lo.0, lo.1, lo.2, hi.0, hi.1, hi.2, THETA_TOL, 100);
    TrimOutcome { theta_75: root.x, loads: root.aux, converged: met(&root), unreachable: false }
}

/// Golden-section search for the maximum of CT between the points before and after a
/// fall of CT; then either refines the trim below the maximum or flags the target
/// unreachable at the maximum.
fn max_thrust(
    eval: impl Fn(f64) -> (f64, RotorLoads),
    lo: (f64, f64, RotorLoads),
    hi: (f64, f64, RotorLoads),
    ct_target: f64,
) -> TrimOutcome {
    // The maximum lies left of `hi`; widen left by one interval so it is inside.
    let width = hi.0 - lo.0;
    let a0 = (lo.0 - width).max(THETA_MIN);
    let (mut a, mut b) = (a0, hi.0);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let mut p1 = eval(x1);
    let mut p2 = eval(x2);
    for _ in 0..GOLDEN_ITER {
        if p1.0 > p2.0 {
            b = x2;
            x2 = x1;
            p2 = p1;
            x1 = b - g * (b - a);
            p1 = eval(x1);
        } else {
            a = x1;
            x1 = x2;
            p1 = p2;
            x2 = a + g * (b - a);
            p2 = eval(x2);
        }
    }
    let (theta_max, best) = if p1.0 > p2.0 { (x1, p1) } else { (x2, p2) };
    if best.0 < 0.0 {
        return TrimOutcome { theta_75: theta_max, loads: best.1, converged: true, unreachable: true };
    }
    // Reachable: CT crosses the target left of the maximum, from a point below target.
    let left = if lo.0 < theta_max {
        (lo.0, lo.1, lo.2)
    } else {
        let (f, l) = eval(a0);
        (a0, f, l)
    };
    if left.1 > 0.0 {
        return TrimOutcome { theta_75: theta_max, loads: best.1, converged: false, unreachable: false };
    }
    let root = brent(&eval, left.0, left.1, left.2, theta_max, best.0, best.1, THETA_TOL, 100);
    let converged = root.converged && root.aux.converged && root.fx.abs() <= CT_REL_TOL * ct_target;
    TrimOutcome { theta_75: root.x, loads: root.aux, converged, unreachable: false }
}
