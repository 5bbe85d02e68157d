//! The docs: the README is a short user's guide with the licences beside it,
//! `docs/outputs.md` documents every output column with its unit, `docs/sweep-file.md`
//! the bounds of every key, every shipped sweep parses, and every sweep the README or
//! `docs/` names exists and runs as written (`check` for all, `run` for the small ones).

use rotorsweep::model::schema::COLUMNS;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The text of a file of the repository.
fn read(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The README and every page of `docs/`, as (name, text).
fn pages() -> Vec<(String, String)> {
    let mut pages = vec![("README.md".to_string(), read("README.md"))];
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    for entry in std::fs::read_dir(docs).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            let name = format!("docs/{}", path.file_name().unwrap().to_string_lossy());
            pages.push((name.clone(), read(&name)));
        }
    }
    pages
}

#[test]
fn the_readme_is_a_short_guide_with_its_licences() {
    let readme = read("README.md");
    let lines = readme.lines().count();
    assert!(lines <= 250, "README.md has {lines} lines, at most 250");
    for command in [
        "cargo run --release -- run sweeps/hover_fm_map.toml",
        "cargo test --release",
        "cargo install --path .",
    ] {
        assert!(readme.contains(command), "README.md names `{command}`");
    }
    assert!(read("LICENSE-MIT").contains("Permission is hereby granted"));
    assert!(read("LICENSE-APACHE").contains("Apache License"));
    assert!(read("Cargo.toml").contains("license = \"MIT OR Apache-2.0\""));
    // Every relative link and picture of the README and docs/ names a file that exists.
    for (name, text) in pages() {
        let base = if name.starts_with("docs/") { "docs" } else { "." };
        for target in text.split("](").skip(1).filter_map(|t| t.split(')').next()) {
            if target.starts_with("http") || target.starts_with('#') {
                continue;
            }
            let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(base).join(target);
            assert!(path.exists(), "{name} links {target}, which does not exist");
        }
    }
}

#[test]
fn the_outputs_reference_lists_every_output_column_with_its_unit() {
    let outputs = read("docs/outputs.md");
    for c in COLUMNS.iter() {
        let row = format!("| `{}` | {} |", c.name, c.unit);
        assert!(outputs.contains(&row), "docs/outputs.md misses the row of {}: {row}", c.name);
    }
}

#[test]
fn every_shipped_sweep_parses() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            rotorsweep::sweep::parse::load(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 3);
}

#[test]
fn the_sweep_file_reference_lists_the_bounds_of_every_key() {
    use rotorsweep::model::params::Param;
    let reference = read("docs/sweep-file.md");
    let missing: Vec<String> = Param::ALL
        .iter()
        .map(|p| format!("| `{}.{}` | {} | {} |", p.section().name(), p.key(), p.range().phrase(), p.doc()))
        .filter(|row| !reference.contains(row.as_str()))
        .collect();
    assert!(missing.is_empty(), "docs/sweep-file.md misses the rows:\n{}", missing.join("\n"));
}

/// Every `NAME.toml` of `sweeps/` that the README or a page of `docs/` names (as
/// `sweeps/NAME.toml` or, in a list of shipped sweeps, `NAME.toml`).
fn named_sweeps() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut named = Vec::new();
    for (name, text) in pages() {
        for word in text.split(|c: char| !(c.is_alphanumeric() || "_./-".contains(c))) {
            let file = word.strip_prefix("sweeps/").unwrap_or(word);
            if !file.ends_with(".toml")
                || file.contains('/')
                || file == "Cargo.toml"
                || file == "sweep.toml"
                || file.contains("SWEEP")
            {
                continue;
            }
            let path = dir.join(file);
            assert!(path.is_file(), "{name} names {word}, which is not in sweeps/");
            if !named.contains(&path) {
                named.push(path);
            }
        }
    }
    named.sort();
    named
}

#[test]
fn every_sweep_the_docs_name_runs_as_written() {
    let named = named_sweeps();
    for example in ["hover_fm_map.toml", "hover_fm_ct.toml", "forward_power_by_weight.toml"] {
        assert!(named.iter().any(|p| p.ends_with(example)), "the README's example {example}");
    }
    let out = std::env::temp_dir().join(format!("rotorsweep-docs-{}", std::process::id()));
    for sweep in &named {
        let bin = |args: &[&str]| {
            let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep")).args(args).output().unwrap();
            assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
            String::from_utf8_lossy(&o.stdout).into_owned()
        };
        let path = sweep.to_str().unwrap();
        let check = bin(&["check", path]);
        let designs: u64 = check
            .lines()
            .find_map(|l| l.strip_prefix("designs: "))
            .and_then(|d| d.trim().parse().ok())
            .unwrap_or_else(|| panic!("{path}: check prints the designs: {check}"));
        // The small ones run as the docs show them (on the CPU path: the GPU path has
        // its own tests); the big ones are for a GPU or a cluster, and `check` is theirs.
        if designs <= 2_000 {
            bin(&["run", path, "--backend", "cpu", "-q", "--force", "-o", out.to_str().unwrap()]);
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}
