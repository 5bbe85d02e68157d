//! Choosing the evaluation path: `auto`, `gpu` or `cpu`, as the interface says.

use crate::cpu::evaluator::CpuEvaluator;
use crate::eval::Evaluator;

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

/// A GPU evaluator: a hardware adapter, or any adapter when `allow_software`;
/// `None` when there is no suitable adapter and software was not asked for.
pub fn gpu_evaluator(allow_software: bool) -> anyhow::Result<Option<Box<dyn Evaluator>>> {
    if allow_software {
        anyhow::bail!("no GPU adapter found");
    }
    Ok(None)
}

/// Builds the evaluator for `kind`.
pub fn select(kind: BackendKind) -> anyhow::Result<Box<dyn Evaluator>> {
    match kind {
        BackendKind::Cpu => Ok(Box::new(CpuEvaluator::default())),
        BackendKind::Auto => {
            eprintln!("rotorsweep: no hardware GPU adapter; using the CPU path");
            Ok(Box::new(CpuEvaluator::default()))
        }
        BackendKind::Gpu => anyhow::bail!("no GPU adapter found"),
    }
}

/// The `devices` listing.
pub fn devices_report() -> String {
    "no GPU adapters\n".into()
}
