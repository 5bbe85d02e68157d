//! The spanwise loads of one axial-flight design on the CPU reference path: the design
//! solved as [`crate::cpu::hover::evaluate_hover`] solves it (trimmed to its thrust, or at
//! its collective), then every annulus at that collective by
//! [`crate::cpu::rotor::rotor_loads_each`], one [`StationRow`] each. The rows' `dct_dr dr`
//! and `dcp_dr dr` are the terms of that pass's CT and CQ, in its order. No WGSL twin:
//! the post-reduction stage runs on the CPU (`post::spanwise`).

use crate::cpu::annulus::{Element, Station};
use crate::cpu::element::{swirl_loss, swirl_ratio};
use crate::cpu::rotor::{rotor_loads_each, stations, RotorLoads, WarmStart};
use crate::cpu::trim::trim;
use crate::model::design::Design;
use crate::model::reynolds::section_reynolds;
use crate::model::stations::StationRow;

/// Appends the stations of design `d` (grid index `design_index`) to `out`, root to tip;
/// returns the loads they integrate to.
pub fn hover_stations(d: &Design, design_index: u64, out: &mut Vec<StationRow>) -> RotorLoads {
    let zero = Station::default();
    let mut all = vec![zero; d.radial_stations as usize];
    let n = stations(d, &mut all);
    let st = &all[..n];
    let theta_75 = match (d.ct_target, d.collective) {
        (Some(ct), _) => trim(d, st, &mut vec![WarmStart::default(); n], ct).theta_75,
        (None, Some(theta)) => theta,
        (None, None) => unreachable!("a design has a thrust target or a collective"),
    };
    rotor_loads_each(d, st, theta_75, |s, theta, sol| {
        out.push(station_row(d, design_index, s, theta, &sol.element));
    })
}

/// Blade chord [m] at a station of local solidity `sigma`: `sigma pi R / N`.
pub fn chord_m(d: &Design, sigma: f64) -> f64 {
    sigma * std::f64::consts::PI * d.radius_m / d.blades
}

/// The row of station `st` at local pitch `theta` [rad] with element `el`.
fn station_row(d: &Design, design_index: u64, st: &Station, theta: f64, el: &Element) -> StationRow {
    let u = el.u2.sqrt();
    let chord = chord_m(d, st.sigma);
    let a_prime = swirl_ratio(d, st, el);
    StationRow {
        design_index,
        r: st.r,
        dr: st.dr,
        r_m: st.r * d.radius_m,
        chord_m: chord,
        twist_deg: theta.to_degrees(),
        phi_deg: el.phi.to_degrees(),
        alpha_deg: el.alpha.to_degrees(),
        cl: el.cl,
        cd: el.cd,
        loss_factor: el.loss,
        inflow_ratio: el.lambda,
        swirl_ratio: a_prime * st.r,
        // The terms of `cpu::rotor`'s integral, before the width dr (with the wake's
        // rotation where swirl is on).
        dct_dr: 0.5 * st.sigma * el.u2 * el.cn,
        dcp_dr: 0.5 * st.sigma * el.u2 * el.cq * st.r + swirl_loss(d, st, el),
        mach: d.tip_mach() * u,
        re: section_reynolds(d, u, chord),
    }
}
