//! One axial-flight design, start to finish: stations, trim or fixed collective, outputs.
//! Twin of `evaluate_hover` in `shaders/hover.wgsl`.

use crate::cpu::annulus::Station;
use crate::cpu::inflow::ideal_induced_inflow;
use crate::cpu::rotor::{rotor_loads, stations, StationsKey, WarmStart, MAX_STATIONS};
use crate::cpu::trim::trim;
use crate::model::design::Design;
use crate::model::schema::DesignResult;
use crate::model::status;

/// Smallest CT with an induced power factor `kappa` (both modes): below it kappa is the
/// ratio of two vanishing numbers (a zero-thrust trim lands within `CT_REL_TOL *
/// CT_TOL_FLOOR` of 0, of either sign), and the column is empty.
pub const KAPPA_CT_MIN: f64 = 1e-9;

/// Per-thread working memory, reused across designs (no allocation per design).
pub struct Scratch {
    stations: Vec<Station>,
    /// The design whose stations `stations` holds (none with a blade table).
    stations_of: Option<StationsKey>,
    /// The trim's per-annulus memory between its rotor passes.
    warm: Vec<WarmStart>,
}

impl Default for Scratch {
    fn default() -> Self {
        let zero = Station::default();
        Scratch {
            stations: vec![zero; MAX_STATIONS],
            stations_of: None,
            warm: vec![WarmStart::default(); MAX_STATIONS],
        }
    }
}

/// Evaluates one axial-flight design on the CPU reference path.
pub fn evaluate_hover(d: &Design, scratch: &mut Scratch) -> DesignResult {
    let key = StationsKey::of(d);
    if key.is_none() || key != scratch.stations_of {
        stations(d, &mut scratch.stations);
        scratch.stations_of = key;
    }
    let n = d.radial_stations as usize;
    let st = &scratch.stations[..n];
    let mut bits = 0;
    let (theta_75, loads) = match (d.ct_target, d.collective) {
        (Some(ct), _) => {
            let t = trim(d, st, &mut scratch.warm[..n], ct);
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
    let ct = loads.ct;
    let cp = loads.cq;
    let figure_of_merit =
        (d.lambda_c == 0.0 && ct > 0.0 && cp > 0.0).then(|| ct.powf(1.5) / 2f64.sqrt() / cp);
    let kappa = (ct > KAPPA_CT_MIN)
        .then(|| (loads.cp_induced - d.lambda_c * ct) / (ct * ideal_induced_inflow(ct, d.lambda_c)));
    DesignResult {
        collective_deg: theta_75.to_degrees(),
        cp_induced: loads.cp_induced,
        cp_profile: cp - loads.cp_induced,
        figure_of_merit,
        kappa,
        induced_velocity_mps: loads.lambda_i_mean * d.tip_speed_mps,
        max_alpha_deg: loads.max_alpha.to_degrees(),
        stall_fraction: loads.stall_fraction,
        status: bits,
        forward: None,
        mission: None,
        ..d.design_columns(ct, cp)
    }
}
