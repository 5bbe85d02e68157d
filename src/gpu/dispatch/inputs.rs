//! A sweep's inputs on the device: base values (and the blade table after them), axis
//! descriptors and values, the tabulated polar, the chunk header they are decoded with, and the evaluation kernel's
//! bind group over them.

use crate::gpu::bindings::{self, Binding};
use crate::gpu::blade::blade_values;
use crate::gpu::context::GpuContext;
use crate::gpu::layout::{control_code, inflow_code, option_flags, AxisDesc, ChunkHeader, MAX_AXES};
use crate::gpu::shader::{Kernel, PolarSource};
use crate::gpu::table::table_buffer;
use crate::model::mode::Mode;
use crate::model::params::N_PARAMS;
use crate::sweep::Sweep;
use wgpu::util::DeviceExt;

/// The per-sweep buffers of a run and the bind group of its evaluation kernel.
pub(super) struct SweepInputs {
    pub(super) kernel: Kernel,
    pub(super) polar: PolarSource,
    pub(super) base: wgpu::Buffer,
    pub(super) axes: wgpu::Buffer,
    pub(super) values: wgpu::Buffer,
    /// The kernel's bind group (inputs, results, and the polar table of sweeps with
    /// `[airfoil] table`, which the bind group keeps alive).
    pub(super) bind: wgpu::BindGroup,
    /// The header of every chunk, but for its count, row length and base digits.
    pub(super) header: ChunkHeader,
}

impl SweepInputs {
    /// Uploads `sweep`'s inputs (as f32) for `kernel` composed with `polar`, whose
    /// pipeline `ctx` has prepared.
    pub(super) fn new(
        ctx: &GpuContext,
        sweep: &Sweep,
        kernel: Kernel,
        polar: PolarSource,
    ) -> anyhow::Result<Self> {
        let mut base: Vec<f32> = sweep.base.iter().map(|&v| v as f32).collect();
        debug_assert_eq!(base.len(), N_PARAMS);
        base.extend(blade_values(sweep.blade.as_deref()));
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
        let table = match &sweep.table {
            Some(t) => {
                let (head, values) =
                    table_buffer(t).map_err(|e| anyhow::anyhow!("{}: {e}", t.file.display()))?;
                let mut bytes = bytemuck::bytes_of(&head).to_vec();
                bytes.extend_from_slice(bytemuck::cast_slice(&values));
                Some(storage("polar table", &bytes))
            }
            None => None,
        };
        let base = storage("base values", bytemuck::cast_slice(&base));
        let axes = storage("axes", bytemuck::cast_slice(&descs));
        let values = storage("axis values", bytemuck::cast_slice(&values));
        let mut buffers = vec![
            (bindings::HEADER, &ctx.header),
            (bindings::BASE_VALUES, &base),
            (bindings::AXES, &axes),
            (bindings::AXIS_VALUES, &values),
            (bindings::RESULTS, &ctx.results),
        ];
        if let Some(t) = &table {
            buffers.push((bindings::POLAR_TABLE, t));
        }
        let bind = bindings::bind_group(&ctx.device, "sweep", &ctx.pipeline(kernel, polar).layout, &buffers);
        let header = chunk_header(sweep);
        Ok(SweepInputs { kernel, polar, base, axes, values, bind, header })
    }

    /// The inputs and results every pipeline reads (the reductions' first bindings).
    pub(super) fn shared_bindings<'a>(&'a self, ctx: &'a GpuContext) -> [(Binding, &'a wgpu::Buffer); 5] {
        [
            (bindings::HEADER, &ctx.header),
            (bindings::BASE_VALUES, &self.base),
            (bindings::AXES, &self.axes),
            (bindings::AXIS_VALUES, &self.values),
            (bindings::RESULTS, &ctx.results),
        ]
    }
}

/// The header of `sweep`'s chunks, with count, row length and base digits zero.
fn chunk_header(sweep: &Sweep) -> ChunkHeader {
    let (azimuth_stations, inflow) = match &sweep.mode {
        Mode::Hover | Mode::Mission(_) => (0, 0),
        Mode::Forward(f) => (f.azimuth_stations, inflow_code(f.inflow)),
    };
    ChunkHeader {
        count: 0,
        row_len: 0,
        n_axes: sweep.axes.len() as u32,
        flags: option_flags(&sweep.options, &sweep.mode),
        control: control_code(sweep.options.control),
        radial_stations: sweep.options.radial_stations,
        azimuth_stations,
        inflow,
        base_digits: [0; MAX_AXES],
    }
}
