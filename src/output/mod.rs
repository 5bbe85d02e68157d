//! Writers of the output folder: CSV, PNG, JSON, and the staged folder they go into (with
//! its lock). Writers are functions of the reduced data (`reduce`), what the
//! post-reduction stage re-evaluated (`post`) and the sweep: they never evaluate.

pub mod columns;
pub mod folder;
pub mod heatmap;
pub mod inputs;
pub mod labels;
pub mod lock;
pub mod pareto;
pub mod plot;
pub mod png;
pub mod power_curve;
pub mod rows;
pub mod stations;
pub mod summary;
