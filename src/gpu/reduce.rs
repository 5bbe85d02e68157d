//! Reductions on the device (`shaders/reduce.wgsl`): the plan of a sweep's reductions,
//! the pipelines, and each chunk's reduced data (counts, ranges, heatmap cells, at most
//! `top` candidate records) as a state of the host's [`Reducers`] ([`ReducersState`]),
//! which the run merges through the same `Reducer::merge` as shard states. The merged
//! result equals what the host reducers make of the same records (a test checks it).

use crate::gpu::bindings;
use crate::gpu::layout::{
    ConstraintDesc, ForwardRecord, MapDesc, ReduceHeader, ReduceTotals, SharedRecord, CELL_WORDS,
    MAX_CONSTRAINTS, MAX_FLAGS, MAX_MAPS, N_COLUMNS, REDUCE_MAX, REDUCE_MEAN, REDUCE_MIN, VALUE_INPUT,
};
use crate::gpu::shader::{prelude, Kernel};
use crate::model::params::Param;
use crate::model::schema::COLUMNS;
use crate::model::status::{FAILED, FLAGS};
use crate::reduce::counts::Counts;
use crate::reduce::heatmap::{Cell, HeatmapState, MEAN_SCALE_BITS};
use crate::reduce::{Reducers, ReducersState};
use crate::sweep::{Reduce, Sweep};
use std::borrow::Cow;

/// Entry points of the reduction passes, in `ReducePipelines` order (the `PASS_*`
/// indices).
pub const REDUCE_ENTRIES: [&str; 6] = [
    "reduce_main",
    "reduce_cells_index",
    "select_begin",
    "select_histogram",
    "select_digit",
    "select_compact",
];
/// Counts, ranges and heatmap cells (whole chunk).
pub const PASS_MAIN: usize = 0;
/// The design index achieving each max/min cell (whole chunk).
pub const PASS_CELLS_INDEX: usize = 1;
/// Start of the top-k selection (one invocation).
pub const PASS_SELECT_BEGIN: usize = 2;
/// One round's histogram (whole chunk).
pub const PASS_SELECT_HISTOGRAM: usize = 3;
/// One round's digit (one invocation).
pub const PASS_SELECT_DIGIT: usize = 4;
/// The selected records into the candidates (whole chunk).
pub const PASS_SELECT_COMPACT: usize = 5;

/// Rounds of the radix select (8 bits of the 64-bit key each).
pub const SELECT_ROUNDS: usize = 8;

/// Order-preserving key of a finite f32 (twin of `order_key` in `shaders/reduce.wgsl`).
pub fn order_key(x: f32) -> u32 {
    let b = if x == 0.0 { 0 } else { x.to_bits() };
    if b & 0x8000_0000 != 0 {
        !b
    } else {
        b | 0x8000_0000
    }
}

/// The f32 of an [`order_key`].
pub fn from_order_key(k: u32) -> f32 {
    f32::from_bits(if k & 0x8000_0000 != 0 { k & 0x7fff_ffff } else { !k })
}

/// The reduction constants of the prelude: flag bits in `FLAGS` order, sizes and codes
/// (the column codes `COL_*` and `N_COLUMNS` are the schema's, in the main prelude).
fn wgsl_constants() -> String {
    let mut s = String::new();
    let bits: Vec<String> = FLAGS.iter().map(|(b, _)| format!("{b}u")).collect();
    for (name, v) in [
        ("RANGE_WORDS", 2 * N_COLUMNS as u32),
        ("N_FLAGS", FLAGS.len() as u32),
        ("MAX_FLAGS", MAX_FLAGS as u32),
        ("MAX_CONSTRAINTS", MAX_CONSTRAINTS as u32),
        ("MAX_MAPS", MAX_MAPS as u32),
        ("STATUS_FAILED", FAILED),
        ("VALUE_INPUT", VALUE_INPUT),
        ("REDUCE_MAX", REDUCE_MAX),
        ("REDUCE_MIN", REDUCE_MIN),
        ("REDUCE_MEAN", REDUCE_MEAN),
        ("CELL_WORDS", CELL_WORDS),
        ("MEAN_SCALE_BITS", MEAN_SCALE_BITS),
    ] {
        s.push_str(&format!("const {name}: u32 = {v}u;\n"));
    }
    s.push_str(&format!("const FLAG_BITS = array<u32, {}>({});\n", FLAGS.len(), bits.join(", ")));
    s
}

/// File name and text of the record accessor of `kernel`'s results.
fn record_snippet(kernel: Kernel) -> (&'static str, &'static str) {
    match kernel {
        Kernel::Hover => ("common/record_hover.wgsl", include_str!("../../shaders/common/record_hover.wgsl")),
        Kernel::Forward => {
            ("common/record_forward.wgsl", include_str!("../../shaders/common/record_forward.wgsl"))
        }
    }
}

/// The full WGSL source of the reductions over `kernel`'s records: prelude, reduction
/// constants, `common/layout`, the record accessor, `reduce.wgsl`.
pub fn compose_reduce(kernel: Kernel) -> String {
    let mut s = prelude();
    s.push_str(&wgsl_constants());
    for (name, text) in [
        ("common/layout.wgsl", include_str!("../../shaders/common/layout.wgsl")),
        record_snippet(kernel),
        ("reduce.wgsl", include_str!("../../shaders/reduce.wgsl")),
    ] {
        s.push_str(&format!("\n// ---- {name} ----\n"));
        s.push_str(text);
    }
    s
}

/// Bytes of one result record of `kernel`.
pub fn record_size(kernel: Kernel) -> u64 {
    match kernel {
        Kernel::Hover => std::mem::size_of::<SharedRecord>() as u64,
        Kernel::Forward => std::mem::size_of::<ForwardRecord>() as u64,
    }
}

/// Bytes of one `Candidate` (local index, key, record).
pub fn candidate_size(kernel: Kernel) -> u64 {
    8 + record_size(kernel)
}

/// The compiled reduction passes of one record kind and their bind group layout
/// (`bindings::reduce_bindings`).
pub(crate) struct ReducePipelines {
    pub(crate) layout: wgpu::BindGroupLayout,
    /// One per [`REDUCE_ENTRIES`].
    pub(crate) passes: Vec<wgpu::ComputePipeline>,
}

impl ReducePipelines {
    /// Compiles the passes over `kernel`'s records, with `WORKGROUP_SIZE` invocations per
    /// workgroup on every adapter (unlike the evaluation kernels, which run one per
    /// workgroup on software adapters: these passes have no divergent loops, and so the
    /// tests on lavapipe run their workgroup-shared code as a GPU does).
    pub(crate) fn new(
        device: &wgpu::Device,
        info: &wgpu::AdapterInfo,
        kernel: Kernel,
    ) -> anyhow::Result<ReducePipelines> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("reduce.wgsl"),
            source: wgpu::ShaderSource::Wgsl(Cow::Owned(compose_reduce(kernel))),
        });
        let layout = bindings::layout(device, "reduce", &bindings::reduce_bindings());
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("reduce"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let passes = REDUCE_ENTRIES
            .iter()
            .map(|entry| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: Some(&pipeline_layout),
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    cache: None,
                })
            })
            .collect();
        if let Some(e) = pollster::block_on(scope.pop()) {
            anyhow::bail!(
                "GPU pipeline creation (reduce.wgsl, {kernel:?} records) failed on {}: {e}",
                info.name
            );
        }
        Ok(ReducePipelines { layout, passes })
    }
}

/// The value code of a column or parameter name (validated when the sweep was parsed).
fn value_code(name: &str) -> u32 {
    if let Some(i) = COLUMNS.iter().position(|c| c.name == name) {
        return i as u32;
    }
    let p = Param::ALL.iter().find(|p| p.key() == name);
    VALUE_INPUT + p.unwrap_or_else(|| panic!("value {name} was validated at parse time")).index() as u32
}

/// The f32 bound whose f32 test equals the f64 test `v <= bound` (`is_max`) or
/// `v >= bound` for every f32 `v`: rounded toward the feasible side's inside.
fn f32_bound(bound: f64, is_max: bool) -> f32 {
    let b = bound as f32;
    match (is_max, f64::from(b).partial_cmp(&bound)) {
        (true, Some(std::cmp::Ordering::Greater)) => b.next_down(),
        (false, Some(std::cmp::Ordering::Less)) => b.next_up(),
        _ => b,
    }
}

/// How a sweep's reductions run on the device.
pub struct DeviceReduction {
    kernel: Kernel,
    header: ReduceHeader,
    /// `Reduce` of each map, in `sweep.output.heatmaps` order.
    reduces: Vec<Reduce>,
    /// Heatmap cells in all.
    cells: u64,
}

impl DeviceReduction {
    /// The device plan of `sweep`'s reductions over `kernel`'s records, or `None` when the
    /// kernel cannot hold them (too many constraints or maps, or more cells than
    /// `max_cells`): the host then reduces.
    pub fn plan(sweep: &Sweep, kernel: Kernel, max_cells: u64) -> Option<DeviceReduction> {
        let out = &sweep.output;
        if out.constraints.len() > MAX_CONSTRAINTS || out.heatmaps.len() > MAX_MAPS {
            return None;
        }
        let mut header: ReduceHeader = bytemuck::Zeroable::zeroed();
        header.top_k = u32::try_from(out.top).ok()?;
        header.maximize = u32::from(out.maximize);
        header.objective = value_code(&out.objective);
        header.n_constraints = out.constraints.len() as u32;
        for (slot, c) in header.constraints.iter_mut().zip(&out.constraints) {
            *slot = ConstraintDesc {
                value: value_code(&c.column),
                is_max: u32::from(c.is_max),
                bound: f32_bound(c.bound, c.is_max),
                pad: 0,
            };
        }
        header.n_maps = out.heatmaps.len() as u32;
        let mut cells = 0u64;
        for (slot, h) in header.maps.iter_mut().zip(&out.heatmaps) {
            let (x_axis, x) = sweep.axis(h.x)?;
            // A map of x alone (a line chart of one curve): its y is the x axis with a
            // stride of 0, so that a design's cell is its x digit.
            let (y_axis, ny, stride) = match h.y {
                Some(y) => {
                    let (y_axis, y) = sweep.axis(y)?;
                    (y_axis, y.values.len(), x.values.len() as u32)
                }
                None => (x_axis, 1, 0),
            };
            *slot = MapDesc {
                value: value_code(&h.value),
                reduce: match h.reduce {
                    Reduce::Max => REDUCE_MAX,
                    Reduce::Min => REDUCE_MIN,
                    Reduce::Mean => REDUCE_MEAN,
                },
                x_axis: x_axis as u32,
                y_axis: y_axis as u32,
                nx: stride,
                cells: u32::try_from(cells * u64::from(CELL_WORDS)).ok()?,
                pad0: 0,
                pad1: 0,
            };
            cells += (x.values.len() * ny) as u64;
        }
        if cells > max_cells {
            return None;
        }
        let reduces = out.heatmaps.iter().map(|h| h.reduce).collect();
        Some(DeviceReduction { kernel, header, reduces, cells })
    }

    /// Bytes of the totals buffer: the fixed part and the cells, at least one (a
    /// runtime-sized array binds at least one element).
    pub fn totals_bytes(&self) -> u64 {
        std::mem::size_of::<ReduceTotals>() as u64 + self.cells.max(1) * u64::from(CELL_WORDS) * 4
    }

    /// Bytes of the candidates buffer (at least one candidate: bindings may not be empty).
    pub fn candidates_bytes(&self) -> u64 {
        u64::from(self.header.top_k.max(1)) * candidate_size(self.kernel)
    }

    /// Designs ranked.
    pub fn top_k(&self) -> u32 {
        self.header.top_k
    }

    /// Whether any map needs the index pass (max or min).
    pub fn has_extremum_maps(&self) -> bool {
        self.reduces.iter().any(|r| *r != Reduce::Mean)
    }

    /// The header of the chunk starting at design `first`, whose whole-chunk passes run
    /// `row_len` invocations per row, with the threshold of the ranking `reducers` hold so
    /// far (the k-th best, once there are k).
    pub fn header(&self, first: u64, row_len: u32, reducers: &Reducers) -> ReduceHeader {
        let mut h = self.header;
        h.row_len = row_len;
        h.first_lo = first as u32;
        h.first_hi = (first >> 32) as u32;
        let ranked = reducers.topk.ranked();
        if h.top_k > 0 && ranked.len() == h.top_k as usize {
            let last = &ranked[ranked.len() - 1];
            let key = order_key(last.objective as f32);
            h.has_threshold = 1;
            h.threshold_key = if h.maximize == 1 { key } else { !key };
            h.threshold_lo = last.index as u32;
            h.threshold_hi = (last.index >> 32) as u32;
        }
        h
    }

    /// One chunk's reduced data (`bytes`: the totals, then the candidates) of the `count`
    /// designs from `first`, as the state the host reducers `reducers` would have made of
    /// those designs: their counts and ranges, each map's cells, and the ranking of the
    /// candidates (no power curves or front: the device does not reduce those). The run
    /// merges it with `Reducer::merge`.
    pub fn chunk_state(
        &self,
        sweep: &Sweep,
        (first, count): (u64, u32),
        bytes: &[u8],
        reducers: &Reducers,
    ) -> ReducersState {
        let fixed = std::mem::size_of::<ReduceTotals>();
        let totals: ReduceTotals = bytemuck::pod_read_unaligned(&bytes[..fixed]);
        let cell_bytes = (self.cells * u64::from(CELL_WORDS) * 4) as usize;
        let words: Vec<u32> = bytes[fixed..fixed + cell_bytes]
            .chunks_exact(4)
            .map(|w| u32::from_le_bytes(w.try_into().expect("4 bytes")))
            .collect();
        let maps = self
            .header
            .maps
            .iter()
            .zip(&self.reduces)
            .zip(&reducers.maps)
            .map(|((map, &reduce), acc)| {
                map_state(&words[map.cells as usize..], acc.cells().len(), reduce, first)
            })
            .collect();
        let written = totals.written.min(self.header.top_k) as usize;
        let size = candidate_size(self.kernel) as usize;
        let candidates = bytes[self.totals_bytes() as usize..].chunks_exact(size).take(written).map(|c| {
            let local = u32::from_le_bytes(c[..4].try_into().expect("4 bytes"));
            let result = match self.kernel {
                Kernel::Hover => bytemuck::pod_read_unaligned::<SharedRecord>(&c[8..]).to_result(),
                Kernel::Forward => bytemuck::pod_read_unaligned::<ForwardRecord>(&c[8..]).to_result(),
            };
            (first + u64::from(local), result)
        });
        ReducersState {
            counts: counts_of(&totals, count),
            topk: reducers.topk.state_of(sweep, candidates),
            maps,
            curves: None,
            pareto: None,
        }
    }
}

/// The state of one map's `cells` cells from the device's words (`CELL_WORDS` a cell,
/// `gpu::layout`; design indices local to the chunk from `first`).
fn map_state(words: &[u32], cells: usize, reduce: Reduce, first: u64) -> HeatmapState {
    let cells = words
        .chunks_exact(CELL_WORDS as usize)
        .take(cells)
        .enumerate()
        .filter(|(_, w)| w[2] != 0)
        .map(|(k, w)| {
            let sum = w[4..8].iter().rev().fold(0u128, |acc, &x| (acc << 32) | u128::from(x)) as i128;
            let value = match reduce {
                Reduce::Max => f64::from(from_order_key(w[0])),
                Reduce::Min => f64::from(from_order_key(!w[0])),
                Reduce::Mean => 0.0,
            };
            (k, Cell { value, sum, index: first + u64::from(!w[1]), count: u64::from(w[2]) })
        })
        .collect();
    HeatmapState { cells }
}

/// The counts and ranges of a chunk of `count` designs from its totals.
fn counts_of(t: &ReduceTotals, count: u32) -> Counts {
    let mut c = Counts {
        total: u64::from(count),
        ok: u64::from(t.ok),
        failed: u64::from(t.failed),
        ..Counts::default()
    };
    for (n, &f) in c.per_flag.iter_mut().zip(&t.flags) {
        *n = u64::from(f);
    }
    for (r, w) in c.ranges.iter_mut().zip(t.ranges.chunks_exact(2)) {
        if w[0] != 0 {
            *r = Some((f64::from(from_order_key(!w[1])), f64::from(from_order_key(w[0]))));
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_keys_keep_the_order_of_finite_floats() {
        let xs = [-3.0e38f32, -1.5, -1e-30, -0.0, 0.0, 1e-40, 1e-30, 2.5, 3.0e38];
        for w in xs.windows(2) {
            let (a, b) = (order_key(w[0]), order_key(w[1]));
            assert!(a <= b, "{} {}", w[0], w[1]);
            assert_eq!(a == b, w[0] == w[1]);
            assert_ne!(a, 0);
            assert_ne!(!a, 0);
        }
        for x in xs {
            assert_eq!(from_order_key(order_key(x)), x);
        }
    }

    #[test]
    fn f32_bounds_test_as_the_f64_bound_does() {
        for bound in [0.1f64, -0.1, 0.12, 1.0, 1e-9, 900.0] {
            for is_max in [true, false] {
                let b = f32_bound(bound, is_max);
                let around =
                    [b.next_down().next_down(), b.next_down(), b, b.next_up(), b.next_up().next_up()];
                for v in around {
                    let f64_ok = if is_max { f64::from(v) <= bound } else { f64::from(v) >= bound };
                    let f32_ok = if is_max { v <= b } else { v >= b };
                    assert_eq!(f64_ok, f32_ok, "bound {bound} is_max {is_max} v {v}");
                }
            }
        }
    }

    #[test]
    fn reduce_kernels_parse_validate_and_write_spirv() {
        for kernel in [Kernel::Hover, Kernel::Forward] {
            crate::gpu::shader::assert_valid_spirv(&compose_reduce(kernel), &format!("reduce ({kernel:?})"));
        }
    }
}
