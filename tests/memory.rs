//! Peak memory of `rotorsweep run` does not grow with the number of designs when
//! `points = false`: two grids ten times apart differ by a few MiB at most, on the CPU
//! path and on the GPU path (reductions on the device; any adapter, lavapipe in CI,
//! skipped loudly without one unless `ROTORSWEEP_REQUIRE_GPU=1`).

mod common;
use std::process::Command;

fn peak_mib(designs_per_axis: usize, backend: &str, dir: &std::path::Path) -> (f64, u64) {
    let sweep = dir.join(format!("m{designs_per_axis}.toml"));
    std::fs::write(
        &sweep,
        format!(
            "[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = {{ from = 0.05, to = 0.12, steps = {designs_per_axis} }}\ntwist_deg = {{ from = -20.0, to = 0.0, steps = 100 }}\ntip_speed_mps = 220.0\n[operating]\ncollective_deg = {{ from = 2.0, to = 14.0, steps = 20 }}\n[output]\npoints = false\n[[output.heatmap]]\nx = \"twist_deg\"\ny = \"solidity\"\nvalue = \"figure_of_merit\"\n"
        ),
    )
    .unwrap();
    let out = dir.join(format!("out{designs_per_axis}-{backend}"));
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args([
            "run",
            sweep.to_str().unwrap(),
            "--backend",
            backend,
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (s["peak_memory_mib"].as_f64().expect("Linux reports VmHWM"), s["designs"].as_u64().unwrap())
}

/// Peak memory of the two grids on `backend`, asserted within a few MiB.
fn assert_flat(backend: &str) {
    let dir = std::env::temp_dir().join(format!("rotorsweep-mem-{backend}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (small, n_small) = peak_mib(5, backend, &dir);
    let (large, n_large) = peak_mib(50, backend, &dir);
    assert_eq!(n_large, 10 * n_small);
    eprintln!(
        "{backend}: peak memory {small:.1} MiB for {n_small} designs, {large:.1} MiB for {n_large} designs"
    );
    assert!((large - small).abs() < 8.0, "{backend}: {small} MiB vs {large} MiB");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn peak_memory_is_independent_of_the_grid_size() {
    assert_flat("cpu");
}

#[test]
fn peak_memory_on_the_gpu_path_is_independent_of_the_grid_size() {
    let Some(found) = common::gpu_context("GPU peak-memory test") else { return };
    drop(found);
    assert_flat("gpu");
}
