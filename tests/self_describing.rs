//! Output folders describe their own inputs: `sweep.toml` and a copy of every table with
//! their SHA-256 in `summary.json`, the version, the fixed inputs, `columns.csv` covering
//! every column of every CSV written, and `rotorsweep run OUT/sweep.toml` reproducing the
//! folder (every file byte for byte, `summary.json` but for its timings and the sweep
//! file's path).

use rotorsweep::model::schema::COLUMNS;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-self-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `sweep` on the CPU path into `out`, in `cwd`.
fn run(cwd: &Path, sweep: &Path, out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .current_dir(cwd)
        .args(["run", sweep.to_str().unwrap(), "--backend", "cpu", "-q", "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}: {}", sweep.display(), String::from_utf8_lossy(&o.stderr));
    assert!(o.stdout.is_empty() && o.stderr.is_empty(), "-q prints nothing on success");
}

fn summary(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// Every file under `dir`, relative to it.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    out.sort();
    out
}

/// `b` reproduces `a`: the same files, byte for byte but `summary.json`, which differs
/// only in its timings, its memory and the sweep file's path.
fn assert_reproduces(a: &Path, b: &Path) {
    assert_eq!(files(a), files(b));
    for f in files(a).iter().filter(|f| *f != "summary.json") {
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
    let strip = |mut v: Value| {
        for k in ["wall_time_s", "designs_per_s", "peak_memory_mib"] {
            v.as_object_mut().unwrap().remove(k);
        }
        v["sweep"].as_object_mut().unwrap().remove("file");
        v
    };
    assert_eq!(strip(summary(a)), strip(summary(b)), "summary.json beyond timings");
}

#[test]
fn a_folder_reruns_from_itself() {
    let dir = scratch("rerun");
    let sweeps = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    for name in ["hover_fm_map", "naca0012_table", "forward_power_curve", "mission_pareto"] {
        let (a, b) = (dir.join(format!("{name}-a")), dir.join(format!("{name}-b")));
        run(&dir, &sweeps.join(format!("{name}.toml")), &a);
        // From another working directory, with nothing but the folder.
        run(&a, Path::new("sweep.toml"), &b);
        assert_reproduces(&a, &b);
        let s = summary(&a);
        assert_eq!(s["rotorsweep_version"], env!("CARGO_PKG_VERSION"));
        let copy = std::fs::read(a.join("sweep.toml")).unwrap();
        assert_eq!(
            copy,
            std::fs::read(sweeps.join(format!("{name}.toml"))).unwrap(),
            "{name}: a verbatim copy"
        );
        assert_eq!(s["inputs"]["sweep"]["sha256"], s["sweep"]["sha256"]);
    }
    let s = summary(&dir.join("naca0012_table-a"));
    let table = &s["inputs"]["tables"][0];
    assert_eq!(table["given"], "polars/naca0012v2.txt");
    assert_eq!(table["copy"], "polars/naca0012v2.txt");
    let original = std::fs::read(sweeps.join("polars/naca0012v2.txt")).unwrap();
    assert_eq!(std::fs::read(dir.join("naca0012_table-a/polars/naca0012v2.txt")).unwrap(), original);
    assert_eq!(table["sha256"].as_str().unwrap(), rotorsweep::sweep::files::sha256_hex(&original));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_table_outside_the_sweeps_folder_is_copied_and_named_in_the_copy() {
    let dir = scratch("outside");
    std::fs::create_dir_all(dir.join("sweeps")).unwrap();
    let table = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/polars/naca0012v2.txt");
    std::fs::copy(&table, dir.join("polar.txt")).unwrap();
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/naca0012_table.toml"))
            .unwrap()
            .replace("\"polars/naca0012v2.txt\"", "'../polar.txt'");
    std::fs::write(dir.join("sweeps/s.toml"), &text).unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    run(&dir, Path::new("sweeps/s.toml"), &a);
    let copy = std::fs::read_to_string(a.join("sweep.toml")).unwrap();
    assert_eq!(copy, text.replace("'../polar.txt'", "\"tables/0-polar.txt\""), "only the path changes");
    let s = summary(&a);
    assert_eq!(s["inputs"]["tables"][0]["given"], "../polar.txt");
    assert_eq!(s["inputs"]["tables"][0]["copy"], "tables/0-polar.txt");
    assert_eq!(
        s["inputs"]["sweep"]["sha256"].as_str().unwrap(),
        rotorsweep::sweep::files::sha256_hex(copy.as_bytes())
    );
    // The table is gone: the folder alone reruns.
    std::fs::remove_file(dir.join("polar.txt")).unwrap();
    run(&dir, &a.join("sweep.toml"), &b);
    let points = |d: &Path| std::fs::read(d.join("points.csv")).unwrap();
    assert!(points(&a) == points(&b));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The header of the CSV file `path`.
fn header(path: &Path) -> Vec<String> {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    r.headers().unwrap().iter().map(str::to_string).collect()
}

#[test]
fn columns_csv_covers_every_column_written_and_summary_the_fixed_inputs() {
    let dir = scratch("columns");
    let sweeps = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    for name in
        ["hover_fm_map", "hover_fm_ct", "forward_power_curve", "forward_power_by_weight", "mission_pareto"]
    {
        let out = dir.join(name);
        run(&dir, &sweeps.join(format!("{name}.toml")), &out);
        let mut columns = csv::Reader::from_path(out.join("columns.csv")).unwrap();
        assert_eq!(columns.headers().unwrap(), vec!["name", "unit", "description", "modes", "files"]);
        let rows: Vec<csv::StringRecord> = columns.records().map(Result::unwrap).collect();
        let holds = |r: &csv::StringRecord, file: &str| r[4].split(' ').any(|f| f == file);
        let names: Vec<&str> = rows.iter().filter(|r| holds(r, "points.csv")).map(|r| &r[0]).collect();
        assert_eq!(names, header(&out.join("points.csv")), "{name}: the columns of points.csv, in order");
        // Every CSV written with a header row: each of its columns is a row naming it.
        let written: Vec<String> = summary(&out)["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f.as_str().unwrap().to_string())
            .filter(|f| f.ends_with(".csv") && f != "columns.csv")
            .filter(|f| !f.starts_with("heatmap_") || f.ends_with("_cells.csv"))
            .collect();
        assert!(written.len() >= 3, "{name}: {written:?}");
        for file in &written {
            for column in header(&out.join(file)) {
                assert!(
                    rows.iter().any(|r| r[0] == *column && holds(r, file)),
                    "{name}: columns.csv misses {column} of {file}"
                );
            }
        }
        for r in &rows {
            assert!(r.iter().all(|field| !field.is_empty()), "{name}: {r:?}");
            assert!(r[4].split(' ').all(|f| written.iter().any(|w| w == f)), "{name}: {r:?}");
            // `stations.csv`'s `inflow_ratio` is each station's lambda: a row of its own.
            let stations_only = &r[4] == "stations.csv";
            if let Some(c) = COLUMNS.iter().find(|c| c.name == &r[0]).filter(|_| !stations_only) {
                assert_eq!((&r[1], &r[2], &r[3]), (c.unit, c.doc, c.modes.names().as_str()));
            }
        }
        let s = summary(&out);
        let fixed = s["fixed_inputs"].as_object().unwrap();
        for key in ["radius_m", "blades", "tip_speed_mps", "altitude_m"] {
            assert!(fixed.contains_key(key), "{name}: fixed inputs hold {key}: {fixed:?}");
        }
        for axis in s["axes"].as_array().unwrap() {
            assert!(!fixed.contains_key(axis["key"].as_str().unwrap()), "{name}: an axis is not fixed");
        }
    }
    let s = summary(&dir.join("hover_fm_map"));
    assert_eq!(s["fixed_inputs"]["radius_m"], 8.18);
    assert_eq!(s["fixed_inputs"]["thrust_coefficient"], 0.0065);
    assert!(
        s["fixed_inputs"].get("advance_ratio").is_none(),
        "forward flight's defaults are not hover's inputs"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
