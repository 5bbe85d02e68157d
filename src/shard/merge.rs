//! `rotorsweep merge`: shard folders in, the outputs of a single run out.
//!
//! Every shard is checked first (`shard::verify`: complete, every file against its
//! checksum, same sweep file, tables and version, each of `0..N` exactly once, design
//! ranges that add up to the sweep's grid); the rows are checked as they are read
//! (counts, design indices of the shard's own ranges, finite values). Any fault is a
//! one-line error naming the shard folder and file, and nothing is written. The sweep is
//! parsed from the first shard's copy, with the shard's copies of its tables: never the
//! user's files, whatever the working directory.

use crate::eval::{BackendInfo, Precision};
use crate::output::folder::StagedFolder;
use crate::output::pareto::FrontRow;
use crate::reduce::counts::Counts;
use crate::reduce::heatmap::{Cell, HeatmapAccumulator};
use crate::reduce::pareto::{FrontPoint, ParetoFront};
use crate::run::{write_outputs, Candidate, Reduced};
use crate::shard::folder::{cells_file, FRONT_POINTS, FRONT_ROWS};
use crate::shard::verify::{
    check_listing, check_ranges, check_set, check_sums, holds, listed_rows, read_shard, ShardIn,
};
use crate::shard::{ShardSpec, SWEEP_COPY};
use crate::sweep::parse::parse_with;
use crate::sweep::Sweep;
use anyhow::{bail, Context};
use serde_json::Value;
use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap};
use std::io::{BufRead, BufReader, BufWriter, Lines, Write};
use std::path::{Path, PathBuf};

/// The sweep of the set, from the first shard's copies of the sweep file and tables.
fn sweep_of(s: &ShardIn) -> anyhow::Result<Sweep> {
    let copy = s.file(SWEEP_COPY);
    let text = std::fs::read_to_string(&copy).with_context(|| format!("{}", copy.display()))?;
    let tables: BTreeMap<String, PathBuf> =
        s.manifest.tables.iter().map(|t| (t.given.clone(), s.file(&t.copy))).collect();
    let mut sweep = parse_with(&copy, &text, Some(&tables)).map_err(|e| s.fault(SWEEP_COPY, e))?;
    sweep.sha256 = s.manifest.sweep_sha256.clone();
    sweep.path = PathBuf::from(&s.manifest.sweep_file);
    Ok(sweep)
}

/// A number of field `i` of a CSV row of `name` (line `line`).
fn field<T: std::str::FromStr>(
    s: &ShardIn,
    name: &str,
    row: &csv::StringRecord,
    i: usize,
) -> anyhow::Result<T> {
    let line = row.position().map_or(0, |p| p.line());
    let text = row.get(i).ok_or_else(|| s.fault(name, format!("line {line}: a short row")))?;
    text.parse()
        .map_err(|_| s.fault(name, format!("line {line}: `{text}` is not a number of the right kind")))
}

/// The data rows of CSV file `name`, checked against the manifest's row count.
fn csv_rows(s: &ShardIn, name: &str) -> anyhow::Result<Vec<csv::StringRecord>> {
    let mut r = csv::Reader::from_path(s.file(name)).map_err(|e| s.fault(name, e))?;
    let rows = r.records().collect::<Result<Vec<_>, _>>().map_err(|e| s.fault(name, e))?;
    let listed = listed_rows(s, name)?;
    if rows.len() as u64 != listed {
        bail!(s.fault(name, format!("{} rows, the manifest says {listed}", rows.len())));
    }
    Ok(rows)
}

/// The entries of JSON list `name`, as many as `rows` (the CSV beside it).
fn json_list(s: &ShardIn, name: &str, rows: usize) -> anyhow::Result<Vec<Value>> {
    let text = std::fs::read_to_string(s.file(name)).map_err(|e| s.fault(name, e))?;
    let list: Vec<Value> = serde_json::from_str(&text).map_err(|e| s.fault(name, e))?;
    if list.len() != rows || list.len() as u64 != listed_rows(s, name)? {
        bail!(s.fault(name, format!("{} entries, for {rows} rows", list.len())));
    }
    Ok(list)
}

/// A number of a JSON entry: finite, or a design index of this shard.
fn number(s: &ShardIn, name: &str, v: &Value, key: &str) -> anyhow::Result<f64> {
    v[key]
        .as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| s.fault(name, format!("an entry has no finite `{key}`")))
}

fn index(s: &ShardIn, name: &str, v: &Value, len: u64) -> anyhow::Result<u64> {
    match v["index"].as_u64() {
        Some(i) if holds(&s.manifest, i, len) => Ok(i),
        _ => Err(s.fault(name, format!("an entry's `index` {} is not a design of this shard", v["index"]))),
    }
}

fn read_candidates(s: &ShardIn, sweep: &Sweep) -> anyhow::Result<Vec<Candidate>> {
    let rows = csv_rows(s, "candidates.csv")?;
    if rows.len() > sweep.output.top {
        bail!(s.fault(
            "candidates.csv",
            format!("{} rows, more than output.top = {}", rows.len(), sweep.output.top)
        ));
    }
    let json = json_list(s, "candidates.json", rows.len())?;
    let mut out = Vec::new();
    for (j, row) in json.into_iter().zip(rows) {
        out.push(Candidate {
            objective: number(s, "candidates.json", &j, "objective")?,
            index: index(s, "candidates.json", &j, sweep.len())?,
            fields: row.iter().map(str::to_string).collect(),
            design: j["design"].clone(),
        });
    }
    Ok(out)
}

/// Folds a shard's Pareto front into `front`.
fn merge_front(s: &ShardIn, sweep: &Sweep, front: &mut ParetoFront<FrontRow>) -> anyhow::Result<()> {
    let rows = csv_rows(s, FRONT_ROWS)?;
    let json = json_list(s, FRONT_POINTS, rows.len())?;
    for (j, row) in json.into_iter().zip(rows) {
        front.insert(FrontPoint {
            figure_of_merit: number(s, FRONT_POINTS, &j, "figure_of_merit")?,
            cruise_power_kw: number(s, FRONT_POINTS, &j, "cruise_power_kw")?,
            index: index(s, FRONT_POINTS, &j, sweep.len())?,
            item: FrontRow { fields: row.iter().map(str::to_string).collect(), design: j["design"].clone() },
        });
    }
    Ok(())
}

fn merge_cells(s: &ShardIn, sweep: &Sweep, k: usize, acc: &mut HeatmapAccumulator) -> anyhow::Result<()> {
    let name = cells_file(k);
    let (nx, ny, reduce) = (acc.nx, acc.ny, acc.spec.reduce);
    for row in csv_rows(s, &name)? {
        let line = row.position().map_or(0, |p| p.line());
        let (ix, iy): (usize, usize) = (field(s, &name, &row, 0)?, field(s, &name, &row, 1)?);
        if ix >= nx || iy >= ny {
            bail!(s.fault(&name, format!("line {line}: cell ({ix}, {iy}) outside the {nx} x {ny} map")));
        }
        let cell = Cell {
            value: field(s, &name, &row, 2)?,
            sum: field(s, &name, &row, 3)?,
            index: field(s, &name, &row, 4)?,
            count: field(s, &name, &row, 5)?,
        };
        if !cell.value.is_finite() || cell.count == 0 || cell.count > s.manifest.designs {
            bail!(s.fault(
                &name,
                format!("line {line}: a cell of {} designs, value {}", cell.count, cell.value)
            ));
        }
        if !holds(&s.manifest, cell.index, sweep.len()) {
            bail!(s.fault(&name, format!("line {line}: design {} is not one of this shard", cell.index)));
        }
        acc.cells_mut()[iy * nx + ix].merge(&cell, reduce);
    }
    Ok(())
}

/// One shard's `points.csv` as it is read: its rows must be its designs, in order.
struct PointRows<'a> {
    shard: &'a ShardIn,
    lines: Lines<BufReader<std::fs::File>>,
    /// The shard's designs, in order.
    designs: Box<dyn Iterator<Item = u64>>,
    line: u64,
}

impl PointRows<'_> {
    /// The next row and its design index, checked.
    fn next(&mut self) -> anyhow::Result<Option<(u64, String)>> {
        let name = "points.csv";
        let row = self.lines.next().transpose().map_err(|e| self.shard.fault(name, e))?;
        self.line += 1;
        let want = self.designs.next();
        match (row, want) {
            (None, None) => Ok(None),
            (Some(row), Some(want)) => {
                let got = row.rsplit(',').next().unwrap_or_default().trim();
                if got != want.to_string() {
                    bail!(self
                        .shard
                        .fault(name, format!("line {}: design `{got}`, expected {want}", self.line)));
                }
                Ok(Some((want, row)))
            }
            (None, Some(want)) => {
                bail!(self.shard.fault(name, format!("ends at line {} before design {want}", self.line - 1)))
            }
            (Some(_), None) => bail!(self
                .shard
                .fault(name, format!("line {}: a row past the shard's last design", self.line))),
        }
    }
}

/// Interleaves the shards' `points.csv` rows by design index, checking each shard's rows
/// against its own designs.
fn merge_points(shards: &[ShardIn], len: u64, out: &Path) -> anyhow::Result<()> {
    let mut readers = Vec::new();
    let mut header: Option<String> = None;
    for s in shards {
        let file = std::fs::File::open(s.file("points.csv")).map_err(|e| s.fault("points.csv", e))?;
        let mut lines = BufReader::new(file).lines();
        let h = lines.next().transpose().map_err(|e| s.fault("points.csv", e))?.unwrap_or_default();
        if header.get_or_insert_with(|| h.clone()) != &h {
            bail!(s.fault("points.csv", "its header differs from the other shards'"));
        }
        let spec = ShardSpec { index: s.manifest.shard, count: s.manifest.of };
        let designs = Box::new(spec.ranges(len).into_iter().flatten());
        readers.push(PointRows { shard: s, lines, designs, line: 1 });
    }
    let path = out.display().to_string();
    let mut w = BufWriter::new(std::fs::File::create(out).with_context(|| format!("creating {path}"))?);
    writeln!(w, "{}", header.unwrap_or_default()).with_context(|| format!("writing {path}"))?;
    let mut heads = BinaryHeap::new();
    let mut pending: Vec<Option<String>> = vec![None; readers.len()];
    for (k, r) in readers.iter_mut().enumerate() {
        if let Some((i, line)) = r.next()? {
            heads.push(Reverse((i, k)));
            pending[k] = Some(line);
        }
    }
    while let Some(Reverse((_, k))) = heads.pop() {
        writeln!(w, "{}", pending[k].take().expect("a pending line"))
            .with_context(|| format!("writing {path}"))?;
        if let Some((i, line)) = readers[k].next()? {
            heads.push(Reverse((i, k)));
            pending[k] = Some(line);
        }
    }
    w.flush().with_context(|| format!("writing {path}"))?;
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
    for s in &shards {
        check_sums(s)?;
    }
    let sweep = sweep_of(&shards[0])?;
    let len = sweep.len();
    let mut total = 0u64;
    for s in &shards {
        check_listing(s, &sweep)?;
        check_ranges(s, len)?;
        total += s.manifest.designs;
    }
    if total != len {
        bail!("the shards hold {total} designs, the sweep {len}: the design ranges do not add up");
    }
    let mut counts = Counts::default();
    let mut candidates = Vec::new();
    let mut maps: Vec<HeatmapAccumulator> =
        sweep.output.heatmaps.iter().map(|h| HeatmapAccumulator::new(&sweep, h)).collect();
    let mut pareto = sweep.mode.mission().map(|_| ParetoFront::default());
    let mut wall: f64 = 0.0;
    for s in &shards {
        counts.merge(&s.manifest.counts);
        candidates.extend(read_candidates(s, &sweep)?);
        for (k, m) in maps.iter_mut().enumerate() {
            merge_cells(s, &sweep, k, m)?;
        }
        if let Some(front) = &mut pareto {
            merge_front(s, &sweep, front)?;
        }
        wall = wall.max(s.manifest.wall_time_s);
    }
    let maximize = sweep.output.maximize;
    candidates.sort_by(|a, b| {
        let by_objective =
            if maximize { b.objective.total_cmp(&a.objective) } else { a.objective.total_cmp(&b.objective) };
        by_objective.then(a.index.cmp(&b.index))
    });
    candidates.truncate(sweep.output.top);
    let first = &shards[0].manifest;
    let same = |f: fn(&crate::shard::manifest::Manifest) -> &String| {
        shards.iter().all(|s| f(&s.manifest) == f(first)).then(|| f(first).clone())
    };
    let precision =
        if same(|m| &m.precision).as_deref() == Some("f64") { Precision::F64 } else { Precision::F32 };
    let info = BackendInfo {
        backend: same(|m| &m.backend).unwrap_or_else(|| "mixed".into()),
        adapter: same(|m| &m.adapter).map_or_else(
            || "mixed (see the shard manifests)".into(),
            |a| format!("{a}; merged from {} shards", shards.len()),
        ),
        precision,
    };
    let points = shards.iter().all(|s| s.manifest.points);
    if points != shards.iter().any(|s| s.manifest.points) {
        bail!("some shards wrote points.csv and some did not: run them with the same sweep file");
    }
    if points {
        merge_points(&shards, len, &folder.file("points.csv"))?;
    }
    let designs = counts.total;
    let reduced = Reduced { counts, candidates, maps, curves: None, pareto };
    write_outputs(&folder, &sweep, &info, &reduced, points, wall.max(started.elapsed().as_secs_f64()))?;
    folder.commit()?;
    Ok(designs)
}
