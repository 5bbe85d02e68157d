//! Forward flight on the GPU path (`shaders/forward.wgsl`) against the CPU reference
//! (`cpu::forward`): seeded random designs and the shipped forward sweeps, design by
//! design.
//!
//! Adapter policy as in `tests/gpu_vs_cpu.rs` (lavapipe in CI; skipped loudly without an
//! adapter unless `ROTORSWEEP_REQUIRE_GPU=1`). Run in release mode.
//!
//! llvmpipe (lavapipe) caps an invocation at 65535 loop iterations in all; the kernel
//! detects the cut and the GPU path refuses such designs with an error. The designs here
//! use small discretizations (4-8 radial by 8-12 azimuth stations; the shipped sweeps
//! reduced to 8 x 12 on software adapters) so that most fit; each design is evaluated
//! alone, a refused one is counted, and at least `MIN_COMPARED_FRACTION` must compare.
//!
//! Status rule: identical bits, except `stalled` where the CPU's stalled share of the
//! dynamic pressure lies within `STALL_FLAG_EPS` of the flag's threshold (f32 sums).
//! Value rule, on designs with identical status and no failure bit: CP within `CP_REL`
//! relative (of max(|CPU|, `CP_FLOOR`)), CT within `CT_REL` (floor 1e-4), theta_75,
//! theta_1c, theta_1s and the disk angle within `CONTROL_DEG`.

mod common;
use common::gpu_context;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::cpu::forward::STALL_FLAG_FRACTION;
use rotorsweep::eval::Evaluator;
use rotorsweep::gpu::GpuEvaluator;
use rotorsweep::model::options::Mode;
use rotorsweep::model::result::HoverResult;
use rotorsweep::model::status::{status_text, FAILED, STALLED};
use rotorsweep::sweep::parse::parse_str;
use rotorsweep::sweep::Sweep;
use std::path::Path;

const CP_REL: f64 = 2e-3;
const CP_FLOOR: f64 = 1e-5;
const CT_REL: f64 = 1e-3;
const CONTROL_DEG: f64 = 0.02;
const STALL_FLAG_EPS: f64 = 2e-3;
const MAX_EXCEPTION_FRACTION: f64 = 0.05;
const MIN_COMPARED_FRACTION: f64 = 0.8;

/// The results of design `i`, or the error.
fn one(ev: &mut dyn Evaluator, sweep: &Sweep, i: u64) -> anyhow::Result<HoverResult> {
    let mut out = Vec::new();
    ev.evaluate(sweep, i..i + 1, &mut |_, chunk| {
        out.extend_from_slice(chunk);
        Ok(())
    })?;
    Ok(out[0])
}

fn rel(g: f64, c: f64, floor: f64) -> f64 {
    (g - c).abs() / c.abs().max(floor)
}

/// Comparison tallies with the worst design of each measure.
#[derive(Default)]
struct Report {
    compared: usize,
    refused: usize,
    failed: usize,
    exceptions: Vec<String>,
    mismatches: Vec<String>,
    worst: Vec<(&'static str, f64, String)>,
}

impl Report {
    fn note(&mut self, what: &'static str, v: f64, at: &str) {
        match self.worst.iter_mut().find(|w| w.0 == what) {
            Some(w) if v > w.1 => *w = (what, v, at.to_string()),
            Some(_) => {}
            None => self.worst.push((what, v, at.to_string())),
        }
    }

    fn compare(&mut self, label: &str, c: &HoverResult, g: &HoverResult) {
        self.compared += 1;
        let (cf, gf) = (c.forward.expect("forward"), g.forward.expect("forward"));
        let both = format!(
            "{label}: status {} / {}, CP {:.6e} / {:.6e}, CT {:.6e} / {:.6e}, theta_75 {:.4} / {:.4}, \
             theta_1c {:.4} / {:.4}, theta_1s {:.4} / {:.4}, alpha {:.4} / {:.4} deg (CPU / GPU), \
             trim iterations {} / {}",
            status_text(c.status),
            status_text(g.status),
            c.cp,
            g.cp,
            c.ct,
            g.ct,
            c.collective_deg,
            g.collective_deg,
            cf.theta_1c_deg,
            gf.theta_1c_deg,
            cf.theta_1s_deg,
            gf.theta_1s_deg,
            cf.disk_angle_deg,
            gf.disk_angle_deg,
            cf.trim_iterations,
            gf.trim_iterations,
        );
        if c.status != g.status {
            let diff = c.status ^ g.status;
            if diff == STALLED && (c.stall_fraction - STALL_FLAG_FRACTION).abs() < STALL_FLAG_EPS {
                self.exceptions.push(both);
            } else {
                self.mismatches.push(both);
            }
            return;
        }
        if c.status & FAILED != 0 {
            self.failed += 1;
            return;
        }
        let cp = rel(g.cp, c.cp, CP_FLOOR);
        let ct = rel(g.ct, c.ct, 1e-4);
        let controls = [
            (g.collective_deg - c.collective_deg).abs(),
            (gf.theta_1c_deg - cf.theta_1c_deg).abs(),
            (gf.theta_1s_deg - cf.theta_1s_deg).abs(),
            (gf.disk_angle_deg - cf.disk_angle_deg).abs(),
        ];
        let control = controls.iter().fold(0.0f64, |m, v| m.max(*v));
        self.note("CP rel", cp, &both);
        self.note("CT rel", ct, &both);
        self.note("controls deg", control, &both);
        if cp > CP_REL || ct > CT_REL || control > CONTROL_DEG || !cp.is_finite() || !control.is_finite() {
            self.mismatches.push(both);
        }
    }

    fn check(&self, total: usize) {
        eprintln!(
            "forward GPU vs CPU: {} compared ({} with the same failure bits, values not compared), {} \
             refused (loops cut by the driver), {} near-boundary status exceptions, {} mismatches",
            self.compared,
            self.failed,
            self.refused,
            self.exceptions.len(),
            self.mismatches.len()
        );
        for (what, v, at) in &self.worst {
            eprintln!("  worst {what}: {v:.3e} at {at}");
        }
        for e in &self.exceptions {
            eprintln!("  exception: {e}");
        }
        for m in &self.mismatches {
            eprintln!("  MISMATCH: {m}");
        }
        assert!(self.mismatches.is_empty(), "{} designs differ", self.mismatches.len());
        assert!(
            (self.exceptions.len() as f64) <= MAX_EXCEPTION_FRACTION * self.compared.max(1) as f64,
            "too many near-boundary exceptions"
        );
        assert!(
            self.compared as f64 >= MIN_COMPARED_FRACTION * total as f64,
            "only {} of {total} designs compared",
            self.compared
        );
    }
}

/// One random forward-flight design (a one-design sweep).
fn random_design(seed: u64, table: Option<&Path>) -> Sweep {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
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
        radial = r.random_range(4..=8u32),
        azimuth = r.random_range(8..=12u32),
    );
    parse_str(Path::new(&format!("random-forward-{seed}.toml")), &text)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Evaluates design `i` of `sweep` on both paths and compares (a refusal for cut loops
/// is counted; any other error fails).
fn compare_design(report: &mut Report, gpu: &mut GpuEvaluator, label: &str, sweep: &Sweep, i: u64) {
    let c = one(&mut CpuEvaluator::default(), sweep, i).expect("CPU path");
    match one(gpu, sweep, i) {
        Ok(g) => report.compare(label, &c, &g),
        Err(e) if e.to_string().contains("loops early") => report.refused += 1,
        Err(e) => panic!("{label}: {e}"),
    }
}

#[test]
fn random_forward_designs_match_the_cpu() {
    let Some(ctx) = gpu_context("GPU forward comparisons") else { return };
    let mut ev = GpuEvaluator::new(ctx);
    let table = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/polars/naca0012v2.txt");
    let mut report = Report::default();
    let n = 120;
    for seed in 0..n {
        let sweep = random_design(seed, (seed % 4 == 3).then_some(table.as_path()));
        compare_design(&mut report, &mut ev, &format!("seed {seed}"), &sweep, 0);
    }
    report.check(n as usize);
}

#[test]
fn shipped_forward_sweeps_match_the_cpu() {
    let Some(ctx) = gpu_context("GPU forward comparisons") else { return };
    let software = ctx.is_software();
    let mut ev = GpuEvaluator::new(ctx);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut report = Report::default();
    let mut total = 0;
    for name in ["forward_power_curve.toml", "forward_design_map.toml"] {
        let mut sweep = rotorsweep::sweep::parse::load(&dir.join(name)).expect("shipped sweep parses");
        // Within llvmpipe's loop cap: the same designs on a coarser disk.
        if software {
            sweep.options.radial_stations = 8;
            if let Mode::Forward(f) = &mut sweep.options.mode {
                f.azimuth_stations = 12;
            }
        }
        let len = sweep.len();
        let step = (len / 12).max(1);
        for i in (0..len).step_by(step as usize) {
            total += 1;
            compare_design(&mut report, &mut ev, &format!("{name} design {i}"), &sweep, i);
        }
    }
    report.check(total);
}

#[test]
fn designs_beyond_the_gpu_limits_are_refused_not_truncated() {
    let Some(ctx) = gpu_context("GPU forward comparisons") else { return };
    let software = ctx.is_software();
    let mut ev = GpuEvaluator::new(ctx);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut sweep = rotorsweep::sweep::parse::load(&dir.join("forward_power_curve.toml")).expect("parses");
    // The shipped 40 x 36 disk: beyond llvmpipe's loop cap, within a hardware GPU's means.
    match (one(&mut ev, &sweep, 10), software) {
        (Err(e), true) => assert!(e.to_string().contains("loops early"), "{e}"),
        (Ok(g), false) => {
            let c = one(&mut CpuEvaluator::default(), &sweep, 10).expect("CPU path");
            let mut report = Report::default();
            report.compare("forward_power_curve.toml design 10", &c, &g);
            report.check(1);
        }
        (r, _) => panic!("software adapter {software}: {:?}", r.map(|g| g.cp)),
    }
    // More radial stations than the kernel's inflow arrays hold.
    sweep.options.radial_stations = 200;
    let e = one(&mut ev, &sweep, 0).expect_err("200 radial stations");
    assert!(e.to_string().contains("at most 128 radial stations"), "{e}");
}
