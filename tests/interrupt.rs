//! SIGINT, SIGTERM and SIGHUP during `rotorsweep run` stop the run cleanly on both paths
//! and in every mode, within about a second: one line on stderr, exit status 130, 143 or
//! 129, the earlier output folder untouched, and nothing else left beside it (no staging
//! folder, no lock file). A signal while the GPU adapter starts is handled the same way.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// About 10^6 fixed-collective hover designs: far longer than the test on either path.
const HOVER: &str =
    "[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = { from = 0.05, to = 0.12, steps = 100 }\n\
     twist_deg = { from = -20.0, to = 0.0, steps = 100 }\ntip_speed_mps = 220.0\n\
     [operating]\ncollective_deg = { from = 2.0, to = 14.0, steps = 100 }\n[output]\npoints = true\n";

/// Forward flight (`disk`: radial x azimuth stations), 10^4 designs of some milliseconds each.
fn forward(disk: (u32, u32)) -> String {
    format!(
        "mode = \"forward\"\n[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = 0.08\ntip_speed_mps = 220.0\n\
         twist_deg = {{ from = -20.0, to = 0.0, steps = 100 }}\n[operating]\nweight_n = 70000.0\nflat_plate_area_m2 = 2.0\n\
         advance_ratio = {{ from = 0.05, to = 0.4, steps = 100 }}\n[numerics]\nradial_stations = {}\nazimuth_stations = {}\n",
        disk.0, disk.1
    )
}

/// Mission mode (CPU only), about 13 ms a design.
const MISSION: &str = "mode = \"mission\"\n[rotor]\nradius_m = 8.0\nblades = 4\ntip_speed_mps = 220.0\n\
     solidity = { from = 0.05, to = 0.1, steps = 100 }\ntwist_deg = { from = -20.0, to = 0.0, steps = 100 }\n\
     [operating]\nweight_n = 70000.0\nflat_plate_area_m2 = 2.0\n[mission]\ncruise_advance_ratios = [0.2, 0.3]\n";

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-interrupt-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("out")).unwrap();
    // An earlier output folder (rotorsweep's: it has a summary.json).
    std::fs::write(dir.join("out/summary.json"), "{}").unwrap();
    std::fs::write(dir.join("out/earlier.txt"), "an earlier run").unwrap();
    dir
}

fn start(dir: &Path, sweep: &str, backend: &str) -> Child {
    std::fs::write(dir.join("sweep.toml"), sweep).unwrap();
    Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", "sweep.toml", "--backend", backend, "--quiet", "--out", "out"])
        .current_dir(dir)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The staging folder's `points.csv` once it holds rows (the run is evaluating).
fn wait_for_rows(dir: &Path, what: &str) {
    let started = Instant::now();
    loop {
        let writing = std::fs::read_dir(dir).unwrap().flatten().any(|e| {
            e.file_name().to_string_lossy().starts_with(".out.partial-")
                && std::fs::metadata(e.path().join("points.csv")).is_ok_and(|m| m.len() > 0)
        });
        if writing {
            return;
        }
        assert!(started.elapsed() < Duration::from_secs(120), "{what}: the run never started writing");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Sends `signal` to `child`; checks the stop (within `within`) and what is left.
fn stop(dir: &Path, child: Child, signal: (&str, i32), within: Duration, what: &str) -> Duration {
    let sent = Instant::now();
    let killed =
        Command::new("kill").args([&format!("-{}", signal.0), &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let took = sent.elapsed();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(128 + signal.1), "{what}: exit status after SIG{}: {stderr}", signal.0);
    assert!(took < within, "{what}: SIG{} took {took:?} to stop the run", signal.0);
    let line = format!("Error: interrupted: no output written (SIG{})", signal.0);
    assert_eq!(stderr.trim().lines().last(), Some(line.as_str()), "{what}: {stderr}");
    assert!(
        !stderr.trim().lines().any(|l| l.starts_with("Error:") && l != line),
        "{what}: one line: {stderr}"
    );
    let mut entries: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    entries.sort();
    assert_eq!(entries, ["out", "sweep.toml"], "{what}: nothing is left beside the output");
    let mut out: Vec<String> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    out.sort();
    assert_eq!(out, ["earlier.txt", "summary.json"], "{what}: the earlier output is untouched");
    took
}

const SIGNALS: [(&str, i32); 3] = [("INT", 2), ("TERM", 15), ("HUP", 1)];

#[test]
fn every_signal_stops_a_cpu_run_in_every_mode_within_a_second() {
    let cases =
        [("hover", HOVER.to_string()), ("forward", forward((40, 36))), ("mission", MISSION.to_string())];
    for (mode, sweep) in &cases {
        for (j, &signal) in SIGNALS.iter().enumerate() {
            let dir = scratch(&format!("cpu-{mode}-{j}"));
            let child = start(&dir, sweep, "cpu");
            wait_for_rows(&dir, mode);
            let took = stop(&dir, child, signal, Duration::from_millis(1500), &format!("CPU {mode}"));
            eprintln!("CPU {mode}: SIG{} stopped the run in {took:?}", signal.0);
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }
}

#[test]
fn every_signal_stops_a_gpu_run_within_a_second() {
    if common::gpu_context("signals on the GPU path").is_none() {
        return;
    }
    let cases =
        [("hover", HOVER.to_string()), ("forward", forward((40, 36))), ("mission", MISSION.to_string())];
    for (mode, sweep) in cases {
        for (j, &signal) in SIGNALS.iter().enumerate() {
            let dir = scratch(&format!("gpu-{mode}-{j}"));
            let child = start(&dir, sweep.as_str(), "gpu");
            wait_for_rows(&dir, mode);
            let took = stop(&dir, child, signal, Duration::from_millis(1500), &format!("GPU {mode}"));
            eprintln!("GPU {mode}: SIG{} stopped the run in {took:?}", signal.0);
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }
}

#[test]
fn a_signal_while_the_run_starts_stops_it_too() {
    let dir = scratch("start");
    let backend = if std::env::var("ROTORSWEEP_REQUIRE_GPU").as_deref() == Ok("1") { "gpu" } else { "cpu" };
    let child = start(&dir, HOVER, backend);
    std::thread::sleep(Duration::from_millis(100));
    let took = stop(&dir, child, SIGNALS[1], Duration::from_millis(1500), "start-up");
    eprintln!("start-up ({backend}): SIGTERM stopped the run in {took:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
