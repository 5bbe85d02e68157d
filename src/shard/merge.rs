//! `rotorsweep merge`: shard folders in, the outputs of a single run out.
//!
//! Every shard is checked first (complete, same sweep file and version, each of
//! `0..N` exactly once); any fault is a one-line error and nothing is written.

use crate::eval::{BackendInfo, Precision};
use crate::output::folder::StagedFolder;
use crate::output::pareto::FrontRow;
use crate::reduce::counts::Counts;
use crate::reduce::heatmap::{Cell, HeatmapAccumulator};
use crate::reduce::pareto::{FrontPoint, ParetoFront};
use crate::run::{write_outputs, Candidate, Reduced};
use crate::shard::folder::{cells_file, FRONT_POINTS, FRONT_ROWS};
use crate::shard::{MANIFEST, MARKER, SWEEP_COPY};
use crate::sweep::parse::parse_str;
use anyhow::{anyhow, bail, Context};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// One shard folder's manifest.
struct ShardIn {
    dir: PathBuf,
    manifest: Value,
    index: u64,
    of: u64,
}

fn field<'a>(s: &'a ShardIn, key: &str) -> anyhow::Result<&'a Value> {
    s.manifest.get(key).ok_or_else(|| anyhow!("{}: {MANIFEST} lacks `{key}`", s.dir.display()))
}

fn text(s: &ShardIn, key: &str) -> anyhow::Result<String> {
    Ok(field(s, key)?.as_str().unwrap_or_default().to_string())
}

fn read_shard(dir: &Path) -> anyhow::Result<ShardIn> {
    let path = dir.join(MANIFEST);
    let raw = std::fs::read_to_string(&path)
        .map_err(|_| anyhow!("{}: not a shard folder (no {MANIFEST})", dir.display()))?;
    let manifest: Value =
        serde_json::from_str(&raw).map_err(|e| anyhow!("{}: unreadable manifest: {e}", path.display()))?;
    let num = |k: &str| manifest.get(k).and_then(Value::as_u64);
    let (Some(index), Some(of)) = (num("shard"), num("of")) else {
        bail!("{}: manifest lacks shard/of", path.display());
    };
    if !dir.join(MARKER).exists() {
        bail!("{}: incomplete shard {index}/{of} (no {MARKER} marker): run it again", dir.display());
    }
    Ok(ShardIn { dir: dir.to_path_buf(), manifest, index, of })
}

/// Checks the set: same version, sweep file and shard count; each index exactly once.
fn check_set(shards: &[ShardIn]) -> anyhow::Result<()> {
    let first = &shards[0];
    let (version, sha) = (text(first, "rotorsweep_version")?, text(first, "sweep_sha256")?);
    let mut seen: Vec<Option<&Path>> = vec![None; first.of as usize];
    for s in shards {
        if text(s, "rotorsweep_version")? != version {
            bail!(
                "{}: foreign shard: made by rotorsweep {}, {} by {version}",
                s.dir.display(),
                text(s, "rotorsweep_version")?,
                first.dir.display()
            );
        }
        if text(s, "sweep_sha256")? != sha || s.of != first.of {
            bail!(
                "{}: foreign shard: shard {}/{} of sweep {}, but {} is shard {}/{} of sweep {}",
                s.dir.display(),
                s.index,
                s.of,
                &text(s, "sweep_sha256")?[..12.min(text(s, "sweep_sha256")?.len())],
                first.dir.display(),
                first.index,
                first.of,
                &sha[..12.min(sha.len())]
            );
        }
        let slot = &mut seen[s.index as usize];
        if let Some(other) = slot {
            bail!("{}: duplicate shard {}/{} (also {})", s.dir.display(), s.index, s.of, other.display());
        }
        *slot = Some(&s.dir);
    }
    let missing: Vec<String> = seen
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(i, _)| format!("{i}/{}", first.of))
        .collect();
    if !missing.is_empty() {
        bail!(
            "missing shard(s) {}: merge needs every shard 0..{} exactly once",
            missing.join(", "),
            first.of
        );
    }
    Ok(())
}

fn read_candidates(s: &ShardIn) -> anyhow::Result<Vec<Candidate>> {
    let json: Vec<Value> = serde_json::from_str(&std::fs::read_to_string(s.dir.join("candidates.json"))?)
        .with_context(|| format!("{}: candidates.json", s.dir.display()))?;
    let mut rows = csv::Reader::from_path(s.dir.join("candidates.csv"))?;
    let mut out = Vec::new();
    for (j, row) in json.into_iter().zip(rows.records()) {
        let row = row?;
        out.push(Candidate {
            objective: j["objective"]
                .as_f64()
                .ok_or_else(|| anyhow!("{}: bad candidate", s.dir.display()))?,
            index: j["index"].as_u64().ok_or_else(|| anyhow!("{}: bad candidate", s.dir.display()))?,
            fields: row.iter().map(str::to_string).collect(),
            design: j["design"].clone(),
        });
    }
    Ok(out)
}

/// Folds a shard's Pareto front into `front`.
fn merge_front(s: &ShardIn, front: &mut ParetoFront<FrontRow>) -> anyhow::Result<()> {
    let bad = || anyhow!("{}: bad point in {FRONT_POINTS}", s.dir.display());
    let json: Vec<Value> = serde_json::from_str(&std::fs::read_to_string(s.dir.join(FRONT_POINTS))?)
        .with_context(|| format!("{}: {FRONT_POINTS}", s.dir.display()))?;
    let mut rows = csv::Reader::from_path(s.dir.join(FRONT_ROWS))?;
    for (j, row) in json.into_iter().zip(rows.records()) {
        front.insert(FrontPoint {
            figure_of_merit: j["figure_of_merit"].as_f64().ok_or_else(bad)?,
            cruise_power_kw: j["cruise_power_kw"].as_f64().ok_or_else(bad)?,
            index: j["index"].as_u64().ok_or_else(bad)?,
            item: FrontRow { fields: row?.iter().map(str::to_string).collect(), design: j["design"].clone() },
        });
    }
    Ok(())
}

fn merge_cells(s: &ShardIn, k: usize, acc: &mut HeatmapAccumulator) -> anyhow::Result<()> {
    let path = s.dir.join(cells_file(k));
    let mut r = csv::Reader::from_path(&path).with_context(|| format!("{}", path.display()))?;
    let (nx, ny, reduce) = (acc.nx, acc.ny, acc.spec.reduce);
    for row in r.records() {
        let row = row?;
        let num = |i: usize| row.get(i).ok_or_else(|| anyhow!("{}: short row", path.display()));
        let (ix, iy): (usize, usize) = (num(0)?.parse()?, num(1)?.parse()?);
        if ix >= nx || iy >= ny {
            bail!("{}: cell ({ix}, {iy}) outside the {nx} x {ny} map", path.display());
        }
        let cell = Cell {
            value: num(2)?.parse()?,
            sum: num(3)?.parse()?,
            index: num(4)?.parse()?,
            count: num(5)?.parse()?,
        };
        acc.cells_mut()[iy * nx + ix].merge(&cell, reduce);
    }
    Ok(())
}

/// Interleaves the shards' `points.csv` rows by design index (each file is in order).
fn merge_points(shards: &[ShardIn], out: &Path) -> anyhow::Result<()> {
    let mut readers = Vec::new();
    let mut header = None;
    for s in shards {
        let mut lines = BufReader::new(std::fs::File::open(s.dir.join("points.csv"))?).lines();
        let h = lines.next().transpose()?.unwrap_or_default();
        header.get_or_insert(h);
        readers.push(lines);
    }
    let index_of = |line: &str| -> anyhow::Result<u64> {
        Ok(line.rsplit(',').next().unwrap_or_default().trim().parse()?)
    };
    let mut w = BufWriter::new(std::fs::File::create(out)?);
    writeln!(w, "{}", header.unwrap_or_default())?;
    let mut heads = BinaryHeap::new();
    let mut pending: Vec<Option<String>> = vec![None; readers.len()];
    for (k, r) in readers.iter_mut().enumerate() {
        if let Some(line) = r.next().transpose()? {
            heads.push(Reverse((index_of(&line)?, k)));
            pending[k] = Some(line);
        }
    }
    while let Some(Reverse((_, k))) = heads.pop() {
        writeln!(w, "{}", pending[k].take().expect("a pending line"))?;
        if let Some(line) = readers[k].next().transpose()? {
            heads.push(Reverse((index_of(&line)?, k)));
            pending[k] = Some(line);
        }
    }
    w.flush()?;
    Ok(())
}

/// Merges complete shard folders `dirs` into the outputs of a single run in the staged
/// `folder`. Returns the number of designs.
pub fn merge(folder: StagedFolder, dirs: &[PathBuf]) -> anyhow::Result<u64> {
    if dirs.is_empty() {
        bail!("merge: no shard folders given");
    }
    let started = std::time::Instant::now();
    let shards = dirs.iter().map(|d| read_shard(d)).collect::<anyhow::Result<Vec<_>>>()?;
    check_set(&shards)?;
    let first = &shards[0];
    let copy = first.dir.join(SWEEP_COPY);
    let bytes = std::fs::read(&copy).with_context(|| format!("{}", copy.display()))?;
    let sha: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
    if sha != text(first, "sweep_sha256")? {
        bail!("{}: the sweep copy does not match the manifest's SHA-256", copy.display());
    }
    let original = PathBuf::from(text(first, "sweep_file")?);
    let mut sweep = parse_str(&original, std::str::from_utf8(&bytes)?).map_err(|e| anyhow!("{e}"))?;
    sweep.sha256 = sha;

    let mut counts = Counts::default();
    let mut candidates = Vec::new();
    let mut maps: Vec<HeatmapAccumulator> =
        sweep.output.heatmaps.iter().map(|h| HeatmapAccumulator::new(&sweep, h)).collect();
    let mut pareto = sweep.mission.as_ref().map(|_| ParetoFront::default());
    let mut wall: f64 = 0.0;
    for s in &shards {
        let c: Counts = serde_json::from_value(field(s, "counts")?.clone())
            .with_context(|| format!("{}: counts", s.dir.display()))?;
        counts.merge(&c);
        candidates.extend(read_candidates(s)?);
        for (k, m) in maps.iter_mut().enumerate() {
            merge_cells(s, k, m)?;
        }
        if let Some(front) = &mut pareto {
            merge_front(s, front)?;
        }
        wall = wall.max(field(s, "wall_time_s")?.as_f64().unwrap_or(0.0));
    }
    let maximize = sweep.output.maximize;
    candidates.sort_by(|a, b| {
        let by_objective =
            if maximize { b.objective.total_cmp(&a.objective) } else { a.objective.total_cmp(&b.objective) };
        by_objective.then(a.index.cmp(&b.index))
    });
    candidates.truncate(sweep.output.top);

    let same = |k: &str| -> anyhow::Result<Option<String>> {
        let v = text(first, k)?;
        Ok(shards.iter().all(|s| text(s, k).is_ok_and(|x| x == v)).then_some(v))
    };
    let precision =
        if same("precision")?.as_deref() == Some("f64") { Precision::F64 } else { Precision::F32 };
    let info = BackendInfo {
        backend: same("backend")?.unwrap_or_else(|| "mixed".into()),
        adapter: same("adapter")?.map_or_else(
            || "mixed (see the shard manifests)".into(),
            |a| format!("{a}; merged from {} shards", shards.len()),
        ),
        precision,
    };
    let points = field(first, "points")?.as_bool().unwrap_or(false);
    if points {
        merge_points(&shards, &folder.file("points.csv"))?;
    }
    let designs = counts.total;
    let reduced = Reduced { counts, candidates, maps, curves: None, pareto };
    write_outputs(&folder, &sweep, &info, &reduced, points, wall.max(started.elapsed().as_secs_f64()))?;
    folder.commit()?;
    Ok(designs)
}
