//! One run: sweep → evaluator → reducers → writers, into a staged output folder.

use crate::eval::Evaluator;
use crate::output::folder::StagedFolder;
use crate::output::heatmap::{stem, write_heatmap};
use crate::output::rows::RowWriter;
use crate::output::summary::{summary_json, RunReport};
use crate::reduce::counts::Counts;
use crate::reduce::heatmap::HeatmapAccumulator;
use crate::reduce::topk::TopK;
use crate::sweep::Sweep;
use anyhow::{bail, Context};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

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

/// Runs `sweep` on `evaluator` into `out`. `interrupt` stops the run cleanly (nothing
/// is written); `progress` shows a bar on stderr when it is a terminal.
pub fn run(
    sweep: &Sweep,
    out: &Path,
    evaluator: &mut dyn Evaluator,
    progress: bool,
    interrupt: Arc<AtomicBool>,
) -> anyhow::Result<RunOutcome> {
    check_points_limit(sweep)?;
    let started = Instant::now();
    let folder = StagedFolder::create(out)?;
    let info = evaluator.info();
    let n = sweep.len();
    let mut points = if sweep.output.points {
        let f = File::create(folder.file("points.csv")).context("creating points.csv")?;
        Some(RowWriter::new(BufWriter::new(f), sweep, info.precision)?)
    } else {
        None
    };
    let mut counts = Counts::default();
    let mut topk = TopK::new(&sweep.output);
    let mut maps: Vec<HeatmapAccumulator> =
        sweep.output.heatmaps.iter().map(|h| HeatmapAccumulator::new(sweep, h)).collect();
    let bar = if progress {
        let b = ProgressBar::with_draw_target(Some(n), ProgressDrawTarget::stderr());
        b.set_style(
            ProgressStyle::with_template(
                "{bar:40} {percent:>3}% {human_pos}/{human_len} designs, {per_sec}, ETA {eta}",
            )
            .expect("static template"),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    evaluator.evaluate(sweep, 0..n, &mut |first, results| {
        if interrupt.load(Ordering::Relaxed) {
            bail!("interrupted: no output written");
        }
        for (k, r) in results.iter().enumerate() {
            let index = first + k as u64;
            counts.add(r);
            topk.add(sweep, index, r);
            for m in &mut maps {
                m.add(sweep, index, r);
            }
            if let Some(p) = &mut points {
                p.write(sweep, index, r)?;
            }
        }
        bar.inc(results.len() as u64);
        Ok(())
    })?;
    bar.finish_and_clear();
    let mut files = Vec::new();
    if let Some(p) = points {
        p.finish()?;
        files.push("points.csv".to_string());
    }
    let mut opt =
        RowWriter::new(BufWriter::new(File::create(folder.file("optimum.csv"))?), sweep, info.precision)?;
    for r in topk.ranked() {
        opt.write(sweep, r.index, &r.result)?;
    }
    opt.finish()?;
    files.push("optimum.csv".into());
    let best = topk.ranked().first();
    for m in &maps {
        write_heatmap(&folder.file(""), sweep, m, best.map(|b| b.index), info.precision)?;
        files.push(format!("{}.csv", stem(m)));
        files.push(format!("{}.png", stem(m)));
    }
    files.push("summary.json".into());
    let wall_time_s = started.elapsed().as_secs_f64();
    let json =
        summary_json(&RunReport { sweep, backend: &info, counts: &counts, best, wall_time_s, files: &files });
    std::fs::write(folder.file("summary.json"), json)?;
    if interrupt.load(Ordering::Relaxed) {
        bail!("interrupted: no output written");
    }
    folder.commit()?;
    Ok(RunOutcome { designs: n, wall_time_s, optimum_rows: topk.ranked().len() })
}
