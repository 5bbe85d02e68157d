//! The hover solver as it was before the Newton solves (main at 2b445c1), kept as a
//! test oracle on the library's public types: the annulus solve by its natural bracket,
//! a step from the closed-form estimate, the outward walk and Brent to 1e-13 rad, every
//! annulus from scratch; the trim by secant bracketing and Brent on the collective, the
//! golden-section maximum-thrust search. Only the solvers are copied: the physics (the
//! polar, the momentum loading, Prandtl's factor) is the library's.
#![allow(dead_code)]

use rotorsweep::cpu::annulus::{prandtl, Element, Station};
use rotorsweep::cpu::brent::brent;
use rotorsweep::cpu::inflow::{ideal_induced_inflow, momentum_loading};
use rotorsweep::cpu::polar::{lift_slope_at, section, wrap_angle};
use rotorsweep::cpu::rotor::{stations, RotorLoads, MAX_STATIONS};
use rotorsweep::model::design::Design;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::model::status;
use std::f64::consts::{FRAC_PI_2, PI};

const PHI_TOL: f64 = 1e-13;
const MAX_BRENT_ITER: u32 = 100;
const MAX_BRACKET_STEPS: u32 = 60;
const PHI_EDGE: f64 = FRAC_PI_2 - 1e-9;
const SWIRL_K_MIN: f64 = -0.5;
const GUESS_STEP: f64 = 0.05;
const THETA_MAX: f64 = 60.0 * PI / 180.0;
const THETA_MIN: f64 = -30.0 * PI / 180.0;
const THETA_TOL: f64 = 1e-12;
const MAX_UP_STEP: f64 = 3.0 * PI / 180.0;
const CT_REL_TOL: f64 = 1e-10;
const TRIM_BRACKET_STEPS: u32 = 40;
const GOLDEN_ITER: u32 = 60;

/// A solved annulus: the element at the root and whether the solve converged.
#[derive(Clone, Copy, Debug)]
pub struct Solution {
    pub element: Element,
    pub converged: bool,
}

/// The residual and element at `phi` (the element of 2b445c1).
pub fn element(d: &Design, st: &Station, theta: f64, phi: f64) -> (f64, Element) {
    let r = st.r;
    let (sin_phi, cos_phi) = if d.small_angle { (phi, 1.0) } else { phi.sin_cos() };
    let alpha = theta - phi;
    let loss = prandtl(st.tip_k, sin_phi.abs()) * prandtl(st.hub_k, sin_phi.abs());
    let mach = d.tip_mach() * r / cos_phi.abs().max(1e-12);
    let re = d.re_per_sigma() * st.sigma * r / cos_phi.abs().max(1e-12);
    let sec = section(d, st.foil, alpha, mach, re);
    let (cn, cq) = if d.small_angle {
        (sec.cl, sec.cl * phi + sec.cd)
    } else {
        (sec.cl * cos_phi - sec.cd * sin_phi, sec.cl * sin_phi + sec.cd * cos_phi)
    };
    let (lambda, u2) =
        if d.small_angle { (r * phi, r * r) } else { (r * sin_phi / cos_phi, r * r / (cos_phi * cos_phi)) };
    let blade = st.sigma * u2 * cn / (8.0 * r);
    let m = momentum_loading(lambda - d.lambda_c, d.lambda_c);
    let residual = blade - loss * m.loading;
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
        vortex_ring: m.vortex_ring,
    };
    (residual, el)
}

fn zero_induction_phi(d: &Design, r: f64) -> f64 {
    if d.small_angle {
        d.lambda_c / r
    } else if d.lambda_c == 0.0 {
        d.lambda_c
    } else {
        d.lambda_c.atan2(r)
    }
}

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

fn limit(d: &Design, phi: f64) -> f64 {
    if d.small_angle {
        phi
    } else {
        phi.clamp(-PHI_EDGE, PHI_EDGE)
    }
}

/// The annulus solve of 2b445c1.
pub fn solve_annulus(d: &Design, st: &Station, theta: f64) -> Solution {
    let phi_c = zero_induction_phi(d, st.r);
    let (f_c, el_c) = element(d, st, theta, phi_c);
    if f_c == 0.0 {
        return Solution { element: el_c, converged: true };
    }
    let s = f_c.signum();
    let phi_z = limit(d, theta - d.polar.alpha0);
    let bracket = |a: f64, fa: f64, ea: Element, b: f64, fb: f64, eb: Element| {
        let root = brent(|phi| element(d, st, theta, phi), a, fa, ea, b, fb, eb, PHI_TOL, MAX_BRENT_ITER);
        Solution { element: root.aux, converged: root.converged }
    };
    let opposite = |f: f64| f.signum() != s || f == 0.0;
    if s * (phi_z - phi_c) <= 0.0 {
        let guess = limit(d, closed_form_phi(d, st, theta));
        let start = if s * (guess - phi_c) > 0.0 { guess } else { limit(d, phi_c + s * 1e-3) };
        return walk(d, st, theta, (phi_c, f_c, el_c), start);
    }
    let guess = closed_form_phi(d, st, theta);
    let inside = |phi: f64| s * (phi - phi_c) > 0.0 && s * (phi_z - phi) > 0.0;
    if inside(guess) {
        let (f_g, el_g) = element(d, st, theta, guess);
        if f_g == 0.0 {
            return Solution { element: el_g, converged: true };
        }
        let step = GUESS_STEP * (guess - phi_c).abs();
        if opposite(f_g) {
            let next = guess - s * step;
            let (f_n, el_n) = element(d, st, theta, next);
            if opposite(f_n) {
                return bracket(phi_c, f_c, el_c, next, f_n, el_n);
            }
            return bracket(next, f_n, el_n, guess, f_g, el_g);
        }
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

fn walk(d: &Design, st: &Station, theta: f64, c: (f64, f64, Element), start: f64) -> Solution {
    let (phi_c, f_c, el_c) = c;
    let s = f_c.signum();
    let (mut a, mut f_a, mut el_a) = (phi_c, f_c, el_c);
    let mut b = start;
    let (mut f_b, mut el_b) = element(d, st, theta, b);
    let mut step = (b - phi_c).abs().max(1e-3);
    let mut steps = 0;
    while f_b.signum() == s && f_b != 0.0 {
        if steps == MAX_BRACKET_STEPS || (!d.small_angle && b.abs() >= PHI_EDGE) {
            return Solution { element: el_b, converged: false };
        }
        let secant = if f_a != f_b { (b - a) * f_b / (f_a - f_b) } else { 0.0 };
        let jump = (1.5 * secant.abs()).max(step);
        step *= 2.0;
        a = b;
        f_a = f_b;
        el_a = el_b;
        b = limit(d, b + s * jump);
        (f_b, el_b) = element(d, st, theta, b);
        steps += 1;
    }
    let root = brent(|phi| element(d, st, theta, phi), a, f_a, el_a, b, f_b, el_b, PHI_TOL, MAX_BRENT_ITER);
    Solution { element: root.aux, converged: root.converged }
}

/// The rotor integral of 2b445c1: every annulus from scratch.
pub fn rotor_loads(d: &Design, stations: &[Station], theta_75: f64) -> RotorLoads {
    let mut out = RotorLoads { max_alpha: f64::NEG_INFINITY, converged: true, ..Default::default() };
    let r0 = d.root_cutout;
    for st in stations {
        let theta = d.theta_at(theta_75, st.r);
        let sol = solve_annulus(d, st, theta);
        let el = sol.element;
        let dct = 0.5 * st.sigma * el.u2 * el.cn * st.dr;
        out.ct += dct;
        out.cq += 0.5 * st.sigma * el.u2 * el.cq * st.r * st.dr;
        if d.swirl && !d.small_angle {
            // The wake's rotation: 4 F |lambda| a'^2 r^3 dr, a' = k / (1 + k).
            let denom = 8.0 * st.r * el.loss * el.phi.cos();
            let a = if denom > 1e-300 {
                let k = (st.sigma * el.cl / denom).max(SWIRL_K_MIN);
                k / (1.0 + k)
            } else {
                0.0
            };
            let swirl = 4.0 * el.loss * el.lambda.abs() * a * a * st.r.powi(3) * st.dr;
            out.cq += swirl;
            out.cp_induced += swirl;
        }
        out.cp_induced += el.lambda * dct;
        out.max_alpha = out.max_alpha.max(wrap_angle(el.alpha));
        out.lambda_i_mean += (el.lambda - d.lambda_c) * 2.0 * st.r * st.dr;
        if el.stalled {
            out.stall_fraction += st.dr;
        }
        out.converged &= sol.converged;
        out.vortex_ring |= el.vortex_ring;
    }
    out.stall_fraction /= 1.0 - r0;
    out.lambda_i_mean /= 1.0 - r0 * r0;
    out
}

/// The trimmed state (the trim of 2b445c1).
#[derive(Clone, Copy, Debug)]
pub struct Trim {
    pub theta_75: f64,
    pub loads: RotorLoads,
    pub converged: bool,
    pub unreachable: bool,
}

fn initial_estimate(d: &Design, ct: f64) -> (f64, f64) {
    let a = lift_slope_at(&d.polar, 0.75 * d.tip_mach());
    let sa = d.solidity * a;
    let ct = ct.min(0.15 * d.solidity * d.polar.cl_max);
    let li = ideal_induced_inflow(ct, d.lambda_c).max(1e-4);
    let alpha = 6.0 * ct / sa;
    let theta = alpha + 1.5 * (d.lambda_c + li) + d.polar.alpha0;
    let slope = (sa / 6.0) / (1.0 + sa / (16.0 * li));
    (theta.clamp(THETA_MIN, THETA_MAX), slope)
}

/// The trim of 2b445c1.
pub fn trim(d: &Design, stations: &[Station], ct_target: f64) -> Trim {
    let eval = |theta: f64| {
        let loads = rotor_loads(d, stations, theta);
        (loads.ct - ct_target, loads)
    };
    let met = |root: &rotorsweep::cpu::brent::Root<RotorLoads>| {
        root.converged && root.aux.converged && root.fx.abs() <= CT_REL_TOL * ct_target
    };
    let (theta0, slope) = initial_estimate(d, ct_target);
    let (f0, l0) = eval(theta0);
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
            if !rising && hi.0 > lo.0 {
                return max_thrust(eval, lo, hi, ct_target);
            }
            if hi.0 >= THETA_MAX || steps > TRIM_BRACKET_STEPS {
                return Trim { theta_75: hi.0, loads: hi.2, converged: true, unreachable: true };
            }
            let secant = if rising { -hi.1 * (hi.0 - lo.0) / (hi.1 - lo.1) } else { 0.0 };
            let step = (1.5 * secant).max(1f64.to_radians()).min(MAX_UP_STEP);
            let theta = (hi.0 + step).min(THETA_MAX);
            let (f, l) = eval(theta);
            lo = hi;
            hi = (theta, f, l);
        } else {
            if lo.0 <= THETA_MIN || steps > TRIM_BRACKET_STEPS {
                return Trim { theta_75: lo.0, loads: lo.2, converged: true, unreachable: true };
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
    Trim { theta_75: root.x, loads: root.aux, converged: met(&root), unreachable: false }
}

fn max_thrust(
    eval: impl Fn(f64) -> (f64, RotorLoads),
    lo: (f64, f64, RotorLoads),
    hi: (f64, f64, RotorLoads),
    ct_target: f64,
) -> Trim {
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
        return Trim { theta_75: theta_max, loads: best.1, converged: true, unreachable: true };
    }
    let left = if lo.0 < theta_max {
        (lo.0, lo.1, lo.2)
    } else {
        let (f, l) = eval(a0);
        (a0, f, l)
    };
    if left.1 > 0.0 {
        return Trim { theta_75: theta_max, loads: best.1, converged: false, unreachable: false };
    }
    let root = brent(&eval, left.0, left.1, left.2, theta_max, best.0, best.1, THETA_TOL, 100);
    let converged = root.converged && root.aux.converged && root.fx.abs() <= CT_REL_TOL * ct_target;
    Trim { theta_75: root.x, loads: root.aux, converged, unreachable: false }
}

/// One axial-flight design by the oracle (`cpu::hover::evaluate_hover` of 2b445c1, the
/// columns the comparisons read).
pub fn evaluate_hover(d: &Design) -> DesignResult {
    let zero = Station::default();
    let mut buf = vec![zero; MAX_STATIONS];
    let n = stations(d, &mut buf);
    let st = &buf[..n];
    let mut bits = 0;
    let (theta_75, loads) = match (d.ct_target, d.collective) {
        (Some(ct), _) => {
            let t = trim(d, st, ct);
            if t.unreachable {
                bits |= status::THRUST_UNREACHABLE;
            }
            if !t.converged {
                bits |= status::NOT_CONVERGED;
            }
            (t.theta_75, t.loads)
        }
        (None, Some(theta)) => (theta, rotor_loads(d, st, theta)),
        (None, None) => unreachable!("a design has a thrust target or a collective"),
    };
    if !loads.converged {
        bits |= status::NOT_CONVERGED;
    }
    if loads.stall_fraction > 0.0 {
        bits |= status::STALLED;
    }
    if loads.vortex_ring {
        bits |= status::VORTEX_RING;
    }
    let (ct, cp) = (loads.ct, loads.cq);
    DesignResult {
        collective_deg: theta_75.to_degrees(),
        ct,
        cp,
        cp_induced: loads.cp_induced,
        cp_profile: cp - loads.cp_induced,
        ct_over_sigma: ct / d.solidity,
        figure_of_merit: (d.lambda_c == 0.0 && ct > 0.0 && cp > 0.0).then(|| ct.powf(1.5) / 2f64.sqrt() / cp),
        kappa: (ct > 0.0)
            .then(|| (loads.cp_induced - d.lambda_c * ct) / (ct * ideal_induced_inflow(ct, d.lambda_c))),
        thrust_n: ct * d.thrust_scale_n(),
        power_kw: cp * d.thrust_scale_n() * d.tip_speed_mps / 1000.0,
        torque_nm: cp * d.thrust_scale_n() * d.radius_m,
        induced_velocity_mps: loads.lambda_i_mean * d.tip_speed_mps,
        tip_mach: d.tip_mach(),
        re_75: d.re_75(),
        max_alpha_deg: loads.max_alpha.to_degrees(),
        stall_fraction: loads.stall_fraction,
        rpm: d.rpm(),
        chord_m: d.chord_75_m(),
        status: bits,
        forward: None,
        mission: None,
    }
}
