//! Reducers fed by every evaluated design: counts, ranges, top-k, heatmap envelopes,
//! power curves and the Pareto front of mission mode.

pub mod counts;
pub mod feasible;
pub mod heatmap;
pub mod pareto;
pub mod power_curve;
pub mod topk;
pub mod value;
