//! Test oracle: the forward-flight solver of main before the coupled Newton (2b445c1),
//! kept to hold the new solver to the trimmed states it found: damped Newton on the
//! controls with a finite-difference Jacobian, every residual re-solving the whole
//! inflow field (a Drees fixed point of annulus roots, each by an outward walk and
//! Brent to 1e-14). `forward_disk.rs` and `forward_trim.rs` are the old
//! `src/cpu/forward/disk.rs` and `trim.rs`, with imports from the library and an element
//! counter added.
#![allow(dead_code)]

#[path = "forward_disk.rs"]
pub mod forward_disk;
#[path = "forward_trim.rs"]
pub mod forward_trim;

use forward_disk::{Disk, DiskLoads, FlightCase, State};
use rotorsweep::cpu::annulus::Station;
use rotorsweep::cpu::forward::STALL_FLAG_FRACTION;
use rotorsweep::cpu::rotor::stations;
use rotorsweep::model::design::Design;
use rotorsweep::model::status;

/// What the old solver found for one design.
pub struct OracleResult {
    /// Controls, flapping, disk angle.
    pub state: State,
    /// Loads there.
    pub loads: DiskLoads,
    /// Status bits, as the old `evaluate_forward` set them.
    pub status: u32,
    /// Blade elements evaluated.
    pub elements: u64,
}

/// The old solver on design `d` at flight case `case` with `azimuth_stations`.
pub fn evaluate(
    d: &Design,
    case: &rotorsweep::cpu::forward::disk::FlightCase,
    azimuth_stations: u32,
) -> OracleResult {
    let case = FlightCase {
        mu: case.mu,
        lock_number: case.lock_number,
        f_over_a: case.f_over_a,
        disk_angle: case.disk_angle,
        inflow: case.inflow,
    };
    let zero = Station::default();
    let mut st = vec![zero; d.radial_stations as usize];
    let n = stations(d, &mut st);
    let disk = Disk::new(d, &st[..n], case, azimuth_stations);
    let before = forward_disk::ELEMENTS.with(|c| c.get());
    let t = forward_trim::trim(&disk, d.ct_target);
    let elements = forward_disk::ELEMENTS.with(|c| c.get()) - before;
    let mut bits = 0;
    if !t.converged {
        bits |= status::NOT_CONVERGED;
    }
    if t.loads.stall_fraction > STALL_FLAG_FRACTION {
        bits |= status::STALLED;
    }
    if d.tip_mach() * (1.0 + case.mu) > d.polar.mach_crit {
        bits |= status::ADVANCING_TIP_MACH;
    }
    OracleResult { state: t.state, loads: t.loads, status: bits, elements }
}

/// The old solver's equations at the state the new solver reports: the inflow solved by
/// the old solve (from its starting field) and the largest of the old trim's scaled
/// residuals there, with whether that inflow solve converged. A state is a trim of the old
/// equations when the residual is below the old `TRIM_TOL` and the inflow converged.
pub fn residual_at(
    d: &Design,
    case: &rotorsweep::cpu::forward::disk::FlightCase,
    azimuth_stations: u32,
    s: &rotorsweep::cpu::forward::disk::State,
) -> (f64, bool) {
    let propulsive = case.disk_angle.is_none();
    let (mu, gamma) = (case.mu, case.lock_number);
    let f_over_a = case.f_over_a.unwrap_or(0.0);
    let case = FlightCase {
        mu,
        lock_number: gamma,
        f_over_a: case.f_over_a,
        disk_angle: case.disk_angle,
        inflow: case.inflow,
    };
    let zero = Station::default();
    let mut st = vec![zero; d.radial_stations as usize];
    let n = stations(d, &mut st);
    let disk = Disk::new(d, &st[..n], case, azimuth_stations);
    let state = State {
        theta_75: s.theta_75,
        theta_1c: s.theta_1c,
        theta_1s: s.theta_1s,
        beta0: s.beta0,
        beta1c: s.beta1c,
        beta1s: s.beta1s,
        alpha: s.alpha,
    };
    let mut field = disk.initial_field(&state, d.ct_target.unwrap_or(0.005));
    let l = disk.loads(&state, &mut field);
    let mut r = vec![state.beta0 - gamma * l.flap[0], gamma * l.flap[1], gamma * l.flap[2]];
    if let Some(ct) = d.ct_target {
        r.push((l.ct - ct) / ct);
    }
    if propulsive {
        let w = d.ct_target.unwrap_or(l.ct);
        let drag = 0.5 * f_over_a * mu * mu / state.alpha.cos().powi(2);
        r.push(state.alpha.tan() - (drag + l.ch) / w);
    }
    (r.iter().fold(0.0f64, |m, v| m.max(v.abs())), l.converged)
}
