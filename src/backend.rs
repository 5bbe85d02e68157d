//! Choosing the evaluation path: `auto`, `gpu` or `cpu`, as the interface says.

use crate::cpu::evaluator::CpuEvaluator;
use crate::eval::Evaluator;
use crate::gpu::{AdapterPolicy, GpuContext, GpuEvaluator};

/// The `--backend` choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendKind {
    /// A hardware GPU when there is one, else the CPU path (with a notice).
    Auto,
    /// Any GPU adapter (a software one with a notice); an error when there is none.
    Gpu,
    /// The CPU reference path; never touches wgpu.
    Cpu,
}

/// Prints a notice about the path chosen on stderr, unless `quiet`.
fn notice(quiet: bool, text: &str) {
    if !quiet {
        eprintln!("rotorsweep: {text}");
    }
}

/// A GPU evaluator: a hardware adapter, or any adapter when `allow_software` (with a
/// notice on stderr for a software one, unless `quiet`). `None` when `allow_software` is
/// false and there is no hardware adapter; an error when `allow_software` and there is no
/// adapter at all.
pub fn gpu_evaluator(allow_software: bool, quiet: bool) -> anyhow::Result<Option<Box<dyn Evaluator>>> {
    let policy = if allow_software { AdapterPolicy::Gpu } else { AdapterPolicy::Auto };
    match GpuContext::new(policy)? {
        Some(ctx) => {
            if ctx.is_software() {
                notice(
                    quiet,
                    &format!(
                        "notice: GPU adapter \"{}\" is a software (CPU) adapter: correct results, not GPU speed",
                        ctx.adapter_info().name
                    ),
                );
            }
            Ok(Some(Box::new(GpuEvaluator::new(ctx))))
        }
        None if allow_software => anyhow::bail!(
            "--backend gpu: no wgpu adapter found (install a Vulkan driver, e.g. mesa-vulkan-drivers, or use --backend cpu)"
        ),
        None => Ok(None),
    }
}

/// Builds the evaluator for `kind`; `quiet`: no notice on stderr about the path chosen.
pub fn select(kind: BackendKind, quiet: bool) -> anyhow::Result<Box<dyn Evaluator>> {
    match kind {
        BackendKind::Cpu => Ok(Box::new(CpuEvaluator::default())),
        BackendKind::Gpu => Ok(gpu_evaluator(true, quiet)?.expect("an adapter or an error")),
        BackendKind::Auto => match gpu_evaluator(false, quiet) {
            Ok(Some(e)) => Ok(e),
            Ok(None) => {
                notice(
                    quiet,
                    "no hardware GPU adapter (only software or none): using the CPU path; --backend gpu forces a software adapter",
                );
                Ok(Box::new(CpuEvaluator::default()))
            }
            Err(e) => {
                notice(quiet, &format!("GPU unavailable ({e:#}): using the CPU path"));
                Ok(Box::new(CpuEvaluator::default()))
            }
        },
    }
}

/// The `devices` listing.
pub fn devices_report() -> String {
    crate::gpu::devices_report()
}
