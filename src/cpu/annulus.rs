//! Blade-element/momentum balance of one annulus in axial flight, solved for the inflow
//! angle. Twin of `shaders/common/annulus.wgsl`.
//!
//! The unknown is the inflow angle `phi` (Ning 2014): with swirl the tangential induction
//! `a'` is explicit in `phi`, and `phi` lives on the bounded interval (-pi/2, pi/2).
//! Residual: `sigma u^2 cn / (8 r) - F L(lambda - lambda_c)`, blade-element loading minus
//! momentum loading (`cpu::inflow::momentum_loading`), both as `dCT/dr / (4 r)`.
//!
//! The physical root is the one nearest the zero-induction angle `phi_c = atan2(lambda_c, r)`
//! on the side the blade-element loading there points to (positive loading: downwash,
//! `phi > phi_c`; negative loading: upwash). The bracket search walks outward from
//! `phi_c`, so it can only land on the root continuous with the momentum solution.

use crate::cpu::brent::brent;
use crate::cpu::inflow::momentum_loading;
use crate::cpu::polar::{lift_slope_at, section};
use crate::model::design::Design;
use std::f64::consts::{FRAC_PI_2, PI};

/// Absolute tolerance of the inflow angle [rad] on the CPU path.
pub const PHI_TOL: f64 = 1e-13;
/// Iteration bound of the Brent solve.
pub const MAX_BRENT_ITER: u32 = 100;
/// Iteration bound of the outward bracket search.
pub const MAX_BRACKET_STEPS: u32 = 60;
/// Closest approach of `phi` to +-pi/2 (edge-on flow) in full-angle mode.
pub const PHI_EDGE: f64 = FRAC_PI_2 - 1e-9;
/// Lower bound of `k'` in the swirl relation `a' = k'/(1 + k')`: keeps `a' >= -1` in
/// strongly windmilling annuli (deep descent), where the relation has a pole.
pub const SWIRL_K_MIN: f64 = -0.5;

/// One radial station: the fixed geometry of its annulus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station {
    /// Radius r = y/R of the midpoint.
    pub r: f64,
    /// Width dr of the annulus.
    pub dr: f64,
    /// Local solidity sigma(r).
    pub sigma: f64,
    /// Tip-loss exponent factor `(N/2)(1 - r)/r` (0: no tip loss).
    pub tip_k: f64,
    /// Hub-loss exponent factor `(N/2)(r - r0)/r0` (0: no hub loss).
    pub hub_k: f64,
}

/// The flow at one station for one inflow angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Element {
    /// Inflow angle [rad].
    pub phi: f64,
    /// Inflow ratio lambda = lambda_c + lambda_i.
    pub lambda: f64,
    /// Resultant velocity squared u^2 (non-dimensional).
    pub u2: f64,
    /// Angle of attack [rad].
    pub alpha: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Prandtl loss factor F.
    pub loss: f64,
    /// Normal force coefficient `cl cos phi - cd sin phi`.
    pub cn: f64,
    /// In-plane force coefficient `cl sin phi + cd cos phi`.
    pub cq: f64,
    /// Beyond a stall angle.
    pub stalled: bool,
    /// The empirical vortex-ring curve set the momentum loading.
    pub vortex_ring: bool,
}

/// A solved annulus.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AnnulusSolution {
    /// The flow at the root.
    pub element: Element,
    /// Whether the solve met its tolerance.
    pub converged: bool,
}

/// Prandtl's loss factor `(2/pi) acos(exp(-k / |sin phi|))`, 1 where `k = 0`.
pub fn prandtl(k: f64, abs_sin_phi: f64) -> f64 {
    if k <= 0.0 {
        return 1.0;
    }
    if abs_sin_phi <= 1e-300 {
        return 1.0;
    }
    let f = k / abs_sin_phi;
    let e = (-f).exp();
    if e < 1e-8 {
        // acos(e) = pi/2 - e - e^3/6 - ...: the cubic term is below f64 resolution here.
        return 1.0 - (2.0 / PI) * e;
    }
    (2.0 / PI) * e.acos()
}

/// Blade element and momentum at inflow angle `phi`; returns the residual with the element.
pub fn element(d: &Design, st: &Station, theta: f64, phi: f64) -> (f64, Element) {
    let r = st.r;
    let (sin_phi, cos_phi) = if d.small_angle { (phi, 1.0) } else { phi.sin_cos() };
    let alpha = theta - phi;
    let loss = prandtl(st.tip_k, sin_phi.abs()) * prandtl(st.hub_k, sin_phi.abs());
    // Local Mach from the resultant without swirl (swirl changes it by well under 1 %).
    let mach = d.tip_mach() * r / cos_phi.abs().max(1e-12);
    let sec = section(d, alpha, mach);
    let (cn, cq) = if d.small_angle {
        (sec.cl, sec.cl * phi + sec.cd)
    } else {
        (sec.cl * cos_phi - sec.cd * sin_phi, sec.cl * sin_phi + sec.cd * cos_phi)
    };
    let a_prime = if d.swirl && !d.small_angle {
        let denom = 8.0 * r * loss * sin_phi.abs() * cos_phi;
        if denom > 1e-300 {
            let k = (st.sigma * cq / denom).max(SWIRL_K_MIN);
            k / (1.0 + k)
        } else {
            0.0
        }
    } else {
        0.0
    };
    let ut = r * (1.0 - a_prime);
    let (lambda, u2) = if d.small_angle {
        (r * phi, r * r)
    } else {
        (ut * sin_phi / cos_phi, ut * ut / (cos_phi * cos_phi))
    };
    let blade = st.sigma * u2 * cn / (8.0 * r);
    let (momentum, vortex_ring) = momentum_loading(lambda - d.lambda_c, d.lambda_c);
    let residual = blade - loss * momentum;
    let el = Element {
        phi,
        lambda,
        u2,
        alpha,
        cl: sec.cl,
        cd: sec.cd,
        loss,
        cn,
        cq,
        stalled: sec.stalled,
        vortex_ring,
    };
    (residual, el)
}

/// Zero-induction inflow angle `atan2(lambda_c, r)` (small-angle: `lambda_c / r`).
fn zero_induction_phi(d: &Design, r: f64) -> f64 {
    if d.small_angle {
        d.lambda_c / r
    } else if d.lambda_c == 0.0 {
        // Hover: atan2(+-0, r > 0) is +-0 (skips the libm call).
        d.lambda_c
    } else {
        d.lambda_c.atan2(r)
    }
}

/// Starting inflow angle from the small-angle closed form (Leishman eq. 3.131) with the
/// loss factor of that estimate.
fn closed_form_phi(d: &Design, st: &Station, theta: f64) -> f64 {
    let r = st.r;
    let a = lift_slope_at(&d.polar, d.tip_mach() * r);
    let pitch = theta - d.polar.alpha0;
    let mut loss = 1.0;
    let mut lambda = d.lambda_c;
    for _ in 0..2 {
        let b = st.sigma * a / (16.0 * loss) - 0.5 * d.lambda_c;
        let rad = b * b + st.sigma * a * pitch * r / (8.0 * loss);
        lambda = if rad > 0.0 { rad.sqrt() - b } else { d.lambda_c };
        let sin_phi = if d.small_angle { lambda / r } else { lambda / (r * r + lambda * lambda).sqrt() };
        loss = (prandtl(st.tip_k, sin_phi.abs()) * prandtl(st.hub_k, sin_phi.abs())).max(0.05);
    }
    if d.small_angle {
        lambda / r
    } else {
        lambda.atan2(r)
    }
}

/// Relative size of the first step from the closed-form estimate, as a fraction of its
/// induced angle: the estimate is usually within a few per cent of the root, so the
/// step closes a tight bracket and Brent needs only a few more evaluations.
pub const GUESS_STEP: f64 = 0.05;

/// Solves the annulus at pitch `theta`.
///
/// The bracket is natural where it exists: between the zero-induction angle `phi_c` and
/// the zero-lift angle `phi_z = theta - alpha0`, where the blade-element loading has the
/// opposite sign (zero lift, drag only) while the induction does not. Inside it, a step
/// of `GUESS_STEP` from the closed-form estimate usually closes a tight bracket around
/// the root; else the whole natural bracket is used. Where there is no natural bracket,
/// the bracket is found by walking outward from `phi_c` with growing steps.
pub fn solve_annulus(d: &Design, st: &Station, theta: f64) -> AnnulusSolution {
    let phi_c = zero_induction_phi(d, st.r);
    let (f_c, el_c) = element(d, st, theta, phi_c);
    if f_c == 0.0 {
        return AnnulusSolution { element: el_c, converged: true };
    }
    let s = f_c.signum();
    let limit = |phi: f64| if d.small_angle { phi } else { phi.clamp(-PHI_EDGE, PHI_EDGE) };
    let phi_z = limit(theta - d.polar.alpha0);
    let bracket = |a: f64, fa: f64, ea: Element, b: f64, fb: f64, eb: Element| {
        let root = brent(|phi| element(d, st, theta, phi), a, fa, ea, b, fb, eb, PHI_TOL, MAX_BRENT_ITER);
        AnnulusSolution { element: root.aux, converged: root.converged }
    };
    let opposite = |f: f64| f.signum() != s || f == 0.0;
    if s * (phi_z - phi_c) <= 0.0 {
        let guess = limit(closed_form_phi(d, st, theta));
        let start = if s * (guess - phi_c) > 0.0 { guess } else { limit(phi_c + s * 1e-3) };
        return walk(d, st, theta, (phi_c, f_c, el_c), start);
    }
    // Inside the natural bracket (phi_c, phi_z): the estimate, then one step from it
    // toward the side the root is on.
    let guess = closed_form_phi(d, st, theta);
    let inside = |phi: f64| s * (phi - phi_c) > 0.0 && s * (phi_z - phi) > 0.0;
    if inside(guess) {
        let (f_g, el_g) = element(d, st, theta, guess);
        if f_g == 0.0 {
            return AnnulusSolution { element: el_g, converged: true };
        }
        let step = GUESS_STEP * (guess - phi_c).abs();
        if opposite(f_g) {
            // The root lies between phi_c and the estimate.
            let next = guess - s * step;
            let (f_n, el_n) = element(d, st, theta, next);
            if opposite(f_n) {
                return bracket(phi_c, f_c, el_c, next, f_n, el_n);
            }
            return bracket(next, f_n, el_n, guess, f_g, el_g);
        }
        // The root lies between the estimate and phi_z.
        let (mut lo, mut f_lo, mut el_lo) = (guess, f_g, el_g);
        let next = guess + s * step;
        if inside(next) {
            let (f_n, el_n) = element(d, st, theta, next);
            if opposite(f_n) {
                return bracket(guess, f_g, el_g, next, f_n, el_n);
            }
            (lo, f_lo, el_lo) = (next, f_n, el_n);
        }
        let (f_z, el_z) = element(d, st, theta, phi_z);
        if opposite(f_z) {
            return bracket(lo, f_lo, el_lo, phi_z, f_z, el_z);
        }
        return walk(d, st, theta, (phi_c, f_c, el_c), phi_z);
    }
    let (f_z, el_z) = element(d, st, theta, phi_z);
    if opposite(f_z) {
        return bracket(phi_c, f_c, el_c, phi_z, f_z, el_z);
    }
    walk(d, st, theta, (phi_c, f_c, el_c), phi_z)
}

/// Outward bracket search from `phi_c` through `start`, then Brent.
fn walk(d: &Design, st: &Station, theta: f64, c: (f64, f64, Element), start: f64) -> AnnulusSolution {
    let (phi_c, f_c, el_c) = c;
    let s = f_c.signum();
    let limit = |phi: f64| if d.small_angle { phi } else { phi.clamp(-PHI_EDGE, PHI_EDGE) };
    let (mut a, mut f_a, mut el_a) = (phi_c, f_c, el_c);
    let mut b = start;
    let (mut f_b, mut el_b) = element(d, st, theta, b);
    let mut step = (b - phi_c).abs().max(1e-3);
    let mut steps = 0;
    while f_b.signum() == s && f_b != 0.0 {
        if steps == MAX_BRACKET_STEPS || (!d.small_angle && b.abs() >= PHI_EDGE) {
            return AnnulusSolution { element: el_b, converged: false };
        }
        // Secant extrapolation from the last two points with 50 % overshoot, at least
        // a doubling step, so that the bracket closes in one or two steps.
        let secant = if f_a != f_b { (b - a) * f_b / (f_a - f_b) } else { 0.0 };
        let jump = (1.5 * secant.abs()).max(step);
        step *= 2.0;
        a = b;
        f_a = f_b;
        el_a = el_b;
        b = limit(b + s * jump);
        (f_b, el_b) = element(d, st, theta, b);
        steps += 1;
    }
    let root = brent(|phi| element(d, st, theta, phi), a, f_a, el_a, b, f_b, el_b, PHI_TOL, MAX_BRENT_ITER);
    AnnulusSolution { element: root.aux, converged: root.converged }
}
