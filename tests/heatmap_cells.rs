//! `heatmap_<value>_<reduce>_<x>_<y>_cells.csv` names, for every cell, the value, the number of
//! valid designs and (max, min) the design achieving it: checked against a brute-force
//! pass over `points.csv` of the same run.

use std::collections::HashMap;
use std::process::Command;

const SWEEP: &str = r#"name = "cells"
[rotor]
radius_m = 7.0
blades = 4
root_cutout = 0.12
twist_deg = { from = -20.0, to = 0.0, steps = 6 }
solidity = { from = 0.05, to = 0.11, steps = 4 }
taper = [0.6, 1.0]
tip_speed_mps = [200.0, 215.0]
[operating]
thrust_coefficient = [0.005, 0.007, 0.013]
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "figure_of_merit"
reduce = "max"
[[output.heatmap]]
x = "solidity"
y = "taper"
value = "power_kw"
reduce = "min"
[[output.heatmap]]
x = "twist_deg"
y = "taper"
value = "collective_deg"
reduce = "mean"
"#;

type Table = (Vec<String>, Vec<Vec<String>>);

fn read(path: &std::path::Path) -> Table {
    let mut r = csv::Reader::from_path(path).unwrap();
    let head = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|x| x.unwrap().iter().map(String::from).collect()).collect();
    (head, rows)
}

fn col(t: &Table, name: &str) -> usize {
    t.0.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn every_cell_names_the_design_that_achieves_it() {
    let dir = std::env::temp_dir().join(format!("rotorsweep-cells-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sweep = dir.join("cells.toml");
    std::fs::write(&sweep, SWEEP).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", sweep.to_str().unwrap(), "--backend", "cpu", "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let points = read(&out.join("points.csv"));
    let failed = |row: &[String]| {
        let s = &row[col(&points, "status")];
        s.contains("thrust_unreachable") || s.contains("not_converged")
    };
    let some_failed = points.1.iter().filter(|r| failed(r)).count();
    assert!(some_failed > 0, "the grid holds failed designs (CT 0.013 at low solidity)");
    for (value, x, y, reduce, n_cells) in [
        ("figure_of_merit", "twist_deg", "solidity", "max", 6 * 4),
        ("power_kw", "solidity", "taper", "min", 4 * 2),
        ("collective_deg", "twist_deg", "taper", "mean", 6 * 2),
    ] {
        let cells = read(&out.join(format!("heatmap_{value}_{reduce}_{x}_{y}_cells.csv")));
        // Brute force: the valid designs of each (x, y) cell, in index order.
        let mut by_cell: HashMap<(String, String), Vec<(u64, f64)>> = HashMap::new();
        for row in points.1.iter().filter(|r| !failed(r)) {
            let v = &row[col(&points, value)];
            if v.is_empty() {
                continue;
            }
            let key = (row[col(&points, x)].clone(), row[col(&points, y)].clone());
            let index: u64 = row[col(&points, "design_index")].parse().unwrap();
            by_cell.entry(key).or_default().push((index, v.parse().unwrap()));
        }
        assert_eq!(cells.1.len(), n_cells, "{value}: one row per cell");
        for row in &cells.1 {
            let key = (row[0].clone(), row[1].clone());
            let designs = by_cell.get(&key).cloned().unwrap_or_default();
            assert_eq!(row[3], designs.len().to_string(), "{value} cell {key:?}: count");
            if designs.is_empty() {
                assert!(row[2].is_empty());
                continue;
            }
            let got: f64 = row[2].parse().unwrap();
            if reduce == "mean" {
                let mean = designs.iter().map(|d| d.1).sum::<f64>() / designs.len() as f64;
                assert!((got - mean).abs() <= 1e-12 * mean.abs(), "{value} {key:?}: {got} vs {mean}");
                assert_eq!(cells.0.len(), 4, "a mean cell names no design");
                continue;
            }
            let best =
                designs
                    .iter()
                    .copied()
                    .reduce(|a, b| {
                        if (reduce == "max" && b.1 > a.1) || (reduce == "min" && b.1 < a.1) {
                            b
                        } else {
                            a
                        }
                    })
                    .unwrap();
            assert_eq!(got, best.1, "{value} {key:?}");
            assert_eq!(row[4], best.0.to_string(), "{value} {key:?}: design achieving it");
            let point = points.1.iter().find(|r| r[col(&points, "design_index")] == row[4]).unwrap();
            for (k, name) in cells.0.iter().enumerate().skip(5) {
                assert_eq!(row[k], point[col(&points, name)], "{value} {key:?}: {name} of the design");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
