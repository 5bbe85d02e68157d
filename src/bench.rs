//! `rotorsweep bench`: the same grid through both paths in one run — designs/s of each
//! (the GPU path with every record read back, and reduced on the device as `run` does
//! with `points = false`), their ratio, and the worst CPU-vs-GPU differences.

use crate::backend::{self, BackendKind};
use crate::cpu::evaluator::CpuEvaluator;
use crate::eval::Evaluator;
use crate::model::schema::DesignResult;
use crate::reduce::Reducers;
use crate::sweep::{parse, Sweep};
use std::path::Path;
use std::time::Instant;

/// The UH-60-like rotor of the shipped sweeps, at 40 radial stations.
const ROTOR: &str = r#"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
tip_speed_mps = 221.0
twist_deg = { from = -24.0, to = 0.0, steps = 25 }
solidity = { from = 0.05, to = 0.12, steps = 15 }
taper = [1.0, 0.8, 0.6]
[numerics]
radial_stations = 40
[output]
points = false
"#;

/// The forward-flight grid (`sweeps/bench_forward.toml`): the UH-60-like rotor in level
/// flight, propulsive trim, `bemt` inflow, twist x weight x mu on the 40 x 36 disk.
const FORWARD: &str = include_str!("../sweeps/bench_forward.toml");

/// Built-in grids: fixed-collective hover, trimmed hover, and forward flight.
fn builtin() -> Vec<(String, Sweep)> {
    let fixed = format!(
        "name = \"UH-60-like, fixed collective 0..16 deg\"\n{ROTOR}[operating]\ncollective_deg = {{ from = 0.0, to = 16.0, steps = 65 }}\n"
    );
    let trimmed = format!(
        "name = \"UH-60-like, trimmed to CT 0.004..0.009\"\n{ROTOR}[operating]\nthrust_coefficient = {{ from = 0.004, to = 0.009, steps = 6 }}\n"
    );
    [("fixed collective", fixed), ("trimmed", trimmed), ("forward flight, 40 x 36 disk", FORWARD.to_string())]
        .into_iter()
        .map(|(label, text)| {
            let s = parse::parse_str(Path::new("<built-in>"), &text).expect("built-in grid parses");
            (label.to_string(), s)
        })
        .collect()
}

/// Evaluates `n` designs, keeping the results; returns them with designs/s.
fn timed(e: &mut dyn Evaluator, s: &Sweep, n: u64) -> anyhow::Result<(Vec<DesignResult>, f64)> {
    let mut all = Vec::with_capacity(n as usize);
    let started = Instant::now();
    e.evaluate(s, 0..n, &mut |_, chunk| {
        all.extend_from_slice(chunk);
        Ok(())
    })?;
    let rate = n as f64 / started.elapsed().as_secs_f64().max(1e-12);
    Ok((all, rate))
}

/// Evaluates `n` designs of `s` into fresh reducers (what `run` does with
/// `points = false`: on the GPU path, reduced on the device); returns designs/s.
fn timed_reduced(e: &mut dyn Evaluator, s: &Sweep, n: u64) -> anyhow::Result<f64> {
    let mut reducers = Reducers::new(s, false, 0);
    let started = Instant::now();
    e.evaluate_reduced(s, 0..n, &mut reducers, None, &mut |_| Ok(()))?;
    Ok(n as f64 / started.elapsed().as_secs_f64().max(1e-12))
}

/// Worst differences between two result sets of the same designs.
struct Diff {
    status_mismatch: usize,
    ct: f64,
    cp: f64,
    fm: f64,
    collective_deg: f64,
}

/// Worst differences of `b` against `a`: CT relative to max(|CT|, 1e-4), CP relative to
/// max(|CP|, 1e-5) (the floors of the CPU-vs-GPU tests, for designs near zero thrust or
/// power), FM and collective absolute.
fn compare(a: &[DesignResult], b: &[DesignResult]) -> Diff {
    let rel = |x: f64, y: f64, floor: f64| (x - y).abs() / x.abs().max(floor);
    let mut d = Diff { status_mismatch: 0, ct: 0.0, cp: 0.0, fm: 0.0, collective_deg: 0.0 };
    for (x, y) in a.iter().zip(b) {
        if x.status != y.status {
            d.status_mismatch += 1;
            continue;
        }
        // Forward designs flagged only for the advancing-tip Mach number are compared.
        if x.status & !crate::model::status::ADVANCING_TIP_MACH != 0 {
            continue;
        }
        d.ct = d.ct.max(rel(x.ct, y.ct, 1e-4));
        d.cp = d.cp.max(rel(x.cp, y.cp, 1e-5));
        if let (Some(f), Some(g)) = (x.figure_of_merit, y.figure_of_merit) {
            d.fm = d.fm.max((f - g).abs());
        }
        d.collective_deg = d.collective_deg.max((x.collective_deg - y.collective_deg).abs());
    }
    d
}

/// Runs the benchmark and prints its table.
pub fn bench(sweep: Option<&Path>, kind: BackendKind, cpu_designs: Option<u64>) -> anyhow::Result<()> {
    let grids = match sweep {
        Some(p) => vec![(p.display().to_string(), parse::load(p)?)],
        None => builtin(),
    };
    let mut gpu = if kind == BackendKind::Cpu {
        None
    } else {
        backend::gpu_evaluator(kind == BackendKind::Gpu, false)?
    };
    let mut cpu = CpuEvaluator::default();
    println!("rotorsweep bench ({} build)", if cfg!(debug_assertions) { "debug" } else { "release" });
    println!("CPU: {}", cpu.info().adapter);
    if let Some(g) = &gpu {
        println!("GPU: {}", g.info().adapter);
    }
    for (label, s) in &grids {
        let n = s.len();
        let n_cpu = cpu_designs.unwrap_or(n).min(n);
        println!("\n{label}: {n} designs, {} radial stations", s.options.radial_stations);
        let (cres, cpu_rate) = timed(&mut cpu, s, n_cpu)?;
        println!(
            "  cpu: {cpu_rate:>14.0} designs/s ({n_cpu} designs, {} threads)",
            rayon::current_num_threads()
        );
        let forward = matches!(s.mode, crate::model::mode::Mode::Forward(_));
        if let Some(g) = gpu.as_mut() {
            // Warm-up of both ways (pipelines, first allocations), then the timed runs.
            let warm = timed(g.as_mut(), s, n.min(if forward { 4 } else { 1024 }));
            if let (true, Err(e)) = (forward, &warm) {
                // A software adapter refuses forward designs beyond its loop cap.
                println!("  gpu: refused: {e}");
                continue;
            }
            warm?;
            timed_reduced(g.as_mut(), s, n.min(if forward { 4 } else { 1024 }))?;
            let (res, rate) = timed(g.as_mut(), s, n)?;
            println!("  gpu: {rate:>14.0} designs/s ({n} designs, every record read back)");
            let reduced = timed_reduced(g.as_mut(), s, n)?;
            println!("  gpu: {reduced:>14.0} designs/s ({n} designs, reduced on the device)");
            let d = compare(&cres, &res[..cres.len()]);
            println!("  gpu/cpu ratio: {:.2}", rate / cpu_rate);
            println!(
                "  worst differences over {} designs (status ok, or only the advancing-tip Mach flag, on both): CT {:.2e} rel (floor 1e-4), CP {:.2e} rel (floor 1e-5), FM {:.2e} abs, collective {:.2e} deg; status mismatches {}",
                cres.len(),
                d.ct,
                d.cp,
                d.fm,
                d.collective_deg,
                d.status_mismatch
            );
        }
    }
    Ok(())
}
