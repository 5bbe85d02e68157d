//! The staging ring: chunks in flight (at most one per staging buffer, so that chunk k+1
//! computes while chunk k is read back), waited for in order, their records converted
//! and their reduced data merged, and every mapped buffer unmapped whatever happens.

use super::reduction::DeviceSide;
use super::{loops_cut_error, GpuEvaluator};
use crate::eval::{Progress, Sink};
use crate::gpu::context::STAGING_BUFFERS;
use crate::gpu::layout::{ForwardRecord, SharedRecord};
use crate::gpu::reduce::record_size;
use crate::gpu::shader::Kernel;
use crate::model::schema::RECORD_LOOPS_CUT;
use crate::sweep::Sweep;
use std::collections::VecDeque;
use std::sync::mpsc;

/// A mapping for reading that has been asked for; it completes once the submitted work
/// before it is done.
pub(super) struct Mapping(mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>);

impl Mapping {
    /// Maps `buffer`'s first `bytes` for reading.
    pub(super) fn new(buffer: &wgpu::Buffer, bytes: u64) -> Mapping {
        let (tx, rx) = mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, ..bytes, move |r| {
            let _ = tx.send(r);
        });
        Mapping(rx)
    }

    /// Whether the mapping completed successfully (waits for it).
    pub(super) fn succeeded(&self) -> bool {
        matches!(self.0.recv(), Ok(Ok(())))
    }
}

/// Waits for a mapping.
pub(super) fn mapped(m: &Mapping) -> anyhow::Result<()> {
    m.0.recv()
        .map_err(|_| anyhow::anyhow!("GPU readback was dropped"))?
        .map_err(|e| anyhow::anyhow!("GPU readback failed: {e}"))
}

/// A submitted chunk not yet handed on.
pub(super) struct InFlight {
    pub(super) first: u64,
    pub(super) count: u32,
    pub(super) kernel: Kernel,
    /// Its slot of the ring (staging buffer index).
    pub(super) slot: usize,
    pub(super) submission: wgpu::SubmissionIndex,
    /// Mapping of the chunk's records (when read back).
    pub(super) records: Option<Mapping>,
    /// Mapping of the chunk's reduced data (device reductions).
    pub(super) reduced: Option<Mapping>,
}

/// The chunks in flight, oldest first.
#[derive(Default)]
pub(super) struct Ring {
    pending: VecDeque<InFlight>,
    /// Chunks submitted so far (the next one's slot).
    submitted: usize,
}

impl Ring {
    /// The slot of the next chunk.
    pub(super) fn next_slot(&self) -> usize {
        self.submitted % STAGING_BUFFERS
    }

    /// The oldest chunk, when the next one would reuse its staging buffers.
    pub(super) fn take_if_full(&mut self) -> Option<InFlight> {
        if self.pending.len() == STAGING_BUFFERS {
            self.pending.pop_front()
        } else {
            None
        }
    }

    /// The oldest chunk.
    pub(super) fn take(&mut self) -> Option<InFlight> {
        self.pending.pop_front()
    }

    /// Adds a submitted chunk.
    pub(super) fn push(&mut self, p: InFlight) {
        self.pending.push_back(p);
        self.submitted += 1;
    }
}

impl GpuEvaluator {
    /// Waits for chunk `p`, merges its reduced data and hands its records to `rows`; both
    /// staging buffers are unmapped whatever happens.
    pub(super) fn finish(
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
        let adapter = &self.ctx.info.name;
        let reduced = match (&p.reduced, device.as_mut()) {
            (Some(m), Some(side)) => {
                side.merge(m, sweep, p.first, p.count, p.slot, |design| loops_cut_error(adapter, design))
            }
            _ => Ok(()),
        };
        let records = match &p.records {
            Some(m) => self.take_records(m, &p),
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

    /// Converts chunk `p`'s records (once mapped) into `self.buffer`, then unmaps.
    fn take_records(&mut self, m: &Mapping, p: &InFlight) -> anyhow::Result<()> {
        mapped(m)?;
        let staging = &self.ctx.staging[p.slot];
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
    pub(super) fn drain(&self, ring: &mut Ring, device: &Option<DeviceSide>) {
        let _ = self.ctx.device.poll(wgpu::PollType::wait_indefinitely());
        while let Some(p) = ring.take() {
            if let Some(m) = &p.records {
                if m.succeeded() {
                    self.ctx.staging[p.slot].unmap();
                }
            }
            if let (Some(m), Some(side)) = (&p.reduced, device) {
                side.discard(m, p.slot);
            }
        }
    }
}
