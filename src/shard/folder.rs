//! Writing a shard folder: everything `merge` needs, the completion marker last.

use crate::eval::BackendInfo;
use crate::output::folder::StagedFolder;
use crate::output::rows::header;
use crate::reduce::heatmap::HeatmapAccumulator;
use crate::run::Reduced;
use crate::shard::{ShardSpec, MANIFEST, MARKER, SWEEP_COPY};
use crate::sweep::Sweep;
use anyhow::{bail, Context};
use serde_json::json;
use sha2::{Digest, Sha256};

/// The shard's Pareto front (mission sweeps): its rows, as `pareto.csv` has them.
pub const FRONT_ROWS: &str = "pareto.csv";
/// The shard's Pareto front: each point's figure of merit, cruise power, index and design.
pub const FRONT_POINTS: &str = "pareto.json";

/// File name of heatmap `k`'s envelope cells in a shard folder.
pub fn cells_file(k: usize) -> String {
    format!("cells_{k}.csv")
}

/// Writes the cells of one envelope: `ix,iy,value,sum,index,count` for every cell that
/// holds a design (numbers round-trip exactly).
fn write_cells(path: &std::path::Path, m: &HeatmapAccumulator) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(["ix", "iy", "value", "sum", "index", "count"])?;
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
    }
    w.flush()?;
    Ok(())
}

/// Writes shard `spec`'s folder from its reduced results.
pub fn write_shard(
    folder: &StagedFolder,
    sweep: &Sweep,
    info: &BackendInfo,
    reduced: &Reduced,
    spec: ShardSpec,
    wall_time_s: f64,
) -> anyhow::Result<()> {
    let bytes = std::fs::read(&sweep.path).with_context(|| format!("re-reading {}", sweep.path.display()))?;
    let hash: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
    if hash != sweep.sha256 {
        bail!("{}: the sweep file changed during the run", sweep.path.display());
    }
    std::fs::write(folder.file(SWEEP_COPY), &bytes)?;
    let mut w = csv::Writer::from_path(folder.file("candidates.csv"))?;
    w.write_record(header(sweep))?;
    for c in &reduced.candidates {
        w.write_record(&c.fields)?;
    }
    w.flush()?;
    let candidates: Vec<_> = reduced
        .candidates
        .iter()
        .map(|c| json!({ "objective": c.objective, "index": c.index, "design": c.design }))
        .collect();
    std::fs::write(folder.file("candidates.json"), serde_json::to_string_pretty(&candidates)? + "\n")?;
    if let Some(front) = &reduced.pareto {
        let mut w = csv::Writer::from_path(folder.file(FRONT_ROWS))?;
        w.write_record(header(sweep))?;
        let mut points = Vec::new();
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
        std::fs::write(folder.file(FRONT_POINTS), serde_json::to_string_pretty(&points)? + "\n")?;
    }
    for (k, m) in reduced.maps.iter().enumerate() {
        write_cells(&folder.file(&cells_file(k)), m)?;
    }
    let manifest = json!({
        "rotorsweep_version": env!("CARGO_PKG_VERSION"),
        "sweep_sha256": sweep.sha256,
        "sweep_file": sweep.path.display().to_string(),
        "shard": spec.index,
        "of": spec.count,
        "block": spec.block(sweep.len()),
        "designs": reduced.counts.total,
        "points": sweep.output.points,
        "backend": info.backend,
        "adapter": info.adapter,
        "precision": format!("{:?}", info.precision).to_lowercase(),
        "wall_time_s": wall_time_s,
        "counts": reduced.counts,
    });
    std::fs::write(folder.file(MANIFEST), serde_json::to_string_pretty(&manifest)? + "\n")?;
    std::fs::write(folder.file(MARKER), "complete\n")?;
    Ok(())
}
