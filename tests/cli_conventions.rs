//! Command-line habits: `-q` and `-o`, `--quiet` printing nothing on success, no stray
//! `error:` lines from graphics libraries without `XDG_RUNTIME_DIR`, and `check`'s time
//! estimate in hours, minutes and seconds. (SIGINT's exit status 130: `tests/interrupt.rs`.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps").join(name)
}

/// `rotorsweep ARGS` in `dir`, without `XDG_RUNTIME_DIR` when `no_xdg`.
fn bin(dir: &Path, args: &[&str], no_xdg: bool) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rotorsweep"));
    c.current_dir(dir).args(args);
    if no_xdg {
        c.env_remove("XDG_RUNTIME_DIR");
    }
    c.output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn quiet_runs_and_merges_print_nothing_with_the_short_flags() {
    let dir = scratch("quiet");
    let sweep = shipped("hover_fm_map.toml");
    let sweep = sweep.to_str().unwrap();
    for backend in ["auto", "cpu"] {
        let o = bin(&dir, &["run", sweep, "-q", "-o", "whole", "--backend", backend, "--force"], true);
        assert!(o.status.success(), "{}", text(&o));
        assert_eq!(text(&o), "", "--quiet prints nothing on success ({backend})");
        assert!(dir.join("whole/summary.json").is_file());
    }
    for i in 0..2 {
        let shard = format!("{i}/2");
        let out = format!("s{i}");
        let o = bin(&dir, &["run", sweep, "-q", "--backend", "cpu", "--shard", &shard, "-o", &out], false);
        assert!(o.status.success() && text(&o).is_empty(), "{}", text(&o));
    }
    let o = bin(&dir, &["merge", "-q", "-o", "merged", "s0", "s1"], false);
    assert!(o.status.success() && text(&o).is_empty(), "{}", text(&o));
    let read = |d: &str| std::fs::read(dir.join(d).join("optimum.csv")).unwrap();
    assert!(read("whole") == read("merged"));
    // Without -q the run says where its output went.
    let o = bin(&dir, &["run", sweep, "-o", "whole", "--backend", "cpu", "--force"], false);
    assert!(String::from_utf8_lossy(&o.stderr).contains("output in whole"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn devices_and_auto_print_no_error_lines_without_a_runtime_dir() {
    let dir = scratch("xdg");
    let o = bin(&dir, &["devices"], true);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!text(&o).contains("error"), "devices: {}", text(&o));
    assert!(!String::from_utf8_lossy(&o.stdout).contains("| Gl |"), "no GL backend probed: {}", text(&o));
    let sweep = shipped("hover_collective.toml");
    let o = bin(&dir, &["run", sweep.to_str().unwrap(), "-o", "out"], true);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!text(&o).contains("error"), "run: {}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_estimates_the_time_in_hours_minutes_and_seconds() {
    let dir = scratch("check");
    for (name, unit) in [("hover_fm_map.toml", " s ("), ("gpu_hover_map_1e9.toml", " h ")] {
        let o = bin(&dir, &["check", shipped(name).to_str().unwrap()], false);
        assert!(o.status.success(), "{}", text(&o));
        let out = String::from_utf8_lossy(&o.stdout);
        let line =
            out.lines().find(|l| l.starts_with("estimated time on the CPU path: ")).expect("an estimate");
        assert!(line.contains(unit), "{name}: {line}");
        assert!(line.contains("designs/s") && line.contains("of its designs timed"), "{line}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
