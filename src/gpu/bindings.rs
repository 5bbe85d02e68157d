//! The bindings of group 0, numbered once: the WGSL declares its buffers with the
//! generated constants (`@binding(BIND_HEADER)`, in the prelude), the bind group layouts
//! and bind groups are built from the lists here, and a test checks every composed
//! shader's resources against these lists.

/// How a shader uses a buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// `var<storage, read>`.
    Read,
    /// `var<storage, read_write>`.
    ReadWrite,
    /// `var<uniform>`.
    Uniform,
}

/// One binding of group 0: its number and the WGSL constant that names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    /// The constant in the prelude (`BIND_*`).
    pub name: &'static str,
    /// The binding number.
    pub number: u32,
}

/// The chunk header (`ChunkHeader`).
pub const HEADER: Binding = Binding { name: "BIND_HEADER", number: 0 };
/// The base value of every parameter (f32).
pub const BASE_VALUES: Binding = Binding { name: "BIND_BASE_VALUES", number: 1 };
/// The axis descriptors (`AxisDesc`).
pub const AXES: Binding = Binding { name: "BIND_AXES", number: 2 };
/// The axis values of every axis, one after another (f32).
pub const AXIS_VALUES: Binding = Binding { name: "BIND_AXIS_VALUES", number: 3 };
/// The chunk's result records (written by the kernels, read by the reductions).
pub const RESULTS: Binding = Binding { name: "BIND_RESULTS", number: 4 };
/// The tabulated section polar (kernels composed with `PolarSource::Table`).
pub const POLAR_TABLE: Binding = Binding { name: "BIND_POLAR_TABLE", number: 5 };
/// The reduction header (`ReduceHeader`).
pub const REDUCE_HEADER: Binding = Binding { name: "BIND_REDUCE_HEADER", number: 5 };
/// The reductions' totals (`ReduceTotals`: counts, ranges, heatmap cells).
pub const TOTALS: Binding = Binding { name: "BIND_TOTALS", number: 6 };
/// The chunk's top-k candidates.
pub const CANDIDATES: Binding = Binding { name: "BIND_CANDIDATES", number: 7 };
/// Each design's top-k key.
pub const KEYS: Binding = Binding { name: "BIND_KEYS", number: 8 };

/// Every binding constant, for the prelude.
const ALL: [Binding; 10] =
    [HEADER, BASE_VALUES, AXES, AXIS_VALUES, RESULTS, POLAR_TABLE, REDUCE_HEADER, TOTALS, CANDIDATES, KEYS];

/// The sweep's inputs, read by every pipeline.
const INPUTS: [(Binding, Access); 4] =
    [(HEADER, Access::Read), (BASE_VALUES, Access::Read), (AXES, Access::Read), (AXIS_VALUES, Access::Read)];

/// The bindings of an evaluation kernel (`with_table`: composed with the tabulated polar).
pub fn kernel_bindings(with_table: bool) -> Vec<(Binding, Access)> {
    let mut list = INPUTS.to_vec();
    list.push((RESULTS, Access::ReadWrite));
    if with_table {
        list.push((POLAR_TABLE, Access::Read));
    }
    list
}

/// The bindings of the reduction passes.
pub fn reduce_bindings() -> Vec<(Binding, Access)> {
    let mut list = INPUTS.to_vec();
    list.extend([
        (RESULTS, Access::Read),
        (REDUCE_HEADER, Access::Uniform),
        (TOTALS, Access::ReadWrite),
        (CANDIDATES, Access::ReadWrite),
        (KEYS, Access::ReadWrite),
    ]);
    list
}

/// The binding constants as WGSL (`const BIND_HEADER: u32 = 0u;`, ...).
pub fn wgsl_constants() -> String {
    ALL.iter().map(|b| format!("const {}: u32 = {}u;\n", b.name, b.number)).collect()
}

/// The bind group layout of `bindings`, all visible to compute.
pub fn layout(device: &wgpu::Device, label: &str, bindings: &[(Binding, Access)]) -> wgpu::BindGroupLayout {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
        .iter()
        .map(|(b, access)| wgpu::BindGroupLayoutEntry {
            binding: b.number,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: match access {
                    Access::Read => wgpu::BufferBindingType::Storage { read_only: true },
                    Access::ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
                    Access::Uniform => wgpu::BufferBindingType::Uniform,
                },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect();
    device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
}

/// A bind group of whole buffers on `layout`.
pub fn bind_group(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    buffers: &[(Binding, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|(b, buffer)| wgpu::BindGroupEntry { binding: b.number, resource: buffer.as_entire_binding() })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries: &entries })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::reduce::compose_reduce;
    use crate::gpu::shader::{compose, Kernel, PolarSource, KERNELS};

    /// Every resource of `src` as (binding number, access).
    fn resources(src: &str) -> Vec<(u32, Access)> {
        let module = naga::front::wgsl::parse_str(src).expect("composed WGSL parses");
        let mut found: Vec<(u32, Access)> = module
            .global_variables
            .iter()
            .filter_map(|(_, v)| {
                let binding = v.binding.as_ref()?;
                assert_eq!(binding.group, 0, "{:?} in group 0", v.name);
                let access = match v.space {
                    naga::AddressSpace::Uniform => Access::Uniform,
                    naga::AddressSpace::Storage { access } if access.contains(naga::StorageAccess::STORE) => {
                        Access::ReadWrite
                    }
                    naga::AddressSpace::Storage { .. } => Access::Read,
                    other => panic!("{:?}: unexpected address space {other:?}", v.name),
                };
                Some((binding.binding, access))
            })
            .collect();
        found.sort_by_key(|r| r.0);
        found
    }

    fn numbered(list: Vec<(Binding, Access)>) -> Vec<(u32, Access)> {
        let mut list: Vec<(u32, Access)> = list.into_iter().map(|(b, a)| (b.number, a)).collect();
        list.sort_by_key(|r| r.0);
        list
    }

    #[test]
    fn every_shader_declares_exactly_the_bindings_its_layout_has() {
        for parts in KERNELS {
            for polar in [PolarSource::Parametric, PolarSource::Table] {
                assert_eq!(
                    resources(&compose(parts, polar)),
                    numbered(kernel_bindings(polar == PolarSource::Table)),
                    "{} with {polar:?} polar",
                    parts[0].0
                );
            }
        }
        for kernel in [Kernel::Hover, Kernel::Forward] {
            assert_eq!(resources(&compose_reduce(kernel)), numbered(reduce_bindings()), "reduce, {kernel:?}");
        }
    }

    #[test]
    fn the_bindings_of_one_pipeline_are_distinct() {
        for list in [kernel_bindings(true), reduce_bindings()] {
            let mut numbers: Vec<u32> = list.iter().map(|(b, _)| b.number).collect();
            numbers.sort_unstable();
            numbers.dedup();
            assert_eq!(numbers.len(), list.len());
        }
    }
}
