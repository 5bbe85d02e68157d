//! Ctrl-C (SIGINT) during `rotorsweep run` stops the run cleanly: a one-line error, a
//! non-zero exit, no output folder written or changed (an existing one is left as it
//! was), and no staging folder left behind.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn sigint_stops_the_run_and_leaves_the_old_output_untouched() {
    let dir = std::env::temp_dir().join(format!("rotorsweep-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // About 10^6 fixed-collective designs: tens of seconds on the CPU path, streamed to
    // points.csv (a partial file would be there to find, were it not staged).
    let sweep = dir.join("long.toml");
    std::fs::write(
        &sweep,
        "[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = { from = 0.05, to = 0.12, steps = 100 }\n\
         twist_deg = { from = -20.0, to = 0.0, steps = 100 }\ntip_speed_mps = 220.0\n\
         [operating]\ncollective_deg = { from = 2.0, to = 14.0, steps = 100 }\n[output]\npoints = true\n",
    )
    .unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("earlier.txt"), "an earlier run").unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", sweep.to_str().unwrap(), "--backend", "cpu", "--quiet", "--out", out.to_str().unwrap()])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Interrupt once the run is writing (its staging folder exists).
    let started = Instant::now();
    let staging_exists = || {
        std::fs::read_dir(&dir)
            .unwrap()
            .any(|e| e.unwrap().file_name().to_string_lossy().starts_with(".out.partial"))
    };
    while !staging_exists() {
        assert!(started.elapsed() < Duration::from_secs(60), "the run never started writing");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "an interrupted run exits non-zero");
    assert!(stderr.contains("interrupted: no output written"), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    let entries: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(entries, ["earlier.txt"], "the earlier output is untouched");
    assert!(!staging_exists(), "no staging folder is left behind");
    let _ = std::fs::remove_dir_all(&dir);
}
