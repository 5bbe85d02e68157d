//! The device side built once per run: adapter choice, device, pipeline, bind group
//! layout and the reusable chunk buffers.

use crate::gpu::bindings;
use crate::gpu::layout::{ChunkHeader, ForwardRecord, SharedRecord, WORKGROUP_SIZE};
use crate::gpu::reduce::ReducePipelines;
use crate::gpu::shader::{compose, Kernel, PolarSource};
use anyhow::Context as _;
use std::borrow::Cow;
use std::sync::{Arc, Mutex};

/// Which adapters a context may use (the `--backend` choices that touch wgpu).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdapterPolicy {
    /// Hardware adapters only (discrete, integrated or virtual GPU).
    Auto,
    /// The best adapter, a software one (`DeviceType::Cpu`, e.g. llvmpipe/lavapipe) included.
    Gpu,
}

/// Staging buffers that rotate so that chunk k+1 computes while chunk k is read back.
pub const STAGING_BUFFERS: usize = 3;

/// Largest chunk a context sizes its buffers for, whatever the limits allow
/// (bounds host memory: 2^18 forward records of 124 bytes = 31 MiB per buffer).
pub const MAX_CHUNK: u32 = 1 << 18;

/// Whether an adapter is a software rasteriser running on the CPU.
pub fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
}

/// Preference order of an adapter under `policy` (lower is better); `None`: not allowed.
fn rank(info: &wgpu::AdapterInfo, policy: AdapterPolicy) -> Option<(u8, u8)> {
    let kind = match info.device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu if policy == AdapterPolicy::Gpu => 3,
        wgpu::DeviceType::Other if policy == AdapterPolicy::Gpu => 4,
        _ => return None,
    };
    // The native compute APIs before GL.
    let backend = match info.backend {
        wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 0,
        _ => 1,
    };
    Some((kind, backend))
}

/// Invocations per workgroup on an adapter: [`WORKGROUP_SIZE`], except 1 on software
/// adapters. llvmpipe (Mesa 22.3, lavapipe) runs the invocations of a workgroup as SIMD
/// lanes and was seen to mix up their results in this kernel's divergent loops (a design's
/// result depended on its neighbours); one invocation per workgroup gives the
/// per-design results and costs nothing measurable there.
pub fn workgroup_size(info: &wgpu::AdapterInfo) -> u32 {
    if is_software(info) {
        1
    } else {
        WORKGROUP_SIZE
    }
}

/// The backends probed: Vulkan, Metal and DX12 (`wgpu::Backends::PRIMARY`), or those
/// `WGPU_BACKEND` names. OpenGL is left out unless named: compute runs on the primary
/// backends, and probing GL without a display prints errors from the system's EGL.
fn backends() -> wgpu::Backends {
    wgpu::Backends::PRIMARY.with_env()
}

/// Keeps the system's Vulkan layers quiet without a display: Mesa's device-select layer
/// (an implicit layer that reorders adapters to put the display's GPU first) connects to
/// the Wayland compositor and prints `error: XDG_RUNTIME_DIR is invalid` where there is
/// none. rotorsweep chooses its adapter itself ([`pick`]), so the layer is switched off
/// (`NODEVICE_SELECT=1`, its manifest's own switch) unless the user set
/// `NODEVICE_SELECT` or `MESA_VK_DEVICE_SELECT`. Call it first in `main`, before any
/// thread starts (it sets an environment variable).
pub fn quiet_vulkan_layers() {
    if std::env::var_os("NODEVICE_SELECT").is_none() && std::env::var_os("MESA_VK_DEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

/// A new instance on [`backends`], with flags from the environment.
fn instance() -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    desc.backends = backends();
    wgpu::Instance::new(desc)
}

/// Every adapter wgpu finds on [`backends`], in enumeration order.
pub fn enumerate_adapters() -> Vec<wgpu::Adapter> {
    pollster::block_on(instance().enumerate_adapters(backends()))
}

/// Index of the adapter `policy` chooses among `adapters`. `WGPU_ADAPTER_NAME`, when set,
/// restricts the choice to adapters whose name contains it (case-insensitive).
pub fn pick(adapters: &[wgpu::Adapter], policy: AdapterPolicy) -> Option<usize> {
    let wanted = std::env::var("WGPU_ADAPTER_NAME").ok().map(|s| s.to_lowercase());
    adapters
        .iter()
        .enumerate()
        .filter_map(|(i, a)| {
            let info = a.get_info();
            let name_ok = wanted.as_ref().is_none_or(|w| info.name.to_lowercase().contains(w));
            rank(&info, policy).filter(|_| name_ok).map(|r| (r, i))
        })
        .min()
        .map(|(_, i)| i)
}

/// The `devices` listing: one line per adapter (name, type, backend, driver, key limits),
/// the one `auto` picks marked; a single line when there is none.
pub fn devices_report() -> String {
    let adapters = enumerate_adapters();
    if adapters.is_empty() {
        return "no wgpu adapters found\n".into();
    }
    let auto = pick(&adapters, AdapterPolicy::Auto);
    let mut out = String::new();
    for (i, a) in adapters.iter().enumerate() {
        let info = a.get_info();
        let l = a.limits();
        out.push_str(&format!(
            "{} [{i}] {} | {:?} | {:?} | driver: {} {} | max storage binding {} MiB, max workgroups/dim {}, max invocations/workgroup {}\n",
            if auto == Some(i) { "*" } else { " " },
            info.name,
            info.device_type,
            info.backend,
            info.driver,
            info.driver_info,
            l.max_storage_buffer_binding_size >> 20,
            l.max_compute_workgroups_per_dimension,
            l.max_compute_invocations_per_workgroup,
        ));
    }
    out.push_str(if auto.is_some() {
        "* = the adapter `--backend auto` picks\n"
    } else {
        "no hardware adapter: `--backend auto` uses the CPU path\n"
    });
    out
}

/// A compiled pipeline and its bind group layout.
pub(crate) struct Pipeline {
    pub(crate) pipeline: wgpu::ComputePipeline,
    pub(crate) layout: wgpu::BindGroupLayout,
}

impl Pipeline {
    /// Compiles `kernel` with the section polar of `polar` (`bindings::kernel_bindings`).
    fn new(
        device: &wgpu::Device,
        info: &wgpu::AdapterInfo,
        workgroup_size: u32,
        kernel: Kernel,
        polar: PolarSource,
    ) -> anyhow::Result<Pipeline> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let parts = kernel.source();
        let name = parts[0].0;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(name),
            source: wgpu::ShaderSource::Wgsl(Cow::Owned(compose(parts, polar))),
        });
        let layout = bindings::layout(device, name, &bindings::kernel_bindings(polar == PolarSource::Table));
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(name),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(name),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some(kernel.entry()),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &[("WORKGROUP_SIZE", f64::from(workgroup_size))],
                ..Default::default()
            },
            cache: None,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            anyhow::bail!("GPU pipeline creation ({name}, {polar:?} polar) failed on {}: {e}", info.name);
        }
        Ok(Pipeline { pipeline, layout })
    }
}

/// Device, queue, pipelines and chunk buffers, built once and reused for every chunk.
pub struct GpuContext {
    pub(crate) info: wgpu::AdapterInfo,
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    /// The hover pipeline with the parametric polar.
    pub(crate) parametric: Pipeline,
    /// The other pipelines (kernel, polar), each built on the first sweep that needs it.
    pub(crate) lazy: Vec<((Kernel, PolarSource), Pipeline)>,
    /// The reduction passes over each kernel's records, built on first use.
    pub(crate) reduce: Vec<(Kernel, ReducePipelines)>,
    pub(crate) header: wgpu::Buffer,
    pub(crate) results: wgpu::Buffer,
    /// Record staging buffers ([`STAGING_BUFFERS`], made on the first run that reads
    /// records back: a run reduced on the device never needs them).
    pub(crate) staging: Vec<wgpu::Buffer>,
    /// Designs the chunk buffers hold.
    pub(crate) chunk_capacity: u32,
    /// Invocations per workgroup of the pipeline.
    pub(crate) workgroup_size: u32,
    /// The first wgpu error no error scope caught since the last [`GpuContext::check`].
    uncaptured: Arc<Mutex<Option<String>>>,
}

impl GpuContext {
    /// Builds a context on the adapter `policy` picks; `Ok(None)` when there is none.
    pub fn new(policy: AdapterPolicy) -> anyhow::Result<Option<GpuContext>> {
        let mut adapters = enumerate_adapters();
        let Some(i) = pick(&adapters, policy) else { return Ok(None) };
        GpuContext::with_adapter(adapters.swap_remove(i)).map(Some)
    }

    /// Builds a context on `adapter`.
    pub fn with_adapter(adapter: wgpu::Adapter) -> anyhow::Result<GpuContext> {
        let info = adapter.get_info();
        let have = adapter.limits();
        // Defaults, raised to the adapter's own buffer limits (never beyond them).
        let limits = wgpu::Limits {
            max_storage_buffer_binding_size: have.max_storage_buffer_binding_size,
            max_buffer_size: have.max_buffer_size,
            ..Default::default()
        };
        if !limits.check_limits(&have) {
            anyhow::bail!("GPU adapter {} lacks the default WebGPU limits", info.name);
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("rotorsweep"),
            required_limits: limits,
            ..Default::default()
        }))
        .with_context(|| format!("cannot open GPU device {}", info.name))?;

        // Errors outside an error scope (validation of a dispatch, a lost device) become
        // an error of the run instead of wgpu's default panic.
        let uncaptured = Arc::new(Mutex::new(None));
        let slot = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let text = e.to_string().split_whitespace().collect::<Vec<_>>().join(" ");
            slot.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(text);
        }));
        let workgroup_size = workgroup_size(&info);
        let parametric =
            Pipeline::new(&device, &info, workgroup_size, Kernel::Hover, PolarSource::Parametric)?;

        // Chunk capacity from the device's limits: the result buffer must fit one storage
        // binding and one buffer; the dispatch folds onto y past the per-dimension limit.
        let l = device.limits();
        // Sized for the larger record: one set of buffers serves both kernels.
        let record = std::mem::size_of::<SharedRecord>().max(std::mem::size_of::<ForwardRecord>()) as u64;
        let by_binding = l.max_storage_buffer_binding_size.min(l.max_buffer_size) / record;
        let per_dim = u64::from(l.max_compute_workgroups_per_dimension);
        let by_dispatch = per_dim * per_dim * u64::from(workgroup_size);
        let chunk_capacity = by_binding.min(by_dispatch).min(u64::from(MAX_CHUNK)) as u32;
        if chunk_capacity == 0 {
            anyhow::bail!("GPU adapter {}: a storage binding cannot hold one result", info.name);
        }
        let size = u64::from(chunk_capacity) * record;
        let results = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("results"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let header = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("header"),
            size: std::mem::size_of::<ChunkHeader>() as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(GpuContext {
            info,
            device,
            queue,
            parametric,
            lazy: Vec::new(),
            reduce: Vec::new(),
            header,
            results,
            staging: Vec::new(),
            chunk_capacity,
            workgroup_size,
            uncaptured,
        })
    }

    /// The adapter's name, type, backend and driver.
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// Whether the adapter is a software one (`DeviceType::Cpu`).
    pub fn is_software(&self) -> bool {
        is_software(&self.info)
    }

    /// Compiles the pipeline of `kernel` with `polar` unless it is there (all but the
    /// parametric hover one are compiled on first use).
    pub(crate) fn prepare(&mut self, kernel: Kernel, polar: PolarSource) -> anyhow::Result<()> {
        let key = (kernel, polar);
        if key != (Kernel::Hover, PolarSource::Parametric) && !self.lazy.iter().any(|(k, _)| *k == key) {
            let p = Pipeline::new(&self.device, &self.info, self.workgroup_size, kernel, polar)?;
            self.lazy.push((key, p));
        }
        Ok(())
    }

    /// The pipeline of `kernel` with `polar` ([`GpuContext::prepare`] must have built it).
    pub(crate) fn pipeline(&self, kernel: Kernel, polar: PolarSource) -> &Pipeline {
        if (kernel, polar) == (Kernel::Hover, PolarSource::Parametric) {
            return &self.parametric;
        }
        let found = self.lazy.iter().find(|(k, _)| *k == (kernel, polar));
        &found.expect("GpuContext::prepare built the pipeline").1
    }

    /// Fails with the first wgpu error no error scope caught (one line), if there was one.
    pub(crate) fn check(&self) -> anyhow::Result<()> {
        match self.uncaptured.lock().unwrap_or_else(|p| p.into_inner()).take() {
            Some(e) => anyhow::bail!("GPU error on {}: {e}", self.info.name),
            None => Ok(()),
        }
    }

    /// Makes the record staging buffers unless they are there.
    pub(crate) fn prepare_staging(&mut self) {
        if self.staging.is_empty() {
            let size = self.results.size();
            self.staging = (0..STAGING_BUFFERS)
                .map(|_| {
                    self.device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some("staging"),
                        size,
                        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    })
                })
                .collect();
        }
    }

    /// Compiles the reduction passes over `kernel`'s records unless they are there.
    pub(crate) fn prepare_reduce(&mut self, kernel: Kernel) -> anyhow::Result<()> {
        if !self.reduce.iter().any(|(k, _)| *k == kernel) {
            let p = ReducePipelines::new(&self.device, &self.info, kernel)?;
            self.reduce.push((kernel, p));
        }
        Ok(())
    }

    /// The reduction passes over `kernel`'s records ([`GpuContext::prepare_reduce`] must
    /// have built them).
    pub(crate) fn reduce_pipelines(&self, kernel: Kernel) -> &ReducePipelines {
        &self.reduce.iter().find(|(k, _)| *k == kernel).expect("GpuContext::prepare_reduce built them").1
    }

    /// Largest number of designs per chunk.
    pub fn chunk_capacity(&self) -> u32 {
        self.chunk_capacity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_uncaptured_wgpu_error_is_one_line_of_the_run_not_a_panic() {
        let Some(ctx) = GpuContext::new(AdapterPolicy::Gpu).expect("GPU context") else {
            if std::env::var("ROTORSWEEP_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("ROTORSWEEP_REQUIRE_GPU=1 but no wgpu adapter was found");
            }
            eprintln!("\n*** uncaptured-error test SKIPPED: no wgpu adapter ***\n");
            return;
        };
        assert!(ctx.check().is_ok());
        // The results buffer has no COPY_DST: writing to it is a validation error.
        ctx.queue.write_buffer(&ctx.results, 0, &[0u8; 4]);
        ctx.queue.submit([]);
        let e = ctx.check().expect_err("the validation error is reported").to_string();
        assert!(e.starts_with("GPU error on "), "{e}");
        assert!(!e.contains('\n'), "one line: {e}");
        assert!(ctx.check().is_ok(), "reported once");
    }
}
