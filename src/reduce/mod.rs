//! Reducers fed by every evaluated design: counts, ranges, top-k, heatmap envelopes,
//! power curves and the Pareto front of mission mode.

pub mod counts;
pub mod feasible;
pub mod heatmap;
pub mod pareto;
pub mod power_curve;
pub mod topk;
pub mod value;

use crate::model::schema::DesignResult;
use crate::sweep::Sweep;
use counts::Counts;
use heatmap::HeatmapAccumulator;
use pareto::ParetoReducer;
use power_curve::PowerCurves;
use topk::TopK;

/// Every reducer of a run, fed design by design (host) or chunk by chunk with what the
/// device reduced (`gpu::reduce`).
pub struct Reducers {
    /// Status counts and ranges.
    pub counts: Counts,
    /// The best feasible designs.
    pub topk: TopK,
    /// Heatmap envelopes, in `output.heatmaps` order.
    pub maps: Vec<HeatmapAccumulator>,
    /// Best endurance and best range along `advance_ratio` (forward sweeps, when asked).
    pub curves: Option<PowerCurves>,
    /// The Pareto front of hover figure of merit against cruise power (mission sweeps).
    pub pareto: Option<ParetoReducer>,
}

impl Reducers {
    /// Empty reducers for `sweep`; power curves (at most `max_curves`) when `curves`.
    pub fn new(sweep: &Sweep, curves: bool, max_curves: u64) -> Reducers {
        Reducers {
            counts: Counts::default(),
            topk: TopK::new(&sweep.output),
            maps: sweep.output.heatmaps.iter().map(|h| HeatmapAccumulator::new(sweep, h)).collect(),
            curves: if curves { PowerCurves::new(sweep, max_curves) } else { None },
            pareto: ParetoReducer::new(sweep),
        }
    }

    /// Offers one design to every reducer.
    pub fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) {
        self.counts.add(r);
        self.topk.add(sweep, index, r);
        for m in &mut self.maps {
            m.add(sweep, index, r);
        }
        if let Some(c) = &mut self.curves {
            c.add(sweep, index, r);
        }
        if let Some(p) = &mut self.pareto {
            p.add(sweep, index, r);
        }
    }
}
