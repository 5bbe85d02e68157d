//! Helpers shared by the integration tests.
#![allow(dead_code)]

use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::eval::Evaluator;
use rotorsweep::gpu::{AdapterPolicy, GpuContext};
use rotorsweep::model::schema::DesignResult;
use rotorsweep::sweep::{parse::parse_str, Sweep};
use std::path::Path;

/// Parses sweep-file text.
pub fn sweep(text: &str) -> Sweep {
    parse_str(Path::new("test.toml"), text).unwrap_or_else(|e| panic!("{e}"))
}

/// Every design of a sweep on the CPU path, in index order.
pub fn evaluate(s: &Sweep) -> Vec<DesignResult> {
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

/// One random forward-flight design (a one-design sweep) across the parameter space: mu
/// 0..0.5, every inflow model, propulsive trim and given disk angle, thrust targets and
/// fixed collective, climb, small-angle mode, ideal twist, compressibility, and the polar
/// `table` when given; `radial` and `azimuth` bound the disk's stations.
pub fn random_forward_sweep(
    seed: u64,
    table: Option<&Path>,
    radial: std::ops::RangeInclusive<u32>,
    azimuth: std::ops::RangeInclusive<u32>,
) -> Sweep {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let r = &mut rng;
    let radius = r.random_range(3.0..9.0);
    let inflow = ["bemt", "glauert", "uniform"][r.random_range(0..3)];
    let trimmed = r.random_bool(0.7);
    let control = if trimmed {
        format!("thrust_coefficient = {:?}", r.random_range(0.003..0.011))
    } else {
        format!("collective_deg = {:?}", r.random_range(2.0..12.0))
    };
    // Propulsive trim balances a thrust target (fixed collective takes a disk angle).
    let angle = if trimmed && r.random_bool(0.6) {
        format!("flat_plate_area_m2 = {:?}", r.random_range(0.005..0.02) * radius * radius)
    } else {
        format!("disk_angle_deg = {:?}", r.random_range(-10.0..4.0))
    };
    let climb = if r.random_bool(0.8) { 0.0 } else { r.random_range(0.0..5.0) };
    let small_angle = r.random_bool(0.15) && table.is_none();
    let airfoil = match table {
        Some(t) => format!("table = {:?}", t.display().to_string()),
        None => format!(
            "lift_slope = {:?}\nalpha0_deg = {:?}\ncd0 = {:?}\ncl_max = {:?}\nmach_crit = {:?}\ncompressibility = {}",
            r.random_range(5.0..6.5),
            r.random_range(-2.0..0.5),
            r.random_range(0.007..0.014),
            r.random_range(1.1..1.6),
            r.random_range(0.7..0.85),
            r.random_bool(0.5),
        ),
    };
    let text = format!(
        r#"
name = "random forward {seed}"
mode = "forward"
[rotor]
radius_m = {radius:?}
blades = {blades}
root_cutout = {cutout:?}
twist_deg = {twist:?}
twist_kind = "{twist_kind}"
taper = {taper:?}
solidity = {solidity:?}
tip_speed_mps = {tip_speed:?}
lock_number = {lock:?}
[airfoil]
{airfoil}
[operating]
altitude_m = {altitude:?}
{control}
advance_ratio = {mu:?}
{angle}
climb_speed_mps = {climb:?}
inflow = "{inflow}"
tip_loss = "{tip_loss}"
[numerics]
radial_stations = {radial}
azimuth_stations = {azimuth}
small_angle = {small_angle}
"#,
        blades = r.random_range(2..=5u32),
        cutout = r.random_range(0.05..0.25),
        twist = r.random_range(-20.0..0.0),
        twist_kind = if r.random_bool(0.2) { "ideal" } else { "linear" },
        taper = r.random_range(0.5..1.0),
        solidity = r.random_range(0.05..0.12),
        tip_speed = r.random_range(180.0..230.0),
        lock = r.random_range(4.0..10.0),
        altitude = r.random_range(0.0..3000.0),
        mu = r.random_range(0.0..0.5),
        tip_loss = if r.random_bool(0.7) { "prandtl" } else { "none" },
        radial = r.random_range(radial),
        azimuth = r.random_range(azimuth),
    );
    parse_str(Path::new(&format!("random-forward-{seed}.toml")), &text)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
}
