//! Helpers shared by the integration tests.
#![allow(dead_code)]

use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::eval::Evaluator;
use rotorsweep::gpu::{AdapterPolicy, GpuContext};
use rotorsweep::model::result::HoverResult;
use rotorsweep::sweep::{parse::parse_str, Sweep};
use std::path::Path;

/// Parses sweep-file text.
pub fn sweep(text: &str) -> Sweep {
    parse_str(Path::new("test.toml"), text).unwrap_or_else(|e| panic!("{e}"))
}

/// Every design of a sweep on the CPU path, in index order.
pub fn evaluate(s: &Sweep) -> Vec<HoverResult> {
    let mut all = Vec::new();
    CpuEvaluator::default()
        .evaluate(s, 0..s.len(), &mut |_, chunk| {
            all.extend_from_slice(chunk);
            Ok(())
        })
        .unwrap();
    all
}

/// Relative difference |a - b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A GPU context on any adapter (software ones included: lavapipe in CI), or `None` after
/// a loud notice that `what` was skipped; with `ROTORSWEEP_REQUIRE_GPU=1` a missing
/// adapter fails the test instead.
pub fn gpu_context(what: &str) -> Option<GpuContext> {
    let ctx = GpuContext::new(AdapterPolicy::Gpu).expect("GPU context");
    if ctx.is_none() {
        if std::env::var("ROTORSWEEP_REQUIRE_GPU").as_deref() == Ok("1") {
            panic!("ROTORSWEEP_REQUIRE_GPU=1 but no wgpu adapter was found");
        }
        eprintln!("\n*** {what} SKIPPED: no wgpu adapter ***\n");
    }
    ctx
}
