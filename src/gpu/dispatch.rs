//! The GPU path as an [`Evaluator`]: chunks of designs decoded on the device, reduced
//! there (`gpu::reduce`) and/or read back through rotating staging buffers, and handed
//! on in index order.

use crate::cpu::rotor::MAX_STATIONS;
use crate::eval::chunk::ChunkSizer;
use crate::eval::{reduce_on_host, BackendInfo, Evaluator, Precision, Progress, Sink};
use crate::gpu::context::{GpuContext, STAGING_BUFFERS};
use crate::gpu::layout::{
    control_code, inflow_code, option_flags, AxisDesc, ChunkHeader, ForwardRecord, ReduceHeader,
    ReduceTotals, SharedRecord, CELL_WORDS, MAX_AXES, MAX_FORWARD_STATIONS, WORKGROUP_SIZE,
};
use crate::gpu::reduce::{
    record_size, DeviceReduction, PASS_CELLS_INDEX, PASS_MAIN, PASS_SELECT_BEGIN, PASS_SELECT_COMPACT,
    PASS_SELECT_DIGIT, PASS_SELECT_HISTOGRAM, SELECT_ROUNDS,
};
use crate::gpu::shader::{Kernel, PolarSource};
use crate::gpu::table::table_buffer;
use crate::model::mode::Mode;
use crate::model::params::N_PARAMS;
use crate::model::schema::DesignResult;
use crate::model::schema::RECORD_LOOPS_CUT;
use crate::reduce::Reducers;
use crate::sweep::Sweep;
use std::collections::VecDeque;
use std::ops::Range;
use std::sync::mpsc;
use std::time::Duration;
use wgpu::util::DeviceExt;

/// The GPU evaluator (f32 kernels).
pub struct GpuEvaluator {
    ctx: GpuContext,
    chunk: u32,
    /// Reused result buffer of one chunk.
    buffer: Vec<DesignResult>,
}

/// A submitted chunk not yet handed on.
struct InFlight {
    first: u64,
    count: u32,
    kernel: Kernel,
    staging: usize,
    submission: wgpu::SubmissionIndex,
    /// Mapping of the chunk's records (when read back).
    records: Option<mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>>,
    /// Mapping of the chunk's reduced data (device reductions).
    reduced: Option<mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>>,
}

/// The device side of a run's reductions: the plan, the reducers it merges into, and its
/// buffers (header, totals, candidates, keys, one staging buffer per slot).
struct DeviceSide<'a> {
    plan: DeviceReduction,
    reducers: &'a mut Reducers,
    header: wgpu::Buffer,
    totals: wgpu::Buffer,
    candidates: wgpu::Buffer,
    /// Each design's top-k key (`keys` in `shaders/reduce.wgsl`), one chunk's worth.
    keys: wgpu::Buffer,
    staging: Vec<wgpu::Buffer>,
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

/// Maps `buffer`'s first `bytes` for reading; the receiver hears when it is done.
fn map_read(buffer: &wgpu::Buffer, bytes: u64) -> mpsc::Receiver<Result<(), wgpu::BufferAsyncError>> {
    let (tx, rx) = mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, ..bytes, move |r| {
        let _ = tx.send(r);
    });
    rx
}

/// Waits for a mapping.
fn mapped(rx: &mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>) -> anyhow::Result<()> {
    rx.recv()
        .map_err(|_| anyhow::anyhow!("GPU readback was dropped"))?
        .map_err(|e| anyhow::anyhow!("GPU readback failed: {e}"))
}

/// The error of a chunk whose forward-flight records the driver cut short.
fn loops_cut_error(adapter: &str, design: u64) -> anyhow::Error {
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

    /// Waits for chunk `p`, merges its reduced data and hands its records to `rows`; both
    /// staging buffers are unmapped whatever happens.
    fn finish(
        &mut self,
        p: InFlight,
        sweep: &Sweep,
        device: &mut Option<DeviceSide>,
        rows: &mut Option<&mut Sink>,
        progress: &mut Progress,
    ) -> anyhow::Result<()> {
        self.ctx
            .device
            .poll(wgpu::PollType::Wait { submission_index: Some(p.submission.clone()), timeout: None })
            .map_err(|e| anyhow::anyhow!("GPU poll failed: {e}"))?;
        let failed = self.ctx.check();
        let reduced = match (&p.reduced, device.as_mut()) {
            (Some(rx), Some(side)) => self.merge_reduced(rx, &p, sweep, side),
            _ => Ok(()),
        };
        let records = match &p.records {
            Some(rx) => self.take_records(rx, &p),
            None => Ok(()),
        };
        failed?;
        reduced?;
        records?;
        if let (Some(rows), Some(_)) = (rows.as_mut(), &p.records) {
            rows(p.first, &self.buffer)?;
        }
        progress(u64::from(p.count))
    }

    /// Merges chunk `p`'s reduced data into `side`'s reducers (once mapped), then unmaps.
    fn merge_reduced(
        &self,
        rx: &mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
        p: &InFlight,
        sweep: &Sweep,
        side: &mut DeviceSide,
    ) -> anyhow::Result<()> {
        mapped(rx)?;
        let staging = &side.staging[p.staging];
        let merged = (|| {
            let bytes = side.plan.totals_bytes() + side.plan.candidates_bytes();
            let view = staging
                .get_mapped_range(..bytes)
                .map_err(|e| anyhow::anyhow!("GPU readback failed: {e:?}"))?;
            let totals: ReduceTotals =
                bytemuck::pod_read_unaligned(&view[..std::mem::size_of::<ReduceTotals>()]);
            if totals.loops_cut != 0 {
                return Err(loops_cut_error(&self.ctx.info.name, p.first + u64::from(!totals.loops_cut)));
            }
            side.plan.merge(sweep, p.first, p.count, &view, side.reducers);
            Ok(())
        })();
        staging.unmap();
        merged
    }

    /// Converts chunk `p`'s records (once mapped) into `self.buffer`, then unmaps.
    fn take_records(
        &mut self,
        rx: &mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
        p: &InFlight,
    ) -> anyhow::Result<()> {
        mapped(rx)?;
        let staging = &self.ctx.staging[p.staging];
        let bytes = u64::from(p.count) * record_size(p.kernel);
        // A forward record the driver cut short (see `RECORD_LOOPS_CUT`), by local index.
        let mut cut = None;
        let converted = (|| {
            let view = staging
                .get_mapped_range(..bytes)
                .map_err(|e| anyhow::anyhow!("GPU readback failed: {e:?}"))?;
            // Mapped ranges are aligned to wgpu::MAP_ALIGNMENT (8), enough for the records.
            self.buffer.clear();
            match p.kernel {
                Kernel::Hover => {
                    let records: &[SharedRecord] = bytemuck::cast_slice(&view);
                    self.buffer.extend(records.iter().map(SharedRecord::to_result));
                }
                Kernel::Forward => {
                    let records: &[ForwardRecord] = bytemuck::cast_slice(&view);
                    cut = records.iter().position(|r| r.flags & RECORD_LOOPS_CUT != 0);
                    if cut.is_none() {
                        self.buffer.extend(records.iter().map(ForwardRecord::to_result));
                    }
                }
            }
            anyhow::Ok(())
        })();
        staging.unmap();
        converted?;
        match cut {
            Some(i) => Err(loops_cut_error(&self.ctx.info.name, p.first + i as u64)),
            None => Ok(()),
        }
    }

    /// Waits for every chunk in flight and unmaps its staging buffers without using them
    /// (after an error), so that the buffers can be reused.
    fn drain(&self, pending: &mut VecDeque<InFlight>, device: &Option<DeviceSide>) {
        let _ = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        for p in pending.drain(..) {
            if let Some(rx) = &p.records {
                if matches!(rx.recv(), Ok(Ok(()))) {
                    self.ctx.staging[p.staging].unmap();
                }
            }
            if let (Some(rx), Some(side)) = (&p.reduced, device) {
                if matches!(rx.recv(), Ok(Ok(()))) {
                    side.staging[p.staging].unmap();
                }
            }
        }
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
        let kernel = Kernel::of(&sweep.mode).expect("a sweep of one kernel (missions: evaluate_mission)");
        let (azimuth_stations, inflow) = match &sweep.mode {
            Mode::Hover | Mode::Mission(_) => (0, 0),
            Mode::Forward(f) => {
                anyhow::ensure!(
                    sweep.options.radial_stations as usize <= MAX_FORWARD_STATIONS,
                    "mode \"forward\" on the GPU path takes at most {MAX_FORWARD_STATIONS} radial stations \
                     (this sweep has {}): use --backend cpu",
                    sweep.options.radial_stations
                );
                (f.azimuth_stations, inflow_code(f.inflow))
            }
        };
        anyhow::ensure!(sweep.axes.len() <= MAX_AXES, "more than {MAX_AXES} axes");
        anyhow::ensure!(
            sweep.options.radial_stations as usize <= MAX_STATIONS,
            "more than {MAX_STATIONS} radial stations"
        );
        anyhow::ensure!(
            range.end <= sweep.len(),
            "design range {range:?} beyond the grid of {}",
            sweep.len()
        );
        if range.is_empty() {
            return Ok(());
        }
        let polar = if sweep.table.is_some() { PolarSource::Table } else { PolarSource::Parametric };
        let table = match &sweep.table {
            Some(t) => Some(table_buffer(t).map_err(|e| anyhow::anyhow!("{}: {e}", t.file.display()))?),
            None => None,
        };
        self.ctx.prepare(kernel, polar)?;
        if plan.is_some() {
            self.ctx.prepare_reduce(kernel)?;
        }
        if rows.is_some() {
            self.ctx.prepare_staging();
        }
        let ctx = &self.ctx;
        // Per-sweep inputs: base values, axis descriptors and values (f32).
        let base: Vec<f32> = sweep.base.iter().map(|&v| v as f32).collect();
        debug_assert_eq!(base.len(), N_PARAMS);
        let mut descs = Vec::with_capacity(sweep.axes.len().max(1));
        let mut values: Vec<f32> = Vec::new();
        for a in &sweep.axes {
            descs.push(AxisDesc {
                param: a.param.index() as u32,
                len: a.values.len() as u32,
                offset: values.len() as u32,
            });
            values.extend(a.values.iter().map(|&v| v as f32));
        }
        // Bindings may not be empty: a grid without axes gets one unused element each.
        if descs.is_empty() {
            descs.push(AxisDesc { param: 0, len: 1, offset: 0 });
        }
        if values.is_empty() {
            values.push(0.0);
        }
        let storage = |label, contents: &[u8]| {
            ctx.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::STORAGE,
            })
        };
        let base_buf = storage("base values", bytemuck::cast_slice(&base));
        let axes_buf = storage("axes", bytemuck::cast_slice(&descs));
        let values_buf = storage("axis values", bytemuck::cast_slice(&values));
        let table_buf = table.map(|(head, values)| {
            let mut bytes = bytemuck::bytes_of(&head).to_vec();
            bytes.extend_from_slice(bytemuck::cast_slice(&values));
            storage("polar table", &bytes)
        });
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: ctx.header.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: base_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: axes_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 3, resource: values_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 4, resource: ctx.results.as_entire_binding() },
        ];
        if let Some(b) = &table_buf {
            entries.push(wgpu::BindGroupEntry { binding: 5, resource: b.as_entire_binding() });
        }
        let bind = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("sweep"),
            layout: &ctx.pipeline(kernel, polar).layout,
            entries: &entries,
        });
        // Designs per chunk.
        let chunk_designs =
            if kernel == Kernel::Forward { self.chunk.min(FORWARD_MAX_CHUNK) } else { self.chunk };
        let mut device = plan.map(|(plan, reducers)| {
            let buffer = |label, size, usage| {
                ctx.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            use wgpu::BufferUsages as U;
            let reduced = plan.totals_bytes() + plan.candidates_bytes();
            DeviceSide {
                header: buffer(
                    "reduce header",
                    std::mem::size_of::<ReduceHeader>() as u64,
                    U::UNIFORM | U::COPY_DST,
                ),
                totals: buffer("reduce totals", plan.totals_bytes(), U::STORAGE | U::COPY_SRC | U::COPY_DST),
                candidates: buffer("candidates", plan.candidates_bytes(), U::STORAGE | U::COPY_SRC),
                keys: buffer("keys", u64::from(chunk_designs) * 4, U::STORAGE),
                staging: (0..STAGING_BUFFERS)
                    .map(|_| buffer("reduced staging", reduced, U::MAP_READ | U::COPY_DST))
                    .collect(),
                plan,
                reducers,
            }
        });
        let reduce_bind = device.as_ref().map(|side| {
            let entries = [
                wgpu::BindGroupEntry { binding: 0, resource: ctx.header.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: base_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: axes_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: values_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: ctx.results.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 5, resource: side.header.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 6, resource: side.totals.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 7, resource: side.candidates.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 8, resource: side.keys.as_entire_binding() },
            ];
            ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("reduce"),
                layout: &ctx.reduce_pipelines(kernel).layout,
                entries: &entries,
            })
        });
        let mut header = ChunkHeader {
            count: 0,
            row_len: 0,
            n_axes: sweep.axes.len() as u32,
            flags: option_flags(&sweep.options, &sweep.mode),
            control: control_code(sweep.options.control),
            radial_stations: sweep.options.radial_stations,
            azimuth_stations,
            inflow,
            base_digits: [0; MAX_AXES],
        };
        let max_x = ctx.device.limits().max_compute_workgroups_per_dimension;
        let sizer = chunk_sizer(chunk_designs, ctx.workgroup_size, self.chunk < ctx.chunk_capacity);
        let progress: &mut Progress = &mut |n: u64| {
            sizer.done(n);
            progress(n)
        };
        let mut digits = vec![0usize; sweep.axes.len()];
        let mut pending: VecDeque<InFlight> = VecDeque::new();
        let mut first = range.start;
        let mut k = 0usize;
        while first < range.end {
            // The staging buffer about to be reused must have been read back.
            if pending.len() == STAGING_BUFFERS {
                let p = pending.pop_front().expect("pending is not empty");
                if let Err(e) = self.finish(p, sweep, &mut device, &mut rows, progress) {
                    self.drain(&mut pending, &device);
                    return Err(e);
                }
            }
            let ctx = &self.ctx;
            let count = sizer.next(range.end - first) as u32;
            sweep.digits(first, &mut digits);
            for (slot, &d) in header.base_digits.iter_mut().zip(&digits) {
                *slot = d as u32;
            }
            // Hover: designs per invocation; forward flight: one workgroup per design.
            let wg = if kernel == Kernel::Forward { 1 } else { ctx.workgroup_size };
            let groups = count.div_ceil(wg);
            let gx = groups.min(max_x);
            let gy = groups.div_ceil(gx);
            header.count = count;
            header.row_len = gx * wg;
            ctx.queue.write_buffer(&ctx.header, 0, bytemuck::bytes_of(&header));
            // The reduction passes' grid (`WORKGROUP_SIZE` invocations per workgroup).
            let reduce_groups = count.div_ceil(WORKGROUP_SIZE);
            let (rgx, rgy) = (reduce_groups.min(max_x), reduce_groups.div_ceil(reduce_groups.min(max_x)));
            if let Some(side) = &device {
                let h = side.plan.header(first, rgx * WORKGROUP_SIZE, side.reducers);
                ctx.queue.write_buffer(&side.header, 0, bytemuck::bytes_of(&h));
            }
            let mut encoder =
                ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("chunk") });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("sweep"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(&ctx.pipeline(kernel, polar).pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.dispatch_workgroups(gx, gy, 1);
            }
            let staging = k % STAGING_BUFFERS;
            let mut reduced = None;
            if let (Some(side), Some(bind)) = (&device, &reduce_bind) {
                encoder.clear_buffer(&side.totals, 0, None);
                {
                    let passes = &ctx.reduce_pipelines(kernel).passes;
                    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("reduce"),
                        timestamp_writes: None,
                    });
                    pass.set_bind_group(0, bind, &[]);
                    let mut run = |entry: usize, whole_chunk: bool| {
                        pass.set_pipeline(&passes[entry]);
                        if whole_chunk {
                            pass.dispatch_workgroups(rgx, rgy, 1);
                        } else {
                            pass.dispatch_workgroups(1, 1, 1);
                        }
                    };
                    run(PASS_MAIN, true);
                    if side.plan.has_extremum_maps() {
                        run(PASS_CELLS_INDEX, true);
                    }
                    if side.plan.top_k() > 0 {
                        run(PASS_SELECT_BEGIN, false);
                        for _ in 0..SELECT_ROUNDS {
                            run(PASS_SELECT_HISTOGRAM, true);
                            run(PASS_SELECT_DIGIT, false);
                        }
                        run(PASS_SELECT_COMPACT, true);
                    }
                }
                let totals = side.plan.totals_bytes();
                encoder.copy_buffer_to_buffer(&side.totals, 0, &side.staging[staging], 0, totals);
                encoder.copy_buffer_to_buffer(
                    &side.candidates,
                    0,
                    &side.staging[staging],
                    totals,
                    side.plan.candidates_bytes(),
                );
            }
            let bytes = u64::from(count) * record_size(kernel);
            if rows.is_some() {
                encoder.copy_buffer_to_buffer(&ctx.results, 0, &ctx.staging[staging], 0, bytes);
            }
            let submission = ctx.queue.submit([encoder.finish()]);
            // Map right after submit: the callbacks fire once the copies are done.
            if let Some(side) = &device {
                let n = side.plan.totals_bytes() + side.plan.candidates_bytes();
                reduced = Some(map_read(&side.staging[staging], n));
            }
            let records = rows.is_some().then(|| map_read(&ctx.staging[staging], bytes));
            pending.push_back(InFlight { first, count, kernel, staging, submission, records, reduced });
            first += u64::from(count);
            k += 1;
        }
        while let Some(p) = pending.pop_front() {
            if let Err(e) = self.finish(p, sweep, &mut device, &mut rows, progress) {
                self.drain(&mut pending, &device);
                return Err(e);
            }
        }
        Ok(())
    }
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
