//! Reducers fed by every evaluated design: counts, ranges, top-k and heatmap envelopes.

pub mod counts;
pub mod heatmap;
pub mod power_curve;
pub mod topk;
pub mod value;
