//! Writing a shard folder: everything `merge` needs, each file listed in the manifest
//! with its SHA-256, size and row count, and the completion marker (holding the
//! manifest's SHA-256) last.

use crate::eval::BackendInfo;
use crate::output::folder::StagedFolder;
use crate::output::rows::header;
use crate::reduce::heatmap::HeatmapAccumulator;
use crate::run::Reduced;
use crate::shard::manifest::{file_sum, marker_text, FileSum, Manifest, Ranges, TableCopy, FORMAT};
use crate::shard::{ShardSpec, MANIFEST, MARKER, SWEEP_COPY};
use crate::sweep::files::{reread, sha256_hex};
use crate::sweep::Sweep;
use anyhow::Context;
use serde_json::json;
use std::collections::BTreeMap;

/// The shard's Pareto front (mission sweeps): its rows, as `pareto.csv` has them.
pub const FRONT_ROWS: &str = "pareto.csv";
/// The shard's Pareto front: each point's figure of merit, cruise power, index and design.
pub const FRONT_POINTS: &str = "pareto.json";
/// The folder of the copies of the sweep's tables.
pub const TABLES: &str = "tables";

/// File name of heatmap `k`'s envelope cells in a shard folder.
pub fn cells_file(k: usize) -> String {
    format!("cells_{k}.csv")
}

/// Writes the cells of one envelope: `ix,iy,value,sum,index,count` for every cell that
/// holds a design (numbers round-trip exactly). Returns the rows written.
fn write_cells(path: &std::path::Path, m: &HeatmapAccumulator) -> anyhow::Result<u64> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(["ix", "iy", "value", "sum", "index", "count"])?;
    let mut rows = 0;
    for (k, c) in m.cells().iter().enumerate().filter(|(_, c)| c.count > 0) {
        let (ix, iy) = (k % m.nx, k / m.nx);
        w.write_record([
            ix.to_string(),
            iy.to_string(),
            format!("{}", c.value),
            c.sum.to_string(),
            c.index.to_string(),
            c.count.to_string(),
        ])?;
        rows += 1;
    }
    w.flush()?;
    Ok(rows)
}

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

/// Writes shard `spec`'s folder from its reduced results (`points.csv`, when written,
/// is there already, with `points` rows).
pub fn write_shard(
    folder: &StagedFolder,
    sweep: &Sweep,
    info: &BackendInfo,
    reduced: &Reduced,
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
    files.write("candidates.csv", |p| {
        let mut w = csv::Writer::from_path(p)?;
        w.write_record(header(sweep))?;
        for c in &reduced.candidates {
            w.write_record(&c.fields)?;
        }
        w.flush()?;
        Ok(Some(reduced.candidates.len() as u64))
    })?;
    let candidates: Vec<_> = reduced
        .candidates
        .iter()
        .map(|c| json!({ "objective": c.objective, "index": c.index, "design": c.design }))
        .collect();
    files.write("candidates.json", |p| {
        std::fs::write(p, serde_json::to_string_pretty(&candidates)? + "\n")?;
        Ok(Some(candidates.len() as u64))
    })?;
    if let Some(front) = &reduced.pareto {
        let mut points = Vec::new();
        files.write(FRONT_ROWS, |p| {
            let mut w = csv::Writer::from_path(p)?;
            w.write_record(header(sweep))?;
            for p in front.points() {
                w.write_record(&p.item.fields)?;
                points.push(json!({
                    "figure_of_merit": p.figure_of_merit,
                    "cruise_power_kw": p.cruise_power_kw,
                    "index": p.index,
                    "design": p.item.design,
                }));
            }
            w.flush()?;
            Ok(Some(front.points().len() as u64))
        })?;
        files.write(FRONT_POINTS, |p| {
            std::fs::write(p, serde_json::to_string_pretty(&points)? + "\n")?;
            Ok(Some(points.len() as u64))
        })?;
    }
    for (k, m) in reduced.maps.iter().enumerate() {
        files.write(&cells_file(k), |p| write_cells(p, m).map(Some))?;
    }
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
        counts: reduced.counts.clone(),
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
