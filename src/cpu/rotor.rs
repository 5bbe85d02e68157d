//! The rotor integral in axial flight: every annulus solved and summed by the midpoint
//! rule over equal annuli, with `dCT/dtheta_75` from the same pass. Twin of
//! `rotor_loads` in `shaders/hover.wgsl`.

use crate::cpu::annulus::{solve_annulus_from, Accuracy, Angle, AnnulusSolution, Station};
use crate::cpu::element::swirl_loss;
use crate::cpu::polar::wrap_angle;
use crate::model::design::Design;

/// Largest number of radial stations a sweep may ask for.
pub const MAX_STATIONS: usize = 1024;

/// Integrated loads of the rotor at one collective.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorLoads {
    /// Thrust coefficient.
    pub ct: f64,
    /// Torque (= power) coefficient.
    pub cq: f64,
    /// `integral lambda dCT`.
    pub cp_induced: f64,
    /// Largest angle of attack [rad].
    pub max_alpha: f64,
    /// Span fraction beyond a stall angle.
    pub stall_fraction: f64,
    /// Area-weighted mean induced inflow over the blade annuli.
    pub lambda_i_mean: f64,
    /// Every annulus converged.
    pub converged: bool,
    /// Some annulus used the empirical vortex-ring curve.
    pub vortex_ring: bool,
    /// `dCT/dtheta_75`: every annulus' `dCT/dr = 4 r B` differentiated along its root
    /// (`AnnulusSolution::dblade_dtheta`) times `dtheta/dtheta_75`; exact to the solves'
    /// tolerance only from [`rotor_loads_warm`] (the trim's passes).
    pub dct_dtheta: f64,
    /// Residual evaluations of all annulus solves.
    pub evaluations: u32,
    /// Of those, the ones with slopes.
    pub sloped_evaluations: u32,
}

/// What a rotor pass keeps of each annulus for the next pass: its root, the root's
/// slope along the pitch, and the pitch it was solved at.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WarmStart {
    /// Local pitch theta(r) of the solve [rad].
    pub theta: f64,
    /// The root phi [rad].
    pub phi: f64,
    /// `dphi/dtheta` there.
    pub dphi_dtheta: f64,
    /// A converged solve left it (else there is no warm start).
    pub valid: bool,
}

impl WarmStart {
    /// The root extrapolated to pitch `theta` to first order, if there is one.
    pub fn predict(&self, theta: f64) -> Option<f64> {
        self.valid.then_some(self.phi + self.dphi_dtheta * (theta - self.theta))
    }
}

/// Midpoint stations of `radial_stations` equal annuli from the cut-out to the tip.
pub fn stations(d: &Design, out: &mut [Station]) -> usize {
    let n = d.radial_stations as usize;
    let r0 = d.root_cutout;
    let dr = (1.0 - r0) / n as f64;
    let half_n = 0.5 * d.blades;
    for (i, st) in out.iter_mut().take(n).enumerate() {
        let r = r0 + (i as f64 + 0.5) * dr;
        st.r = r;
        st.dr = dr;
        st.sigma = d.sigma_at(r);
        st.foil = d.foil_at(r);
        st.tip_k = if d.tip_loss { half_n * (1.0 - r) / r } else { 0.0 };
        st.hub_k = if d.hub_loss && r0 > 0.0 { half_n * (r - r0) / r0 } else { 0.0 };
    }
    n
}

/// Solves every annulus at collective `theta_75` [rad] and integrates. Each annulus
/// starts from the roots of the stations inboard of it, extrapolated ([`Trail`]), or
/// from its closed-form estimate. Without the roots' own slopes ([`Accuracy::Values`]):
/// `dct_dtheta` is approximate.
pub fn rotor_loads(d: &Design, stations: &[Station], theta_75: f64) -> RotorLoads {
    let mut trail = Trail::default();
    integrate(d, stations, theta_75, |_, st, theta| trail.solve(d, st, theta, None, Accuracy::Values))
}

/// [`rotor_loads`], handing every annulus' station, local pitch and solution to `each`
/// as it is integrated (the same solves: the same loads): the spanwise loads.
pub fn rotor_loads_each(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    mut each: impl FnMut(&Station, f64, &AnnulusSolution),
) -> RotorLoads {
    let mut trail = Trail::default();
    integrate(d, stations, theta_75, |_, st, theta| {
        let sol = trail.solve(d, st, theta, None, Accuracy::Values);
        each(st, theta, &sol);
        sol
    })
}

/// [`rotor_loads`] with every annulus warm-started from `warm` (its root at the previous
/// collective, extrapolated along `dphi/dtheta`), which it then updates. A start is
/// only taken where its bracket holds one root (`cpu::annulus`), so the loads remain a
/// function of the collective alone (to the solves' tolerance).
pub fn rotor_loads_warm(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    warm: &mut [WarmStart],
) -> RotorLoads {
    rotor_loads_warm_to(d, stations, theta_75, warm, Accuracy::Slopes)
}

/// [`rotor_loads_warm`] with the annulus solves' `accuracy` ([`Accuracy::Loose`]: the
/// trim's first pass).
pub fn rotor_loads_warm_to(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    warm: &mut [WarmStart],
    accuracy: Accuracy,
) -> RotorLoads {
    let mut trail = Trail::default();
    integrate(d, stations, theta_75, |i, st, theta| {
        let sol = trail.solve(d, st, theta, warm[i].predict(theta), accuracy);
        warm[i] =
            WarmStart { theta, phi: sol.element.phi, dphi_dtheta: sol.dphi_dtheta, valid: sol.converged };
        sol
    })
}

/// Roots the trail extrapolates from.
pub const TRAIL: usize = 5;

/// The roots of the last stations solved, outboard in turn (taken as starts, like warm
/// starts, only where the bracket holds one root). The radial distribution of
/// phi is smooth, so with equal annuli the polynomial through the last `TRAIL` roots
/// (fewer near the root cut-out) predicts the next one, mid-span mostly within 1e-6 rad
/// at 40 stations, closer than the closed form. Every start is taken from the last
/// root's angle by [`Angle::toward`] (no `sin_cos`). A solve that did not converge
/// breaks the trail.
#[derive(Default)]
struct Trail {
    last: Angle,
    phi: [f64; TRAIL],
    len: usize,
}

impl Trail {
    /// The next root extrapolated from the last `len` (at least two), newest first:
    /// `sum_k (-1)^k C(len, k + 1) phi_k` (the `len`-th difference vanishes).
    fn predict(&self) -> Option<f64> {
        let p = &self.phi;
        match self.len {
            0 | 1 => None,
            2 => Some(2.0 * p[0] - p[1]),
            3 => Some(3.0 * (p[0] - p[1]) + p[2]),
            4 => Some(4.0 * (p[0] + p[2]) - 6.0 * p[1] - p[3]),
            _ => Some(5.0 * (p[0] - p[3]) + 10.0 * (p[2] - p[1]) + p[4]),
        }
    }

    /// Solves the annulus from `warm`, else from the trail's prediction, and extends it
    /// (`accuracy`: see [`solve_annulus_from`]).
    fn solve(
        &mut self,
        d: &Design,
        st: &Station,
        theta: f64,
        warm: Option<f64>,
        accuracy: Accuracy,
    ) -> AnnulusSolution {
        let start = warm.or_else(|| self.predict()).map(|phi| match self.len {
            0 => Angle::new(d, phi),
            _ => self.last.toward(d, phi),
        });
        let sol = solve_annulus_from(d, st, theta, start, accuracy);
        if sol.converged {
            self.last = sol.angle;
            self.phi.copy_within(0..TRAIL - 1, 1);
            self.phi[0] = sol.angle.phi;
            self.len = (self.len + 1).min(TRAIL);
        } else {
            self.len = 0;
        }
        sol
    }
}

/// The midpoint rule over the annuli that `solve(index, station, theta)` solves.
fn integrate(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    mut solve: impl FnMut(usize, &Station, f64) -> AnnulusSolution,
) -> RotorLoads {
    let mut out = RotorLoads { max_alpha: f64::NEG_INFINITY, converged: true, ..Default::default() };
    let r0 = d.root_cutout;
    for (i, st) in stations.iter().enumerate() {
        let theta = d.theta_at(theta_75, st.r);
        let sol = solve(i, st, theta);
        let el = sol.element;
        let dct = 0.5 * st.sigma * el.u2 * el.cn * st.dr;
        out.ct += dct;
        out.cq += 0.5 * st.sigma * el.u2 * el.cq * st.r * st.dr;
        out.cp_induced += el.lambda * dct;
        // The wake's rotation (0 without swirl): an induced loss on top of the element's torque.
        let swirl = swirl_loss(d, st, &el) * st.dr;
        out.cq += swirl;
        out.cp_induced += swirl;
        out.max_alpha = out.max_alpha.max(wrap_angle(el.alpha));
        out.lambda_i_mean += (el.lambda - d.lambda_c) * 2.0 * st.r * st.dr;
        if el.stalled {
            out.stall_fraction += st.dr;
        }
        out.converged &= sol.converged;
        out.vortex_ring |= el.vortex_ring;
        out.dct_dtheta += 4.0 * st.r * st.dr * sol.dblade_dtheta * d.theta_slope(st.r);
        out.evaluations += sol.evaluations;
        out.sloped_evaluations += sol.sloped_evaluations;
    }
    // The widths sum to 1 - r0 only to rounding: a fully stalled blade is 1, not above.
    out.stall_fraction = (out.stall_fraction / (1.0 - r0)).min(1.0);
    out.lambda_i_mean /= 1.0 - r0 * r0;
    out
}
