//! One mission design (`model::mission`): the hover condition and every cruise point,
//! each by the evaluator of its own mode (`evaluate_hover`, `evaluate_forward`), on the
//! same rotor, combined by [`crate::model::mission::Mission::combine`]. The GPU path
//! composes the same from its hover and forward-flight kernels (`gpu::dispatch`).

use crate::cpu::evaluator::DesignScratch;
use crate::cpu::forward::disk::FlightCase;
use crate::cpu::forward::evaluate_forward;
use crate::cpu::hover::evaluate_hover;
use crate::model::mission::{Mission, MAX_CRUISE_POINTS};
use crate::model::params::Param;
use crate::model::schema::DesignResult;
use crate::sweep::Sweep;

/// Evaluates design `index` of `sweep`, whose `[mission]` is `mission`.
pub fn evaluate_mission(
    sweep: &Sweep,
    mission: &Mission,
    index: u64,
    scratch: &mut DesignScratch,
) -> DesignResult {
    let p = sweep.design_params(index);
    let d = sweep.design_of(&p);
    let hover = evaluate_hover(&d, &mut scratch.hover);
    let mut cruise = [DesignResult::default(); MAX_CRUISE_POINTS];
    for (f, c) in cruise.iter_mut().zip(&mission.cruise) {
        let mut q = p;
        q[Param::AdvanceRatio.index()] = c.advance_ratio;
        *f =
            evaluate_forward(&d, FlightCase::new(&q, mission.forward), mission.forward, &mut scratch.forward);
    }
    mission.combine(hover, &cruise[..mission.cruise.len()])
}
