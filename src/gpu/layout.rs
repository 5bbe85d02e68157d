//! Buffer elements shared with the WGSL kernels, and the option constants of the
//! generated prelude: the one source of truth for both sides.
//!
//! Every `#[repr(C)]` struct here has a WGSL twin of the same name and members; the unit
//! tests parse the composed shader with naga and assert that sizes and member offsets
//! agree, so the two cannot drift apart silently.

use crate::cpu::rotor::MAX_STATIONS;
use crate::model::mode::Mode;
use crate::model::options::{AtmosphereSource, Control, ForwardInflow, Options, TwistKind};
use crate::model::params::{Param, N_PARAMS};
use bytemuck::{Pod, Zeroable};

/// Largest number of axes of a sweep the kernels decode (each parameter is at most one axis).
pub const MAX_AXES: usize = 32;
const _: () = assert!(N_PARAMS <= MAX_AXES);

pub use crate::gpu::constants::MAX_FORWARD_STATIONS;

/// Default invocations per workgroup of every kernel (`@workgroup_size(WORKGROUP_SIZE)`,
/// a pipeline-overridable constant; see [`crate::gpu::context::workgroup_size`]).
pub const WORKGROUP_SIZE: u32 = 64;

/// Option bit: ideal twist (`theta = theta_tip / r`) instead of linear.
pub const OPT_IDEAL_TWIST: u32 = 1;
/// Option bit: Prandtl tip loss.
pub const OPT_TIP_LOSS: u32 = 2;
/// Option bit: Prandtl hub loss.
pub const OPT_HUB_LOSS: u32 = 4;
/// Option bit: swirl (tangential induction).
pub const OPT_SWIRL: u32 = 8;
/// Option bit: Prandtl-Glauert lift slope and drag rise.
pub const OPT_COMPRESSIBILITY: u32 = 16;
/// Option bit: textbook small-angle BEMT.
pub const OPT_SMALL_ANGLE: u32 = 32;
/// Option bit: explicit `density_kgm3` / `sound_speed_mps` instead of the ISA atmosphere.
pub const OPT_EXPLICIT_ATMOSPHERE: u32 = 64;
/// Option bit: forward flight with propulsive trim (`flat_plate_area_m2`).
pub const OPT_PROPULSIVE: u32 = 128;

/// `ChunkHeader::inflow` of `inflow = "bemt"` (and of hover sweeps).
pub const INFLOW_BEMT: u32 = 0;
/// `ChunkHeader::inflow` of `inflow = "glauert"`.
pub const INFLOW_GLAUERT: u32 = 1;
/// `ChunkHeader::inflow` of `inflow = "uniform"`.
pub const INFLOW_UNIFORM: u32 = 2;

/// Control: fixed `collective_deg`, no trim.
pub const CONTROL_FIXED_COLLECTIVE: u32 = 0;
/// Control: trim to `thrust_coefficient`.
pub const CONTROL_TRIM_THRUST_COEFFICIENT: u32 = 1;
/// Control: trim to `weight_n`.
pub const CONTROL_TRIM_WEIGHT_N: u32 = 2;
/// Control: trim to `disk_loading_nm2`.
pub const CONTROL_TRIM_DISK_LOADING_NM2: u32 = 3;

/// Every generated `u32` constant with its WGSL name, in prelude order.
const U32_CONSTANTS: &[(&str, u32)] = &[
    ("MAX_AXES", MAX_AXES as u32),
    ("MAX_STATIONS", MAX_STATIONS as u32),
    ("OPT_IDEAL_TWIST", OPT_IDEAL_TWIST),
    ("OPT_TIP_LOSS", OPT_TIP_LOSS),
    ("OPT_HUB_LOSS", OPT_HUB_LOSS),
    ("OPT_SWIRL", OPT_SWIRL),
    ("OPT_COMPRESSIBILITY", OPT_COMPRESSIBILITY),
    ("OPT_SMALL_ANGLE", OPT_SMALL_ANGLE),
    ("OPT_EXPLICIT_ATMOSPHERE", OPT_EXPLICIT_ATMOSPHERE),
    ("OPT_PROPULSIVE", OPT_PROPULSIVE),
    ("INFLOW_BEMT", INFLOW_BEMT),
    ("INFLOW_GLAUERT", INFLOW_GLAUERT),
    ("INFLOW_UNIFORM", INFLOW_UNIFORM),
    ("CONTROL_FIXED_COLLECTIVE", CONTROL_FIXED_COLLECTIVE),
    ("CONTROL_TRIM_THRUST_COEFFICIENT", CONTROL_TRIM_THRUST_COEFFICIENT),
    ("CONTROL_TRIM_WEIGHT_N", CONTROL_TRIM_WEIGHT_N),
    ("CONTROL_TRIM_DISK_LOADING_NM2", CONTROL_TRIM_DISK_LOADING_NM2),
];

/// WGSL declarations of the constants above and of the overridable `WORKGROUP_SIZE`
/// (part of the generated prelude).
pub fn wgsl_constants() -> String {
    let mut s: String =
        U32_CONSTANTS.iter().map(|(name, v)| format!("const {name}: u32 = {v}u;\n")).collect();
    s.push_str(&format!("override WORKGROUP_SIZE: u32 = {WORKGROUP_SIZE}u;\n"));
    s
}

/// The option bits of a sweep's options in `mode` (forward flight's settings of the
/// forward kernel).
pub fn option_flags(o: &Options, mode: &Mode) -> u32 {
    let mut flags = 0;
    for (on, bit) in [
        (o.twist_kind == TwistKind::Ideal, OPT_IDEAL_TWIST),
        (o.tip_loss, OPT_TIP_LOSS),
        (o.hub_loss, OPT_HUB_LOSS),
        (o.swirl, OPT_SWIRL),
        (o.compressibility, OPT_COMPRESSIBILITY),
        (o.small_angle, OPT_SMALL_ANGLE),
        (o.atmosphere == AtmosphereSource::Explicit, OPT_EXPLICIT_ATMOSPHERE),
        (matches!(mode, Mode::Forward(f) if f.propulsive), OPT_PROPULSIVE),
    ] {
        if on {
            flags |= bit;
        }
    }
    flags
}

/// The `CONTROL_*` code of a sweep's control.
pub fn control_code(c: Control) -> u32 {
    match c {
        Control::FixedCollective => CONTROL_FIXED_COLLECTIVE,
        Control::Trim(Param::ThrustCoefficient) => CONTROL_TRIM_THRUST_COEFFICIENT,
        Control::Trim(Param::WeightN) => CONTROL_TRIM_WEIGHT_N,
        // As in `Design::new`: every other trim parameter is the disk loading.
        Control::Trim(_) => CONTROL_TRIM_DISK_LOADING_NM2,
    }
}

/// The `INFLOW_*` code of an inflow model.
pub fn inflow_code(i: ForwardInflow) -> u32 {
    match i {
        ForwardInflow::Bemt => INFLOW_BEMT,
        ForwardInflow::Glauert => INFLOW_GLAUERT,
        ForwardInflow::Uniform => INFLOW_UNIFORM,
    }
}

/// Per-dispatch header. WGSL twin: `struct ChunkHeader` in `shaders/common/layout.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ChunkHeader {
    /// Designs in this chunk.
    pub count: u32,
    /// Invocations per row of the dispatch grid (`workgroups_x * WORKGROUP_SIZE`).
    pub row_len: u32,
    /// Number of axes.
    pub n_axes: u32,
    /// `OPT_*` bits.
    pub flags: u32,
    /// `CONTROL_*` code.
    pub control: u32,
    /// Radial stations per blade.
    pub radial_stations: u32,
    /// Azimuth stations (forward flight; 0 in hover).
    pub azimuth_stations: u32,
    /// `INFLOW_*` code (forward flight; `INFLOW_BEMT` in hover).
    pub inflow: u32,
    /// Mixed-radix digits of the chunk's first design (`Sweep::digits`), per axis.
    pub base_digits: [u32; MAX_AXES],
}

/// Counts at the head of the tabulated-polar buffer. WGSL twin: `struct TableHeader` in
/// `shaders/common/section_table.wgsl`; the values follow it (see `gpu::table`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct TableHeader {
    /// Angles of attack per Mach row.
    pub n_alpha: u32,
    /// Mach rows.
    pub n_mach: u32,
    /// Bins of the angle lookup over -pi..pi.
    pub n_bins: u32,
    /// `n_bins / (2 pi)` [1/rad].
    pub bin_scale: f32,
    /// Re rows (1: the table does not interpolate in Re).
    pub n_re: u32,
    /// 1: the drag is scaled by `(re_ref / Re)^re_exponent` (`[airfoil] re_scaling`).
    pub re_scaled: u32,
    /// `ln re_ref` of the drag scaling (0 without one).
    pub ln_re_ref: f32,
    /// Exponent of the drag scaling (0 without one).
    pub re_exponent: f32,
    /// Airfoils (1: one polar), outermost in the layout of the values.
    pub n_foils: u32,
}

/// One axis. WGSL twin: `struct AxisDesc` in `shaders/common/layout.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct AxisDesc {
    /// `Param` index the axis sets.
    pub param: u32,
    /// Number of values.
    pub len: u32,
    /// Offset of the first value in the axis-values buffer.
    pub offset: u32,
}

pub use crate::model::schema::{ForwardRecord, SharedRecord};

/// Most constraints a device reduction takes (more: the host reduces).
pub const MAX_CONSTRAINTS: usize = 8;
/// Most heatmaps a device reduction takes (more: the host reduces).
pub const MAX_MAPS: usize = 8;
/// Status-flag counters of [`ReduceTotals`] (at least `status::FLAGS.len()`).
pub const MAX_FLAGS: usize = 8;
const _: () = assert!(crate::model::status::FLAGS.len() <= MAX_FLAGS);
/// Output columns the reductions know (`schema::COLUMNS`), each with a `COL_*` code (the
/// mission columns are always empty on the device: mission designs are combined on the host).
pub const N_COLUMNS: usize = crate::model::schema::COLUMNS.len();
/// Value code of an input parameter: `VALUE_INPUT + Param::index()` (a column's is its
/// position in `schema::COLUMNS`).
pub const VALUE_INPUT: u32 = 0x1_0000;
/// `MapDesc::reduce` of `reduce = "max"`.
pub const REDUCE_MAX: u32 = 0;
/// `MapDesc::reduce` of `reduce = "min"`.
pub const REDUCE_MIN: u32 = 1;
/// `MapDesc::reduce` of `reduce = "mean"`.
pub const REDUCE_MEAN: u32 = 2;
/// Words of one heatmap cell in `ReduceTotals::cells`: best value key, complement of the
/// design's local index, count, unused, then the 128-bit mean sum (least significant first).
pub const CELL_WORDS: u32 = 8;

/// One constraint of a device reduction. WGSL twin: `struct ConstraintDesc` in
/// `shaders/reduce.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ConstraintDesc {
    /// Value code (`VALUE_INPUT` + parameter, or column).
    pub value: u32,
    /// 1: the value must not exceed `bound`; 0: not fall below it.
    pub is_max: u32,
    /// The bound, rounded toward the feasible side so that the f32 test equals the f64 one.
    pub bound: f32,
    /// Unused (16-byte uniform array stride).
    pub pad: u32,
}

/// One heatmap of a device reduction. WGSL twin: `struct MapDesc` in `shaders/reduce.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct MapDesc {
    /// Value code.
    pub value: u32,
    /// `REDUCE_*`.
    pub reduce: u32,
    /// Position of the x axis among the sweep's axes.
    pub x_axis: u32,
    /// Position of the y axis.
    pub y_axis: u32,
    /// Cells per y value: the number of x values (0 for a map of x alone, whose
    /// `y_axis` is its x axis).
    pub nx: u32,
    /// Word offset of the map's first cell in `ReduceTotals::cells`.
    pub cells: u32,
    /// Unused.
    pub pad0: u32,
    /// Unused.
    pub pad1: u32,
}

/// Per-chunk settings of the reductions (a uniform buffer). WGSL twin: `struct
/// ReduceHeader` in `shaders/reduce.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ReduceHeader {
    /// Global index of the chunk's first design, low word.
    pub first_lo: u32,
    /// High word.
    pub first_hi: u32,
    /// Designs ranked (`output.top`).
    pub top_k: u32,
    /// 1: maximise the objective.
    pub maximize: u32,
    /// Value code of the objective.
    pub objective: u32,
    /// 1: only designs ranking before the threshold design are eligible.
    pub has_threshold: u32,
    /// Objective key of the threshold design (the k-th best so far).
    pub threshold_key: u32,
    /// Its global index, low word.
    pub threshold_lo: u32,
    /// High word.
    pub threshold_hi: u32,
    /// Constraints in use.
    pub n_constraints: u32,
    /// Heatmaps in use.
    pub n_maps: u32,
    /// Invocations per row of the whole-chunk passes' dispatch grid.
    pub row_len: u32,
    /// The constraints.
    pub constraints: [ConstraintDesc; MAX_CONSTRAINTS],
    /// The heatmaps.
    pub maps: [MapDesc; MAX_MAPS],
}

/// What the reductions of one chunk leave on the device, before the heatmap cells (a
/// runtime-sized array of `u32` after it). WGSL twin: `struct ReduceTotals` in
/// `shaders/reduce.wgsl`; the buffer is cleared before every chunk.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ReduceTotals {
    /// Designs eligible for the top-k (feasible, before the threshold).
    pub eligible: u32,
    /// Candidates written (at most `top_k`).
    pub written: u32,
    /// Designs with status 0.
    pub ok: u32,
    /// Designs with a failure flag.
    pub failed: u32,
    /// Radix-select state: rounds done.
    pub round: u32,
    /// Radix-select state: 1 once the selection is known.
    pub done: u32,
    /// Radix-select state: designs still to take within the prefix.
    pub need: u32,
    /// Radix-select state: key prefix, high word.
    pub prefix_hi: u32,
    /// Radix-select state: key prefix, low word.
    pub prefix_lo: u32,
    /// Complement of the lowest local index whose record the driver cut short
    /// (`RECORD_LOOPS_CUT`); 0: none.
    pub loops_cut: u32,
    /// Unused.
    pub pad1: u32,
    /// Unused.
    pub pad2: u32,
    /// Designs per flag, in `status::FLAGS` order.
    pub flags: [u32; MAX_FLAGS],
    /// Radix-select histogram.
    pub hist: [u32; 256],
    /// Per column: the largest value's key, then the complement of the smallest's.
    pub ranges: [u32; 2 * N_COLUMNS],
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::shader::{compose, PolarSource, KERNELS};
    use std::mem::{offset_of, size_of};

    /// Size and `(member, offset)` list of the WGSL struct `name` in `module`.
    fn wgsl_struct(module: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
        for (_, ty) in module.types.iter() {
            if ty.name.as_deref() == Some(name) {
                if let naga::TypeInner::Struct { members, span } = &ty.inner {
                    let m = members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect();
                    return (*span, m);
                }
            }
        }
        panic!("struct {name} not found in the composed WGSL");
    }

    macro_rules! assert_layout {
        ($module:expr, $ty:ident { $($field:ident),* $(,)? }) => {{
            let (span, members) = wgsl_struct($module, stringify!($ty));
            assert_eq!(span as usize, size_of::<$ty>(), "size of {}", stringify!($ty));
            let rust: Vec<(String, u32)> =
                vec![$((stringify!($field).to_string(), offset_of!($ty, $field) as u32)),*];
            assert_eq!(members, rust, "members and offsets of {}", stringify!($ty));
        }};
    }

    #[test]
    fn wgsl_structs_match_rust_layout() {
        let src = compose(KERNELS[0], PolarSource::Table);
        let module = naga::front::wgsl::parse_str(&src).expect("composed WGSL parses");
        assert_layout!(
            &module,
            TableHeader {
                n_alpha,
                n_mach,
                n_bins,
                bin_scale,
                n_re,
                re_scaled,
                ln_re_ref,
                re_exponent,
                n_foils
            }
        );
        assert_layout!(
            &module,
            ChunkHeader {
                count,
                row_len,
                n_axes,
                flags,
                control,
                radial_stations,
                azimuth_stations,
                inflow,
                base_digits
            }
        );
        assert_layout!(&module, AxisDesc { param, len, offset });
        assert_layout!(&module, SharedRecord { values, status, present });
        let src = crate::gpu::reduce::compose_reduce(crate::gpu::shader::Kernel::Forward);
        let module = naga::front::wgsl::parse_str(&src).expect("composed reduce WGSL parses");
        assert_layout!(&module, ConstraintDesc { value, is_max, bound, pad });
        assert_layout!(&module, MapDesc { value, reduce, x_axis, y_axis, nx, cells, pad0, pad1 });
        assert_layout!(
            &module,
            ReduceHeader {
                first_lo,
                first_hi,
                top_k,
                maximize,
                objective,
                has_threshold,
                threshold_key,
                threshold_lo,
                threshold_hi,
                n_constraints,
                n_maps,
                row_len,
                constraints,
                maps
            }
        );
        // The cells follow the fixed part as a runtime-sized array.
        let (_, members) = wgsl_struct(&module, "ReduceTotals");
        let rust = [
            ("eligible", offset_of!(ReduceTotals, eligible)),
            ("written", offset_of!(ReduceTotals, written)),
            ("ok", offset_of!(ReduceTotals, ok)),
            ("failed", offset_of!(ReduceTotals, failed)),
            ("round", offset_of!(ReduceTotals, round)),
            ("done", offset_of!(ReduceTotals, done)),
            ("need", offset_of!(ReduceTotals, need)),
            ("prefix_hi", offset_of!(ReduceTotals, prefix_hi)),
            ("prefix_lo", offset_of!(ReduceTotals, prefix_lo)),
            ("loops_cut", offset_of!(ReduceTotals, loops_cut)),
            ("pad1", offset_of!(ReduceTotals, pad1)),
            ("pad2", offset_of!(ReduceTotals, pad2)),
            ("flags", offset_of!(ReduceTotals, flags)),
            ("hist", offset_of!(ReduceTotals, hist)),
            ("ranges", offset_of!(ReduceTotals, ranges)),
            ("cells", size_of::<ReduceTotals>()),
        ];
        let rust: Vec<(String, u32)> = rust.iter().map(|(n, o)| (n.to_string(), *o as u32)).collect();
        assert_eq!(members, rust, "members and offsets of ReduceTotals");
        let (span, _) = wgsl_struct(&module, "Candidate");
        assert_eq!(span as usize, 8 + size_of::<ForwardRecord>(), "size of Candidate");
        let src = compose(KERNELS[1], PolarSource::Table);
        let module = naga::front::wgsl::parse_str(&src).expect("composed forward WGSL parses");
        assert_layout!(&module, ForwardRecord { head, values, present, flags });
    }
}
