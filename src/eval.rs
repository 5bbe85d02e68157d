//! The evaluator interface both paths implement: designs of a sweep in, results out,
//! in design-index order, in chunks of bounded size.

pub mod chunk;

use crate::model::schema::DesignResult;
use crate::reduce::{Reducer, Reducers};
use crate::sweep::Sweep;
use std::ops::Range;

/// Floating-point precision of a path's results (decides how many digits are written).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// f32 (the WGSL kernels).
    F32,
    /// f64 (the CPU reference).
    F64,
}

/// What ran the designs, for `summary.json` and the console.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BackendInfo {
    /// `cpu` or `gpu`.
    pub backend: String,
    /// Adapter name and driver (GPU), or thread count (CPU).
    pub adapter: String,
    /// Precision of the results.
    pub precision: Precision,
}

/// Receives consecutive results: `first` is the design index of `results[0]`.
pub type Sink<'a> = dyn FnMut(u64, &[DesignResult]) -> anyhow::Result<()> + 'a;

/// Told after each chunk how many designs it held; an error (an interrupt) stops the run.
pub type Progress<'a> = dyn FnMut(u64) -> anyhow::Result<()> + 'a;

/// An evaluation path.
pub trait Evaluator {
    /// Describes the path.
    fn info(&self) -> BackendInfo;

    /// Evaluates designs `range` of `sweep`, handing results to `sink` in index order,
    /// chunk by chunk (no chunk is larger than the path's chunk size; memory stays
    /// bounded whatever the range). Stops early when `sink` fails.
    fn evaluate(&mut self, sweep: &Sweep, range: Range<u64>, sink: &mut Sink) -> anyhow::Result<()>;

    /// Evaluates designs `range` of `sweep` into `reducers`, handing every result to
    /// `rows` as well when given (`points.csv`), and telling `progress` after each chunk.
    /// The default reduces on the host; the GPU path reduces on the device.
    fn evaluate_reduced(
        &mut self,
        sweep: &Sweep,
        range: Range<u64>,
        reducers: &mut Reducers,
        rows: Option<&mut Sink>,
        progress: &mut Progress,
    ) -> anyhow::Result<()> {
        reduce_on_host(self, sweep, range, reducers, rows, progress)
    }
}

/// [`Evaluator::evaluate_reduced`] with every result reduced on the host.
pub fn reduce_on_host<E: Evaluator + ?Sized>(
    evaluator: &mut E,
    sweep: &Sweep,
    range: Range<u64>,
    reducers: &mut Reducers,
    mut rows: Option<&mut Sink>,
    progress: &mut Progress,
) -> anyhow::Result<()> {
    evaluator.evaluate(sweep, range, &mut |first, results| {
        for (k, r) in results.iter().enumerate() {
            reducers.add(sweep, first + k as u64, r);
        }
        if let Some(rows) = rows.as_mut() {
            rows(first, results)?;
        }
        progress(results.len() as u64)
    })
}
