//! The CPU path as an [`Evaluator`]: rayon over designs, deterministic (each design is
//! independent, results are collected in index order).

use crate::cpu::forward::disk::FlightCase;
use crate::cpu::forward::{evaluate_forward, ForwardScratch};
use crate::cpu::hover::{evaluate_hover, Scratch};
use crate::cpu::mission::evaluate_mission;
use crate::eval::chunk::ChunkSizer;
use crate::eval::{BackendInfo, Evaluator, Precision, Sink};
use crate::model::mode::Mode;
use crate::model::schema::DesignResult;
use crate::sweep::Sweep;
use rayon::prelude::*;
use std::ops::Range;
use std::time::Duration;

/// Most designs per chunk handed to the sink (chunks are sized by work, `ChunkSizer`).
pub const CPU_CHUNK: u64 = 1 << 14;
/// Wall time each chunk aims at: the interrupt flag and the progress bar are looked at
/// between chunks.
pub const CPU_CHUNK_TARGET: Duration = Duration::from_millis(100);

/// The CPU reference evaluator.
pub struct CpuEvaluator {
    /// Reused result buffer of one chunk.
    buffer: Vec<DesignResult>,
    /// Most designs per chunk.
    most: u64,
}

impl Default for CpuEvaluator {
    fn default() -> Self {
        CpuEvaluator { buffer: Vec::new(), most: CPU_CHUNK }
    }
}

impl CpuEvaluator {
    /// An evaluator with chunks of at most `most` designs (at least 1): for tests of the
    /// chunking.
    pub fn with_max_chunk(most: u64) -> CpuEvaluator {
        CpuEvaluator { buffer: Vec::new(), most: most.max(1) }
    }
}

/// Per-thread working memory of every mode, reused from design to design.
#[derive(Default)]
pub struct DesignScratch {
    /// Axial flight.
    pub hover: Scratch,
    /// Forward flight.
    pub forward: ForwardScratch,
}

/// Evaluates one design of `sweep` by index (the single-design entry point).
pub fn evaluate_index(sweep: &Sweep, index: u64, scratch: &mut DesignScratch) -> DesignResult {
    match &sweep.mode {
        Mode::Hover => evaluate_hover(&sweep.design(index), &mut scratch.hover),
        Mode::Forward(settings) => {
            let p = sweep.design_params(index);
            let d = sweep.design_of(&p);
            evaluate_forward(&d, FlightCase::new(&p, *settings), *settings, &mut scratch.forward)
        }
        Mode::Mission(m) => evaluate_mission(sweep, m, index, scratch),
    }
}

impl Evaluator for CpuEvaluator {
    fn info(&self) -> BackendInfo {
        BackendInfo {
            backend: "cpu".into(),
            adapter: format!("CPU reference (f64), {} threads", rayon::current_num_threads()),
            precision: Precision::F64,
        }
    }

    fn evaluate(&mut self, sweep: &Sweep, range: Range<u64>, sink: &mut Sink) -> anyhow::Result<()> {
        // A first chunk of one design per thread, then sized by the throughput.
        let threads = rayon::current_num_threads() as u64;
        let sizer = ChunkSizer::new(CPU_CHUNK_TARGET, threads, 1, self.most);
        let mut start = range.start;
        while start < range.end {
            let end = start + sizer.next(range.end - start);
            self.buffer.clear();
            (0..(end - start) as usize)
                .into_par_iter()
                .map_init(DesignScratch::default, |scratch, i| {
                    evaluate_index(sweep, start + i as u64, scratch)
                })
                .collect_into_vec(&mut self.buffer);
            sink(start, &self.buffer)?;
            sizer.done(end - start);
            start = end;
        }
        Ok(())
    }
}
