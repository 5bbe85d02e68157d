//! The annulus solve by brackets and Brent, for the annuli where the search interval may
//! hold several roots: the bracket search that has always chosen the root there, kept
//! as it was so that it chooses the same one. Twin of the bracket phases of
//! `shaders/common/annulus.wgsl`.
//!
//! From the zero-induction angle `phi_c` (residual of sign `s`): where the natural
//! bracket `(phi_c, phi_z)` exists, the closed-form estimate and one step of
//! `GUESS_STEP` from it toward the root's side close a tight bracket, else the whole
//! natural bracket is used; without one, or where `phi_z` shows no sign change, a walk
//! outward from `phi_c` with growing steps finds the first one. Brent then converges to
//! `PHI_TOL`.

use crate::cpu::annulus::{
    closed_form, limit, newton, zero_induction_phi, Accuracy, AnnulusSolution, Bracket, MAX_BRACKET_STEPS,
    PHI_EDGE, PHI_TOL,
};
use crate::cpu::brent::brent;
use crate::cpu::element::{evaluate, Angle, Element, Evaluation, Station};
use crate::model::design::Design;

/// Iteration bound of the Brent solve.
pub const MAX_BRENT_ITER: u32 = 100;
/// Relative size of the first step from the closed-form estimate, as a fraction of its
/// induced angle: the estimate is usually within a few per cent of the root, so the step
/// closes a tight bracket.
pub const GUESS_STEP: f64 = 0.05;

/// What the search keeps of an evaluation: the angle and the element, not the slopes,
/// which it never reads (104 bytes, copied inline, where an [`Evaluation`]'s 256 would
/// take a call to `memcpy` at every step of the walk and of Brent).
#[derive(Clone, Copy, Debug, Default)]
struct Found {
    angle: Angle,
    el: Element,
}

impl Found {
    fn of(ev: &Evaluation) -> Found {
        Found { angle: ev.angle, el: ev.el }
    }
}

/// A point of the search: the angle, the residual, what it found there.
type Point = (f64, f64, Found);

/// The bracket solve of the annulus at pitch `theta`, from `c` (the evaluation at the
/// zero-induction angle, residual nonzero, counted; `None` where the section is stalled
/// at rest in hover, `cpu::annulus::AtRest::Stalled`: the
/// residual there is positive, and the point is evaluated only where the search below
/// needs it, not on the fast path), as the bracket search has always
/// chosen the root where several may lie, but by Newton wherever its bracket holds one
/// root. Unless `accuracy` is [`Accuracy::Values`], a root that Brent finds is evaluated
/// once more for its slopes.
///
/// Inside the natural bracket, the closed-form estimate `g` comes first (evaluated
/// without slopes where `start` lies beyond it). Where it is in attached flow and its
/// residual still has the sign of zero induction's, the root lies beyond it, in attached
/// flow all the way to zero lift: one root, Newton from `start` (where it lies beyond
/// `g`) or from `g`. Otherwise the search goes on as it always
/// did, from the estimate's step of `GUESS_STEP`; a tight bracket (that step) in
/// attached flow holds one root, for Newton from the secant point of its ends; a wide one
/// may hold several, for Brent.
pub fn solve_by_brackets(
    d: &Design,
    st: &Station,
    theta: f64,
    c: Option<&Evaluation>,
    accuracy: Accuracy,
    start: Option<Angle>,
) -> AnnulusSolution {
    // Not evaluated: stalled at rest in hover, residual positive (`AtRest::Stalled`).
    let (phi_c, s) = c.map_or((zero_induction_phi(d, st.r), 1.0), |c| (c.angle.phi, c.residual.signum()));
    let phi_z = limit(d, theta - d.polar.alpha0);
    let inside = |x: f64, lo: f64, hi: f64| s * (x - lo) > 0.0 && s * (hi - x) > 0.0;
    let lambda_g = closed_form(d, st, theta);
    let g = Angle::of_inflow(d, lambda_g, st.r);
    let (mut n, mut n_sloped) = (u32::from(c.is_some()), 0);
    let mut ev_g = Evaluation::default();
    if s * (phi_z - phi_c) > 0.0 && inside(g.phi, phi_c, phi_z) {
        // The fast path needs phi_z at zero lift (not clamped to the edge).
        let zero_lift = phi_z == theta - d.polar.alpha0;
        // A start beyond the estimate needs only the estimate's values (its slopes serve
        // the Newton step from it).
        let start = start.filter(|w| zero_lift && inside(w.phi, g.phi, phi_z));
        if start.is_some() {
            evaluate::<false>(d, st, theta, g, &mut ev_g);
        } else {
            evaluate::<true>(d, st, theta, g, &mut ev_g);
            n_sloped += 1;
        }
        n += 1;
        if zero_lift && ev_g.residual != 0.0 && ev_g.residual.signum() == s && !ev_g.el.stalled {
            let x = match start {
                Some(w) => w,
                None => {
                    let next = g.phi - ev_g.residual / ev_g.slopes.residual_phi;
                    g.toward(d, if inside(next, g.phi, phi_z) { next } else { 0.5 * (g.phi + phi_z) })
                }
            };
            let bracket = Bracket {
                s,
                lo: (g.phi, ev_g.residual),
                far: phi_z,
                far_opposite: false,
                counts: (n, n_sloped),
                accuracy,
            };
            match newton(d, st, theta, &bracket, x) {
                Ok(sol) => return sol,
                // No sign change up to zero lift: the search goes on (and walks).
                Err(taken) => (n, n_sloped) = taken,
            }
        }
    }
    // Zero induction, evaluated here where it was not.
    let mut at_rest;
    let c = match c {
        Some(c) => c,
        None => {
            n += 1;
            at_rest = Evaluation::default();
            evaluate::<false>(d, st, theta, Angle::new(d, phi_c), &mut at_rest);
            &at_rest
        }
    };
    let mut eval = |phi: f64| {
        n += 1;
        let mut ev = Evaluation::default();
        evaluate::<false>(d, st, theta, Angle::new(d, phi), &mut ev);
        (ev.residual, Found::of(&ev))
    };
    let (found, converged) = match search(d, theta, c, (g, &ev_g), &mut eval) {
        Search::Tight(p, q) => {
            // From the secant point of its ends, never a warm start: should the bracket
            // hold two close roots after all, the root stays a function of the pitch.
            let (lo, far) = if p.1.signum() == s { (p, q) } else { (q, p) };
            let x = lo.2.angle.toward(d, lo.0 - lo.1 * (far.0 - lo.0) / (far.1 - lo.1));
            let bracket = Bracket {
                s,
                lo: (lo.0, lo.1),
                far: far.0,
                far_opposite: true,
                counts: (n, n_sloped),
                accuracy,
            };
            // The far end is known to have the opposite sign: Newton never gives up here.
            return newton(d, st, theta, &bracket, x).unwrap_or_default();
        }
        Search::Bracket(a, b) => {
            let root = brent(&mut eval, a.0, a.1, a.2, b.0, b.1, b.2, PHI_TOL, MAX_BRENT_ITER);
            (root.aux, root.converged)
        }
        Search::Root(found, converged) => (found, converged),
    };
    // The slopes are those of no point (zero: `dphi_dtheta` 0) until evaluated below.
    let mut ev = Evaluation { angle: found.angle, el: found.el, ..Evaluation::default() };
    if accuracy == Accuracy::Values {
        return AnnulusSolution::at(&ev, converged, (n, n_sloped));
    }
    let el = ev.el;
    evaluate::<true>(d, st, theta, ev.angle, &mut ev);
    // The root's own element, as the search found it (the same values).
    ev.el = el;
    AnnulusSolution::at(&ev, converged, (n + 1, n_sloped + 1))
}

/// What the bracket search found.
enum Search {
    /// A tight bracket (one step of `GUESS_STEP` wide) for Newton.
    Tight(Point, Point),
    /// A wide bracket for Brent.
    Bracket(Point, Point),
    /// A root on a point (or the point where the walk gave up, not converged).
    Root(Found, bool),
}

/// The bracket search from `c`: the estimate `g` (evaluated with slopes already where
/// it lies inside the natural bracket: `ev_g`) and its step inside the natural bracket,
/// else the walk. A step in attached flow (from the estimate) gives a tight bracket.
fn search(
    d: &Design,
    theta: f64,
    c: &Evaluation,
    (g, ev_g): (Angle, &Evaluation),
    eval: &mut impl FnMut(f64) -> (f64, Found),
) -> Search {
    let (phi_c, f_c) = (c.angle.phi, c.residual);
    let s = f_c.signum();
    let pc = (phi_c, f_c, Found::of(c));
    let phi_z = limit(d, theta - d.polar.alpha0);
    let opposite = |f: f64| f.signum() != s || f == 0.0;
    if s * (phi_z - phi_c) <= 0.0 {
        let guess = limit(d, g.phi);
        let start = if s * (guess - phi_c) > 0.0 { guess } else { limit(d, phi_c + s * 1e-3) };
        return walk(d, pc, start, eval);
    }
    let guess = g.phi;
    let inside = |phi: f64| s * (phi - phi_c) > 0.0 && s * (phi_z - phi) > 0.0;
    if inside(guess) {
        let f_g = ev_g.residual;
        if f_g == 0.0 {
            return Search::Root(Found::of(ev_g), true);
        }
        let pg = (guess, f_g, Found::of(ev_g));
        let step = GUESS_STEP * (guess - phi_c).abs();
        // A bracket one step wide, in attached flow, holds one root.
        let tight = |p: Point, q: Point| {
            if p.2.el.stalled || q.2.el.stalled {
                Search::Bracket(p, q)
            } else {
                Search::Tight(p, q)
            }
        };
        if opposite(f_g) {
            // The root lies between phi_c and the estimate.
            let next = guess - s * step;
            let (f_n, ev_n) = eval(next);
            if opposite(f_n) {
                return Search::Bracket(pc, (next, f_n, ev_n));
            }
            return tight((next, f_n, ev_n), pg);
        }
        // The root lies between the estimate and phi_z.
        let mut lo = pg;
        let next = guess + s * step;
        if inside(next) {
            let (f_n, ev_n) = eval(next);
            if opposite(f_n) {
                return tight(pg, (next, f_n, ev_n));
            }
            lo = (next, f_n, ev_n);
        }
        let (f_z, ev_z) = eval(phi_z);
        if opposite(f_z) {
            return Search::Bracket(lo, (phi_z, f_z, ev_z));
        }
        return walk(d, pc, phi_z, eval);
    }
    let (f_z, ev_z) = eval(phi_z);
    if opposite(f_z) {
        return Search::Bracket(pc, (phi_z, f_z, ev_z));
    }
    walk(d, pc, phi_z, eval)
}

/// Outward bracket search from `phi_c` through `start`: secant extrapolation from the
/// last two points with 50 % overshoot, at least a doubling step, so that the bracket
/// closes in one or two steps.
fn walk(d: &Design, c: Point, start: f64, eval: &mut impl FnMut(f64) -> (f64, Found)) -> Search {
    let (phi_c, f_c, _) = c;
    let s = f_c.signum();
    let mut a = c;
    let (f_b, ev_b) = eval(start);
    let mut b = (start, f_b, ev_b);
    let mut step = (start - phi_c).abs().max(1e-3);
    let mut steps = 0;
    while b.1.signum() == s && b.1 != 0.0 {
        if steps == MAX_BRACKET_STEPS || (!d.small_angle && b.0.abs() >= PHI_EDGE) {
            return Search::Root(b.2, false);
        }
        let secant = if a.1 != b.1 { (b.0 - a.0) * b.1 / (a.1 - b.1) } else { 0.0 };
        let jump = (1.5 * secant.abs()).max(step);
        step *= 2.0;
        a = b;
        let phi = limit(d, b.0 + s * jump);
        let (f, ev) = eval(phi);
        b = (phi, f, ev);
        steps += 1;
    }
    Search::Bracket(a, b)
}
