//! The GPU path as an [`Evaluator`]: chunks of designs decoded on the device, reduced
//! there (`gpu::reduce`) and/or read back through rotating staging buffers, and handed
//! on in index order.
//!
//! - `inputs`: the sweep's buffers and the kernel's bind group;
//! - `reduction`: the device reductions' buffers, passes and merge;
//! - `ring`: the chunks in flight, waited for in order.

mod inputs;
mod reduction;
mod ring;

use crate::cpu::rotor::MAX_STATIONS;
use crate::eval::chunk::ChunkSizer;
use crate::eval::{reduce_on_host, BackendInfo, Evaluator, Precision, Progress, Sink};
use crate::gpu::context::GpuContext;
use crate::gpu::layout::{ReduceTotals, CELL_WORDS, MAX_AXES, MAX_FORWARD_STATIONS};
use crate::gpu::reduce::{record_size, DeviceReduction};
use crate::gpu::shader::{Kernel, PolarSource};
use crate::model::mode::Mode;
use crate::model::schema::DesignResult;
use crate::reduce::Reducers;
use crate::sweep::Sweep;
use inputs::SweepInputs;
use reduction::DeviceSide;
use ring::{InFlight, Mapping, Ring};
use std::ops::Range;
use std::time::Duration;

/// The GPU evaluator (f32 kernels).
pub struct GpuEvaluator {
    ctx: GpuContext,
    chunk: u32,
    /// Reused result buffer of one chunk.
    buffer: Vec<DesignResult>,
}

/// Most designs per forward-flight chunk: a forward design on the 40 x 36 disk costs some
/// 250 trimmed hover ones (`bench`, CPU path), and smaller chunks keep each dispatch
/// short (driver watchdogs, progress).
pub const FORWARD_MAX_CHUNK: u32 = 1 << 14;

/// Wall time each chunk aims at (three are in flight at once): the interrupt flag and the
/// progress bar are looked at between chunks.
pub const GPU_CHUNK_TARGET: Duration = Duration::from_millis(100);

/// The chunk sizes of a run of at most `most` designs a chunk: by work (`ChunkSizer`),
/// from one workgroup of designs up, or all of `most` when `fixed` (the chunk size a test
/// asked for, `GpuEvaluator::with_chunk_size`).
fn chunk_sizer(most: u32, workgroup: u32, fixed: bool) -> ChunkSizer {
    let first = if fixed { most } else { workgroup.min(most) };
    ChunkSizer::new(GPU_CHUNK_TARGET, u64::from(first), u64::from(first), u64::from(most))
}

/// The error of a chunk whose forward-flight records the driver cut short.
pub(super) fn loops_cut_error(adapter: &str, design: u64) -> anyhow::Error {
    anyhow::anyhow!(
        "GPU adapter {adapter}: the driver ended the forward-flight kernel's loops early at design {design} \
         (llvmpipe caps an invocation at 65535 loop iterations in all; forward flight takes \
         more for all but the smallest discretizations): use --backend cpu"
    )
}

impl GpuEvaluator {
    /// An evaluator with the largest chunk the context's buffers hold.
    pub fn new(ctx: GpuContext) -> GpuEvaluator {
        let chunk = ctx.chunk_capacity;
        GpuEvaluator { ctx, chunk, buffer: Vec::new() }
    }

    /// An evaluator with chunks of `chunk` designs (at least 1; below the context's
    /// capacity, a fixed size rather than one sized by work): for tests of the chunking.
    pub fn with_chunk_size(ctx: GpuContext, chunk: u32) -> GpuEvaluator {
        let chunk = chunk.clamp(1, ctx.chunk_capacity);
        GpuEvaluator { ctx, chunk, buffer: Vec::new() }
    }

    /// Designs per chunk.
    pub fn chunk_size(&self) -> u32 {
        self.chunk
    }

    /// The context it runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// Runs designs `range` chunk by chunk: each chunk's records go to `rows` when given,
    /// its reductions run on the device when `plan` is given (and merge into its
    /// reducers), and `progress` hears of it.
    fn run_chunks(
        &mut self,
        sweep: &Sweep,
        range: Range<u64>,
        plan: Option<(DeviceReduction, &mut Reducers)>,
        mut rows: Option<&mut Sink>,
        progress: &mut Progress,
    ) -> anyhow::Result<()> {
        let kernel = runnable(sweep, &range)?;
        if range.is_empty() {
            return Ok(());
        }
        let polar = if sweep.table.is_some() { PolarSource::Table } else { PolarSource::Parametric };
        self.ctx.prepare(kernel, polar)?;
        if plan.is_some() {
            self.ctx.prepare_reduce(kernel)?;
        }
        if rows.is_some() {
            self.ctx.prepare_staging();
        }
        let mut inputs = SweepInputs::new(&self.ctx, sweep, kernel, polar)?;
        let chunk_designs =
            if kernel == Kernel::Forward { self.chunk.min(FORWARD_MAX_CHUNK) } else { self.chunk };
        let mut device =
            plan.map(|(plan, reducers)| DeviceSide::new(&self.ctx, &inputs, plan, reducers, chunk_designs));
        let sizer = chunk_sizer(chunk_designs, self.ctx.workgroup_size, self.chunk < self.ctx.chunk_capacity);
        let progress: &mut Progress = &mut |n: u64| {
            sizer.done(n);
            progress(n)
        };
        let mut ring = Ring::default();
        let mut first = range.start;
        while first < range.end {
            // The staging buffers about to be reused must have been read back.
            if let Some(p) = ring.take_if_full() {
                if let Err(e) = self.finish(p, sweep, &mut device, &mut rows, progress) {
                    self.drain(&mut ring, &device);
                    return Err(e);
                }
            }
            let count = sizer.next(range.end - first) as u32;
            let p = self.submit(
                sweep,
                &mut inputs,
                device.as_ref(),
                rows.is_some(),
                first,
                count,
                ring.next_slot(),
            );
            ring.push(p);
            first += u64::from(count);
        }
        while let Some(p) = ring.take() {
            if let Err(e) = self.finish(p, sweep, &mut device, &mut rows, progress) {
                self.drain(&mut ring, &device);
                return Err(e);
            }
        }
        Ok(())
    }

    /// Submits the chunk of `count` designs from `first` in ring slot `slot`: the kernel,
    /// the reductions of `device` when given, the copy of the records when `read_back`,
    /// and the mappings of what it reads back.
    #[allow(clippy::too_many_arguments)]
    fn submit(
        &self,
        sweep: &Sweep,
        inputs: &mut SweepInputs,
        device: Option<&DeviceSide>,
        read_back: bool,
        first: u64,
        count: u32,
        slot: usize,
    ) -> InFlight {
        let ctx = &self.ctx;
        let kernel = inputs.kernel;
        let mut digits = vec![0usize; sweep.axes.len()];
        sweep.digits(first, &mut digits);
        let header = &mut inputs.header;
        for (d, &digit) in header.base_digits.iter_mut().zip(&digits) {
            *d = digit as u32;
        }
        // Hover: designs per invocation; forward flight: one workgroup per design.
        let wg = if kernel == Kernel::Forward { 1 } else { ctx.workgroup_size };
        let groups = count.div_ceil(wg);
        let gx = groups.min(ctx.device.limits().max_compute_workgroups_per_dimension);
        header.count = count;
        header.row_len = gx * wg;
        ctx.queue.write_buffer(&ctx.header, 0, bytemuck::bytes_of(header));
        let mut encoder =
            ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("chunk") });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("sweep"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&ctx.pipeline(kernel, inputs.polar).pipeline);
            pass.set_bind_group(0, &inputs.bind, &[]);
            pass.dispatch_workgroups(gx, groups.div_ceil(gx), 1);
        }
        if let Some(side) = device {
            side.encode(ctx, &mut encoder, first, count, slot);
        }
        let bytes = u64::from(count) * record_size(kernel);
        if read_back {
            encoder.copy_buffer_to_buffer(&ctx.results, 0, &ctx.staging[slot], 0, bytes);
        }
        let submission = ctx.queue.submit([encoder.finish()]);
        // Map right after submit: the callbacks fire once the copies are done.
        let reduced = device.map(|side| side.map(slot));
        let records = read_back.then(|| Mapping::new(&ctx.staging[slot], bytes));
        InFlight { first, count, kernel, slot, submission, records, reduced }
    }
}

/// The kernel of `sweep`, once its designs `range` are known to fit the GPU path.
fn runnable(sweep: &Sweep, range: &Range<u64>) -> anyhow::Result<Kernel> {
    let kernel = Kernel::of(&sweep.mode).expect("a sweep of one kernel (missions: evaluate_mission)");
    if kernel == Kernel::Forward {
        anyhow::ensure!(
            sweep.options.radial_stations as usize <= MAX_FORWARD_STATIONS,
            "mode \"forward\" on the GPU path takes at most {MAX_FORWARD_STATIONS} radial stations \
             (this sweep has {}): use --backend cpu",
            sweep.options.radial_stations
        );
    }
    anyhow::ensure!(sweep.axes.len() <= MAX_AXES, "more than {MAX_AXES} axes");
    anyhow::ensure!(
        sweep.options.radial_stations as usize <= MAX_STATIONS,
        "more than {MAX_STATIONS} radial stations"
    );
    anyhow::ensure!(range.end <= sweep.len(), "design range {range:?} beyond the grid of {}", sweep.len());
    Ok(kernel)
}

impl GpuEvaluator {
    /// Mission sweeps (`Sweep::mission_parts`): per chunk, the hover kernel at the hover
    /// condition and the forward-flight kernel at each cruise point, over the same designs,
    /// combined on the host by `Mission::combine` (as the CPU path combines its evaluators).
    fn evaluate_mission(&mut self, sweep: &Sweep, range: Range<u64>, sink: &mut Sink) -> anyhow::Result<()> {
        let (hover, cruise) = sweep.mission_parts().expect("a mission sweep");
        let mission = sweep.mode.mission().expect("a mission sweep");
        let most = self.chunk.min(FORWARD_MAX_CHUNK);
        // Sized by work as every run's chunks: each is 1 + K kernel runs over the designs.
        let sizer = chunk_sizer(most, 1, self.chunk < self.ctx.chunk_capacity);
        let mut parts: Vec<Vec<DesignResult>> = vec![Vec::new(); 1 + cruise.len()];
        let mut start = range.start;
        while start < range.end {
            let end = start + sizer.next(range.end - start);
            for (part, s) in parts.iter_mut().zip(std::iter::once(&hover).chain(&cruise)) {
                part.clear();
                let mut keep = |_: u64, results: &[DesignResult]| {
                    part.extend_from_slice(results);
                    Ok(())
                };
                self.run_chunks(s, start..end, None, Some(&mut keep), &mut |_| Ok(()))?;
            }
            let (hover_part, cruise_parts) = parts.split_first().expect("the hover part");
            let combined: Vec<DesignResult> = (0..hover_part.len())
                .map(|i| {
                    let points: Vec<DesignResult> = cruise_parts.iter().map(|c| c[i]).collect();
                    mission.combine(hover_part[i], &points)
                })
                .collect();
            sink(start, &combined)?;
            sizer.done(end - start);
            start = end;
        }
        Ok(())
    }
}

impl Evaluator for GpuEvaluator {
    fn info(&self) -> BackendInfo {
        let info = &self.ctx.info;
        BackendInfo {
            backend: "gpu".into(),
            adapter: format!("{} ({:?}, {} {})", info.name, info.backend, info.driver, info.driver_info),
            precision: Precision::F32,
        }
    }

    fn evaluate(&mut self, sweep: &Sweep, range: Range<u64>, sink: &mut Sink) -> anyhow::Result<()> {
        if let Mode::Mission(_) = sweep.mode {
            return self.evaluate_mission(sweep, range, sink);
        }
        self.run_chunks(sweep, range, None, Some(sink), &mut |_| Ok(()))
    }

    /// Reduces on the device (only the reduced data is read back, and the records only
    /// when `rows` wants them), except power curves, Pareto fronts and reductions beyond
    /// what the kernel holds (`DeviceReduction::plan`), which the host reduces.
    fn evaluate_reduced(
        &mut self,
        sweep: &Sweep,
        range: Range<u64>,
        reducers: &mut Reducers,
        rows: Option<&mut Sink>,
        progress: &mut Progress,
    ) -> anyhow::Result<()> {
        let limits = self.ctx.device.limits();
        let binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        let max_cells =
            binding.saturating_sub(std::mem::size_of::<ReduceTotals>() as u64) / (u64::from(CELL_WORDS) * 4);
        let cells = max_cells.min(u64::from(u32::MAX / CELL_WORDS));
        let plan = Kernel::of(&sweep.mode).and_then(|kernel| DeviceReduction::plan(sweep, kernel, cells));
        match plan {
            Some(plan) if reducers.curves.is_none() && reducers.pareto.is_none() => {
                self.run_chunks(sweep, range, Some((plan, reducers)), rows, progress)
            }
            _ => reduce_on_host(self, sweep, range, reducers, rows, progress),
        }
    }
}
