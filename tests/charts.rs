//! Heatmaps named by their reduction and line charts (`[[output.plot]]`): two heatmaps
//! that differ only in `reduce` write two sets of files, identical maps are refused, a
//! line chart is written as CSV, PNG and SVG with the brute-force reduction of
//! `points.csv`, and a sweep of one axis gets a line chart, not a heatmap.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SWEEP: &str = r#"name = "charts"
[rotor]
radius_m = 5.0
blades = 4
twist_deg = [-16.0, -8.0, 0.0]
solidity = [0.06, 0.09]
tip_speed_mps = 200.0
[operating]
thrust_coefficient = { from = 0.003, to = 0.009, steps = 4 }
[numerics]
radial_stations = 16
[output]
top = 3
"#;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-charts-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `text` as `sweep.toml` in `dir` on the CPU path into `dir/out`.
fn run(dir: &Path, text: &str) -> Output {
    std::fs::write(dir.join("sweep.toml"), text).unwrap();
    Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .current_dir(dir)
        .args(["run", "sweep.toml", "--backend", "cpu", "-q", "-o", "out", "--force"])
        .output()
        .unwrap()
}

fn listed(out: &Path) -> Vec<String> {
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    s["files"].as_array().unwrap().iter().map(|f| f.as_str().unwrap().to_string()).collect()
}

fn map(kind: &str, keys: &[(&str, &str)]) -> String {
    let mut t = format!("[[output.{kind}]]\n");
    for (k, v) in keys {
        t.push_str(&format!("{k} = \"{v}\"\n"));
    }
    t
}

fn refused(o: &Output, key: &str, line: usize, says: &str) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains(&format!("sweep.toml:{line}:")), "line {line}: {stderr}");
    assert!(stderr.contains(&format!("`{key}`")) && stderr.contains(says), "{stderr}");
}

#[test]
fn heatmaps_differing_only_in_reduce_write_two_sets_of_files_and_twins_are_refused() {
    let dir = scratch("reduce");
    let keys = |r| vec![("x", "twist_deg"), ("y", "solidity"), ("value", "figure_of_merit"), ("reduce", r)];
    let text = format!("{SWEEP}{}{}", map("heatmap", &keys("max")), map("heatmap", &keys("min")));
    let o = run(&dir, &text);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let files = listed(&dir.join("out"));
    for r in ["max", "min"] {
        for ext in [".csv", "_cells.csv", ".png", ".svg"] {
            let f = format!("heatmap_figure_of_merit_{r}_twist_deg_solidity{ext}");
            assert_eq!(files.iter().filter(|g| **g == f).count(), 1, "{f} listed once: {files:?}");
            assert!(dir.join("out").join(&f).is_file(), "{f}");
        }
    }
    let read =
        |r: &str| std::fs::read(dir.join(format!("out/heatmap_figure_of_merit_{r}_twist_deg_solidity.csv")));
    assert_ne!(read("max").unwrap(), read("min").unwrap());
    // The same map twice, and a heatmap whose reduce is the default written out.
    let twice = format!("{SWEEP}{}{}", map("heatmap", &keys("min")), map("heatmap", &keys("min")));
    refused(&run(&dir, &twice), "output.heatmap", 19, "given twice");
    let default = format!("{SWEEP}{}{}", map("heatmap", &keys("max")), map("heatmap", &keys("max")[..3]));
    refused(&run(&dir, &default), "output.heatmap", 19, "heatmap_figure_of_merit_max_twist_deg_solidity");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The rows of a CSV file: header, then records.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    (header, r.records().map(|x| x.unwrap().iter().map(str::to_string).collect()).collect())
}

#[test]
fn a_line_chart_is_written_as_csv_png_and_svg_with_the_reduction_of_the_points() {
    let dir = scratch("plot");
    let plot = [
        ("x", "thrust_coefficient"),
        ("series", "solidity"),
        ("value", "figure_of_merit"),
        ("reduce", "max"),
    ];
    let o = run(&dir, &format!("{SWEEP}{}", map("plot", &plot)));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.join("out");
    let stem = "plot_figure_of_merit_thrust_coefficient_by_solidity";
    for ext in ["csv", "png", "svg"] {
        assert!(
            listed(&out).contains(&format!("{stem}.{ext}")) && out.join(format!("{stem}.{ext}")).is_file()
        );
    }
    let png = std::fs::File::open(out.join(format!("{stem}.png"))).unwrap();
    let info = png::Decoder::new(std::io::BufReader::new(png)).read_info().unwrap();
    assert_eq!((info.info().width, info.info().height), (1600, 1200));
    // Brute force: the best figure of merit over twist at each (CT, solidity).
    let (ph, points) = table(&out.join("points.csv"));
    let col = |name: &str| ph.iter().position(|h| h == name).unwrap();
    let mut best: HashMap<(String, String), f64> = HashMap::new();
    for row in points.iter().filter(|r| !r[col("figure_of_merit")].is_empty()) {
        let fm: f64 = row[col("figure_of_merit")].parse().unwrap();
        let cell =
            best.entry((row[col("thrust_coefficient")].clone(), row[col("solidity")].clone())).or_insert(fm);
        *cell = cell.max(fm);
    }
    let (h, rows) = table(&out.join(format!("{stem}.csv")));
    assert_eq!(&h[..5], ["thrust_coefficient", "solidity", "max_figure_of_merit", "designs", "design_index"]);
    assert_eq!(h[5], "twist_deg");
    assert_eq!(rows.len(), 4 * 2);
    for r in &rows {
        let want = best.get(&(r[0].clone(), r[1].clone())).copied();
        assert_eq!(r[2].parse::<f64>().ok(), want, "{r:?}");
        assert_eq!(r[3], "3", "three twists per point");
    }
    // The same chart with another reduce writes the same files: refused.
    let min = [
        ("x", "thrust_coefficient"),
        ("series", "solidity"),
        ("value", "figure_of_merit"),
        ("reduce", "min"),
    ];
    let twins = format!("{SWEEP}{}{}", map("plot", &plot), map("plot", &min));
    refused(&run(&dir, &twins), "output.plot", 19, "same value, x and series");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_of_one_axis_gets_a_line_chart_not_a_heatmap() {
    let dir = scratch("one-axis");
    let one = SWEEP.replace("[-16.0, -8.0, 0.0]", "-8.0").replace("[0.06, 0.09]", "0.08");
    let heatmap =
        map("heatmap", &[("x", "thrust_coefficient"), ("y", "thrust_coefficient"), ("value", "ct")]);
    refused(
        &run(&dir, &format!("{one}{heatmap}")),
        "output.heatmap.x",
        15,
        "[[output.plot]] x = \"thrust_coefficient\"",
    );
    let o =
        run(&dir, &format!("{one}{}", map("plot", &[("x", "thrust_coefficient"), ("value", "power_kw")])));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.join("out");
    let (h, rows) = table(&out.join("plot_power_kw_thrust_coefficient.csv"));
    assert_eq!(h, ["thrust_coefficient", "max_power_kw", "designs", "design_index"]);
    let (_, points) = table(&out.join("points.csv"));
    assert_eq!(rows.len(), 4);
    for (r, p) in rows.iter().zip(&points) {
        assert_eq!((&r[0], &r[3]), (&p[0], &p[p.len() - 1]), "one design per point");
    }
    for ext in ["png", "svg"] {
        assert!(out.join(format!("plot_power_kw_thrust_coefficient.{ext}")).is_file());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
