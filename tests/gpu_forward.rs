//! Forward flight on the GPU path (`shaders/forward/`, one workgroup per design) against
//! the CPU reference (`cpu::forward`): seeded random designs across the parameter space on
//! the shipped 40 x 36 disk and on other disks, and every design of the shipped forward
//! sweeps, design by design.
//!
//! Adapter policy as in `tests/gpu_vs_cpu.rs` (lavapipe in CI; skipped loudly without an
//! adapter unless `ROTORSWEEP_REQUIRE_GPU=1`). Run in release mode.
//!
//! llvmpipe (lavapipe) caps an invocation at 65535 loop iterations in all; the kernel
//! detects the cut (a canary loop) and the GPU path refuses such a chunk with an error.
//! With one workgroup per design each invocation's loops stay short: no design here may be
//! refused.
//!
//! Status rule: identical bits, except `stalled` where the CPU's stalled share of the
//! dynamic pressure lies within `STALL_FLAG_EPS` of the flag's threshold (f32 sums).
//! Value rule, on designs with identical status and no failure bit: CP within `CP_REL`
//! relative (of max(|CPU|, `CP_FLOOR`)), CT within `CT_REL` (floor 1e-4), theta_75,
//! theta_1c, theta_1s and the disk angle within `CONTROL_DEG`, the airspeed within
//! `AIRSPEED_REL`, `rpm` and `chord_m` within `GEOMETRY_REL`.

mod common;
use common::gpu_context;
use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::cpu::forward::STALL_FLAG_FRACTION;
use rotorsweep::eval::Evaluator;
use rotorsweep::gpu::layout::MAX_FORWARD_STATIONS;
use rotorsweep::gpu::GpuEvaluator;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::model::status::{status_text, FAILED, STALLED};
use rotorsweep::sweep::Sweep;
use std::path::Path;

const CP_REL: f64 = 1e-3;
const CP_FLOOR: f64 = 1e-5;
const CT_REL: f64 = 1e-3;
const CONTROL_DEG: f64 = 0.01;
/// Airspeed, relative (of max(|CPU|, 1 m/s)): mu Omega R / cos(alpha_tpp) moves by
/// tan(alpha_tpp) times the disk angle's difference.
const AIRSPEED_REL: f64 = 1e-5;
/// `rpm` and `chord_m`, relative: the design's geometry, a few f32 roundings.
const GEOMETRY_REL: f64 = 1e-6;
const STALL_FLAG_EPS: f64 = 2e-3;
const MAX_EXCEPTION_FRACTION: f64 = 0.05;

/// The results of design `i`, or the error.
fn one(ev: &mut dyn Evaluator, sweep: &Sweep, i: u64) -> anyhow::Result<DesignResult> {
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

    fn compare(&mut self, label: &str, c: &DesignResult, g: &DesignResult) {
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
        // Airspeed (m/s, floor 1 m/s) and its knots.
        let airspeed =
            rel(gf.airspeed_mps, cf.airspeed_mps, 1.0).max(rel(gf.airspeed_kt, cf.airspeed_kt, 2.0));
        self.note("airspeed rel", airspeed, &both);
        let geometry = rel(g.rpm, c.rpm, 0.0).max(rel(g.chord_m, c.chord_m, 0.0));
        self.note("rpm, chord rel", geometry, &both);
        self.note("CP rel", cp, &both);
        self.note("CT rel", ct, &both);
        self.note("controls deg", control, &both);
        if cp > CP_REL
            || ct > CT_REL
            || control > CONTROL_DEG
            || airspeed > AIRSPEED_REL
            || geometry > GEOMETRY_REL
            || !cp.is_finite()
            || !control.is_finite()
        {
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
        assert_eq!(self.refused, 0, "designs refused for cut loops");
        assert_eq!(self.compared, total, "only {} of {total} designs compared", self.compared);
    }
}

/// Evaluates design `i` of `sweep` on both paths and compares (a refusal for cut loops
/// is counted; any other error fails).
fn compare_design(report: &mut Report, gpu: &mut GpuEvaluator, label: &str, sweep: &Sweep, i: u64) {
    let c = one(&mut CpuEvaluator::default(), sweep, i).expect("CPU path");
    match one(gpu, sweep, i) {
        Ok(g) => report.compare(label, &c, &g),
        Err(e) if e.to_string().contains("loops early") => {
            eprintln!("refused: {label}");
            report.refused += 1
        }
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
        let table = (seed % 4 == 3).then_some(table.as_path());
        // A third on the shipped 40 x 36 disk, the rest on disks of 4..40 x 8..36 stations.
        let sweep = if seed % 3 == 0 {
            common::random_forward_sweep(seed, table, 40..=40, 36..=36)
        } else {
            common::random_forward_sweep(seed, table, 4..=40, 8..=36)
        };
        compare_design(&mut report, &mut ev, &format!("seed {seed}"), &sweep, 0);
    }
    report.check(n as usize);
}

#[test]
fn shipped_forward_sweeps_match_the_cpu() {
    let Some(ctx) = gpu_context("GPU forward comparisons") else { return };
    let mut ev = GpuEvaluator::new(ctx);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut report = Report::default();
    let mut total = 0;
    for name in ["forward_power_curve.toml", "forward_design_map.toml"] {
        // The shipped 40 x 36 disk, every design: the whole sweep on each path.
        let sweep = rotorsweep::sweep::parse::load(&dir.join(name)).expect("shipped sweep parses");
        let cpu = common::evaluate(&sweep);
        let gpu = all(&mut ev, &sweep).expect("GPU path");
        for (i, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
            total += 1;
            report.compare(&format!("{name} design {i}"), c, g);
        }
    }
    report.check(total);
}

/// Every design of `sweep` on the GPU path, in index order.
fn all(ev: &mut dyn Evaluator, sweep: &Sweep) -> anyhow::Result<Vec<DesignResult>> {
    let mut out = Vec::new();
    ev.evaluate(sweep, 0..sweep.len(), &mut |_, chunk| {
        out.extend_from_slice(chunk);
        Ok(())
    })?;
    Ok(out)
}

#[test]
fn designs_beyond_the_gpu_limits_are_refused() {
    let Some(ctx) = gpu_context("GPU forward comparisons") else { return };
    let mut ev = GpuEvaluator::new(ctx);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut sweep = rotorsweep::sweep::parse::load(&dir.join("forward_power_curve.toml")).expect("parses");
    // More radial stations than the kernel's workgroup holds annuli for.
    sweep.options.radial_stations = MAX_FORWARD_STATIONS as u32 + 1;
    let e = one(&mut ev, &sweep, 0).expect_err("too many radial stations");
    assert!(e.to_string().contains(&format!("at most {MAX_FORWARD_STATIONS} radial stations")), "{e}");
}

#[test]
fn blade_table_forward_designs_match_the_cpu() {
    // A nonlinear blade (chord and twist per row) with two airfoils blended between
    // 0.5 R and 0.7 R, in forward flight: the kernel's blade geometry and airfoil blend.
    let Some(ctx) = gpu_context("GPU forward comparisons") else { return };
    let mut ev = GpuEvaluator::new(ctx);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/polars");
    let dir = std::env::temp_dir().join(format!("rotorsweep-gpu-forward-blade-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let blade = dir.join("blade.csv");
    std::fs::write(
        &blade,
        "r_R,c_R,twist_deg,airfoil\n0.15,0.08,9.0,thick\n0.5,0.07,3.0,thick\n0.7,0.065,-1.0,thin\n0.9,0.06,-4.5,thin\n1.0,0.045,-6.5,thin\n",
    )
    .unwrap();
    let text = format!(
        "mode = \"forward\"\n[blade]\ntable = {:?}\n[rotor]\nradius_m = 8.18\nblades = 4\ntwist_deg = [-4.0, 0.0]\nsolidity = [0.07, 0.09]\ntip_speed_mps = 221.0\n\
         [airfoil.thick]\ntable = {:?}\n[airfoil.thin]\ntable = {:?}\n\
         [operating]\nweight_n = 68000.0\nflat_plate_area_m2 = 2.2\nadvance_ratio = [0.15, 0.3]\n[numerics]\nradial_stations = 20\nazimuth_stations = 24\n",
        blade.display().to_string(),
        root.join("naca0015_xfoil_re200k_ncrit5.csv").display().to_string(),
        root.join("naca0012v2.txt").display().to_string(),
    );
    let sweep =
        rotorsweep::sweep::parse::parse_str(&dir.join("s.toml"), &text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sweep.table.as_ref().unwrap().foils, 2);
    let mut report = Report::default();
    for i in 0..sweep.len() {
        compare_design(&mut report, &mut ev, &format!("blade design {i}"), &sweep, i);
    }
    std::fs::remove_dir_all(&dir).ok();
    report.check(sweep.len() as usize);
}
