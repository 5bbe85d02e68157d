//! One mission design (`model::mission`): the hover condition and every cruise point,
//! each by the evaluator of its own mode (`evaluate_hover`, `evaluate_forward`), on the
//! same rotor. CPU path only: there is no WGSL twin.

use crate::cpu::evaluator::DesignScratch;
use crate::cpu::forward::disk::FlightCase;
use crate::cpu::forward::evaluate_forward;
use crate::cpu::hover::evaluate_hover;
use crate::model::design::Design;
use crate::model::mission::{Mission, MAX_CRUISE_POINTS};
use crate::model::params::Param;
use crate::model::result::{HoverResult, MissionResult};
use crate::model::status::cruise_flags;
use crate::sweep::Sweep;

/// Evaluates design `index` of `sweep`, whose `[mission]` is `mission`: the hover outputs
/// (trimmed to the thrust target), with the cruise points' flags added to the status and
/// their powers in `mission`.
pub fn evaluate_mission(
    sweep: &Sweep,
    mission: &Mission,
    index: u64,
    scratch: &mut DesignScratch,
) -> HoverResult {
    let p = sweep.design_params(index);
    let d = Design::new(&p, &sweep.options).with_table(sweep.table.as_deref());
    let mut r = evaluate_hover(&d, &mut scratch.hover);
    let mut cruise_point_kw = [0.0; MAX_CRUISE_POINTS];
    for (kw, c) in cruise_point_kw.iter_mut().zip(&mission.cruise) {
        let mut q = p;
        q[Param::AdvanceRatio.index()] = c.advance_ratio;
        let f =
            evaluate_forward(&d, FlightCase::new(&q, mission.forward), mission.forward, &mut scratch.forward);
        r.status |= cruise_flags(f.status);
        *kw = f.power_kw;
    }
    let n = mission.cruise.len();
    r.mission = Some(MissionResult {
        cruise_points: n,
        cruise_point_kw,
        cruise_power_kw: mission.cruise_power_kw(&cruise_point_kw[..n]),
        mission_power_kw: mission.mission_power_kw(r.power_kw, &cruise_point_kw[..n]),
    });
    r
}
