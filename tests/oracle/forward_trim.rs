//! Forward-flight trim ("wind-tunnel" trim in the tip-path plane) by damped Newton with a
//! finite-difference Jacobian, solved with nalgebra (docs/physics.md, "Forward flight").
//!
//! The flap equation `beta'' + beta = gamma M_beta` of a centrally hinged blade, in first
//! harmonics, reads `beta0 = gamma M0`, `0 = gamma M1c`, `0 = gamma M1s`. Unknowns and
//! conditions:
//! - thrust target: `theta_75, theta_1c, theta_1s, beta0` with `beta1c = beta1s = 0`
//!   (the reference plane is the tip-path plane); conditions `CT = CT_target` and the
//!   three flap harmonics;
//! - fixed collective (`collective_deg`): no cyclic, the blade flaps freely:
//!   `beta0, beta1c, beta1s` from the three flap harmonics, relative to the reference
//!   plane at `disk_angle_deg` (the no-feathering plane);
//! - with `flat_plate_area_m2` the disk angle is one more unknown, with the propulsive
//!   condition `tan(alpha) = (D + H)/W`, `D = 1/2 (f/A) mu^2 / cos^2(alpha)` in thrust
//!   coefficients and `W` the thrust target (fixed collective: the rotor's thrust).
//!
//! Residuals are scaled to be comparable: `(CT - CT_target)/CT_target`, flap harmonics in
//! radians, the propulsive condition in `tan(alpha)`. Converged: every residual below
//! `TRIM_TOL` with every inflow solve converged.

use super::forward_disk::{Disk, DiskLoads, InflowField, State};
use nalgebra::{DMatrix, DVector};
use rotorsweep::cpu::forward::inflow::{glauert_inflow, KAPPA_F};

/// Convergence tolerance on every scaled residual.
pub const TRIM_TOL: f64 = 1e-8;
/// Iteration bound of the Newton solve.
pub const MAX_NEWTON_ITER: u32 = 40;
/// Finite-difference step of the Jacobian [rad].
pub const FD_STEP: f64 = 1e-6;
/// Largest Newton step in any unknown [rad] (the damping of far-off steps).
pub const MAX_STEP: f64 = 0.1;
/// Step halvings of the backtracking line search.
pub const MAX_HALVINGS: u32 = 10;
/// Bound of the disk angle searched [rad] (60 deg).
pub const ALPHA_MAX: f64 = 60.0 * std::f64::consts::PI / 180.0;

/// The trimmed (or freely flapping) state.
#[derive(Clone, Debug)]
pub struct TrimOutcome {
    /// Controls, flapping, disk angle.
    pub state: State,
    /// Loads there.
    pub loads: DiskLoads,
    /// Residuals met `TRIM_TOL` and every inflow solve converged.
    pub converged: bool,
    /// Newton iterations taken.
    pub iterations: u32,
}

/// Which unknowns the Newton solve has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Unknowns {
    /// `theta_75, theta_1c, theta_1s, beta0` (thrust target).
    Trim,
    /// `beta0, beta1c, beta1s` (fixed collective).
    Flap,
}

/// Closed-form starting state (small angles, linear lift, uniform Glauert inflow, no
/// cut-out or tip loss): `CT/(sigma a) = 1/2 [theta_0/3 (1 + 3/2 mu^2) + theta_tw/4 (1 + mu^2) +
/// mu theta_1s/2 - lambda/2]` with `theta_0 = theta_75 - 0.75 theta_tw`, and the
/// flap harmonics (Johnson, *Helicopter Theory*, ch. 5).
fn initial_state(disk: &Disk, ct_target: Option<f64>, alpha: f64) -> State {
    let d = disk.d;
    let mu = disk.case.mu;
    let gamma = disk.case.lock_number;
    let sa = d.solidity * d.polar.lift_slope;
    let tw = if d.ideal_twist { 0.0 } else { d.twist };
    let mut s = State { alpha, ..Default::default() };
    let lambda_0 = disk.lambda_0(&s);
    let ct = ct_target.unwrap_or(0.0).max(1e-5);
    let lambda = lambda_0 + glauert_inflow(ct, mu, lambda_0, KAPPA_F);
    let m2 = mu * mu;
    match ct_target {
        Some(ct) => {
            // theta_1s (1/4 + 3/8 mu^2) = -2 mu (theta_0/3 + theta_tw/4) + mu lambda/2, into CT.
            let k = 1.0 / (0.25 + 0.375 * m2);
            let t1s_0 = k * mu * (-0.5 * tw + 0.5 * lambda);
            let t1s_th = -k * 2.0 * mu / 3.0;
            let rhs = 2.0 * ct / sa - tw / 4.0 * (1.0 + m2) + lambda / 2.0 - mu * t1s_0 / 2.0;
            let theta_0 = rhs / ((1.0 + 1.5 * m2) / 3.0 + mu * t1s_th / 2.0);
            s.theta_1s = t1s_0 + t1s_th * theta_0;
            s.theta_75 = theta_0 + 0.75 * tw;
            s.beta0 = gamma
                * (theta_0 / 8.0 * (1.0 + m2) + tw / 10.0 + m2 * tw / 12.0 + mu * s.theta_1s / 6.0
                    - lambda / 6.0);
            s.theta_1c = (4.0 / 3.0) * mu * s.beta0 / (1.0 + 0.5 * m2);
        }
        None => {
            let theta_0 = d.collective.unwrap_or(0.0) - 0.75 * tw;
            s.theta_75 = d.collective.unwrap_or(0.0);
            s.beta0 = gamma * (theta_0 / 8.0 * (1.0 + m2) + tw / 10.0 + m2 * tw / 12.0 - lambda / 6.0);
            s.beta1c = -mu * (8.0 / 3.0 * theta_0 + 2.0 * tw - 2.0 * lambda) / (1.0 - 0.5 * m2);
            s.beta1s = -(4.0 / 3.0) * mu * s.beta0 / (1.0 + 0.5 * m2);
        }
    }
    s
}

/// Solves the trim of `disk` (to `ct_target`, or freely flapping at the fixed collective).
pub fn trim(disk: &Disk, ct_target: Option<f64>) -> TrimOutcome {
    let case = disk.case;
    let unknowns = if ct_target.is_some() { Unknowns::Trim } else { Unknowns::Flap };
    let propulsive = case.disk_angle.is_none();
    let f_over_a = case.f_over_a.unwrap_or(0.0);
    let mu = case.mu;
    let gamma = case.lock_number;
    let alpha0 = match case.disk_angle {
        Some(a) => a,
        None => {
            let ct = ct_target.unwrap_or(0.005).max(1e-5);
            (0.5 * f_over_a * mu * mu / ct).atan()
        }
    };
    let start = initial_state(disk, ct_target, alpha0);
    let n = 3 + usize::from(unknowns == Unknowns::Trim) + usize::from(propulsive);
    let pack = |s: &State| {
        let mut x = DVector::zeros(n);
        let core = match unknowns {
            Unknowns::Trim => vec![s.theta_75, s.theta_1c, s.theta_1s, s.beta0],
            Unknowns::Flap => vec![s.beta0, s.beta1c, s.beta1s],
        };
        for (i, v) in core.iter().enumerate() {
            x[i] = *v;
        }
        if propulsive {
            x[n - 1] = s.alpha;
        }
        x
    };
    let unpack = |x: &DVector<f64>| {
        let mut s = start;
        match unknowns {
            Unknowns::Trim => {
                (s.theta_75, s.theta_1c, s.theta_1s, s.beta0) = (x[0], x[1], x[2], x[3]);
            }
            Unknowns::Flap => (s.beta0, s.beta1c, s.beta1s) = (x[0], x[1], x[2]),
        }
        if propulsive {
            s.alpha = x[n - 1].clamp(-ALPHA_MAX, ALPHA_MAX);
        }
        s
    };
    let residual = |x: &DVector<f64>, field: &mut InflowField| {
        let s = unpack(x);
        let l = disk.loads(&s, field);
        let mut r = DVector::zeros(n);
        let mut i = 0;
        if let Some(ct) = ct_target {
            r[0] = (l.ct - ct) / ct;
            i = 1;
        }
        r[i] = s.beta0 - gamma * l.flap[0];
        r[i + 1] = gamma * l.flap[1];
        r[i + 2] = gamma * l.flap[2];
        if propulsive {
            let w = ct_target.unwrap_or(l.ct);
            let drag = 0.5 * f_over_a * mu * mu / s.alpha.cos().powi(2);
            r[n - 1] = s.alpha.tan() - (drag + l.ch) / w;
        }
        (r, l)
    };
    // Largest |residual|; NaN counts as infinite (f64::max would drop it).
    let norm = |r: &DVector<f64>| {
        r.iter().fold(0.0f64, |m, v| if v.is_nan() { f64::INFINITY } else { m.max(v.abs()) })
    };
    let mut x = pack(&start);
    let mut field = disk.initial_field(&start, ct_target.unwrap_or(0.005));
    let (mut r, mut loads) = residual(&x, &mut field);
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_NEWTON_ITER {
        let rn = norm(&r);
        if !rn.is_finite() {
            break;
        }
        if rn <= TRIM_TOL && loads.converged {
            converged = true;
            break;
        }
        iterations += 1;
        let mut jac = DMatrix::zeros(n, n);
        for k in 0..n {
            let mut xp = x.clone();
            xp[k] += FD_STEP;
            let mut fp = field.clone();
            let (rp, _) = residual(&xp, &mut fp);
            jac.set_column(k, &((rp - &r) / FD_STEP));
        }
        let Some(dx) = jac.lu().solve(&(-&r)) else { break };
        let biggest = norm(&dx);
        if !biggest.is_finite() {
            break;
        }
        let mut t = if biggest > MAX_STEP { MAX_STEP / biggest } else { 1.0 };
        let mut accepted = false;
        for _ in 0..=MAX_HALVINGS {
            let xn = &x + &dx * t;
            let mut fnew = field.clone();
            let (rnew, lnew) = residual(&xn, &mut fnew);
            if norm(&rnew) < rn {
                x = xn;
                r = rnew;
                loads = lnew;
                field = fnew;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    TrimOutcome { state: unpack(&x), loads, converged, iterations }
}
