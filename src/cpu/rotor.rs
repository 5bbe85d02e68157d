//! The rotor integral in axial flight: every annulus solved and summed by the midpoint
//! rule over equal annuli. Twin of `rotor_loads` in `shaders/hover.wgsl`.

use crate::cpu::annulus::{solve_annulus, Station};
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
        st.tip_k = if d.tip_loss { half_n * (1.0 - r) / r } else { 0.0 };
        st.hub_k = if d.hub_loss && r0 > 0.0 { half_n * (r - r0) / r0 } else { 0.0 };
    }
    n
}

/// Solves every annulus at collective `theta_75` [rad] and integrates.
/// Each annulus is solved from scratch (no warm start), so the loads are a function of
/// the collective alone, whatever the trim history.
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
