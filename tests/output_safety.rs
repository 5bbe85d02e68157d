//! Never lose a user's file: `--out` (of `run` and of `merge`) refuses, before any work,
//! a file, a folder that is not rotorsweep's and a folder holding what the run reads,
//! unless `--force`; names beside the output that look like rotorsweep's own are left
//! alone; a second run into the same `--out` is refused while the first runs; staging
//! folders of killed runs are removed by the next run into that place; parents a failed
//! run created are removed; a write that fails names its file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const SWEEP: &str = "[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = [0.06, 0.08]\ntip_speed_mps = 220.0\n\
     twist_deg = [-10.0, -5.0]\n[operating]\nthrust_coefficient = 0.006\n[numerics]\nradial_stations = 10\n";

/// About 10^6 fixed-collective designs: a run that lasts.
const LONG: &str =
    "[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = { from = 0.05, to = 0.12, steps = 100 }\n\
     twist_deg = { from = -20.0, to = 0.0, steps = 100 }\ntip_speed_mps = 220.0\n\
     [operating]\ncollective_deg = { from = 2.0, to = 14.0, steps = 100 }\n";

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-safety-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("sweep.toml"), SWEEP).unwrap();
    std::fs::write(dir.join("long.toml"), LONG).unwrap();
    dir
}

fn bin(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorsweep")).args(args).current_dir(dir).output().unwrap()
}

fn run(dir: &Path, out: &str, extra: &[&str]) -> Output {
    let mut args = vec!["run", "sweep.toml", "--backend", "cpu", "--quiet", "--out", out];
    args.extend_from_slice(extra);
    bin(dir, &args)
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A forward-flight sweep the GPU path refuses once the run has begun (after its output's
/// place is prepared): more radial stations than the forward kernel takes, or, without a
/// wgpu adapter, no adapter; both errors name `--backend cpu`.
const WIDE_FORWARD: &str = "mode = \"forward\"\n[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = 0.08\n\
    tip_speed_mps = 220.0\n[operating]\nweight_n = 70000.0\nflat_plate_area_m2 = 2.0\nadvance_ratio = 0.2\n\
    [numerics]\nradial_stations = 300\n";

fn refused(o: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains(needle), "{needle}: {stderr}");
}

#[test]
fn an_existing_file_is_never_replaced_without_force() {
    let dir = scratch("file");
    // The sweep file itself, and any other file.
    refused(&run(&dir, "sweep.toml", &[]), "which this run reads");
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    refused(&run(&dir, "notes.txt", &[]), "exists and is not a folder");
    assert_eq!(std::fs::read_to_string(dir.join("sweep.toml")).unwrap(), SWEEP);
    assert_eq!(std::fs::read_to_string(dir.join("notes.txt")).unwrap(), "mine");
    assert_eq!(names(&dir), ["long.toml", "notes.txt", "sweep.toml"], "nothing beside them");
    // --force replaces it (but never the sweep file the run reads).
    assert!(run(&dir, "notes.txt", &["--force"]).status.success());
    assert!(dir.join("notes.txt/summary.json").is_file());
    refused(&run(&dir, "sweep.toml", &["--force"]), "which this run reads");
    refused(&run(&dir, ".", &[]), "name the output folder");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_folder_that_is_not_an_output_is_never_replaced_without_force() {
    let dir = scratch("folder");
    std::fs::create_dir(dir.join("mine")).unwrap();
    std::fs::write(dir.join("mine/thesis.tex"), "years of work").unwrap();
    refused(&run(&dir, "mine", &[]), "is not a rotorsweep output folder");
    assert_eq!(names(&dir.join("mine")), ["thesis.tex"]);
    // The folder holding the sweep file is refused even with --force.
    std::fs::copy(dir.join("sweep.toml"), dir.join("mine/sweep.toml")).unwrap();
    let o = bin(&dir, &["run", "mine/sweep.toml", "--backend", "cpu", "--out", "mine", "--force"]);
    refused(&o, "which this run reads");
    std::fs::remove_file(dir.join("mine/sweep.toml")).unwrap();
    // An empty folder and an earlier output are replaced; --force replaces the rest.
    std::fs::create_dir(dir.join("empty")).unwrap();
    assert!(run(&dir, "empty", &[]).status.success());
    assert!(run(&dir, "empty", &[]).status.success(), "an output folder is replaced");
    assert!(run(&dir, "mine", &["--force"]).status.success());
    assert!(!dir.join("mine/thesis.tex").exists() && dir.join("mine/summary.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn names_beside_the_output_are_left_alone() {
    let dir = scratch("beside");
    assert!(run(&dir, "out", &[]).status.success());
    // A user's folders with names the old fixed aside and staging names had.
    for user in [".out.old", ".out.partial-1", ".out.partial-12345"] {
        std::fs::create_dir(dir.join(user)).unwrap();
        std::fs::write(dir.join(user).join("data.txt"), "mine").unwrap();
    }
    assert!(run(&dir, "out", &[]).status.success());
    assert!(run(&dir, "out", &[]).status.success());
    for user in [".out.old", ".out.partial-1", ".out.partial-12345"] {
        assert_eq!(std::fs::read_to_string(dir.join(user).join("data.txt")).unwrap(), "mine", "{user}");
    }
    assert_eq!(
        names(&dir),
        [".out.old", ".out.partial-1", ".out.partial-12345", "long.toml", "out", "sweep.toml"],
        "no aside, staging or lock left"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn stale_staging_folders_are_removed_and_live_ones_kept() {
    let dir = scratch("stale");
    // PID 2^22 + 1 is above Linux's pid_max: never a live process.
    let dead = format!(".out.partial-{}-0123456789abcdef", (1u32 << 22) + 1);
    let dead_old = format!(".out.old-{}-fedcba9876543210", (1u32 << 22) + 1);
    let live = format!(".out.partial-{}-0123456789abcdef", std::process::id());
    for d in [&dead, &dead_old, &live] {
        std::fs::create_dir(dir.join(d)).unwrap();
        std::fs::write(dir.join(d).join("points.csv"), "x").unwrap();
    }
    std::fs::write(dir.join(&dead_old).join("summary.json"), "{}").unwrap();
    let o = run(&dir, "out", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!dir.join(&dead).exists() && !dir.join(&dead_old).exists());
    assert!(dir.join(&live).join("points.csv").exists(), "a live process's folder is kept");
    // With no output in place, a dead run's aside folder is the earlier output (the run
    // was killed between its two renames): it is put back, here by a run that then fails.
    std::fs::remove_dir_all(dir.join("out")).unwrap();
    std::fs::create_dir(dir.join(&dead_old)).unwrap();
    std::fs::write(dir.join(&dead_old).join("summary.json"), "{}").unwrap();
    std::fs::write(dir.join("wide.toml"), WIDE_FORWARD).unwrap();
    refused(
        &bin(&dir, &["run", "wide.toml", "--backend", "gpu", "--quiet", "--out", "out"]),
        "--backend cpu",
    );
    assert!(dir.join("out/summary.json").exists() && !dir.join(&dead_old).exists(), "put back as out");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_second_run_into_the_same_out_is_refused_while_the_first_runs() {
    let dir = scratch("lock");
    let first = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", "long.toml", "--backend", "cpu", "--quiet", "--out", "out"])
        .current_dir(&dir)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !names(&dir).iter().any(|n| n.starts_with(".out.partial-")) {
        assert!(started.elapsed() < Duration::from_secs(60), "the first run never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = run(&dir, "out", &[]);
    refused(&o, "in use by another rotorsweep run");
    assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("pid {}", first.id())));
    // Another --out in the same folder is not blocked.
    assert!(run(&dir, "out2", &[]).status.success());
    assert!(Command::new("kill").args(["-TERM", &first.id().to_string()]).status().unwrap().success());
    let status = first.wait_with_output().unwrap().status;
    assert_eq!(status.code(), Some(143));
    assert_eq!(names(&dir), ["long.toml", "out2", "sweep.toml"]);
    assert!(run(&dir, "out", &[]).status.success(), "the lock went with the first run");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn parents_created_by_a_failed_run_are_removed() {
    let dir = scratch("parents");
    std::fs::write(dir.join("wide.toml"), WIDE_FORWARD).unwrap();
    // Refused after its output's place was prepared (see `WIDE_FORWARD`).
    let o = bin(&dir, &["run", "wide.toml", "--backend", "gpu", "--quiet", "--out", "new1/new2/out"]);
    refused(&o, "--backend cpu");
    assert!(!dir.join("new1").exists(), "the parents it created are gone");
    std::fs::create_dir(dir.join("kept")).unwrap();
    let o = bin(&dir, &["run", "wide.toml", "--backend", "gpu", "--quiet", "--out", "kept/new/out"]);
    refused(&o, "--backend cpu");
    assert_eq!(names(&dir.join("kept")), Vec::<String>::new(), "an existing parent stays");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn merge_out_is_checked_the_same_way() {
    let dir = scratch("merge");
    for i in 0..2 {
        let shard = format!("{i}/2");
        let out = format!("s{i}");
        let o = bin(
            &dir,
            &["run", "sweep.toml", "--backend", "cpu", "--quiet", "--shard", &shard, "--out", &out],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    refused(&bin(&dir, &["merge", "--out", "notes.txt", "s0", "s1"]), "exists and is not a folder");
    assert_eq!(std::fs::read_to_string(dir.join("notes.txt")).unwrap(), "mine");
    refused(&bin(&dir, &["merge", "--out", "s0", "s0", "s1"]), "which this run reads");
    refused(&bin(&dir, &["merge", "--out", ".", "s0", "s1"]), "name the output folder");
    assert!(bin(&dir, &["merge", "--out", "merged", "s0", "s1"]).status.success());
    assert!(bin(&dir, &["merge", "--out", "notes.txt", "--force", "s0", "s1"]).status.success());
    assert_eq!(names(&dir), ["long.toml", "merged", "notes.txt", "s0", "s1", "sweep.toml"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_write_names_its_file() {
    // A file size limit (writes past it fail with EFBIG, SIGXFSZ ignored) stands in for a
    // full disk: the error names the file, and nothing is left behind.
    let dir = scratch("full");
    for (limit, sweep, file) in [(8, "long.toml", "points.csv"), (1, "sweep.toml", ".csv")] {
        let script = format!(
            "trap '' XFSZ; ulimit -f {limit}; exec '{}' run {sweep} --backend cpu --quiet --out out",
            env!("CARGO_BIN_EXE_rotorsweep")
        );
        let o = Command::new("bash").args(["-c", &script]).current_dir(&dir).output().unwrap();
        refused(&o, "Error: writing ./.out.partial-");
        refused(&o, &format!("{file}: "));
        refused(&o, "File too large");
        assert_eq!(names(&dir), ["long.toml", "sweep.toml"]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
