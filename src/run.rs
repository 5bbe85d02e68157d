//! One run: sweep → evaluator → reducers → post-reduction stage (`crate::post`: the
//! chosen designs re-evaluated on the same evaluator) → writers, into a staged output
//! folder. A sharded run (`--shard I/N`) evaluates its share of the designs and writes a
//! shard folder of its reducers' state instead (`crate::shard`); `merge` merges those
//! states and writes the same outputs through [`write_outputs`].

use crate::eval::{BackendInfo, Evaluator, Sink};
use crate::model::schema::DesignResult;
use crate::output::columns::{write_columns, COLUMNS_FILE};
use crate::output::folder::StagedFolder;
use crate::output::heatmap::write_heatmap;
use crate::output::inputs::write_inputs;
use crate::output::pareto::write_pareto;
use crate::output::plot::write_plot;
use crate::output::power_curve::write_power_curves;
use crate::output::rows::RowWriter;
use crate::output::stations::write_stations;
use crate::output::summary::{design_json, summary_json, RunReport};
use crate::post::{reevaluate, Reevaluated};
use crate::reduce::{Reducer, Reducers};
use crate::shard::{self, ShardSpec};
use crate::sweep::{Chart, Sweep};
use anyhow::{bail, Context};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs::File;
use std::io::BufWriter;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Most curves (combinations of the axes other than `advance_ratio`) whose best
/// endurance and best range a forward sweep reports in `power_curves.csv`.
pub const MAX_CURVES: u64 = 1_000_000;

/// What a finished run reports back to the command line.
pub struct RunOutcome {
    /// Designs evaluated.
    pub designs: u64,
    /// Wall time [s].
    pub wall_time_s: f64,
    /// Designs ranked feasible in `optimum.csv`.
    pub optimum_rows: usize,
}

/// Refuses a sweep whose `points.csv` would exceed `max_points` (before any work).
pub fn check_points_limit(sweep: &Sweep) -> anyhow::Result<()> {
    let n = sweep.len();
    if sweep.output.points && n > sweep.output.max_points {
        bail!(
            "{}: the grid holds {n} designs, more than output.max_points = {} for points.csv: raise `output.max_points` or set `output.points = false`",
            sweep.path.display(),
            sweep.output.max_points
        );
    }
    Ok(())
}

fn progress_bar(total: u64, progress: bool) -> ProgressBar {
    if !progress {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template(
            "{bar:40} {percent:>3}% {human_pos}/{human_len} designs, {per_sec}, ETA {eta}",
        )
        .expect("static template"),
    );
    b
}

/// Runs `sweep` (or its shard `shard`) on `evaluator` into the staged `folder`.
/// `interrupt` stops the run cleanly (nothing is written); `progress` shows a bar on
/// stderr when it is a terminal.
pub fn run(
    sweep: &Sweep,
    folder: StagedFolder,
    evaluator: &mut dyn Evaluator,
    progress: bool,
    interrupt: Arc<AtomicBool>,
    shard: Option<ShardSpec>,
) -> anyhow::Result<RunOutcome> {
    check_points_limit(sweep)?;
    let started = Instant::now();
    let n = sweep.len();
    let ranges = match shard {
        Some(s) => s.ranges(n),
        None => std::iter::once(0..n).collect(),
    };
    let designs: u64 = ranges.iter().map(|r| r.end - r.start).sum();
    let bar = progress_bar(designs, progress);
    let reduced = evaluate(sweep, &folder, evaluator, (ranges, shard.is_none()), &bar, &interrupt);
    bar.finish_and_clear();
    let (reducers, points_written) = reduced?;
    let info = evaluator.info();
    let wall_time_s = started.elapsed().as_secs_f64();
    match shard {
        Some(spec) => {
            let rows = points_written.then_some(designs);
            shard::write_shard(&folder, sweep, &info, &reducers.state(), spec, (rows, wall_time_s))?
        }
        None => {
            let post = reevaluate(sweep, &reducers, evaluator)?;
            write_outputs(&folder, sweep, &info, (&reducers, &post), points_written, wall_time_s)?
        }
    }
    if interrupt.load(Ordering::Relaxed) {
        bail!("interrupted: no output written");
    }
    folder.commit()?;
    Ok(RunOutcome { designs, wall_time_s, optimum_rows: reducers.topk.ranked().len() })
}

/// Evaluates `ranges` (`whole`: the whole grid, unsharded) into reducers (and
/// `points.csv` in `folder`, when enabled), ticking `bar`; stops at the first chunk
/// after `interrupt` is set. Returns the reducers and whether `points.csv` was written.
fn evaluate(
    sweep: &Sweep,
    folder: &StagedFolder,
    evaluator: &mut dyn Evaluator,
    (ranges, whole): (Vec<std::ops::Range<u64>>, bool),
    bar: &ProgressBar,
    interrupt: &AtomicBool,
) -> anyhow::Result<(Reducers, bool)> {
    let info = evaluator.info();
    let mut points = if sweep.output.points {
        let path = folder.file("points.csv");
        let f = File::create(&path).with_context(|| format!("creating {}", path.display()))?;
        Some(RowWriter::new(BufWriter::new(f), sweep, info.precision)?)
    } else {
        None
    };
    let mut reducers = Reducers::new(sweep, whole, MAX_CURVES);
    let mut progress = |n: u64| {
        if interrupt.load(Ordering::Relaxed) {
            bail!("interrupted: no output written");
        }
        bar.inc(n);
        Ok(())
    };
    for range in ranges {
        let mut write_rows = |first: u64, results: &[DesignResult]| -> anyhow::Result<()> {
            if let Some(p) = &mut points {
                for (k, r) in results.iter().enumerate() {
                    p.write(sweep, first + k as u64, r)
                        .with_context(|| format!("writing {}", folder.file("points.csv").display()))?;
                }
            }
            Ok(())
        };
        let rows: Option<&mut Sink> = if sweep.output.points { Some(&mut write_rows) } else { None };
        evaluator.evaluate_reduced(sweep, range, &mut reducers, rows, &mut progress)?;
    }
    let points_written = match points {
        Some(p) => {
            p.finish().with_context(|| format!("writing {}", folder.file("points.csv").display()))?;
            true
        }
        None => false,
    };
    Ok((reducers, points_written))
}

/// Writes `optimum.csv`, the heatmaps and line charts, the power curves, the Pareto
/// front, `columns.csv`, the copies of the inputs and `summary.json` of `reducers` (and
/// what the post-reduction stage re-evaluated for them, `post`) into the staged folder
/// (`points.csv`, when written, is already there).
pub fn write_outputs(
    folder: &StagedFolder,
    sweep: &Sweep,
    info: &BackendInfo,
    (reducers, post): (&Reducers, &Reevaluated),
    points_written: bool,
    wall_time_s: f64,
) -> anyhow::Result<()> {
    let mut files = Vec::new();
    if points_written {
        files.push("points.csv".to_string());
    }
    let path = folder.file("optimum.csv");
    let write = || -> anyhow::Result<()> {
        let mut opt = RowWriter::new(BufWriter::new(File::create(&path)?), sweep, info.precision)?;
        for r in reducers.topk.ranked() {
            opt.write(sweep, r.index, &r.result)?;
        }
        opt.finish().map(drop)
    };
    write().with_context(|| format!("writing {}", path.display()))?;
    files.push("optimum.csv".into());
    let best = reducers.topk.ranked().first();
    let best_index = best.map(|b| b.index);
    for m in &reducers.maps {
        let dir = &folder.file("");
        files.extend(match m.spec.chart {
            Chart::Heatmap => write_heatmap(dir, sweep, m, best_index, info.precision)?,
            Chart::Line => write_plot(dir, sweep, m, info.precision)?,
        });
    }
    let power_curve = match &reducers.curves {
        Some(c) => {
            let (written, json) =
                write_power_curves(&folder.file(""), sweep, c, post.best_curve.as_ref(), info.precision)?;
            files.extend(written);
            Some(json)
        }
        None => None,
    };
    let pareto = match &reducers.pareto {
        Some(p) => {
            let (written, json) =
                write_pareto(&folder.file(""), sweep, p.front(), best_index, info.precision)?;
            files.extend(written);
            Some(json)
        }
        None => None,
    };
    if let Some(spanwise) = &post.stations {
        files.extend(write_stations(&folder.file(""), sweep, spanwise)?);
    }
    write_columns(&folder.file(""), sweep, &files)?;
    files.push(COLUMNS_FILE.into());
    let taken: Vec<String> = files.iter().cloned().chain(["summary.json".to_string()]).collect();
    let (copies, inputs) = write_inputs(folder, sweep, &taken)?;
    files.extend(copies);
    files.push("summary.json".into());
    let best = best.map(|b| design_json(sweep, b.index, &b.result));
    let json = summary_json(&RunReport {
        sweep,
        backend: info,
        counts: &reducers.counts,
        best: best.as_ref(),
        wall_time_s,
        files: &files,
        power_curve: power_curve.as_ref(),
        pareto: pareto.as_ref(),
        inputs: &inputs,
    });
    let path = folder.file("summary.json");
    std::fs::write(&path, json).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}
