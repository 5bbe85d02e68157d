//! rotorsweep: rotor design sweeps by blade element momentum theory, on the GPU (wgpu,
//! WGSL) or on the CPU reference path (f64).
//!
//! A design flows one way: sweep file → axes → design index → evaluator (CPU or GPU)
//! → reducers (on the device, on the GPU path; shard states merged) → post-reduction
//! stage (the chosen designs re-evaluated on the same evaluator) → writers.

pub mod backend;
pub mod bench;
pub mod check;
pub mod cli;
pub mod cpu;
pub mod error;
pub mod eval;
pub mod gpu;
pub mod model;
pub mod output;
pub mod post;
pub mod reduce;
pub mod run;
pub mod shard;
pub mod signals;
pub mod sweep;
