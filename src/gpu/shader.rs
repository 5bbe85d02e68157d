//! Composition of the WGSL kernels: generated prelude, shared snippets, kernel.
//!
//! The final source of a kernel is the fixed concatenation
//! `prelude + common/layout + common/polar + common/inflow + common/blade + common/design + common/brent + common/element + common/annulus + section +
//! kernel`, where `section` is `common/section_parametric` or `common/section_table`
//! ([`PolarSource`]: each pipeline compiles one polar only). WGSL resolves module-scope
//! names in any order, so the order only keeps the text readable. The prelude is generated from Rust, the one source of truth for indices
//! and bits: `Param::wgsl_constants` (`P_*`, `N_PARAMS`), `status::wgsl_constants`
//! (`STATUS_*`) and `gpu::layout::wgsl_constants` (`OPT_*`, `CONTROL_*`, `INFLOW_*`,
//! `MAX_AXES`, `MAX_STATIONS`, `WORKGROUP_SIZE`). See `shaders/README.md`.

use crate::gpu::{bindings, constants, layout};
use crate::model::mode::Mode;
use crate::model::schema;
use crate::model::{params::Param, status};

/// The shared snippets, in concatenation order, with their file names.
pub const COMMON: &[(&str, &str)] = &[
    ("common/layout.wgsl", include_str!("../../shaders/common/layout.wgsl")),
    ("common/polar.wgsl", include_str!("../../shaders/common/polar.wgsl")),
    ("common/inflow.wgsl", include_str!("../../shaders/common/inflow.wgsl")),
    ("common/blade.wgsl", include_str!("../../shaders/common/blade.wgsl")),
    ("common/design.wgsl", include_str!("../../shaders/common/design.wgsl")),
    ("common/brent.wgsl", include_str!("../../shaders/common/brent.wgsl")),
    ("common/element.wgsl", include_str!("../../shaders/common/element.wgsl")),
    ("common/annulus.wgsl", include_str!("../../shaders/common/annulus.wgsl")),
    ("common/newton.wgsl", include_str!("../../shaders/common/newton.wgsl")),
];

/// Which section polar a kernel is composed with (`section_polar` in WGSL).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolarSource {
    /// The parametric polar (`common/section_parametric.wgsl`).
    Parametric,
    /// A tabulated polar in a storage buffer (`bindings::POLAR_TABLE`,
    /// `common/section_table.wgsl`).
    Table,
}

impl PolarSource {
    /// File name and text of the snippet that defines `section_polar`.
    pub fn snippet(self) -> (&'static str, &'static str) {
        match self {
            PolarSource::Parametric => (
                "common/section_parametric.wgsl",
                include_str!("../../shaders/common/section_parametric.wgsl"),
            ),
            PolarSource::Table => {
                ("common/section_table.wgsl", include_str!("../../shaders/common/section_table.wgsl"))
            }
        }
    }
}

/// Which kernel a pipeline runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Axial flight (`hover.wgsl`, [`HOVER_ENTRY`]).
    Hover,
    /// Forward flight (`forward.wgsl`, [`FORWARD_ENTRY`]).
    Forward,
}

impl Kernel {
    /// The kernel that evaluates the designs of `mode` in one pass (`None` for mission
    /// mode, which composes the hover and forward kernels: `GpuEvaluator::evaluate_mission`).
    pub fn of(mode: &Mode) -> Option<Kernel> {
        match mode {
            Mode::Hover => Some(Kernel::Hover),
            Mode::Forward(_) => Some(Kernel::Forward),
            Mode::Mission(_) => None,
        }
    }

    /// File names and texts of the kernel's parts, in concatenation order.
    pub fn source(self) -> &'static [(&'static str, &'static str)] {
        KERNELS[self as usize]
    }

    /// Entry point of the kernel.
    pub fn entry(self) -> &'static str {
        match self {
            Kernel::Hover => HOVER_ENTRY,
            Kernel::Forward => FORWARD_ENTRY,
        }
    }
}

/// Every kernel: the file names and texts of its parts (indexed by [`Kernel`]). The forward
/// kernel is one file per CPU module of `src/cpu/forward/`.
pub const KERNELS: &[&[(&str, &str)]] = &[
    &[("hover.wgsl", include_str!("../../shaders/hover.wgsl"))],
    &[
        ("forward/inflow.wgsl", include_str!("../../shaders/forward/inflow.wgsl")),
        ("forward/disk.wgsl", include_str!("../../shaders/forward/disk.wgsl")),
        ("forward/trim.wgsl", include_str!("../../shaders/forward/trim.wgsl")),
        ("forward/main.wgsl", include_str!("../../shaders/forward/main.wgsl")),
    ],
];

/// Entry point of the hover kernel.
pub const HOVER_ENTRY: &str = "hover_main";
/// Entry point of the forward-flight kernel.
pub const FORWARD_ENTRY: &str = "forward_main";

/// The generated prelude.
pub fn prelude() -> String {
    let mut s = String::from("// Generated from Rust by rotorsweep::gpu::shader::prelude; do not edit.\n");
    s.push_str(&Param::wgsl_constants());
    s.push_str(&status::wgsl_constants());
    s.push_str(&layout::wgsl_constants());
    s.push_str(&bindings::wgsl_constants());
    s.push_str(&constants::wgsl_constants());
    s.push_str(&schema::wgsl_records());
    s
}

/// The full WGSL source of a kernel (the parts of one of [`KERNELS`]) with the section
/// polar of `polar`.
pub fn compose(kernel: &[(&str, &str)], polar: PolarSource) -> String {
    let mut s = prelude();
    for (name, text) in COMMON.iter().chain([polar.snippet()].iter()).chain(kernel) {
        s.push_str(&format!("\n// ---- {name} ----\n"));
        s.push_str(text);
    }
    s
}

/// Parses and validates composed WGSL with naga and writes it to SPIR-V (what the
/// Vulkan backend does), panicking with `what` and the error: naga's SPIR-V writer has
/// rejected (by a panic) WGSL that the validator accepts.
#[cfg(test)]
pub(crate) fn assert_valid_spirv(src: &str, what: &str) {
    let module =
        naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{what}: {}", e.emit_to_string(src)));
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{what}: {}", e.emit_to_string(src)));
    let (module, info) = naga::back::pipeline_constants::process_overrides(
        &module,
        &info,
        None,
        &naga::back::PipelineConstants::default(),
    )
    .unwrap_or_else(|e| panic!("{what}: overrides: {e}"));
    naga::back::spv::write_vec(&module, &info, &naga::back::spv::Options::default(), None)
        .unwrap_or_else(|e| panic!("{what}: SPIR-V: {e}"));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kernel_parses_validates_and_writes_spirv() {
        for (parts, polar) in
            KERNELS.iter().flat_map(|k| [PolarSource::Parametric, PolarSource::Table].map(|p| (k, p)))
        {
            assert_valid_spirv(&compose(parts, polar), &format!("{} ({polar:?})", parts[0].0));
        }
    }
}
