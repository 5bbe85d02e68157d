//! Bad sweep files: one-line error naming file, line, column and key; non-zero exit;
//! no output folder created.

use std::path::{Path, PathBuf};
use std::process::Command;

const GOOD: &str = r#"name = "ok"
mode = "hover"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
twist_deg = { from = -24.0, to = 0.0, steps = 3 }
solidity = [0.06, 0.08]
tip_speed_mps = 221.0
[operating]
thrust_coefficient = 0.0065
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "figure_of_merit"
"#;

fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorsweep-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `rotorsweep run` on `text`; returns (exit ok, stderr, output folder exists).
fn run_text(name: &str, text: &str) -> (bool, String, bool, PathBuf) {
    let dir = scratch_dir(name);
    let file = dir.join("sweep.toml");
    std::fs::write(&file, text).unwrap();
    run_file(&dir, &file)
}

fn run_file(dir: &Path, file: &Path) -> (bool, String, bool, PathBuf) {
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", file.to_str().unwrap(), "--backend", "cpu", "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let leftovers =
        std::fs::read_dir(dir).unwrap().filter_map(|e| e.ok()).any(|e| e.file_name() != "sweep.toml");
    (o.status.success(), stderr, out.exists() || leftovers, file.to_path_buf())
}

/// Asserts a one-line error naming the file, `line:col` when given, and the key.
fn assert_bad(name: &str, text: &str, key: &str, line: Option<usize>) {
    let (ok, stderr, wrote, file) = run_text(name, text);
    assert!(!ok, "{name}: must fail");
    assert!(!wrote, "{name}: no output may be written");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{name}: one line, got {stderr:?}");
    let msg = lines[0];
    assert!(msg.contains(file.to_str().unwrap()), "{name}: names the file: {msg}");
    assert!(msg.contains(key), "{name}: names key {key}: {msg}");
    if let Some(l) = line {
        assert!(msg.contains(&format!("sweep.toml:{l}:")), "{name}: names line {l}: {msg}");
    }
}

fn replace(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

#[test]
fn the_good_file_runs() {
    let (ok, stderr, wrote, _) = run_text("good", GOOD);
    assert!(ok && wrote, "{stderr}");
}

#[test]
fn unknown_key() {
    assert_bad(
        "unknown",
        &replace("blades = 4", "blades = 4\nblade_count = 4"),
        "rotor.blade_count",
        Some(6),
    );
    assert_bad("unknown_top", &format!("colour = \"red\"\n{GOOD}"), "colour", Some(1));
    assert_bad("unknown_section", &format!("{GOOD}[rotors]\nradius_m = 1.0\n"), "rotors", None);
}

#[test]
fn wrong_type() {
    assert_bad("type", &replace("radius_m = 8.18", "radius_m = \"big\""), "rotor.radius_m", Some(4));
    assert_bad("type_bool", &format!("{GOOD}[numerics]\nsmall_angle = 1\n"), "numerics.small_angle", None);
}

#[test]
fn zero_steps() {
    assert_bad("steps", &replace("steps = 3", "steps = 0"), "rotor.twist_deg.steps", Some(7));
}

#[test]
fn out_of_range_values() {
    assert_bad("radius", &replace("radius_m = 8.18", "radius_m = -8.18"), "rotor.radius_m", Some(4));
    assert_bad("cutout", &replace("root_cutout = 0.15", "root_cutout = 1.0"), "rotor.root_cutout", Some(6));
    assert_bad("blades", &replace("blades = 4", "blades = 0"), "rotor.blades", Some(5));
    assert_bad("blades_frac", &replace("blades = 4", "blades = 2.5"), "rotor.blades", Some(5));
    assert_bad("solidity_list", &replace("[0.06, 0.08]", "[0.06, -0.08]"), "rotor.solidity", Some(8));
    assert_bad(
        "stations",
        &format!("{GOOD}[numerics]\nradial_stations = 1\n"),
        "numerics.radial_stations",
        None,
    );
}

#[test]
fn thrust_target_and_collective_together() {
    assert_bad(
        "both",
        &replace("thrust_coefficient = 0.0065", "thrust_coefficient = 0.0065\ncollective_deg = 8.0"),
        "operating.collective_deg",
        Some(12),
    );
    assert_bad("none", &replace("thrust_coefficient = 0.0065", ""), "operating.thrust_coefficient", None);
}

#[test]
fn empty_list_unknown_mode_and_syntax() {
    assert_bad("empty", &replace("[0.06, 0.08]", "[]"), "rotor.solidity", Some(8));
    assert_bad("mode", &replace("mode = \"hover\"", "mode = \"hovering\""), "mode", Some(2));
    let (ok, stderr, wrote, _) = run_text("syntax", &replace("radius_m = 8.18", "radius_m = = 8.18"));
    assert!(!ok && !wrote);
    assert!(stderr.contains("sweep.toml:4:") && stderr.contains("syntax"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1);
}

#[test]
fn heatmap_over_a_key_that_is_not_an_axis() {
    assert_bad("heatmap", &replace("y = \"solidity\"", "y = \"taper\""), "output.heatmap.y", Some(14));
    assert_bad(
        "heatmap_value",
        &replace("value = \"figure_of_merit\"", "value = \"fm\""),
        "output.heatmap.value",
        Some(15),
    );
}

#[test]
fn missing_required_key_and_missing_file() {
    assert_bad("required", &replace("radius_m = 8.18\n", ""), "rotor.radius_m", None);
    let dir = scratch_dir("missing");
    let (ok, stderr, wrote, _) = run_file(&dir, &dir.join("nope.toml"));
    assert!(!ok && !wrote);
    assert!(stderr.contains("nope.toml") && stderr.lines().count() == 1, "{stderr}");
}

#[test]
fn points_limit_names_the_key_to_raise() {
    let text = format!("{GOOD}[output]\nmax_points = 2\n");
    let text = text.replacen(
        "[[output.heatmap]]\nx = \"twist_deg\"\ny = \"solidity\"\nvalue = \"figure_of_merit\"\n",
        "",
        1,
    );
    assert_bad("max_points", &text, "output.max_points", None);
}
