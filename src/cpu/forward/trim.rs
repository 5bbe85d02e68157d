//! Forward-flight trim ("wind-tunnel" trim in the tip-path plane): one damped Newton
//! solve of the controls, the flapping, the disk angle and the inflow field together
//! (docs/physics.md, "Forward flight"). Twin of `shaders/forward/trim.wgsl`.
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
//!   coefficients and `W` the thrust target (fixed collective: the rotor's thrust);
//! - the inflow: `bemt`, every annulus' induced inflow `li_j` with its balance
//!   `h_j = 4 F li sqrt(mu^2 + lambda^2) r - mean_psi dFz = 0`; `glauert` and `uniform`,
//!   one mean inflow with `li sqrt(mu^2 + lambda^2) = kappa_f CT / 2`; Drees' gradient `kx`
//!   with `kx = kx_Drees(lambda_bar)` (not for `uniform`; `ky = -2 mu` is fixed).
//!
//! **Coupled Newton.** Every iteration is one pass over the disk's elements
//! ([`Disk::pass`]), which returns the residuals with their exact derivatives (up to the
//! Mach-number term the pass neglects). The per-annulus inflows are eliminated by the Schur
//! complement (each balance depends on its own annulus' inflow only): the dense system
//! `(A - B D^-1 C) dy = -R + B D^-1 h` is solved with nalgebra's LU, then
//! `dli_j = -(h_j + C_j dy) / D_j`. Steps are limited to `MAX_STEP` rad in the angles,
//! `MAX_INFLOW_STEP` in inflow ratio and `MAX_KX_STEP` in `kx`, then halved until the merit
//! (the sum of squared scaled residuals) falls.
//!
//! **Inflow-only steps.** The start is the closed-form state with Glauert's mean inflow and
//! its Drees gradients. The same step with the controls held (their rows and columns
//! dropped) first settles the inflow there, and again (at most `CORRECTION_STEPS`) after each
//! coupled step taken while a trim residual exceeds `CORRECT_ABOVE`, until the inflow step is
//! below `SETTLE_RATIO` of the trim residual. Far from the trim the iteration thereby follows
//! the Newton path of the reduced system (controls only, the inflow balanced at each
//! iterate), which matters where the trim equations have several solutions (deep stall:
//! the coupled path alone can end on another one); near it the coupled steps converge
//! quadratically by themselves. An inflow-only step must lower the inflow part of the merit.
//!
//! **Converged** when every trim residual is below `TRIM_TOL` (scaled: `(CT -
//! CT_target)/CT_target`, flap harmonics in rad, the propulsive condition in `tan(alpha)`)
//! and the inflow-only Newton step of every inflow unknown is below `LAMBDA_TOL` (Drees'
//! `kx`: `DREES_TOL`): every inflow balance converged at the reported state. Else
//! `not_converged`.

use crate::cpu::forward::disk::{mean_inflow, AnnulusBalance, Disk, DiskLoads, Inflow, PassSums, State};
use crate::cpu::forward::inflow::{drees_kx, glauert_inflow, KAPPA_F};
use crate::cpu::forward::unknowns::{Layout, Sum, Unknown, MAX_DENSE, N_SUMS};
use crate::model::options::ForwardInflow;
use nalgebra::{SMatrix, SVector};

/// Convergence tolerance on every scaled trim residual.
pub const TRIM_TOL: f64 = 1e-8;
/// Convergence tolerance on the Newton step of every induced inflow.
pub const LAMBDA_TOL: f64 = 1e-14;
/// Convergence tolerance on the Newton step of Drees' `kx`.
pub const DREES_TOL: f64 = 1e-13;
/// Iteration bound of the Newton solve.
pub const MAX_NEWTON_ITER: u32 = 40;
/// Bound of the passes over the disk of one solve (the first, every trial point of every
/// step): a design that needs more is `not_converged`. Seeded random designs that trim
/// need at most 60 (99 % within 20); the bound keeps a hopeless solve's cost, on either
/// path, at a few times a typical one's.
pub const MAX_PASSES: u32 = 100;
/// Largest Newton step in any angle [rad] (the damping of far-off steps).
pub const MAX_STEP: f64 = 0.1;
/// Largest Newton step in any induced inflow ratio.
pub const MAX_INFLOW_STEP: f64 = 0.05;
/// Largest Newton step in Drees' `kx` (which lies within about 0..2).
pub const MAX_KX_STEP: f64 = 0.5;
/// Step halvings of the backtracking line search.
pub const MAX_HALVINGS: u32 = 10;
/// Bound of the disk angle searched [rad] (60 deg).
pub const ALPHA_MAX: f64 = 60.0 * std::f64::consts::PI / 180.0;
/// Merit below which a step is accepted without decrease: rounding, not a residual.
pub const MERIT_FLOOR: f64 = 1e-28;

/// The trimmed (or freely flapping) state.
#[derive(Clone, Debug)]
pub struct TrimOutcome {
    /// Controls, flapping, disk angle.
    pub state: State,
    /// Loads there.
    pub loads: DiskLoads,
    /// Residuals met `TRIM_TOL` and every inflow balance converged.
    pub converged: bool,
    /// Newton iterations taken.
    pub iterations: u32,
    /// Passes over the disk's elements (one per iteration, plus the line search's halvings).
    pub passes: u32,
}

/// Working memory of the solve, reused from design to design.
#[derive(Default)]
pub struct Workspace {
    field: Inflow,
    trial: Inflow,
    balances: Vec<AnnulusBalance>,
    trial_balances: Vec<AnnulusBalance>,
}

impl Workspace {
    /// The inflow field of the last solve (at its reported state).
    pub fn inflow(&self) -> &Inflow {
        &self.field
    }
}

/// The dense unknowns of a solve: controls or flapping, the disk angle (propulsive trim),
/// Drees' `kx` (not `uniform`), the mean inflow (`glauert`, `uniform`).
pub fn layout(trimmed: bool, propulsive: bool, inflow: ForwardInflow) -> Layout {
    let mut unknowns = [Unknown::Theta75; MAX_DENSE];
    let mut len = 0;
    let mut push = |u: Unknown| {
        unknowns[len] = u;
        len += 1;
    };
    if trimmed {
        [Unknown::Theta75, Unknown::Theta1c, Unknown::Theta1s, Unknown::Beta0]
            .into_iter()
            .for_each(&mut push);
    } else {
        [Unknown::Beta0, Unknown::Beta1c, Unknown::Beta1s].into_iter().for_each(&mut push);
    }
    if propulsive {
        push(Unknown::DiskAngle);
    }
    if inflow != ForwardInflow::Uniform {
        push(Unknown::DreesKx);
    }
    if inflow != ForwardInflow::Bemt {
        push(Unknown::MeanInflow);
    }
    Layout { unknowns, len, per_annulus: inflow == ForwardInflow::Bemt }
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
    let tw = d.guess_twist();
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

/// The value of dense unknown `u` at `(s, field)`.
fn get(u: Unknown, s: &State, field: &Inflow) -> f64 {
    match u {
        Unknown::Theta75 => s.theta_75,
        Unknown::Theta1c => s.theta_1c,
        Unknown::Theta1s => s.theta_1s,
        Unknown::Beta0 => s.beta0,
        Unknown::Beta1c => s.beta1c,
        Unknown::Beta1s => s.beta1s,
        Unknown::DiskAngle => s.alpha,
        Unknown::DreesKx => field.kx,
        Unknown::MeanInflow => field.li[0],
    }
}

/// Sets dense unknown `u` to `v` (the disk angle clamped to `ALPHA_MAX`).
fn set(u: Unknown, v: f64, s: &mut State, field: &mut Inflow) {
    match u {
        Unknown::Theta75 => s.theta_75 = v,
        Unknown::Theta1c => s.theta_1c = v,
        Unknown::Theta1s => s.theta_1s = v,
        Unknown::Beta0 => s.beta0 = v,
        Unknown::Beta1c => s.beta1c = v,
        Unknown::Beta1s => s.beta1s = v,
        Unknown::DiskAngle => s.alpha = v.clamp(-ALPHA_MAX, ALPHA_MAX),
        Unknown::DreesKx => field.kx = v,
        Unknown::MeanInflow => field.li.iter_mut().for_each(|li| *li = v),
    }
}

/// The dense residuals of a pass with their derivatives: `d_sums` through the pass's sums,
/// `direct` in the dense unknowns themselves.
struct Residuals {
    r: [f64; MAX_DENSE],
    d_sums: [[f64; N_SUMS]; MAX_DENSE],
    direct: [[f64; MAX_DENSE]; MAX_DENSE],
    /// Largest |trim residual| (thrust, flapping, propulsive); infinite if any is not finite.
    trim_norm: f64,
    /// Sum of squared scaled residuals (dense and per-annulus).
    merit: f64,
    /// The part of `merit` from the inflow equations (per-annulus, Drees, mean inflow): what
    /// an inflow-only step must lower.
    inflow_merit: f64,
}

/// One equation: the residual with its derivatives through the sums and directly in the
/// dense unknowns (by unknown), and its merit weight (1, or the scale to inflow units).
struct Row {
    r: f64,
    d_sums: [f64; N_SUMS],
    direct: [(Unknown, f64); 2],
    weight: f64,
}

impl Row {
    fn new(r: f64) -> Row {
        Row { r, d_sums: [0.0; N_SUMS], direct: [(Unknown::Theta75, 0.0); 2], weight: 1.0 }
    }
}

/// The equation paired with unknown `u` at `(s, field)` with pass sums `p`: thrust with
/// theta_75, the flap harmonics with the cyclic or flapping angles, the propulsive
/// condition with the disk angle, Drees with `kx`, Glauert's momentum with the mean inflow.
fn row(disk: &Disk, u: Unknown, ct_target: Option<f64>, s: &State, field: &Inflow, p: &PassSums) -> Row {
    let case = &disk.case;
    let (mu, gamma) = (case.mu, case.lock_number);
    let sums = &p.sums;
    let sum = |q: Sum| sums[q as usize];
    match u {
        Unknown::Theta75 => {
            let ct = ct_target.expect("theta_75 is trimmed to a thrust target");
            let mut row = Row::new((sum(Sum::Ct) - ct) / ct);
            row.d_sums[Sum::Ct as usize] = 1.0 / ct;
            row
        }
        Unknown::Beta0 => {
            let mut row = Row::new(s.beta0 - gamma * sum(Sum::M0));
            row.d_sums[Sum::M0 as usize] = -gamma;
            row.direct[0] = (Unknown::Beta0, 1.0);
            row
        }
        Unknown::Theta1c | Unknown::Beta1c => {
            let mut row = Row::new(gamma * sum(Sum::M1c));
            row.d_sums[Sum::M1c as usize] = gamma;
            row
        }
        Unknown::Theta1s | Unknown::Beta1s => {
            let mut row = Row::new(gamma * sum(Sum::M1s));
            row.d_sums[Sum::M1s as usize] = gamma;
            row
        }
        Unknown::DiskAngle => {
            let f_over_a = case.f_over_a.unwrap_or(0.0);
            let (w, dw_ct) = match ct_target {
                Some(ct) => (ct, 0.0),
                None => (sum(Sum::Ct), 1.0),
            };
            let (tan, sec2) = (s.alpha.tan(), 1.0 / s.alpha.cos().powi(2));
            let force = 0.5 * f_over_a * mu * mu * sec2 + sum(Sum::Ch);
            let mut row = Row::new(tan - force / w);
            row.d_sums[Sum::Ch as usize] = -1.0 / w;
            row.d_sums[Sum::Ct as usize] = dw_ct * force / (w * w);
            // d drag / d alpha = (f/A) mu^2 tan / cos^2.
            row.direct[0] = (Unknown::DiskAngle, sec2 - f_over_a * mu * mu * tan * sec2 / w);
            row
        }
        Unknown::DreesKx => {
            let (lambda_bar, d_bar) = mean_inflow(sums, p.area);
            let (kx, dkx) = drees_kx(mu, lambda_bar);
            let mut row = Row::new(field.kx - kx);
            for (d, b) in row.d_sums.iter_mut().zip(d_bar) {
                *d = -dkx * b;
            }
            row.direct[0] = (Unknown::DreesKx, 1.0);
            row
        }
        Unknown::MeanInflow => {
            // li sqrt(mu^2 + lambda^2) = kappa_f CT / 2; the merit scales it to inflow units.
            let li = field.li[0];
            let lambda = disk.lambda_0(s) + li;
            let q = (mu * mu + lambda * lambda).sqrt();
            let dq = if q > 0.0 { lambda / q } else { 0.0 };
            let mut row = Row::new(li * q - 0.5 * KAPPA_F * sum(Sum::Ct));
            row.d_sums[Sum::Ct as usize] = -0.5 * KAPPA_F;
            row.direct = [
                (Unknown::MeanInflow, q + li * dq),
                (Unknown::DiskAngle, li * dq * mu / s.alpha.cos().powi(2)),
            ];
            row.weight = 1.0 / q.max(1e-12);
            row
        }
    }
}

/// Whether unknown `u`'s equation is a trim condition (thrust, flapping, propulsive), the
/// ones `TRIM_TOL` applies to.
fn is_trim(u: Unknown) -> bool {
    !matches!(u, Unknown::DreesKx | Unknown::MeanInflow)
}

/// The residuals of `layout` at `(s, field)` from pass sums `p`, one equation per unknown.
fn residuals(
    disk: &Disk,
    layout: &Layout,
    ct_target: Option<f64>,
    s: &State,
    field: &Inflow,
    p: &PassSums,
) -> Residuals {
    let n = layout.len;
    let unknowns = &layout.unknowns[..n];
    let mut out = Residuals {
        r: [0.0; MAX_DENSE],
        d_sums: [[0.0; N_SUMS]; MAX_DENSE],
        direct: [[0.0; MAX_DENSE]; MAX_DENSE],
        trim_norm: 0.0,
        merit: p.annulus_merit,
        inflow_merit: p.annulus_merit,
    };
    for (i, &u) in unknowns.iter().enumerate() {
        let row = row(disk, u, ct_target, s, field, p);
        out.r[i] = row.r;
        out.d_sums[i] = row.d_sums;
        for (v, d) in row.direct {
            if let Some(k) = unknowns.iter().position(|&w| w == v) {
                out.direct[i][k] += d;
            }
        }
        let square = (row.r * row.weight).powi(2);
        out.merit += square;
        if is_trim(u) {
            out.trim_norm = if row.r.is_finite() { out.trim_norm.max(row.r.abs()) } else { f64::INFINITY };
        } else {
            out.inflow_merit += square;
        }
    }
    out
}

/// The Newton step of the dense unknowns (`None`: singular or not finite); the per-annulus
/// steps follow from it ([`annulus_step`]).
/// `active` selects the unknowns that move (an inflow-only step holds the controls: their
/// rows and columns become the identity and their steps 0).
fn dense_step(
    layout: &Layout,
    res: &Residuals,
    p: &PassSums,
    active: &[bool; MAX_DENSE],
) -> Option<[f64; MAX_DENSE]> {
    let n = layout.len;
    // Padded to MAX_DENSE with the identity: a fixed-size solve, no allocation.
    let mut a = SMatrix::<f64, MAX_DENSE, MAX_DENSE>::identity();
    let mut b = SVector::<f64, MAX_DENSE>::zeros();
    for i in (0..n).filter(|&i| active[i]) {
        b[i] = -res.r[i];
        for q in 0..N_SUMS {
            b[i] += res.d_sums[i][q] * p.schur_h[q];
        }
        for k in (0..n).filter(|&k| active[k]) {
            let mut v = res.direct[i][k];
            for q in 0..N_SUMS {
                v += res.d_sums[i][q] * (p.d_sums[q][k] - p.schur[q][k]);
            }
            a[(i, k)] = v;
        }
    }
    let x = a.lu().solve(&b)?;
    let mut dy = [0.0; MAX_DENSE];
    for (d, v) in dy.iter_mut().zip(x.iter()).take(n) {
        *d = *v;
    }
    dy.iter().all(|v| v.is_finite()).then_some(dy)
}

/// The Newton step of one annulus' inflow after the dense step `dy`.
fn annulus_step(b: &AnnulusBalance, dy: &[f64; MAX_DENSE], n: usize) -> f64 {
    let coupled: f64 = b.d_dense[..n].iter().zip(&dy[..n]).map(|(c, d)| c * d).sum();
    -(b.h + coupled) / b.d_li
}

/// How far the Newton solve went.
struct Solve {
    converged: bool,
    iterations: u32,
    passes: u32,
}

/// Inflow-only steps (controls held) settle the inflow at the closed-form start, and after
/// coupled steps far from the trim (see [`CORRECT_ABOVE`]), until their size is below this
/// fraction of the largest trim residual: the coupled step is then the reduced system's
/// Newton step (the inflow balanced at the control iterate) to that fraction. At most
/// `MAX_SETTLE_STEPS` at the start.
pub const SETTLE_RATIO: f64 = 1e-3;
/// Most inflow-only steps at the start.
pub const MAX_SETTLE_STEPS: u32 = 20;
/// While the largest trim residual exceeds this, every coupled step is followed by up to
/// `CORRECTION_STEPS` inflow-only steps: far from the trim the joint iteration then follows
/// the reduced system's Newton path (the inflow balanced at each control iterate), which
/// keeps to the trim nearest the closed-form start where the equations have several (deep
/// stall); near it the coupled steps converge quadratically on their own.
pub const CORRECT_ABOVE: f64 = 1e-3;
/// Inflow-only steps after a coupled step far from the trim.
pub const CORRECTION_STEPS: u32 = 2;

/// Damped Newton on every unknown of `layout` from `(s, ws.field)` (updated in place),
/// whose pass is `base`: coupled steps, with inflow-only ones at the start and after each
/// coupled step far from the trim (see [`CORRECT_ABOVE`]).
fn newton(
    disk: &Disk,
    layout: &Layout,
    ct_target: Option<f64>,
    s: &mut State,
    ws: &mut Workspace,
    base: &mut PassSums,
) -> Solve {
    let n = layout.len;
    let unknowns = &layout.unknowns[..n];
    let all = [true; MAX_DENSE];
    let mut inflow_only = [false; MAX_DENSE];
    for (a, u) in inflow_only.iter_mut().zip(unknowns) {
        *a = !is_trim(*u);
    }
    let mut res = residuals(disk, layout, ct_target, s, &ws.field, base);
    let mut out = Solve { converged: false, iterations: 0, passes: 0 };
    // Inflow-only steps still allowed (at the start, then after coupled steps far off).
    let mut settle = MAX_SETTLE_STEPS;
    loop {
        if !res.trim_norm.is_finite() || !res.merit.is_finite() {
            return out;
        }
        let Some(full) = dense_step(layout, &res, base, &all) else { return out };
        // Converged: the trim residuals, and the inflow equations at these controls (the
        // inflow-only Newton step: the coupled one may cancel an inflow residual against
        // the remaining trim error).
        let Some(balance) = dense_step(layout, &res, base, &inflow_only) else { return out };
        let (balance_step, balance_kx, _) = step_sizes(layout, &balance, &ws.balances);
        if res.trim_norm <= TRIM_TOL && balance_step <= LAMBDA_TOL && balance_kx <= DREES_TOL {
            out.converged = true;
            return out;
        }
        let (inflow_step, kx_step, angle_step) = step_sizes(layout, &full, &ws.balances);
        // An inflow-only step while the inflow is unsettled against the trim error.
        let coupled = settle == 0 || balance_step.max(balance_kx) <= SETTLE_RATIO * res.trim_norm;
        let dy = if coupled {
            settle = 0;
            full
        } else {
            settle -= 1;
            balance
        };
        if coupled {
            if out.iterations == MAX_NEWTON_ITER {
                return out;
            }
            out.iterations += 1;
        }
        let (inflow_step, kx_step, angle_step) =
            if coupled { (inflow_step, kx_step, angle_step) } else { step_sizes(layout, &dy, &ws.balances) };
        if !inflow_step.is_finite() {
            return out;
        }
        let mut t = 1.0f64.min(MAX_STEP / angle_step.max(1e-300));
        t = t.min(MAX_INFLOW_STEP / inflow_step.max(1e-300)).min(MAX_KX_STEP / kx_step.max(1e-300));
        let trim_before = res.trim_norm;
        let mut accepted = false;
        for _ in 0..=MAX_HALVINGS {
            let mut trial_state = *s;
            ws.trial.clone_from(&ws.field);
            if layout.per_annulus {
                for (li, b) in ws.trial.li.iter_mut().zip(&ws.balances) {
                    *li += t * annulus_step(b, &dy, n);
                }
            }
            for (m, &u) in unknowns.iter().enumerate() {
                let v = get(u, &trial_state, &ws.trial) + t * dy[m];
                set(u, v, &mut trial_state, &mut ws.trial);
            }
            if out.passes + 1 >= MAX_PASSES {
                return out;
            }
            let p = disk.pass(layout, &trial_state, &ws.trial, &mut ws.trial_balances);
            out.passes += 1;
            let r = residuals(disk, layout, ct_target, &trial_state, &ws.trial, &p);
            let (now, before) =
                if coupled { (r.merit, res.merit) } else { (r.inflow_merit, res.inflow_merit) };
            if now.is_finite() && r.merit.is_finite() && (now < before || now <= MERIT_FLOOR) {
                *s = trial_state;
                std::mem::swap(&mut ws.field, &mut ws.trial);
                std::mem::swap(&mut ws.balances, &mut ws.trial_balances);
                *base = p;
                res = r;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            if coupled {
                return out;
            }
            // An inflow-only step that does not lower the merit: go on with coupled ones.
            settle = 0;
        } else if coupled && trim_before > CORRECT_ABOVE {
            settle = CORRECTION_STEPS;
        }
    }
}

/// The largest inflow step (per annulus and mean), Drees' kx step and the largest angle
/// step of dense step `dy`.
fn step_sizes(layout: &Layout, dy: &[f64; MAX_DENSE], balances: &[AnnulusBalance]) -> (f64, f64, f64) {
    let n = layout.len;
    let (mut inflow, mut kx, mut angle) = (0.0f64, 0.0f64, 0.0f64);
    for (m, u) in layout.unknowns[..n].iter().enumerate() {
        match u {
            Unknown::DreesKx => kx = dy[m].abs(),
            Unknown::MeanInflow => inflow = inflow.max(dy[m].abs()),
            _ => angle = angle.max(dy[m].abs()),
        }
    }
    if layout.per_annulus {
        for b in balances {
            inflow = inflow.max(annulus_step(b, dy, n).abs());
        }
    }
    (inflow, kx, angle)
}

/// Solves the trim of `disk` (to `ct_target`, or freely flapping at the fixed collective).
pub fn trim(disk: &Disk, ct_target: Option<f64>, ws: &mut Workspace) -> TrimOutcome {
    let case = disk.case;
    let layout = layout(ct_target.is_some(), case.disk_angle.is_none(), case.inflow);
    // Propulsive trim starts from tan(alpha) = D / W (no H-force), within the searched range.
    let alpha0 = match case.disk_angle {
        Some(a) => a,
        None => {
            let ct = ct_target.unwrap_or(0.005).max(1e-5);
            (0.5 * case.f_over_a.unwrap_or(0.0) * case.mu * case.mu / ct).atan().min(ALPHA_MAX)
        }
    };
    let mut s = initial_state(disk, ct_target, alpha0);
    disk.initial_inflow(&s, ct_target.unwrap_or(0.005), &mut ws.field);
    let n_rings = disk.rings.len();
    ws.balances.resize(n_rings, AnnulusBalance::default());
    ws.trial_balances.resize(n_rings, AnnulusBalance::default());
    let mut base = disk.pass(&layout, &s, &ws.field, &mut ws.balances);
    let solve = newton(disk, &layout, ct_target, &mut s, ws, &mut base);
    let mut converged = solve.converged;
    let mut passes = 1 + solve.passes;
    let mut loads = base.loads;
    if !finite_loads(&loads) {
        // Should the solve ever leave the finite range, report Glauert's mean inflow at
        // the closed-form state: finite numbers, flagged not converged.
        converged = false;
        s = initial_state(disk, ct_target, alpha0);
        let li = glauert_inflow(ct_target.unwrap_or(0.005), case.mu, disk.lambda_0(&s), KAPPA_F);
        ws.field.li.iter_mut().for_each(|v| *v = li);
        ws.field.kx = 0.0;
        ws.field.ky = 0.0;
        loads = disk.pass(&layout, &s, &ws.field, &mut ws.balances).loads;
        passes += 1;
    }
    loads.converged = converged;
    TrimOutcome { state: s, loads, converged, iterations: solve.iterations, passes }
}

/// Whether every output of `l` is finite.
fn finite_loads(l: &DiskLoads) -> bool {
    [l.ct, l.cq, l.ch, l.cp_induced, l.lambda_bar, l.lambda_i_mean, l.stall_fraction, l.max_alpha]
        .iter()
        .chain(&l.flap)
        .all(|v| v.is_finite())
}
