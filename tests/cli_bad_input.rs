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

#[test]
fn values_past_the_documented_bounds_have_their_own_message() {
    // Each used to panic (`unreachable!` past an undocumented 1e30 cap) or say "> 0".
    let op = |extra: &str| {
        replace("thrust_coefficient = 0.0065", &format!("thrust_coefficient = 0.0065\n{extra}"))
    };
    let airfoil = |extra: &str| replace("[operating]", &format!("[airfoil]\n{extra}\n[operating]"));
    assert_bad("climb_huge", &op("climb_speed_mps = 1e31"), "operating.climb_speed_mps", Some(12));
    let (_, stderr, _, _) = run_text("radius_huge", &replace("radius_m = 8.18", "radius_m = 1e31"));
    assert!(stderr.contains("must be >= 0.001 and <= 1000"), "{stderr}");
    assert_bad("cd1", &airfoil("cd1 = -1e300"), "airfoil.cd1", Some(11));
    assert_bad(
        "sound",
        &op("density_kgm3 = 1.2\nsound_speed_mps = 1e-75"),
        "operating.sound_speed_mps",
        Some(13),
    );
    // Across keys: a climb of more than 10 tip speeds, a weight that is CT > 1.
    let (_, stderr, _, _) = run_text("climb_tips", &op("climb_speed_mps = -2500.0"));
    assert!(stderr.contains("10 tip speeds") && stderr.contains("operating.climb_speed_mps"), "{stderr}");
    let heavy = replace("thrust_coefficient = 0.0065", "weight_n = 1e9");
    assert_bad("weight", &heavy, "operating.weight_n", Some(11));
    let (_, stderr, _, _) = run_text("weight_ct", &heavy);
    assert!(stderr.contains("thrust coefficient"), "{stderr}");
    // Negative drag from the parametric polar.
    assert_bad("cd0_zero", &airfoil("cd0 = 0.0"), "airfoil.cd0", Some(11));
}

#[test]
fn a_range_of_one_step_must_not_span() {
    assert_bad("one_step", &replace("steps = 3", "steps = 1"), "rotor.twist_deg.steps", Some(7));
    let (ok, stderr, _, _) = run_text(
        "one_step_ok",
        &replace("blades = 4", "blades = 4\ntaper = { from = 0.8, to = 0.8, steps = 1 }"),
    );
    assert!(ok, "{stderr}");
}

#[test]
fn mission_weights_are_bounded() {
    let text = "mode = \"mission\"\n[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = 0.08\ntip_speed_mps = 220.0\n\
                [operating]\nweight_n = 70000.0\nflat_plate_area_m2 = 2.0\n[numerics]\nradial_stations = 6\nazimuth_stations = 8\n\
                [mission]\ncruise_advance_ratios = [0.2, 0.3]\ncruise_weights = [1e308, 1e308]\n";
    assert_bad("weights", text, "mission.cruise_weights", Some(15));
}

/// A sweep on the polar table `table` (written beside it as `polar.csv` unless `None`).
fn table_sweep(name: &str, table: Option<&[u8]>, extra: &str) -> (PathBuf, PathBuf) {
    let dir = scratch_dir(name);
    if let Some(t) = table {
        std::fs::write(dir.join("polar.csv"), t).unwrap();
    }
    let text =
        GOOD.replacen("[operating]", &format!("[airfoil]\ntable = \"polar.csv\"\n{extra}[operating]"), 1);
    let file = dir.join("sweep.toml");
    std::fs::write(&file, text).unwrap();
    (dir, file)
}

/// Runs `table_sweep`'s sweep; asserts a one-line failure containing `needles`, nothing written.
fn assert_table_refused(dir: &Path, file: &Path, needles: &[&str]) {
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", file.to_str().unwrap(), "--backend", "cpu", "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && !out.exists(), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{n}: {stderr}");
    }
}

const TABLE: &str = "alpha_deg,cl,cd\n-10,-1.0,0.02\n0,0.0,0.01\n10,1.0,0.02\n";

#[test]
fn polar_tables_bad_and_odd() {
    // A byte-order mark is accepted.
    let (dir, file) = table_sweep("bom", Some(format!("\u{feff}{TABLE}").as_bytes()), "");
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", file.to_str().unwrap(), "--backend", "cpu", "--quiet", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Negative drag, in the table or from cd_offset: the table's line.
    let (dir, file) = table_sweep("neg_cd", Some(TABLE.replace("0,0.0,0.01", "0,0.0,-0.01").as_bytes()), "");
    assert_table_refused(&dir, &file, &["polar.csv:3:", "cd -0.01 is negative"]);
    let (dir, file) = table_sweep("offset", Some(TABLE.as_bytes()), "cd_offset = -1\n");
    assert_table_refused(&dir, &file, &["polar.csv:2:", "with cd_offset = -1"]);
    let (dir, file) = table_sweep("offset_range", Some(TABLE.as_bytes()), "cd_offset = -2\n");
    assert_table_refused(&dir, &file, &["sweep.toml:12:", "airfoil.cd_offset"]);
    // A C81 header with an absurd count: refused before allocating (it aborted).
    let (dir, file) = table_sweep("c81", Some(b"T 2 999999999999999 2 3\n0.3 0.6\n-180 0 0\n"), "");
    assert_table_refused(&dir, &file, &["polar.csv:1:", "C81 header", "the file has 2 lines"]);
    // A folder or a FIFO is reported as what it is, not as missing.
    let (dir, file) = table_sweep("dir", None, "");
    std::fs::create_dir(dir.join("polar.csv")).unwrap();
    assert_table_refused(&dir, &file, &["sweep.toml:11:", "airfoil.table", "is a folder"]);
    let (dir, file) = table_sweep("fifo", None, "");
    assert!(Command::new("mkfifo").arg(dir.join("polar.csv")).status().unwrap().success());
    assert_table_refused(&dir, &file, &["sweep.toml:11:", "airfoil.table", "FIFO"]);
}
