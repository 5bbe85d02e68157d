//! Damaged shards are refused: `merge` checks every file of every shard folder against
//! the checksums of its manifest (itself checked by the completion marker), and — for a
//! manifest or a reducers' state that is consistent but wrong, re-signed here as a
//! hand-made one would be — the shard indices, the design ranges against the sweep's
//! grid, the rows and design indices of `points.csv`, and the state (`state.json`): its
//! layout version, counts, ranking and cells against the shard's designs and their
//! results. Every refusal is one line naming the shard folder and the file, exit 1,
//! nothing written. Tables travel in the
//! shard folders: a merge reads their copies, wherever it runs and whatever happened to
//! the originals.

use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SWEEP: &str = "[rotor]\nradius_m = 7.0\nblades = 4\ntwist_deg = { from = -20.0, to = 0.0, steps = 4 }\n\
     solidity = [0.06, 0.08, 0.1]\ntip_speed_mps = 215.0\n[operating]\nthrust_coefficient = 0.006\n\
     [numerics]\nradial_stations = 10\n[output]\ntop = 5\n[[output.heatmap]]\nx = \"twist_deg\"\ny = \"solidity\"\n\
     value = \"figure_of_merit\"\n";

fn bin(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorsweep")).args(args).current_dir(dir).output().unwrap()
}

fn ok(o: Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A folder with the sweep, its 3 shards s0..s2 and the whole run `whole`.
fn setup(name: &str, sweep: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-integrity-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("sweep.toml"), sweep).unwrap();
    for i in 0..3 {
        let (shard, out) = (format!("{i}/3"), format!("s{i}"));
        ok(bin(
            &dir,
            &["run", "sweep.toml", "--backend", "cpu", "--quiet", "--shard", &shard, "--out", &out],
        ));
    }
    ok(bin(&dir, &["run", "sweep.toml", "--backend", "cpu", "--quiet", "--out", "whole"]));
    dir
}

fn fresh(dir: &Path) {
    for i in 0..3 {
        let _ = std::fs::remove_dir_all(dir.join(format!("s{i}")));
        let (shard, out) = (format!("{i}/3"), format!("s{i}"));
        ok(bin(dir, &["run", "sweep.toml", "--backend", "cpu", "--quiet", "--shard", &shard, "--out", &out]));
    }
}

fn sha(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Rewrites shard `s`'s manifest by `edit` and signs it again (as a consistent but wrong
/// hand-made manifest would be).
fn resign(s: &Path, edit: impl FnOnce(&mut Value)) {
    let mut m: Value = serde_json::from_str(&std::fs::read_to_string(s.join("shard.json")).unwrap()).unwrap();
    edit(&mut m);
    let text = serde_json::to_string_pretty(&m).unwrap() + "\n";
    std::fs::write(s.join("shard.json"), &text).unwrap();
    std::fs::write(s.join("COMPLETE"), format!("complete\nshard.json sha256 {}\n", sha(text.as_bytes())))
        .unwrap();
}

/// Replaces file `name` of shard `s` by `bytes` and, when `sign`, records it in the
/// manifest (checksum, size, and `rows` when given).
fn replace(s: &Path, name: &str, bytes: &[u8], sign: bool, rows: Option<u64>) {
    std::fs::write(s.join(name), bytes).unwrap();
    if sign {
        resign(s, |m| {
            let f = &mut m["files"][name];
            f["sha256"] = sha(bytes).into();
            f["bytes"] = (bytes.len() as u64).into();
            if let Some(r) = rows {
                f["rows"] = r.into();
            }
        });
    }
}

/// `merge` refuses with one line naming shard folder `s` and file `file`, and `needle`.
fn refused(dir: &Path, s: &str, file: &str, needle: &str) {
    let o = bin(dir, &["merge", "--out", "merged", "s0", "s1", "s2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{s}/{file}, {needle}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(&format!("{s}/{file}")), "names {s}/{file}: {err}");
    assert!(err.contains(needle), "`{needle}` in: {err}");
    assert!(!dir.join("merged").exists(), "nothing written: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The file without its last line (a file of one line: its first half).
fn truncated(p: &Path) -> Vec<u8> {
    let b = std::fs::read(p).unwrap();
    let cut = b[..b.len() - 2].iter().rposition(|&c| c == b'\n').map_or(b.len() / 2, |k| k + 1);
    b[..cut].to_vec()
}

/// Rewrites shard `s`'s `state.json` by `edit` and signs it again.
fn edit_state(s: &Path, edit: impl FnOnce(&mut Value)) {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(s.join("state.json")).unwrap()).unwrap();
    edit(&mut v);
    replace(s, "state.json", (serde_json::to_string(&v).unwrap() + "\n").as_bytes(), true, None);
}

#[test]
fn damaged_files_are_refused_by_their_checksums() {
    let dir = setup("sums", SWEEP);
    ok(bin(&dir, &["merge", "--out", "check", "s0", "s1", "s2"]));
    for file in ["points.csv", "state.json", "sweep.toml"] {
        let s1 = dir.join("s1");
        let original = std::fs::read(s1.join(file)).unwrap();
        replace(&s1, file, &truncated(&s1.join(file)), false, None);
        refused(&dir, "s1", file, "truncated or damaged");
        replace(&s1, file, &[], false, None);
        refused(&dir, "s1", file, "truncated or damaged");
        // The same size, one byte changed.
        let mut edited = original.clone();
        let k = edited.iter().position(|c| c.is_ascii_digit()).unwrap();
        edited[k] = if edited[k] == b'9' { b'8' } else { edited[k] + 1 };
        replace(&s1, file, &edited, false, None);
        refused(&dir, "s1", file, "does not match its checksum");
        replace(&s1, file, &original, false, None);
    }
    // The manifest itself, against the marker.
    let m = std::fs::read_to_string(dir.join("s2/shard.json")).unwrap();
    std::fs::write(dir.join("s2/shard.json"), m.replace("\"shard\": 2", "\"shard\": 7")).unwrap();
    refused(&dir, "s2", "shard.json", "does not match its checksum in COMPLETE");
    std::fs::write(dir.join("s2/shard.json"), &m).unwrap();
    std::fs::write(dir.join("s2/COMPLETE"), "complete\n").unwrap();
    refused(&dir, "s2", "COMPLETE", "no checksum");
    std::fs::remove_file(dir.join("s2/COMPLETE")).unwrap();
    refused(&dir, "s2", "COMPLETE", "incomplete shard 2/3");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn consistent_but_wrong_manifests_are_refused() {
    let dir = setup("manifests", SWEEP);
    type Edit = fn(&mut Value);
    let cases: [(Edit, &str); 8] = [
        (|m| m["shard"] = 7.into(), "shard 7 of 3"),
        (|m| m["of"] = serde_json::json!(1e15), "unreadable manifest"),
        (|m| m["of"] = 1_000_000_000_000_000u64.into(), "of <= 1048576"),
        // A shard folder of the previous layout (its manifest held the counts).
        (
            |m| {
                m["format"] = 2.into();
                m["counts"] = serde_json::json!({ "total": 4 });
            },
            "layout version 2 (this rotorsweep reads 3)",
        ),
        (|m| m["designs"] = 1000.into(), "are not those of shard 1/3"),
        (|m| m["block"] = 2.into(), "are not those of shard 1/3"),
        (
            |m| m["files"].as_object_mut().unwrap().remove("state.json").map(drop).unwrap(),
            "lists no checksum of state.json",
        ),
        (
            |m| m["files"]["../../sweep.toml"] = m["files"]["sweep.toml"].clone(),
            "not a file of the shard folder",
        ),
    ];
    for (edit, needle) in cases {
        resign(&dir.join("s1"), edit);
        refused(&dir, "s1", "shard.json", needle);
        fresh(&dir);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn re_signed_damage_is_refused_by_the_rows() {
    let dir = setup("rows", SWEEP);
    let s1 = dir.join("s1");
    // A truncated points.csv with its checksum and row count made to match.
    let cut = truncated(&s1.join("points.csv"));
    let rows = cut.iter().filter(|&&c| c == b'\n').count() as u64 - 1;
    replace(&s1, "points.csv", &cut, true, Some(rows));
    refused(&dir, "s1", "points.csv", "ends at line");
    fresh(&dir);
    // A row of another shard's design.
    let text = std::fs::read_to_string(s1.join("points.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let last = lines.len() - 1;
    let (head, _) = lines[last].rsplit_once(',').unwrap();
    lines[last] = format!("{head},0");
    replace(&s1, "points.csv", (lines.join("\n") + "\n").as_bytes(), true, None);
    refused(&dir, "s1", "points.csv", "expected");
    fresh(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn re_signed_wrong_states_are_refused() {
    let dir = setup("states", SWEEP);
    let s1 = dir.join("s1");
    type Edit = fn(&mut Value);
    let cases: [(Edit, &str); 13] = [
        (|v| v["format"] = 2.into(), "state layout version 2 (this rotorsweep reads 1)"),
        (|v| v["reducers"]["extra"] = 1.into(), "unreadable state"),
        (|v| v["reducers"]["counts"]["total"] = 1000.into(), "counts: 1000 designs, its ranges hold 4"),
        (|v| v["reducers"]["counts"]["per_flag"][0] = 5.into(), "more designs per status"),
        // The ranking: too long, a design of another shard, a wrong objective, disorder.
        (
            |v| {
                let t = v["reducers"]["topk"].as_array().unwrap().clone();
                v["reducers"]["topk"] = t.iter().chain(&t).cloned().collect::<Vec<_>>().into();
            },
            "more than output.top = 5",
        ),
        (|v| v["reducers"]["topk"][0]["index"] = 0.into(), "design 0 is not one of this shard"),
        (|v| v["reducers"]["topk"][0]["objective"] = 0.5.into(), "not its objective"),
        (|v| v["reducers"]["topk"].as_array_mut().unwrap().swap(0, 1), "out of order"),
        // A cell: a NaN value, no designs, another shard's design, off the map, another cell's design.
        (|v| v["reducers"]["maps"][0]["cells"][0][1][0] = "NaN".into(), "unreadable state"),
        (|v| v["reducers"]["maps"][0]["cells"][0][1][3] = 0.into(), "0 designs"),
        (|v| v["reducers"]["maps"][0]["cells"][0][1][2] = 0.into(), "design 0 is not one of this shard"),
        (|v| v["reducers"]["maps"][0]["cells"][0][0] = 99.into(), "outside the 4 x 3 map"),
        (
            |v| {
                let cells = &mut v["reducers"]["maps"][0]["cells"];
                let other = cells[1][1][2].clone();
                cells[0][1][2] = other;
            },
            "lies in another cell",
        ),
    ];
    for (edit, needle) in cases {
        edit_state(&s1, edit);
        refused(&dir, "s1", "state.json", needle);
        fresh(&dir);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn tables_travel_with_the_shards() {
    let table = "alpha_deg,cl,cd\n-180,0,0.02\n-10,-1.0,0.02\n0,0.0,0.01\n10,1.0,0.02\n180,0,0.02\n";
    let sweep = SWEEP.replace("[operating]", "[airfoil]\ntable = \"polars/t.csv\"\n[operating]");
    let dir = std::env::temp_dir().join(format!("rotorsweep-integrity-{}-tables", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("polars")).unwrap();
    std::fs::write(dir.join("polars/t.csv"), table).unwrap();
    let dir = {
        std::fs::write(dir.join("sweep.toml"), &sweep).unwrap();
        for i in 0..3 {
            let (shard, out) = (format!("{i}/3"), format!("s{i}"));
            ok(bin(
                &dir,
                &["run", "sweep.toml", "--backend", "cpu", "--quiet", "--shard", &shard, "--out", &out],
            ));
        }
        ok(bin(&dir, &["run", "sweep.toml", "--backend", "cpu", "--quiet", "--out", "whole"]));
        dir
    };
    // The original table edited, then gone; the merge runs from another folder.
    std::fs::write(dir.join("polars/t.csv"), table.replace("0.01", "0.5")).unwrap();
    std::fs::remove_dir_all(dir.join("polars")).unwrap();
    let elsewhere = std::env::temp_dir();
    let arg = |p: &str| dir.join(p).display().to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["merge", "--out", &arg("merged"), &arg("s0"), &arg("s1"), &arg("s2")])
        .current_dir(&elsewhere)
        .output()
        .unwrap();
    ok(o);
    for f in ["points.csv", "optimum.csv", "heatmap_figure_of_merit_max_twist_deg_solidity.csv"] {
        assert!(
            std::fs::read(dir.join("whole").join(f)).unwrap()
                == std::fs::read(dir.join("merged").join(f)).unwrap(),
            "{f}"
        );
    }
    // A damaged copy is refused by its checksum.
    let copy = std::fs::read_dir(dir.join("s0/tables")).unwrap().next().unwrap().unwrap().file_name();
    let name = format!("tables/{}", copy.to_string_lossy());
    std::fs::write(dir.join("s0").join(&name), "alpha_deg,cl,cd\n").unwrap();
    std::fs::remove_dir_all(dir.join("merged")).unwrap();
    refused(&dir, "s0", &name, "truncated or damaged");
    std::fs::remove_dir_all(&dir).unwrap();
}
