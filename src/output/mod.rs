//! Writers of the output folder: CSV, PNG, JSON, and the staged folder they go into.

pub mod columns;
pub mod folder;
pub mod heatmap;
pub mod pareto;
pub mod png;
pub mod power_curve;
pub mod rows;
pub mod summary;
