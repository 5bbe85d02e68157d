//! `rotorsweep merge`: shard folders in, the outputs of a single run out.
//!
//! Every shard is checked first (`shard::verify`: complete, every file against its
//! checksum, same sweep file, tables and version, each of `0..N` exactly once, design
//! ranges that add up to the sweep's grid). Each shard's reducers' state (`state.json`)
//! is checked against the shard's designs (`Reducer::check`: counts, design indices of
//! the shard's own ranges, cells on the map, values against their results) and merged
//! into one set of reducers (`Reducer::merge`), which the writers of a single run write
//! out; the rows of `points.csv` are checked as they are interleaved. Any fault is a
//! one-line error naming the shard folder and file, and nothing is written. The sweep is
//! parsed from the first shard's copy, with the shard's copies of its tables: never the
//! user's files, whatever the working directory.

use crate::eval::{BackendInfo, Precision};
use crate::output::folder::StagedFolder;
use crate::post::reevaluate_merged;
use crate::reduce::{Reducer, Reducers, Scope};
use crate::run::write_outputs;
use crate::shard::state::{read_state, STATE};
use crate::shard::verify::{check_listing, check_ranges, check_set, check_sums, holds, read_shard, ShardIn};
use crate::shard::{ShardSpec, SWEEP_COPY};
use crate::sweep::parse::parse_with;
use crate::sweep::Sweep;
use anyhow::{bail, Context};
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

/// Folds shard `s`'s reducers' state into `reducers`, once it is checked to be a state
/// of the shard's own designs.
fn merge_state(s: &ShardIn, sweep: &Sweep, reducers: &mut Reducers) -> anyhow::Result<()> {
    let state = read_state(s)?;
    let len = sweep.len();
    let owns = |index: u64| holds(&s.manifest, index, len);
    let scope = Scope { designs: s.manifest.designs, owns: &owns };
    reducers.check(sweep, &state, &scope).map_err(|e| s.fault(STATE, e))?;
    reducers.merge(&state);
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
        check_listing(s)?;
        check_ranges(s, len)?;
        total += s.manifest.designs;
    }
    if total != len {
        bail!("the shards hold {total} designs, the sweep {len}: the design ranges do not add up");
    }
    // Power curves are reduced in unsharded runs only (`run`).
    let mut reducers = Reducers::new(&sweep, false, 0);
    let mut wall: f64 = 0.0;
    for s in &shards {
        merge_state(s, &sweep, &mut reducers)?;
        wall = wall.max(s.manifest.wall_time_s);
    }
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
    let designs = reducers.counts.total;
    let wall = wall.max(started.elapsed().as_secs_f64());
    // The post-reduction stage without an evaluator: no power curves, the CPU twin's stations.
    let post = reevaluate_merged(&sweep, &reducers);
    write_outputs(&folder, &sweep, &info, (&reducers, &post), points, wall)?;
    folder.commit()?;
    Ok(designs)
}
