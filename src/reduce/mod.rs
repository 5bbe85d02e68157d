//! Reducers fed by every evaluated design: counts, ranges, top-k and heatmap envelopes.

pub mod counts;
pub mod heatmap;
pub mod topk;
pub mod value;
