//! A sweep run whole, and as 3 and as 7 shards (separate processes) then merged, gives
//! identical optimum, heatmap and points files, on the CPU path and (3 shards) on the GPU
//! path; each shard-set fault is refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SWEEP: &str = r#"name = "shards"
[rotor]
radius_m = 7.0
blades = 4
root_cutout = 0.12
twist_deg = { from = -20.0, to = 0.0, steps = 9 }
solidity = { from = 0.05, to = 0.11, steps = 7 }
taper = [0.6, 1.0]
tip_speed_mps = 215.0
[operating]
thrust_coefficient = [0.005, 0.007, 0.012]
[output]
top = 15
objective = "min:power_kw"
constraints = { ct_over_sigma_max = 0.13 }
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "figure_of_merit"
reduce = "max"
[[output.heatmap]]
x = "solidity"
y = "taper"
value = "power_kw"
reduce = "mean"
"#;

fn bin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorsweep")).args(args).output().unwrap()
}

fn ok(o: Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn setup(name: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("rotorsweep-shards-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sweep = dir.join("sweep.toml");
    std::fs::write(&sweep, SWEEP).unwrap();
    (dir, sweep)
}

fn run_shards(sweep: &Path, dir: &Path, n: usize, backend: &str) -> Vec<PathBuf> {
    (0..n)
        .map(|i| {
            let out = dir.join(format!("s{i}-of-{n}"));
            ok(bin(&[
                "run",
                sweep.to_str().unwrap(),
                "--backend",
                backend,
                "--quiet",
                "--shard",
                &format!("{i}/{n}"),
                "--out",
                out.to_str().unwrap(),
            ]));
            out
        })
        .collect()
}

fn merge(out: &Path, shards: &[PathBuf]) -> Output {
    let mut args = vec!["merge".to_string(), "--out".into(), out.display().to_string()];
    args.extend(shards.iter().map(|s| s.display().to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    bin(&refs)
}

/// Runs the sweep whole and as each of `shard_counts` shards on `backend`, merges, and
/// compares the files.
fn shards_equal_whole(name: &str, backend: &str, shard_counts: &[usize]) {
    let (dir, sweep) = setup(name);
    let whole = dir.join("whole");
    ok(bin(&[
        "run",
        sweep.to_str().unwrap(),
        "--backend",
        backend,
        "--quiet",
        "--out",
        whole.to_str().unwrap(),
    ]));
    for &n in shard_counts {
        let mut shards = run_shards(&sweep, &dir, n, backend);
        shards.reverse();
        let merged = dir.join(format!("merged-{n}"));
        ok(merge(&merged, &shards));
        for f in [
            "points.csv",
            "optimum.csv",
            "heatmap_figure_of_merit_max_twist_deg_solidity.csv",
            "heatmap_figure_of_merit_max_twist_deg_solidity_cells.csv",
            "heatmap_power_kw_mean_solidity_taper.csv",
            "heatmap_power_kw_mean_solidity_taper_cells.csv",
        ] {
            let a = std::fs::read(whole.join(f)).unwrap();
            let b = std::fs::read(merged.join(f)).unwrap();
            assert!(a == b, "{f} differs after merging {n} shards ({backend})");
        }
        let summary = |p: &Path| {
            let mut v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap()).unwrap();
            for k in ["wall_time_s", "designs_per_s", "peak_memory_mib", "adapter", "backend", "precision"] {
                v.as_object_mut().unwrap().remove(k);
            }
            v
        };
        assert_eq!(summary(&whole), summary(&merged), "summary.json beyond timings and backend");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merged_shards_equal_the_whole_run() {
    shards_equal_whole("equal", "cpu", &[3, 7]);
}

#[test]
fn merged_gpu_shards_equal_the_whole_gpu_run() {
    let found =
        rotorsweep::gpu::GpuContext::new(rotorsweep::gpu::AdapterPolicy::Gpu).ok().flatten().is_some();
    if !found {
        assert!(
            std::env::var("ROTORSWEEP_REQUIRE_GPU").as_deref() != Ok("1"),
            "ROTORSWEEP_REQUIRE_GPU=1 but no GPU adapter was found"
        );
        eprintln!("*** no GPU adapter: the GPU shard test was SKIPPED ***");
        return;
    }
    shards_equal_whole("equal-gpu", "gpu", &[3]);
}

fn assert_refused(o: Output, out: &Path, needle: &str) {
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(needle), "expected `{needle}` in: {err}");
    assert!(!out.exists(), "merge wrote output despite the fault");
}

#[test]
fn faulty_shard_sets_are_refused() {
    let (dir, sweep) = setup("faults");
    let shards = run_shards(&sweep, &dir, 3, "cpu");
    let out = dir.join("merged");
    // Missing.
    assert_refused(merge(&out, &shards[..2]), &out, "missing shard(s) 2/3");
    // Duplicated.
    let dup = vec![shards[0].clone(), shards[1].clone(), shards[1].clone(), shards[2].clone()];
    assert_refused(merge(&out, &dup), &out, "duplicate shard 1/3");
    // Foreign: a shard of another sweep file.
    let other = dir.join("other.toml");
    std::fs::write(&other, SWEEP.replace("radius_m = 7.0", "radius_m = 7.5")).unwrap();
    let foreign = dir.join("foreign");
    ok(bin(&[
        "run",
        other.to_str().unwrap(),
        "--backend",
        "cpu",
        "--quiet",
        "--shard",
        "2/3",
        "--out",
        foreign.to_str().unwrap(),
    ]));
    let set = vec![shards[0].clone(), shards[1].clone(), foreign.clone()];
    assert_refused(merge(&out, &set), &out, "foreign shard");
    // Not a shard folder at all.
    let set = vec![shards[0].clone(), shards[1].clone(), dir.clone()];
    assert_refused(merge(&out, &set), &out, "not a shard folder");
    // Incomplete: the marker is missing.
    std::fs::remove_file(shards[2].join("COMPLETE")).unwrap();
    assert_refused(merge(&out, &shards), &out, "incomplete shard 2/3");
    let _ = std::fs::remove_dir_all(&dir);
}
