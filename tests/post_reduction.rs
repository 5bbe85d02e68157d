//! The post-reduction stage (`rotorsweep::post`) re-evaluates the chosen designs with the
//! run's own evaluator: after a GPU run, the best design's power curve holds the GPU's f32
//! numbers, bit for bit those of the run (not the CPU path's f64 ones), and so do
//! `power_curve`'s points in `summary.json` next to `points.csv` and `power_curves.csv`.
//! On the CPU path the stage gives the CPU's own results.
//!
//! Adapter policy as in `tests/gpu_vs_cpu.rs` (lavapipe in CI; skipped loudly without an
//! adapter unless `ROTORSWEEP_REQUIRE_GPU=1`).

mod common;
use common::{evaluate, gpu_context, sweep};
use rotorsweep::eval::Evaluator;
use rotorsweep::gpu::GpuEvaluator;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::model::status::FAILED;
use rotorsweep::post::reevaluate;
use rotorsweep::reduce::Reducers;
use rotorsweep::run::MAX_CURVES;
use rotorsweep::sweep::Sweep;
use std::process::Command;

/// Level flight along `advance_ratio` (3 curves of 7 points) on a coarse disk.
const FORWARD: &str = r#"name = "post"
mode = "forward"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
twist_deg = [-18.0, -12.0, -6.0]
solidity = 0.0826
tip_speed_mps = 221.0
lock_number = 8.0
[operating]
weight_n = 68646.55
advance_ratio = { from = 0.05, to = 0.35, steps = 7 }
flat_plate_area_m2 = 2.2
[numerics]
radial_stations = 10
azimuth_stations = 12
[output]
top = 3
objective = "min:power_kw"
"#;

/// Every design of `s` on `ev`, in index order.
fn all(ev: &mut dyn Evaluator, s: &Sweep) -> Vec<DesignResult> {
    let mut out = Vec::new();
    ev.evaluate(s, 0..s.len(), &mut |_, chunk| {
        out.extend_from_slice(chunk);
        Ok(())
    })
    .unwrap();
    out
}

/// The post-reduction stage's best curve on `ev`, checked against `results` (what `ev`
/// gave over the whole grid): the same designs, bit for bit.
fn curve_equals_the_run(
    ev: &mut dyn Evaluator,
    s: &Sweep,
    results: &[DesignResult],
) -> Vec<(u64, DesignResult)> {
    let mut reducers = Reducers::new(s, true, MAX_CURVES);
    ev.evaluate_reduced(s, 0..s.len(), &mut reducers, None, &mut |_| Ok(())).unwrap();
    let post = reevaluate(s, &reducers, ev).unwrap();
    let curve = post.best_curve.expect("a best design's curve");
    assert_eq!(curve.best, reducers.topk.ranked()[0].index);
    assert_eq!(curve.designs.len(), 7);
    for (index, r) in &curve.designs {
        assert_eq!(format!("{r:?}"), format!("{:?}", results[*index as usize]), "design {index}");
    }
    let best = reducers.curves.as_ref().unwrap().endurance[curve.curve].unwrap();
    let on_curve = curve.designs.iter().find(|(i, _)| *i == best.index).expect("the best endurance design");
    assert_eq!(on_curve.1.power_kw.to_bits(), best.value.to_bits(), "min power_kw is a point of the curve");
    curve.designs
}

#[test]
fn the_best_curve_holds_the_runs_own_numbers() {
    let s = sweep(FORWARD);
    let cpu_results = evaluate(&s);
    let cpu_curve =
        curve_equals_the_run(&mut rotorsweep::cpu::evaluator::CpuEvaluator::default(), &s, &cpu_results);
    let Some(ctx) = gpu_context("the post-reduction stage on the GPU path") else { return };
    let mut gpu = GpuEvaluator::new(ctx);
    let gpu_results = all(&mut gpu, &s);
    let gpu_curve = curve_equals_the_run(&mut gpu, &s, &gpu_results);
    // f32 numbers, not the CPU path's.
    let mut compared = 0;
    for ((i, g), (_, c)) in gpu_curve.iter().zip(&cpu_curve) {
        assert_eq!(f64::from(g.power_kw as f32), g.power_kw, "design {i}: an f32 value");
        if (g.status | c.status) & FAILED == 0 {
            assert_ne!(g.power_kw, c.power_kw, "design {i}: the GPU's, not the CPU's");
            compared += 1;
        }
    }
    assert!(compared >= 5, "{compared} designs compared");
}

#[test]
fn gpu_run_outputs_show_the_runs_f32_numbers() {
    if gpu_context("power_curve after a GPU run").is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("rotorsweep-post-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("post.toml"), FORWARD.replace("[output]", "[output]\npoints = true")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", "post.toml", "--backend", "gpu", "--quiet", "--out", "out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.join("out");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let curve = &summary["power_curve"]["best_design_curve"];
    // power_kw of every design in points.csv, as written (f32 digits).
    let mut points = csv::Reader::from_path(out.join("points.csv")).unwrap();
    let header = points.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (kw, index) = (col("power_kw"), col("design_index"));
    let written: Vec<(u64, String)> = points
        .records()
        .map(|r| r.unwrap())
        .map(|r| (r[index].parse().unwrap(), r[kw].to_string()))
        .collect();
    let pts = curve["points"].as_array().unwrap();
    assert!(pts.len() >= 2, "{curve}");
    for p in pts {
        let i = p["design_index"].as_u64().unwrap();
        let v = p["power_kw"].as_f64().unwrap();
        let row = written.iter().find(|(d, _)| *d == i).unwrap();
        assert_eq!(format!("{}", v as f32), row.1, "design {i}: summary.json and points.csv");
        assert_eq!(f64::from(v as f32), v, "design {i}: an f32 value");
    }
    let min = curve["min_power_kw"].as_f64().unwrap();
    assert!(
        pts.iter().any(|p| p["power_kw"].as_f64() == Some(min)),
        "min_power_kw {min} is a point: {curve}"
    );
    // power_curves.csv: the best endurance design of the curve, at the same power.
    let mut rows = csv::Reader::from_path(out.join("power_curves.csv")).unwrap();
    let header = rows.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (kw, index) = (col("min_power_kw"), col("best_endurance_design_index"));
    let on_curve: Vec<csv::StringRecord> = rows
        .records()
        .map(|r| r.unwrap())
        .filter(|r| {
            pts.iter()
                .any(|p| p["design_index"].as_u64().map(|i| i.to_string()).as_deref() == Some(&r[index]))
        })
        .collect();
    assert_eq!(on_curve.len(), 1, "one row of power_curves.csv is the best design's curve");
    assert_eq!(on_curve[0][kw], format!("{}", min as f32), "power_curves.csv and summary.json");
    assert!(out.join("power_curve.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
