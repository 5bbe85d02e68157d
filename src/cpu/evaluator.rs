//! The CPU path as an [`Evaluator`]: rayon over designs, deterministic (each design is
//! independent, results are collected in index order).

use crate::cpu::forward::disk::FlightCase;
use crate::cpu::forward::{evaluate_forward, ForwardScratch};
use crate::cpu::hover::{evaluate_hover, Scratch};
use crate::cpu::mission::evaluate_mission;
use crate::eval::{BackendInfo, Evaluator, Precision, Sink};
use crate::model::design::Design;
use crate::model::options::Mode;
use crate::model::result::HoverResult;
use crate::sweep::Sweep;
use rayon::prelude::*;
use std::ops::Range;

/// Designs evaluated per chunk handed to the sink.
pub const CPU_CHUNK: u64 = 1 << 14;

/// The CPU reference evaluator.
#[derive(Default)]
pub struct CpuEvaluator {
    /// Reused result buffer of one chunk.
    buffer: Vec<HoverResult>,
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
pub fn evaluate_index(sweep: &Sweep, index: u64, scratch: &mut DesignScratch) -> HoverResult {
    if let Some(m) = &sweep.mission {
        return evaluate_mission(sweep, m, index, scratch);
    }
    match sweep.options.mode {
        Mode::Hover => evaluate_hover(&sweep.design(index), &mut scratch.hover),
        Mode::Forward(settings) => {
            let p = sweep.design_params(index);
            let d = Design::new(&p, &sweep.options).with_table(sweep.table.as_deref());
            evaluate_forward(&d, FlightCase::new(&p, settings), settings, &mut scratch.forward)
        }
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
        let mut start = range.start;
        while start < range.end {
            let end = (start + CPU_CHUNK).min(range.end);
            self.buffer.clear();
            (0..(end - start) as usize)
                .into_par_iter()
                .map_init(DesignScratch::default, |scratch, i| {
                    evaluate_index(sweep, start + i as u64, scratch)
                })
                .collect_into_vec(&mut self.buffer);
            sink(start, &self.buffer)?;
            start = end;
        }
        Ok(())
    }
}
