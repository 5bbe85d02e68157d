//! The device side of a run's reductions: its buffers and bind group, the encoding of
//! the reduction passes after each chunk's kernel, and the merge of a chunk's reduced
//! data once read back.

use super::inputs::SweepInputs;
use super::ring::{mapped, Mapping};
use crate::gpu::bindings;
use crate::gpu::context::{GpuContext, STAGING_BUFFERS};
use crate::gpu::layout::{ReduceHeader, ReduceTotals, WORKGROUP_SIZE};
use crate::gpu::reduce::{
    DeviceReduction, PASS_CELLS_INDEX, PASS_MAIN, PASS_SELECT_BEGIN, PASS_SELECT_COMPACT, PASS_SELECT_DIGIT,
    PASS_SELECT_HISTOGRAM, SELECT_ROUNDS,
};
use crate::gpu::shader::Kernel;
use crate::reduce::{Reducer, Reducers};
use crate::sweep::Sweep;

/// The plan, the reducers it merges into, and the buffers (header, totals, candidates,
/// one staging buffer per slot of the ring) with their bind group (which also holds the
/// designs' keys).
pub(super) struct DeviceSide<'a> {
    plan: DeviceReduction,
    reducers: &'a mut Reducers,
    kernel: Kernel,
    header: wgpu::Buffer,
    totals: wgpu::Buffer,
    candidates: wgpu::Buffer,
    staging: Vec<wgpu::Buffer>,
    bind: wgpu::BindGroup,
}

/// The dispatch grid of `count` reduction invocations (`WORKGROUP_SIZE` each), folded
/// onto y past `max_x` workgroups.
fn reduction_grid(count: u32, max_x: u32) -> (u32, u32) {
    let groups = count.div_ceil(WORKGROUP_SIZE);
    let x = groups.min(max_x);
    (x, groups.div_ceil(x))
}

impl<'a> DeviceSide<'a> {
    /// The buffers of `plan` for chunks of at most `chunk_designs` over `inputs`, merging
    /// into `reducers` (`ctx` has prepared the reduction pipelines of `inputs.kernel`).
    pub(super) fn new(
        ctx: &GpuContext,
        inputs: &SweepInputs,
        plan: DeviceReduction,
        reducers: &'a mut Reducers,
        chunk_designs: u32,
    ) -> DeviceSide<'a> {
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
        let header =
            buffer("reduce header", std::mem::size_of::<ReduceHeader>() as u64, U::UNIFORM | U::COPY_DST);
        let totals = buffer("reduce totals", plan.totals_bytes(), U::STORAGE | U::COPY_SRC | U::COPY_DST);
        let candidates = buffer("candidates", plan.candidates_bytes(), U::STORAGE | U::COPY_SRC);
        // Each design's top-k key (`keys` in `shaders/reduce.wgsl`), one chunk's worth (the
        // bind group keeps it).
        let keys = buffer("keys", u64::from(chunk_designs) * 4, U::STORAGE);
        let staging = (0..STAGING_BUFFERS)
            .map(|_| buffer("reduced staging", reduced, U::MAP_READ | U::COPY_DST))
            .collect();
        let mut buffers = inputs.shared_bindings(ctx).to_vec();
        buffers.extend([
            (bindings::REDUCE_HEADER, &header),
            (bindings::TOTALS, &totals),
            (bindings::CANDIDATES, &candidates),
            (bindings::KEYS, &keys),
        ]);
        let layout = &ctx.reduce_pipelines(inputs.kernel).layout;
        let bind = bindings::bind_group(&ctx.device, "reduce", layout, &buffers);
        DeviceSide { plan, reducers, kernel: inputs.kernel, header, totals, candidates, staging, bind }
    }

    /// Bytes of one chunk's reduced data (totals, then candidates).
    fn reduced_bytes(&self) -> u64 {
        self.plan.totals_bytes() + self.plan.candidates_bytes()
    }

    /// Encodes the reduction passes over the `count` records of the chunk starting at
    /// design `first` and the copy of their result into staging buffer `slot`.
    pub(super) fn encode(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        first: u64,
        count: u32,
        slot: usize,
    ) {
        let max_x = ctx.device.limits().max_compute_workgroups_per_dimension;
        let (gx, gy) = reduction_grid(count, max_x);
        let h = self.plan.header(first, gx * WORKGROUP_SIZE, self.reducers);
        ctx.queue.write_buffer(&self.header, 0, bytemuck::bytes_of(&h));
        encoder.clear_buffer(&self.totals, 0, None);
        {
            let passes = &ctx.reduce_pipelines(self.kernel).passes;
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("reduce"),
                timestamp_writes: None,
            });
            pass.set_bind_group(0, &self.bind, &[]);
            let mut run = |entry: usize, whole_chunk: bool| {
                pass.set_pipeline(&passes[entry]);
                let (x, y) = if whole_chunk { (gx, gy) } else { (1, 1) };
                pass.dispatch_workgroups(x, y, 1);
            };
            run(PASS_MAIN, true);
            if self.plan.has_extremum_maps() {
                run(PASS_CELLS_INDEX, true);
            }
            if self.plan.top_k() > 0 {
                run(PASS_SELECT_BEGIN, false);
                for _ in 0..SELECT_ROUNDS {
                    run(PASS_SELECT_HISTOGRAM, true);
                    run(PASS_SELECT_DIGIT, false);
                }
                run(PASS_SELECT_COMPACT, true);
            }
        }
        let totals = self.plan.totals_bytes();
        encoder.copy_buffer_to_buffer(&self.totals, 0, &self.staging[slot], 0, totals);
        encoder.copy_buffer_to_buffer(
            &self.candidates,
            0,
            &self.staging[slot],
            totals,
            self.plan.candidates_bytes(),
        );
    }

    /// Maps staging buffer `slot` once the submitted copies are done.
    pub(super) fn map(&self, slot: usize) -> Mapping {
        Mapping::new(&self.staging[slot], self.reduced_bytes())
    }

    /// Merges the reduced data of the `count` designs from `first` in staging buffer
    /// `slot` (once `mapping` is done) into the reducers, then unmaps; a chunk the driver
    /// cut short fails with `cut(design)`.
    pub(super) fn merge(
        &mut self,
        mapping: &Mapping,
        sweep: &Sweep,
        first: u64,
        count: u32,
        slot: usize,
        cut: impl Fn(u64) -> anyhow::Error,
    ) -> anyhow::Result<()> {
        mapped(mapping)?;
        let merged = self.merge_mapped(sweep, first, count, slot, cut);
        self.staging[slot].unmap();
        merged
    }

    /// The body of [`DeviceSide::merge`], on the mapped staging buffer `slot`.
    fn merge_mapped(
        &mut self,
        sweep: &Sweep,
        first: u64,
        count: u32,
        slot: usize,
        cut: impl Fn(u64) -> anyhow::Error,
    ) -> anyhow::Result<()> {
        let view = self.staging[slot]
            .get_mapped_range(..self.reduced_bytes())
            .map_err(|e| anyhow::anyhow!("GPU readback failed: {e:?}"))?;
        let totals: ReduceTotals = bytemuck::pod_read_unaligned(&view[..std::mem::size_of::<ReduceTotals>()]);
        if totals.loops_cut != 0 {
            return Err(cut(first + u64::from(!totals.loops_cut)));
        }
        let state = self.plan.chunk_state(sweep, (first, count), &view, self.reducers);
        self.reducers.merge(&state);
        Ok(())
    }

    /// Unmaps staging buffer `slot` if `mapping` completed (after an error).
    pub(super) fn discard(&self, mapping: &Mapping, slot: usize) {
        if mapping.succeeded() {
            self.staging[slot].unmap();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reduction_grid_covers_the_chunk_and_folds_past_the_limit() {
        for (count, max_x) in [(1, 65535), (WORKGROUP_SIZE * 70_000, 65535), (WORKGROUP_SIZE * 10 + 1, 4)] {
            let (x, y) = reduction_grid(count, max_x);
            assert!(x <= max_x);
            assert!(u64::from(x) * u64::from(y) * u64::from(WORKGROUP_SIZE) >= u64::from(count));
            assert!(u64::from(x) * u64::from(y - 1) * u64::from(WORKGROUP_SIZE) < u64::from(count));
        }
    }
}
