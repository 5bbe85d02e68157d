//! The inputs of a run in its output folder, so that the folder reruns from itself
//! (`rotorsweep run OUT/sweep.toml`): `sweep.toml`, the text of the sweep file, and a
//! copy of every table it read.
//!
//! A table keeps the path the sweep file gives it, inside the output folder, when that
//! path stays below the sweep file's folder and does not take the name of an output file
//! (`polars/naca0012v2.txt` is copied to `OUT/polars/naca0012v2.txt`), and the copy of the
//! sweep file is then its text unchanged. Otherwise (a path with `..`, an absolute path,
//! a table named like an output file) the copy goes to `tables/<k>-<file name>` and the
//! copy of the sweep file names it there instead: the one change made to its text.

use crate::output::folder::StagedFolder;
use crate::sweep::files::{reread, sha256_hex};
use crate::sweep::Sweep;
use anyhow::{bail, Context};
use serde_json::{json, Value};
use std::path::{Component, Path};

/// The copy of the sweep file.
pub const SWEEP_COPY: &str = "sweep.toml";
/// The folder of the copies of tables that cannot keep their path.
pub const TABLES: &str = "tables";

/// Where the copy of table `k`, named `given` by the sweep file, goes in an output folder
/// whose own files are `taken` (see the module doc); `true` when it keeps its path.
fn place(k: usize, given: &str, taken: &[String]) -> (String, bool) {
    let path = Path::new(given);
    let below = path.components().all(|c| matches!(c, Component::Normal(_)));
    let first = path.components().next().map(|c| c.as_os_str().to_string_lossy().into_owned());
    let free = first.is_some_and(|f| f != TABLES && !taken.contains(&f));
    if below && free {
        return (path.to_string_lossy().into_owned(), true);
    }
    let name = path.file_name().map_or_else(|| "table".into(), |n| n.to_string_lossy().into_owned());
    (format!("{TABLES}/{k}-{name}"), false)
}

/// `text` with the string at `span` replaced by the TOML string of `path`.
fn renamed(text: &str, span: &std::ops::Range<usize>, path: &str) -> String {
    let quoted = toml::Value::String(path.to_string()).to_string();
    format!("{}{quoted}{}", &text[..span.start], &text[span.end..])
}

/// Writes the copies of `sweep`'s inputs into `folder`, whose other files are `taken`.
/// Returns the files written and their account for `summary.json` (`sweep`: the copy of
/// the sweep file and its SHA-256; `tables`: each table's key, the path given, the
/// SHA-256 of what was read and where its copy is).
pub fn write_inputs(
    folder: &StagedFolder,
    sweep: &Sweep,
    taken: &[String],
) -> anyhow::Result<(Vec<String>, Value)> {
    let mut text = sweep.text.to_string();
    let mut files = Vec::new();
    let mut tables = Vec::new();
    // From the last table back, so that the spans before each rename stay valid.
    let mut inputs: Vec<_> = sweep.inputs.iter().enumerate().collect();
    inputs.sort_by_key(|(_, i)| std::cmp::Reverse(i.span.start));
    for (k, input) in inputs {
        let bytes = reread(&input.path, &input.sha256, "polar table")?;
        let (copy, kept) = place(k, &input.given, taken);
        if files.contains(&copy) {
            bail!("{}: two tables would be copied to {copy}", sweep.path.display());
        }
        if !kept {
            text = renamed(&text, &input.span, &copy);
        }
        let path = folder.file(&copy);
        let write = || -> anyhow::Result<()> {
            std::fs::create_dir_all(path.parent().expect("a file in the folder"))?;
            Ok(std::fs::write(&path, &bytes)?)
        };
        write().with_context(|| format!("writing {}", path.display()))?;
        tables.push(json!({ "key": input.key, "given": input.given, "sha256": input.sha256, "copy": copy }));
        files.push(copy);
    }
    tables.reverse();
    files.reverse();
    let path = folder.file(SWEEP_COPY);
    std::fs::write(&path, &text).with_context(|| format!("writing {}", path.display()))?;
    files.insert(0, SWEEP_COPY.to_string());
    let account = json!({
        "sweep": { "copy": SWEEP_COPY, "sha256": sha256_hex(text.as_bytes()) },
        "tables": tables,
    });
    Ok((files, account))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_keep_their_path_below_the_sweep_only() {
        let taken = vec!["points.csv".to_string()];
        assert_eq!(place(0, "polars/a.txt", &taken), ("polars/a.txt".into(), true));
        assert_eq!(place(0, "a.csv", &taken), ("a.csv".into(), true));
        assert_eq!(place(1, "../polars/a.txt", &taken), ("tables/1-a.txt".into(), false));
        assert_eq!(place(0, "/data/a.txt", &taken), ("tables/0-a.txt".into(), false));
        assert_eq!(place(0, "./a.txt", &taken), ("tables/0-a.txt".into(), false));
        assert_eq!(place(0, "points.csv", &taken), ("tables/0-points.csv".into(), false));
        assert_eq!(place(0, "tables/a.txt", &taken), ("tables/0-a.txt".into(), false));
    }

    #[test]
    fn a_renamed_table_is_a_toml_string() {
        let text = "[airfoil]\ntable = '../x\\y.txt'\n";
        let span = 18..30;
        assert_eq!(&text[span.clone()], "'../x\\y.txt'");
        for path in ["tables/0-x.txt", "tables/0-x\"y.txt", "tables/0-x'y\\z.txt"] {
            let t: toml::Table = toml::from_str(&renamed(text, &span, path)).unwrap();
            assert_eq!(t["airfoil"]["table"].as_str(), Some(path));
        }
    }
}
