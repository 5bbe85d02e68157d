//! Trim of the collective to a thrust target. Twin of `trim` in `shaders/hover.wgsl`.
//!
//! CT rises with collective until stall. Newton on `theta_75` with `dCT/dtheta_75` from
//! the same rotor pass (`RotorLoads::dct_dtheta`), every annulus warm-started from its
//! root at the previous iterate (`cpu::rotor::rotor_loads_warm`). The search starts
//! from the uniform-inflow closed form, whose pass only steers and is solved loosely
//! (`Accuracy::Loose`, CT to about 1e-9: see `LOOSE_CT_REL`), and steps toward the
//! target (upward by at most `MAX_UP_STEP`, never past `THETA_MAX`); once two iterates
//! straddle the target, Newton stays inside their bracket and bisects where a step would
//! leave it. When CT stops rising before the target is reached, a golden-section search
//! finds the maximum thrust: a target above it is `thrust_unreachable`, reported at the
//! collective of maximum thrust.

use crate::cpu::annulus::{Accuracy, Station};
use crate::cpu::inflow::ideal_induced_inflow;
use crate::cpu::polar::lift_slope_at;
use crate::cpu::rotor::{rotor_loads_warm_to, RotorLoads, WarmStart};
use crate::model::design::Design;

/// Highest collective the trim searches [rad] (60 deg).
pub const THETA_MAX: f64 = 60.0 * std::f64::consts::PI / 180.0;
/// Lowest collective the trim searches [rad] (-30 deg).
pub const THETA_MIN: f64 = -30.0 * std::f64::consts::PI / 180.0;
/// Collective tolerance of the bracketed refinement [rad]: a bracket this narrow ends it.
pub const THETA_TOL: f64 = 1e-12;
/// Largest collective step while searching upward [rad] (3 deg): small enough never to
/// step over the stall peak of CT onto the rising flat-plate branch beyond it.
pub const MAX_UP_STEP: f64 = 3.0 * std::f64::consts::PI / 180.0;
/// Relative tolerance on CT at the trimmed collective.
pub const CT_REL_TOL: f64 = 1e-10;
/// Targets below this CT are met to `CT_REL_TOL * CT_TOL_FLOOR` absolute: a zero-thrust
/// target (`thrust_coefficient = 0`) has no relative tolerance.
pub const CT_TOL_FLOOR: f64 = 1e-6;
/// Largest Newton step on the collective at the trimmed collective [rad].
pub const THETA_STEP_TOL: f64 = 1e-9;
/// Bound on the search steps before the target is bracketed (30 steps of 3 deg span the
/// whole range).
pub const MAX_BRACKET_STEPS: u32 = 40;
/// Bound on the rotor passes of the bracketed refinement.
pub const MAX_REFINE_PASSES: u32 = 100;
/// How much steeper than the slopes at its ends a fall of CT between two iterates must
/// be to count as a jump rather than as a maximum passed.
pub const JUMP_RATIO: f64 = 10.0;
/// Step down from a point above the target where CT does not rise [rad] (1 deg).
pub const DOWN_STEP: f64 = std::f64::consts::PI / 180.0;
/// The first pass is solved loosely ([`Accuracy::Loose`]: CT to about 1e-9 relative),
/// unless CT there lies within this of the target (relative, with `CT_TOL_FLOOR`): then it
/// might end the trim, and the pass is taken again, exactly.
pub const LOOSE_CT_REL: f64 = 1e-6;
/// Golden-section iterations of the maximum-thrust search: 0.618^34 ~ 8e-8 of the
/// interval (at most two upward steps, 0.1 rad), about the 1e-8 rad to which CT's
/// rounding fixes a maximum (`sqrt(eps CT / CT'')`); further iterations only compare
/// values equal to rounding.
pub const GOLDEN_ITER: u32 = 34;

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
    /// Rotor passes the trim took.
    pub passes: u32,
    /// Residual evaluations of all its annulus solves.
    pub evaluations: u32,
}

/// Closed-form starting collective (uniform inflow, linear lift), the angle of attack
/// part capped below stall so that the search starts on the attached branch of
/// CT(theta_75).
fn initial_estimate(d: &Design, ct: f64) -> f64 {
    let a = lift_slope_at(&d.polar, 0.75 * d.tip_mach());
    let sa = d.solidity * a;
    // A mean lift coefficient 6 CT / sigma beyond 0.9 cl_max is past the stall peak.
    let ct = ct.min(0.15 * d.solidity * d.polar.cl_max);
    let li = ideal_induced_inflow(ct, d.lambda_c).max(1e-4);
    let alpha = 6.0 * ct / sa;
    let theta = alpha + 1.5 * (d.lambda_c + li) + d.polar.alpha0;
    theta.clamp(THETA_MIN, THETA_MAX)
}

/// One iterate: the collective, CT minus the target, the loads.
#[derive(Clone, Copy, Debug)]
struct Point {
    theta: f64,
    f: f64,
    loads: RotorLoads,
}

/// The rotor passes of one trim, each warm-started from the one before.
struct Passes<'a, 'd> {
    d: &'a Design<'d>,
    stations: &'a [Station],
    warm: &'a mut [WarmStart],
    ct_target: f64,
    /// Passes and residual evaluations so far.
    count: u32,
    evaluations: u32,
}

impl Passes<'_, '_> {
    fn eval(&mut self, theta: f64) -> Point {
        self.eval_to(theta, Accuracy::Slopes)
    }

    fn eval_to(&mut self, theta: f64, accuracy: Accuracy) -> Point {
        let loads = rotor_loads_warm_to(self.d, self.stations, theta, self.warm, accuracy);
        self.count += 1;
        self.evaluations += loads.evaluations;
        Point { theta, f: loads.ct - self.ct_target, loads }
    }

    /// Every annulus converged, CT is on target, and the Newton step from there is within
    /// `THETA_STEP_TOL` (where CT(theta) is flat, CT on target alone leaves the collective
    /// loose).
    fn met(&self, p: &Point) -> bool {
        p.loads.converged
            && p.f.abs() <= CT_REL_TOL * self.ct_target.max(CT_TOL_FLOOR)
            && p.f.abs() <= THETA_STEP_TOL * p.loads.dct_dtheta.abs()
    }

    /// The outcome at `p`.
    fn outcome(&self, p: &Point, converged: bool, unreachable: bool) -> TrimOutcome {
        let (passes, evaluations) = (self.count, self.evaluations);
        TrimOutcome { theta_75: p.theta, loads: p.loads, converged, unreachable, passes, evaluations }
    }

    /// `p` as the answer: converged where it meets the target.
    fn done(&self, p: &Point) -> TrimOutcome {
        self.outcome(p, self.met(p), false)
    }

    /// `p` as the answer for an unreachable target.
    fn unreachable(&self, p: &Point) -> TrimOutcome {
        self.outcome(p, true, true)
    }
}

/// Solves `CT(theta_75) = ct_target`, with `warm` (one per station) as the annuli's
/// memory between passes. Converged means every annulus converged, CT meets the target
/// to `CT_REL_TOL` and the Newton step is within `THETA_STEP_TOL`.
pub fn trim(d: &Design, stations: &[Station], warm: &mut [WarmStart], ct_target: f64) -> TrimOutcome {
    warm.iter_mut().for_each(|w| *w = WarmStart::default());
    let mut passes = Passes { d, stations, warm, ct_target, count: 0, evaluations: 0 };
    // The first pass only steers (its CT, slope and roots), except where it lies so near
    // the target that it might end the trim, or at a bound of the range (where it may be
    // the answer): there it is exact.
    let theta = initial_estimate(d, ct_target);
    let inside = theta > THETA_MIN && theta < THETA_MAX;
    let mut p = passes.eval_to(theta, if inside { Accuracy::Loose } else { Accuracy::Slopes });
    if inside && p.f.abs() <= LOOSE_CT_REL * ct_target.max(CT_TOL_FLOOR) {
        p = passes.eval(theta);
    }
    let mut prev: Option<Point> = None;
    for _ in 0..=MAX_BRACKET_STEPS {
        if p.f == 0.0 || passes.met(&p) {
            return passes.done(&p);
        }
        if let Some(q) = prev.filter(|q| (q.f > 0.0) != (p.f > 0.0)) {
            // The target lies between the last two iterates.
            return refine(&mut passes, q, p);
        }
        let dct = p.loads.dct_dtheta;
        let next = if p.f < 0.0 {
            // Below target: go up, unless CT stopped rising (a maximum lies near): its
            // slope says so, or CT fell from the iterate below. A fall far steeper than
            // the slopes at both ends is a jump (an annulus changing roots), not a
            // maximum: the search goes on.
            let falls = prev.is_some_and(|q| {
                let fall = (q.f - p.f) / (p.theta - q.theta);
                q.theta < p.theta && fall >= 0.0 && fall <= JUMP_RATIO * q.loads.dct_dtheta.max(dct)
            });
            if dct <= 0.0 || falls {
                let lo = match prev.filter(|q| q.theta < p.theta) {
                    Some(q) => q,
                    None => passes.eval((p.theta - MAX_UP_STEP).max(THETA_MIN)),
                };
                match max_thrust(&mut passes, lo, p) {
                    MaxThrust::Done(outcome) => return outcome,
                    // CT rises again past a dip, above the maximum: the search goes on.
                    MaxThrust::Beyond(max, beyond) => {
                        prev = Some(max);
                        p = beyond;
                        continue;
                    }
                }
            }
            if p.theta >= THETA_MAX {
                return passes.unreachable(&p);
            }
            (p.theta + (-p.f / dct).min(MAX_UP_STEP)).min(THETA_MAX)
        } else {
            // Above target: go down.
            if p.theta <= THETA_MIN {
                return passes.unreachable(&p);
            }
            let step = if dct > 0.0 { -p.f / dct } else { -DOWN_STEP };
            (p.theta + step).max(THETA_MIN)
        };
        prev = Some(p);
        p = passes.eval(next);
    }
    passes.unreachable(&p)
}

/// Newton inside the bracket of `other` and `start` (CT minus target of opposite signs),
/// from `start`, bisecting where a step would leave the bracket or fails to halve every
/// second step. Ends when CT meets the target, or the bracket closes to `THETA_TOL`
/// (not converged unless CT meets the target there).
fn refine(passes: &mut Passes, other: Point, start: Point) -> TrimOutcome {
    let (mut lo, mut hi) = if start.f < 0.0 { (start, other) } else { (other, start) };
    let mut p = start;
    let (mut step_last, mut step_before) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..MAX_REFINE_PASSES {
        if p.f == 0.0 || passes.met(&p) {
            return passes.done(&p);
        }
        if p.f < 0.0 {
            lo = p;
        } else {
            hi = p;
        }
        if (hi.theta - lo.theta).abs() <= THETA_TOL {
            return passes.done(&p);
        }
        let step = -p.f / p.loads.dct_dtheta;
        let next = p.theta + step;
        let inside = (next - lo.theta) * (next - hi.theta) < 0.0;
        let theta =
            if inside && step.abs() <= 0.5 * step_before.abs() { next } else { 0.5 * (lo.theta + hi.theta) };
        (step_before, step_last) = (step_last, theta - p.theta);
        p = passes.eval(theta);
    }
    passes.done(&p)
}

/// Golden-section search for the maximum of CT between the points before and after a
/// fall of CT; then either refines the trim below the maximum or flags the target
/// unreachable at the maximum, unless CT one upward step past the search rises above
/// the maximum.
fn max_thrust(passes: &mut Passes, lo: Point, hi: Point) -> MaxThrust {
    // The maximum lies left of `hi`; widen left by one interval so it is inside.
    let width = hi.theta - lo.theta;
    let a0 = (lo.theta - width).max(THETA_MIN);
    let (mut a, mut b) = (a0, hi.theta);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let x1 = b - g * (b - a);
    let x2 = a + g * (b - a);
    let mut p1 = passes.eval(x1);
    let mut p2 = passes.eval(x2);
    for _ in 0..GOLDEN_ITER {
        if p1.f > p2.f {
            b = p2.theta;
            p2 = p1;
            p1 = passes.eval(b - g * (b - a));
        } else {
            a = p1.theta;
            p1 = p2;
            p2 = passes.eval(a + g * (b - a));
        }
    }
    let best = if p1.f > p2.f { p1 } else { p2 };
    if best.f < 0.0 {
        // A maximum of CT below the target, unless CT rises above it again one upward
        // step further (past a dip, as stall develops along the span).
        let theta = (hi.theta + MAX_UP_STEP).min(THETA_MAX);
        if theta > hi.theta {
            let beyond = passes.eval(theta);
            if beyond.f > best.f {
                return MaxThrust::Beyond(best, beyond);
            }
        }
        return MaxThrust::Done(passes.unreachable(&best));
    }
    // Reachable: CT crosses the target left of the maximum, from a point below target.
    let left = if lo.theta < best.theta { lo } else { passes.eval(a0) };
    if left.f > 0.0 {
        return MaxThrust::Done(passes.outcome(&best, false, false));
    }
    MaxThrust::Done(refine(passes, best, left))
}

/// What the maximum-thrust search found.
enum MaxThrust {
    /// The trim's outcome.
    Done(TrimOutcome),
    /// A maximum below the target, and a point one step past it where CT is higher: the
    /// search goes on from there.
    Beyond(Point, Point),
}
