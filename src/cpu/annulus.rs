//! The annulus solve in axial flight: the inflow angle where the blade-element and
//! momentum loadings balance (`cpu::element`). Twin of `shaders/common/annulus.wgsl`.
//!
//! The physical root lies on the side of the zero-induction angle
//! `phi_c = atan2(lambda_c, r)` that the blade-element loading there points to (positive
//! loading: downwash, `phi > phi_c`; negative loading: upwash), before the zero-lift angle
//! `phi_z = theta - alpha0`, where the blade-element loading has the opposite sign (zero
//! lift, drag only) while the induction does not: the natural bracket. Where the
//! residual is monotone over a part of it that holds a sign change, that part holds
//! exactly one root, and safeguarded Newton finds it from any start inside (the
//! closed-form estimate, or a warm start: the root at the previous collective, or at the
//! stations inboard, extrapolated). That part is the whole natural bracket where its
//! zero-induction end is in attached flow, and its attached part, from the stall angle
//! to zero lift, where the residual at the stall angle still has the sign of zero
//! induction's. Everywhere else (the root in stall, no natural bracket, or no sign change
//! up to `phi_z`) the interval may hold several roots, and the bracket search that has
//! always chosen among them chooses (`cpu::brackets`).
//!
//! Zero induction is not always evaluated. Where the polar's own test shows a hovering
//! annulus stalled there with a positive lift (`AtRest::Stalled`), the bracket search
//! takes over before that point is evaluated, and evaluates it only if it leaves its
//! fast path (the GPU twin still evaluates it). Where it shows the annulus attached there
//! (`AtRest::Attached`: the residual's sign is the lift's) and a start lies inside the
//! natural bracket, Newton searches from the start at once, its first correction held to
//! a bound of the curvature ([`blind_curvature`]) instead of an estimate from zero
//! induction's point; where it finds no sign change up to zero lift, zero induction is
//! evaluated and the search goes on as below (both twins). The same roots either way.
//!
//! Newton: every correction `-R / R_phi` with the exact slope, inside the bracket (a step
//! that would leave it, or fails to halve every second step, bisects instead once a sign
//! change is known, else goes to `phi_z`). Converged when a correction is within `tol1`
//! (the point is then within `PHI_TOL` of the root, and that correction is applied to the
//! element, to first order: on the GPU, in f32, `tol1` alone would leave the loads of a
//! lightly loaded annulus off by a per cent); a correction within `DX_LINEAR`
//! whose error estimate `K dx^2` is below `tol1 / 4` is taken without evaluating its
//! point (the element stepped to it to first order); else the point after a correction
//! within `DX_FINAL` (`DX_CHORD` where the solve need not hold the root's own slopes:
//! the fixed-collective rotor pass) is evaluated without slopes, and its chord
//! correction `dx_c` by the slope before it is taken where it is within `tol1` or its
//! error estimate `|R''/R'| |dx| |dx_c|` (the curvature from the two points) is below
//! `tol1 / 4`; else the search goes on from it, with slopes. A loose solve (the trim's
//! first pass, `Accuracy::Loose`) takes a correction within `DX_LOOSE` unseen where
//! `K dx^2` is below `LOOSE_TOL`.

use crate::cpu::brackets::solve_by_brackets;
use crate::cpu::element::{evaluate, Evaluation};
use crate::cpu::polar::{lift_slope_at, stall_angles};
use crate::model::design::Design;
use std::f64::consts::{FRAC_PI_2, PI};

pub use crate::cpu::element::{element, prandtl, Angle, Element, Station};

/// Absolute tolerance of the inflow angle [rad] on the CPU path.
pub const PHI_TOL: f64 = 1e-13;
/// Bound on the residual evaluations of one Newton solve.
pub const MAX_NEWTON_EVALS: u32 = 100;
/// Newton correction within which the corrected point is taken as the root: its error is
/// about `K dx^2` (`K = |R'' / (2 R')|`, of order 1 to 10 here), below `PHI_TOL`. That
/// point is evaluated without slopes, and its correction from the last slope confirms it
/// or, small enough, is taken (the module doc; else the search goes on from it, with
/// slopes).
pub const DX_FINAL: f64 = 1e-7;
/// [`DX_FINAL`] of a solve that need not hold the root's own slopes
/// ([`Accuracy::Values`]): the chord correction's error estimate `|R''/R'| |dx| |dx_c|`,
/// about `2 K^2 dx^3`, is within `tol1 / 4` up to a few 1e-6 (the trim keeps
/// `DX_FINAL`: its `dCT/dtheta` wants the slopes near the root).
pub const DX_CHORD: f64 = 1e-5;
/// Newton correction taken unseen in a loose solve ([`Accuracy::Loose`]) where its
/// error estimate `K dx^2` is below [`LOOSE_TOL`] (and the residual is smooth over twice
/// the step): the root's slopes are then those of a point within it.
pub const DX_LOOSE: f64 = 1e-5;
/// Error estimate up to which a loose solve takes a correction unseen [rad]: the root to
/// about 1e-10 rad, the loads to about 1e-9 relative.
pub const LOOSE_TOL: f64 = 1e-10;

/// Newton correction that is taken without evaluating its point when its error estimate
/// `K dx^2` is below `tol1 / 4` and the residual is smooth over twice the step
/// ([`Kinks::smooth`](crate::cpu::element::Kinks::smooth)): the element there is the
/// first-order step of the element from the last point (its error, `O(dx^2)`, is far
/// below what the integrals resolve).
pub const DX_LINEAR: f64 = 1e-7;
/// The bound on `|R'' / (2 R')|` that a Newton correction from a start is held to where
/// zero induction was not evaluated (`AtRest::Attached`), so that no curvature
/// estimate is at hand: the correction is taken unseen where `K dx^2` is below
/// `tol1 / 4`, with `K = K_BLIND + 16 r / (sigma a)` ([`blind_curvature`]).
pub const K_BLIND: f64 = 50.0;

/// [`K_BLIND`] plus twice the bound of the momentum term's part in hover: with
/// `R ~ sigma a (theta - phi) r / 8 - F r^2 phi |phi|` near zero induction,
/// `|R''| / (2 |R'|) <= F r^2 / (sigma a r / 8) <= 8 r / (sigma a)` (`a` the
/// incompressible lift slope, below the compressible one). It dominates where the annulus
/// is lightly loaded and the solidity small (88 at `sigma = 0.012` near zero pitch); the
/// rest (blade element, Prandtl factor) stays below 30 on the built-in grids.
/// `tests/curvature_bound.rs` holds every attached hover root of seeded random designs
/// below half of it.
pub fn blind_curvature(d: &Design, st: &Station) -> f64 {
    K_BLIND + 16.0 * st.r / (st.sigma * d.polar.lift_slope)
}
/// Bound on the outward steps of the bracket search's walk.
pub const MAX_BRACKET_STEPS: u32 = 60;
/// Closest approach of `phi` to +-pi/2 (edge-on flow) in full-angle mode.
pub const PHI_EDGE: f64 = FRAC_PI_2 - 1e-9;

/// What an annulus solve holds besides its root.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Accuracy {
    /// The root to `PHI_TOL` with its own slopes along the pitch (of a point within
    /// [`DX_FINAL`] of it): the trim's passes, whose Newton steps use them.
    Slopes,
    /// The root to `PHI_TOL`; Newton's slopes of a point within [`DX_CHORD`], none for a
    /// root that Brent finds: the fixed-collective pass.
    Values,
    /// As `Slopes`, but a Newton correction within [`DX_LOOSE`] whose error estimate is
    /// below [`LOOSE_TOL`] is taken unseen: the trim's first pass, which only steers.
    Loose,
}

/// A solved annulus.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AnnulusSolution {
    /// The flow at the root.
    pub element: Element,
    /// The root with its sine and cosine.
    pub angle: Angle,
    /// Whether the solve met its tolerance.
    pub converged: bool,
    /// `dphi/dtheta` of the root (implicit differentiation, `-R_theta / R_phi`).
    pub dphi_dtheta: f64,
    /// `dB/dtheta` of the blade-element loading along the root (`B_phi dphi/dtheta +
    /// B_theta`): `dCT/dr = 4 r B`.
    pub dblade_dtheta: f64,
    /// Residual evaluations the solve took (at most a few hundred: [`MAX_NEWTON_EVALS`],
    /// the walk's and Brent's bounds). `u16`, so that the solution fits 128 bytes, which
    /// the compiler copies inline rather than by a call to `memcpy`.
    pub evaluations: u16,
    /// Of those, the ones with slopes.
    pub sloped_evaluations: u16,
}

// Copied by value from every solve to the integral: kept within the size that is copied inline.
const _: () = assert!(std::mem::size_of::<AnnulusSolution>() <= 128);

impl AnnulusSolution {
    /// The solution at `ev`, with the slopes it holds (of its last point evaluated with
    /// them: itself, or the point one correction before it).
    pub(crate) fn at(ev: &Evaluation, converged: bool, counts: (u32, u32)) -> AnnulusSolution {
        let slopes = &ev.slopes;
        let dphi = -slopes.residual_theta / slopes.residual_phi;
        let dphi_dtheta = if dphi.is_finite() { dphi } else { 0.0 };
        AnnulusSolution {
            element: ev.el,
            angle: ev.angle,
            converged,
            dphi_dtheta,
            dblade_dtheta: slopes.blade_phi * dphi_dtheta + slopes.blade_theta,
            evaluations: u16::try_from(counts.0).expect("a solve's evaluations are bounded"),
            sloped_evaluations: u16::try_from(counts.1).expect("a solve's evaluations are bounded"),
        }
    }
}

/// Zero-induction inflow angle `atan2(lambda_c, r)` (small-angle: `lambda_c / r`).
pub fn zero_induction_phi(d: &Design, r: f64) -> f64 {
    if d.small_angle {
        d.lambda_c / r
    } else if d.lambda_c == 0.0 {
        // Hover: atan2(+-0, r > 0) is +-0 (skips the libm call).
        d.lambda_c
    } else {
        d.lambda_c.atan2(r)
    }
}

/// Starting inflow ratio from the small-angle closed form (Leishman eq. 3.131) with the
/// loss factor of that estimate.
pub fn closed_form(d: &Design, st: &Station, theta: f64) -> f64 {
    let r = st.r;
    let a = lift_slope_at(&d.polar, d.tip_mach() * r);
    let pitch = theta - d.polar.alpha0;
    let lambda = closed_form_inflow(d, st, a, pitch, 1.0);
    let sin_phi = if d.small_angle { lambda / r } else { lambda / (r * r + lambda * lambda).sqrt() };
    let loss = (prandtl(st.tip_k, sin_phi.abs()) * prandtl(st.hub_k, sin_phi.abs())).max(0.05);
    // Where the estimate's loss factor is 1 (inboard), the second iteration would repeat
    // the first exactly.
    if loss == 1.0 {
        lambda
    } else {
        closed_form_inflow(d, st, a, pitch, loss)
    }
}

/// The closed form's inflow ratio at loss factor `loss` (>= 0.05: the divisions are
/// safe), lift slope `a` and pitch from zero lift `pitch`; `lambda_c` where the
/// radicand is not positive.
pub fn closed_form_inflow(d: &Design, st: &Station, a: f64, pitch: f64, loss: f64) -> f64 {
    let b = st.sigma * a / (16.0 * loss) - 0.5 * d.lambda_c;
    let rad = b * b + st.sigma * a * pitch * st.r / (8.0 * loss);
    if rad > 0.0 {
        rad.sqrt() - b
    } else {
        d.lambda_c
    }
}

/// `phi` clamped to +-PHI_EDGE in full-angle mode.
pub(crate) fn limit(d: &Design, phi: f64) -> f64 {
    if d.small_angle {
        phi
    } else {
        phi.clamp(-PHI_EDGE, PHI_EDGE)
    }
}

/// `Angle::new` where the search jumps (to `phi_z`, a bisection midpoint, a walk step).
/// Out of line: inlined, the compiler hoists the `sin_cos` of the loop-invariant `phi_z`
/// out of the loop, paying it on every solve, where it is seldom needed.
#[cold]
#[inline(never)]
fn jump_to(d: &Design, phi: f64) -> Angle {
    Angle::new(d, phi)
}

/// Brent's tolerance form: `2 eps |x| + PHI_TOL / 2`.
fn tol1(x: f64) -> f64 {
    2.0 * f64::EPSILON * x.abs() + 0.5 * PHI_TOL
}

/// What the polar's own stall test (`cpu::polar`, from the same lift slope) says of a
/// hovering annulus with the parametric polar at zero induction (`phi = 0`, the angle
/// of attack the pitch itself), where the sign of the residual there follows from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum AtRest {
    /// Stalled above the upper stall angle (itself positive) and below 90 degrees, where
    /// the stalled lift blends `cl_max > 0` with the flat plate's `sin 2 alpha > 0`: the
    /// residual is positive. The bracket search takes it as known and evaluates zero
    /// induction only where it needs the point itself.
    Stalled,
    /// Attached (between the stall angles): the residual has the sign of the lift,
    /// `sign(theta - alpha0)` (the attached lift is `a_M (alpha - alpha0)`, with
    /// `cl_min < 0 < cl_max`), held here, where the pitch is not within 1e-9 rad of zero
    /// lift. With a start, Newton searches the natural bracket without evaluating zero
    /// induction (`solve_annulus_from`).
    Attached(f64),
    /// Neither (not hovering, a tabulated polar, the small-angle mode, stalled below the
    /// lower stall angle, ...): zero induction is evaluated.
    Unknown,
}

/// [`AtRest`] of the annulus at pitch `theta`.
pub(crate) fn at_rest(d: &Design, st: &Station, theta: f64) -> AtRest {
    if d.lambda_c != 0.0 || d.small_angle || d.polar.small_angle || d.table.is_some() || st.sigma <= 0.0 {
        return AtRest::Unknown;
    }
    let (alpha_lo, alpha_hi) = stall_angles(&d.polar, lift_slope_at(&d.polar, d.tip_mach() * st.r));
    let pitch = theta - d.polar.alpha0;
    let lift_changes_sign = d.polar.cl_min < 0.0 && d.polar.cl_max > 0.0 && d.polar.lift_slope > 0.0;
    if d.polar.cl_max > 0.0 && alpha_hi > 0.0 && theta > alpha_hi && theta < FRAC_PI_2 {
        AtRest::Stalled
    } else if theta >= alpha_lo
        && theta <= alpha_hi
        && theta > -PI
        && theta <= PI
        && lift_changes_sign
        && pitch.abs() > 1e-9
    {
        // Within (-pi, pi], where the polar does not wrap the angle of attack.
        AtRest::Attached(pitch.signum())
    } else {
        AtRest::Unknown
    }
}

/// Solves the annulus at pitch `theta` from the closed-form estimate.
pub fn solve_annulus(d: &Design, st: &Station, theta: f64) -> AnnulusSolution {
    solve_annulus_from(d, st, theta, None, Accuracy::Slopes)
}

/// Solves the annulus at pitch `theta`, by Newton from `start` (else the closed-form
/// estimate) where one root is certain, else by brackets (see the module doc), holding
/// the root's slopes along the pitch (`dphi_dtheta`, `dblade_dtheta`) as `accuracy`
/// says.
pub fn solve_annulus_from(
    d: &Design,
    st: &Station,
    theta: f64,
    start: Option<Angle>,
    accuracy: Accuracy,
) -> AnnulusSolution {
    let rest = at_rest(d, st, theta);
    if rest == AtRest::Stalled {
        return solve_by_brackets(d, st, theta, None, accuracy, start);
    }
    let phi_c = zero_induction_phi(d, st.r);
    if let (Some(w), AtRest::Attached(s)) = (start, rest) {
        // Where the natural bracket holds the start, and ends at zero lift itself.
        let phi_z = theta - d.polar.alpha0;
        if limit(d, phi_z) == phi_z && s * (w.phi - phi_c) > 0.0 && s * (phi_z - w.phi) > 0.0 {
            return solve_from_unseen_rest(d, st, theta, (phi_c, s, phi_z), w, accuracy);
        }
    }
    let mut c = Evaluation::default();
    evaluate::<false>(d, st, theta, Angle::new(d, phi_c), &mut c);
    if c.residual == 0.0 {
        return AnnulusSolution::at(&c, true, (1, 0));
    }
    let s = c.residual.signum();
    let phi_z = limit(d, theta - d.polar.alpha0);
    // The loss factor peaks at phi = 0 (where |sin phi| does): a bracket across it may hold
    // several roots even in attached flow.
    let lossy = st.tip_k > 0.0 || st.hub_k > 0.0;
    let across_zero = lossy && phi_c != 0.0 && (phi_c > 0.0) != (phi_z > 0.0);
    // Where the zero-lift angle lies beyond the edge, phi_z is clamped: not zero lift.
    let clamped = phi_z != theta - d.polar.alpha0;
    if s * (phi_z - phi_c) <= 0.0 || c.el.stalled || across_zero || clamped {
        return solve_by_brackets(d, st, theta, Some(&c), accuracy, start);
    }
    // From zero induction to zero lift the angle of attack only moves toward zero lift
    // (the stall angles move with the Mach number, 1/cos phi, far more slowly): attached
    // flow all along, so the blade-element loading falls with phi as the lift does, and
    // the momentum loading rises faster than the loss factor falls away from phi = 0.
    // One root, if any.
    let bracket =
        Bracket { s, lo: (phi_c, c.residual), far: phi_z, far_opposite: false, counts: (1, 0), accuracy };
    let inside = |x: f64| s * (x - phi_c) > 0.0 && s * (phi_z - x) > 0.0;
    let x = match start.filter(|w| inside(w.phi)) {
        Some(w) => w,
        None => {
            let g = Angle::of_inflow(d, closed_form(d, st, theta), st.r);
            if inside(g.phi) {
                g
            } else {
                jump_to(d, phi_z)
            }
        }
    };
    match newton(d, st, theta, &bracket, x) {
        Ok(sol) => sol,
        Err((n, n_sloped)) => {
            // No sign change up to zero lift: the bracket search walks on.
            let mut sol = solve_by_brackets(d, st, theta, Some(&c), accuracy, None);
            (sol.evaluations, sol.sloped_evaluations) =
                (sol.evaluations + n as u16 - 1, sol.sloped_evaluations + n_sloped as u16);
            sol
        }
    }
}

/// The solve of a hovering annulus attached at zero induction (`phi_c`, residual of sign
/// `s`: [`AtRest::Attached`]) from the start `w` inside its natural bracket, up to zero
/// lift `phi_z`: the bracket and the root of the general path, without zero induction's
/// evaluation, which Newton then has no curvature estimate from ([`blind_curvature`]). Where
/// Newton finds no sign change up to zero lift, zero induction is evaluated and the
/// bracket search goes on as on the general path.
#[inline(always)]
fn solve_from_unseen_rest(
    d: &Design,
    st: &Station,
    theta: f64,
    (phi_c, s, phi_z): (f64, f64, f64),
    w: Angle,
    accuracy: Accuracy,
) -> AnnulusSolution {
    // The residual at zero induction is not known, only its sign: NaN.
    let bracket =
        Bracket { s, lo: (phi_c, f64::NAN), far: phi_z, far_opposite: false, counts: (0, 0), accuracy };
    match newton(d, st, theta, &bracket, w) {
        Ok(sol) => sol,
        Err((n, n_sloped)) => {
            let mut c = Evaluation::default();
            evaluate::<false>(d, st, theta, Angle::new(d, phi_c), &mut c);
            let mut sol = solve_by_brackets(d, st, theta, Some(&c), accuracy, None);
            (sol.evaluations, sol.sloped_evaluations) =
                (sol.evaluations + n as u16, sol.sloped_evaluations + n_sloped as u16);
            sol
        }
    }
}

/// A bracket that Newton searches: from `lo` (angle and residual, of sign `s`; the
/// residual NaN where that point was not evaluated) to `far`, whose residual is of the
/// opposite sign where `far_opposite`, else unknown until evaluated (`phi_z`); `counts`
/// evaluations (with slopes) taken so far; `accuracy` of the solve. It holds at most one
/// root.
pub(crate) struct Bracket {
    pub s: f64,
    pub lo: (f64, f64),
    pub far: f64,
    pub far_opposite: bool,
    pub counts: (u32, u32),
    pub accuracy: Accuracy,
}

/// Newton inside `br` from `start`: a step leaving the bracket, or failing to halve
/// every second step, bisects once the far end or a point has shown the sign change,
/// else goes to the far end. `Err` with the counts where the far end, evaluated, shows
/// no sign change.
pub(crate) fn newton(
    d: &Design,
    st: &Station,
    theta: f64,
    br: &Bracket,
    start: Angle,
) -> Result<AnnulusSolution, (u32, u32)> {
    let (s, far) = (br.s, br.far);
    let beyond = |x: f64, y: f64| s * (x - y) > 0.0;
    let mut x = start;
    // The bracket: `a` (residual of sign s) and `b` (opposite sign, once seen).
    let (mut a, mut b) = (br.lo.0, br.far_opposite.then_some(far));
    // The point evaluated before `x` (for the curvature estimate) and the last two
    // corrections taken (Newton's progress test).
    let (mut y, mut f_y) = br.lo;
    let (mut dx_last, mut dx_before) = (f64::INFINITY, f64::INFINITY);
    // Whether `x` is evaluated with slopes (else it is a final point: `ev.slopes` are
    // those of the point before it); whether it is the start or a Newton step, not a jump
    // (the far end, a bisection midpoint): only there does Newton's local model vouch for
    // a correction taken unseen (beside the pole of the residual at +-pi/2, R / R_phi is
    // small far from any root).
    let (mut sloped, mut newton_point) = (true, true);
    let (mut n, mut n_sloped) = br.counts;
    let mut ev = Evaluation::default();
    let dx_final = if br.accuracy == Accuracy::Values { DX_CHORD } else { DX_FINAL };
    let loose = br.accuracy == Accuracy::Loose;
    while n < MAX_NEWTON_EVALS {
        n += 1;
        if sloped {
            evaluate::<true>(d, st, theta, x, &mut ev);
            n_sloped += 1;
        } else {
            evaluate::<false>(d, st, theta, x, &mut ev);
        }
        let f = ev.residual;
        if f == 0.0 {
            return Ok(AnnulusSolution::at(&ev, true, (n, n_sloped)));
        }
        if f.signum() == s {
            if x.phi == far {
                return Err((n, n_sloped));
            }
            a = x.phi;
        } else {
            b = Some(x.phi);
        }
        let slopes = &ev.slopes;
        let dx = -f / slopes.residual_phi;
        if dx.abs() <= tol1(x.phi) {
            // Converged: the last correction applied to the element (to first order; the
            // point is within tol1 of the root, the step closes most of that).
            (ev.el, ev.angle) = (ev.el.advanced(&slopes.el, dx), x.step(d, dx));
            return Ok(AnnulusSolution::at(&ev, true, (n, n_sloped)));
        }
        let (dx_unseen, tol_unseen) =
            if loose { (DX_LOOSE, LOOSE_TOL) } else { (DX_LINEAR, 0.25 * tol1(x.phi)) };
        if sloped && newton_point && dx.abs() <= dx_unseen && 2.0 * dx.abs() <= slopes.kinks.smooth() {
            // |R'' / (2 R')| from the point before (its bound where that was not evaluated).
            let k = if f_y.is_nan() {
                blind_curvature(d, st)
            } else {
                let h = y - x.phi;
                (2.0 * (f_y - f - slopes.residual_phi * h) / (h * h) / (2.0 * slopes.residual_phi)).abs()
            };
            if k * dx * dx <= tol_unseen {
                (ev.el, ev.angle) = (ev.el.advanced(&slopes.el, dx), x.step(d, dx));
                return Ok(AnnulusSolution::at(&ev, true, (n, n_sloped)));
            }
        }
        if !sloped {
            let h = y - x.phi;
            if 2.0 * (h.abs() + dx.abs()) <= slopes.kinks.smooth() {
                let curvature = 2.0 * (f_y - f - slopes.residual_phi * h) / (h * h);
                if (curvature / slopes.residual_phi).abs() * h.abs() * dx.abs() <= 0.25 * tol1(x.phi) {
                    (ev.el, ev.angle) = (ev.el.advanced(&slopes.el, dx), x.step(d, dx));
                    return Ok(AnnulusSolution::at(&ev, true, (n, n_sloped)));
                }
            }
        }
        (y, f_y) = (x.phi, f);
        // A final point that its correction does not confirm is followed by one with slopes.
        let last = sloped && dx.abs() <= dx_final;
        let next = x.phi + dx;
        if b.is_some_and(|b| (b - a).abs() <= 2.0 * tol1(x.phi)) {
            return Ok(AnnulusSolution::at(&ev, true, (n, n_sloped)));
        }
        // Newton while it stays inside and at least halves every second step.
        if beyond(next, a) && beyond(b.unwrap_or(far), next) && dx.abs() <= 0.5 * dx_before.abs() {
            (dx_before, dx_last) = (dx_last, dx);
            (sloped, newton_point) = (!last, true);
            x = x.step(d, dx);
        } else {
            let to = b.map_or(far, |b| 0.5 * (a + b));
            (dx_before, dx_last) = (dx_last, to - x.phi);
            (sloped, newton_point) = (true, false);
            x = jump_to(d, to);
        }
    }
    Ok(AnnulusSolution::at(&ev, false, (n, n_sloped)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::design::testing::{default_params, hover_options};
    use crate::model::options::Options;
    use crate::model::params::Param;

    /// Where `at_rest` says stalled, the element at zero induction is stalled with a
    /// positive residual (what the bracket search then takes without evaluating it);
    /// where it says attached, the element there is attached with the residual of the
    /// sign given; and it says one or the other wherever the element there is stalled
    /// above the upper stall angle below 90 degrees, or attached away from zero lift:
    /// with and without compressibility, across pitch, radius and tip speed.
    #[test]
    fn the_tests_at_rest_are_the_polars_own() {
        let (mut held, mut attached, mut checked) = (0, 0, 0);
        for compressibility in [false, true] {
            for tip_speed in [120.0, 220.0, 280.0] {
                let mut p = default_params();
                p[Param::Solidity.index()] = 0.08;
                p[Param::TipSpeedMps.index()] = tip_speed;
                p[Param::CollectiveDeg.index()] = 8.0;
                let o = Options { compressibility, ..hover_options() };
                let d = Design::new(&p, &o);
                for i in 0..50 {
                    let r = 0.1 + 0.018 * i as f64;
                    let st = Station {
                        r,
                        dr: 0.02,
                        sigma: 0.08,
                        tip_k: 2.0 * (1.0 - r) / r,
                        ..Station::default()
                    };
                    for k in -100..=200 {
                        let theta = 0.01 * k as f64;
                        let (f, el) = element(&d, &st, theta, zero_induction_phi(&d, r));
                        checked += 1;
                        match at_rest(&d, &st, theta) {
                            AtRest::Stalled => {
                                held += 1;
                                assert!(
                                    el.stalled && f > 0.0,
                                    "theta {theta} r {r}: stalled {} residual {f}",
                                    el.stalled
                                );
                            }
                            AtRest::Attached(s) => {
                                attached += 1;
                                assert!(
                                    !el.stalled && f.signum() == s,
                                    "theta {theta} r {r}: attached, residual {f}"
                                );
                            }
                            AtRest::Unknown => {
                                // Only stalled below the lower stall angle, at 90 degrees or
                                // beyond, or at zero lift.
                                let (lo, _) =
                                    stall_angles(&d.polar, lift_slope_at(&d.polar, d.tip_mach() * r));
                                let zero_lift = (theta - d.polar.alpha0).abs() <= 1e-9;
                                let unknowable =
                                    theta >= FRAC_PI_2 || (el.stalled && theta < lo) || zero_lift;
                                assert!(unknowable, "theta {theta} r {r}: stalled {} unknown", el.stalled);
                            }
                        }
                    }
                }
            }
        }
        assert!(
            held > checked / 10 && attached > checked / 10,
            "stalled {held}, attached {attached} of {checked}"
        );
    }
}
