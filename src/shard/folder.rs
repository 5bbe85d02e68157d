//! Writing a shard folder: everything `merge` needs, each file listed in the manifest
//! with its SHA-256, size and row count, and the completion marker (holding the
//! manifest's SHA-256) last.

use crate::eval::BackendInfo;
use crate::output::folder::StagedFolder;
use crate::reduce::ReducersState;
use crate::shard::manifest::{file_sum, marker_text, FileSum, Manifest, Ranges, TableCopy, FORMAT};
use crate::shard::state::{write_state, STATE};
use crate::shard::{ShardSpec, MANIFEST, MARKER, SWEEP_COPY};
use crate::sweep::files::{reread, sha256_hex};
use crate::sweep::Sweep;
use anyhow::Context;
use std::collections::BTreeMap;

/// The folder of the copies of the sweep's tables.
pub const TABLES: &str = "tables";

/// The shard folder's files as they are written, each with its checksum.
struct Files<'a> {
    folder: &'a StagedFolder,
    sums: BTreeMap<String, FileSum>,
}

impl Files<'_> {
    /// Writes `name` by `write` (which returns its rows, if it has rows) and records it.
    fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&std::path::Path) -> anyhow::Result<Option<u64>>,
    ) -> anyhow::Result<()> {
        let path = self.folder.file(name);
        let rows = write(&path).with_context(|| format!("writing {}", path.display()))?;
        self.record(name, rows)
    }

    /// Records file `name`, already written, with `rows`.
    fn record(&mut self, name: &str, rows: Option<u64>) -> anyhow::Result<()> {
        let path = self.folder.file(name);
        let (sha256, bytes) = file_sum(&path).with_context(|| format!("reading back {}", path.display()))?;
        self.sums.insert(name.to_string(), FileSum { sha256, bytes, rows });
        Ok(())
    }
}

/// Writes shard `spec`'s folder with its reducers' `state` (`points.csv`, when written,
/// is there already, with `points` rows).
pub fn write_shard(
    folder: &StagedFolder,
    sweep: &Sweep,
    info: &BackendInfo,
    state: &ReducersState,
    spec: ShardSpec,
    (points, wall_time_s): (Option<u64>, f64),
) -> anyhow::Result<()> {
    let mut files = Files { folder, sums: BTreeMap::new() };
    let bytes = reread(&sweep.path, &sweep.sha256, "sweep file")?;
    files.write(SWEEP_COPY, |p| Ok(std::fs::write(p, &bytes).map(|_| None)?))?;
    let mut tables = Vec::new();
    if !sweep.inputs.is_empty() {
        std::fs::create_dir(folder.file(TABLES))?;
    }
    for (k, input) in sweep.inputs.iter().enumerate() {
        let bytes = reread(&input.path, &input.sha256, "polar table")?;
        let base =
            input.path.file_name().map_or_else(|| "table".into(), |n| n.to_string_lossy().into_owned());
        let copy = format!("{TABLES}/{k}-{base}");
        files.write(&copy, |p| Ok(std::fs::write(p, &bytes).map(|_| None)?))?;
        tables.push(TableCopy { key: input.key.clone(), given: input.given.clone(), copy });
    }
    files.write(STATE, |p| write_state(p, state).map(|_| None))?;
    if let Some(rows) = points {
        files.record("points.csv", Some(rows))?;
    }
    let (ranges, designs) = Ranges::of(&spec, sweep.len());
    let manifest = Manifest {
        format: FORMAT,
        rotorsweep_version: env!("CARGO_PKG_VERSION").into(),
        sweep_sha256: sweep.sha256.clone(),
        sweep_file: sweep.path.display().to_string(),
        shard: spec.index,
        of: spec.count,
        block: spec.block(sweep.len()),
        designs,
        ranges,
        points: points.is_some(),
        backend: info.backend.clone(),
        adapter: info.adapter.clone(),
        precision: format!("{:?}", info.precision).to_lowercase(),
        wall_time_s,
        tables,
        files: files.sums,
    };
    let text = serde_json::to_string_pretty(&manifest)? + "\n";
    let path = folder.file(MANIFEST);
    std::fs::write(&path, &text).with_context(|| format!("writing {}", path.display()))?;
    let path = folder.file(MARKER);
    std::fs::write(&path, marker_text(&sha256_hex(text.as_bytes())))
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}
