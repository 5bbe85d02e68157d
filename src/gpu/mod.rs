//! The GPU path: WGSL f32 kernels (`shaders/`) run through wgpu.
//!
//! - [`context`]: adapter choice ([`AdapterPolicy`]: `Auto` hardware only, `Gpu` any
//!   adapter including software ones), the `devices` listing, and [`GpuContext`], built
//!   once (device, pipeline, bind group layout, chunk buffers).
//! - [`dispatch`]: [`GpuEvaluator`], the [`crate::eval::Evaluator`] of this path.
//! - [`bindings`]: the binding numbers of group 0 (generated into the prelude) and the
//!   bind group layouts built from them.
//! - [`constants`]: the model constants shared with WGSL (generated into the prelude).
//! - [`layout`]: the buffer structs shared with WGSL and the generated option constants.
//! - [`reduce`]: the reductions on the device (`shaders/reduce.wgsl`) and the merge of
//!   each chunk's reduced data into the host's reducers.
//! - [`shader`]: composition of a kernel's source (generated prelude + `shaders/common` +
//!   kernel), with the parametric or the tabulated section polar.
//! - [`table`]: a tabulated polar as the table pipeline's storage buffer.
//!
//! ```no_run
//! use rotorsweep::gpu::{AdapterPolicy, GpuContext, GpuEvaluator};
//! if let Some(ctx) = GpuContext::new(AdapterPolicy::Auto)? {
//!     let evaluator = GpuEvaluator::new(ctx);
//! }
//! # anyhow::Ok(())
//! ```

pub mod bindings;
pub mod blade;
pub mod constants;
pub mod context;
pub mod dispatch;
pub mod layout;
pub mod reduce;
pub mod shader;
pub mod table;

pub use context::{devices_report, AdapterPolicy, GpuContext};
pub use dispatch::GpuEvaluator;
