//! Forward flight on the CPU path (docs/physics.md, "Forward flight"): the disk of blade
//! elements and its pass ([`disk`]), the inflow models ([`inflow`]), the coupled trim
//! ([`trim`]), and the outputs of one design ([`evaluate_forward`]). The GPU twins are in
//! `shaders/forward/`.
//!
//! Power breakdown (coefficients; each documented in `model::schema`):
//! - `cp_induced = integral (lambda_i + lambda_c) dCT` (induced plus climb, as in hover);
//! - `cp_parasite = mu (CT tan(alpha_tpp) - CH)`: the rotor's propulsive power, `mu` times
//!   its net propulsive force; in propulsive trim this is the airframe's drag power
//!   `1/2 (f/A) mu^3 / cos^2(alpha_tpp)`;
//! - `cp_profile = CP - cp_induced - cp_parasite`. From the element energy balance
//!   (`CQ = integral lambda dFz + integral 1/2 sigma u^3 cd - mu CH` plus the flap work,
//!   which vanishes for trimmed first-harmonic flapping) this is the profile drag
//!   dissipation `integral 1/2 sigma u^3 cd`, for constant `cd0` without radial flow
//!   `sigma cd0 / 8 (1 + 3 mu^2)` (K = 3).

pub mod disk;
pub mod inflow;
mod moments;
pub mod spanwise;
pub mod trim;
pub mod unknowns;

use crate::cpu::annulus::Station;
use crate::cpu::rotor::stations;
use crate::model::design::Design;
use crate::model::options::ForwardSettings;
use crate::model::params::{Param, ParamValues};
use crate::model::schema::{DesignResult, ForwardOutputs, KNOT_MPS};
use crate::model::status;
use disk::{fill_rings, fill_trig, Disk, FlightCase, Ring};
use inflow::glauert_inflow;

impl FlightCase {
    /// The flight condition of a design's parameter values.
    pub fn new(p: &ParamValues, settings: ForwardSettings) -> FlightCase {
        let get = |k: Param| p[k.index()];
        let area = std::f64::consts::PI * get(Param::RadiusM).powi(2);
        FlightCase {
            mu: get(Param::AdvanceRatio),
            lock_number: get(Param::LockNumber),
            f_over_a: settings.propulsive.then(|| get(Param::FlatPlateAreaM2) / area),
            disk_angle: (!settings.propulsive).then(|| get(Param::DiskAngleDeg).to_radians()),
            inflow: settings.inflow,
        }
    }
}

/// Stalled share of the disk's dynamic pressure (`stall_fraction`) above which a
/// forward-flight design is flagged `stalled`.
pub const STALL_FLAG_FRACTION: f64 = 0.01;

/// Per-thread working memory of forward-flight designs, reused from design to design (no
/// allocation per design once sized).
#[derive(Default)]
pub struct ForwardScratch {
    stations: Vec<Station>,
    rings: Vec<Ring>,
    trig: Vec<(f64, f64)>,
    trim: trim::Workspace,
}

/// Evaluates one forward-flight design on the CPU path.
pub fn evaluate_forward(
    d: &Design,
    case: FlightCase,
    settings: ForwardSettings,
    scratch: &mut ForwardScratch,
) -> DesignResult {
    let zero = Station::default();
    scratch.stations.resize(d.radial_stations as usize, zero);
    let n = stations(d, &mut scratch.stations);
    let n_psi = settings.azimuth_stations as usize;
    fill_rings(d, &scratch.stations[..n], n_psi, &mut scratch.rings);
    fill_trig(n_psi, &mut scratch.trig);
    let disk = Disk { d, rings: &scratch.rings, case, trig: &scratch.trig };
    let t = trim::trim(&disk, d.ct_target, &mut scratch.trim);
    let s = t.state;
    let l = t.loads;
    let mu = case.mu;
    let mut bits = 0;
    if !t.converged {
        bits |= status::NOT_CONVERGED;
    }
    if l.stall_fraction > STALL_FLAG_FRACTION {
        bits |= status::STALLED;
    }
    let advancing_tip_mach = d.tip_mach() * (1.0 + mu);
    if advancing_tip_mach > d.polar.mach_crit {
        bits |= status::ADVANCING_TIP_MACH;
    }
    let ct = l.ct;
    let cp = l.cq;
    let cp_climb = d.lambda_c * ct;
    let cp_induced = l.cp_induced + cp_climb;
    let cp_parasite = mu * (ct * s.alpha.tan() - l.ch);
    let lambda_0 = disk.lambda_0(&s);
    let kappa = (ct > crate::cpu::hover::KAPPA_CT_MIN)
        .then(|| l.cp_induced / (ct * glauert_inflow(ct, mu, lambda_0, 1.0)));
    let effective = cp - cp_parasite;
    let airspeed = mu * d.tip_speed_mps / s.alpha.cos();
    DesignResult {
        collective_deg: s.theta_75.to_degrees(),
        cp_induced,
        cp_profile: cp - cp_induced - cp_parasite,
        figure_of_merit: None,
        kappa,
        induced_velocity_mps: l.lambda_i_mean * d.tip_speed_mps,
        max_alpha_deg: l.max_alpha.to_degrees(),
        stall_fraction: l.stall_fraction,
        status: bits,
        forward: Some(ForwardOutputs {
            airspeed_mps: airspeed,
            airspeed_kt: airspeed / KNOT_MPS,
            theta_1c_deg: s.theta_1c.to_degrees(),
            theta_1s_deg: s.theta_1s.to_degrees(),
            beta0_deg: s.beta0.to_degrees(),
            beta1c_deg: s.beta1c.to_degrees(),
            beta1s_deg: s.beta1s.to_degrees(),
            disk_angle_deg: s.alpha.to_degrees(),
            cp_parasite,
            cp_climb,
            ch: l.ch,
            l_over_de: (effective > 0.0).then(|| ct * mu / effective),
            advancing_tip_mach,
            reverse_flow_fraction: l.reverse_fraction,
            inflow_ratio: l.lambda_bar,
            trim_iterations: t.iterations,
        }),
        mission: None,
        ..d.design_columns(ct, cp)
    }
}
