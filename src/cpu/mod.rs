//! The CPU reference path (f64): each module the twin of a WGSL kernel or snippet.

pub mod annulus;
pub mod brackets;
pub mod brent;
pub mod element;
pub mod evaluator;
pub mod forward;
pub mod hover;
pub mod inflow;
pub mod mission;
pub mod polar;
pub mod rotor;
pub mod stations;
pub mod trim;
