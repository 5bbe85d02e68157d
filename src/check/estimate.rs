//! `check`'s time estimate: a short calibration run of the sweep's own designs on the CPU
//! path, all threads, as `run --backend cpu` evaluates them, plus what `run` writes.
//!
//! The designs timed are spread over the whole grid by a Weyl sequence (design
//! `floor(frac(k phi) n)`, phi the golden ratio), so every axis is sampled at all of its
//! values whatever the grid's shape (a strided sample can fall on one value of the
//! fastest axes); batches of doubling size run until [`CALIBRATION`] is spent or the grid
//! is covered. Their rows are formatted as `points.csv` writes them when it is on, and
//! each figure adds [`FIGURE_S`].

use crate::cpu::evaluator::{evaluate_index, DesignScratch};
use crate::eval::Precision;
use crate::output::rows::fill_row;
use crate::reduce::power_curve::PowerCurves;
use crate::run::MAX_CURVES;
use crate::sweep::Sweep;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Wall time spent calibrating (at most about twice this, for one last batch).
pub const CALIBRATION: Duration = Duration::from_millis(300);
/// Designs of the first calibration batch.
const FIRST_BATCH: u64 = 8;
/// Writing one figure (PNG and SVG) [s], as measured on the shipped sweeps.
pub const FIGURE_S: f64 = 0.05;
/// What a run costs besides its designs and figures (start, summary, copies) [s].
const FIXED_S: f64 = 0.02;

/// The calibration of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Designs timed.
    pub designs: u64,
    /// Wall time of the calibration [s].
    pub calibration_s: f64,
    /// Designs per second of the CPU path on all threads.
    pub designs_per_s: f64,
    /// Estimated wall time of `run --backend cpu` [s].
    pub run_s: f64,
}

/// Design `k` of a sample spread over `n` designs.
fn spread(k: u64, n: u64) -> u64 {
    const PHI: f64 = 0.618_033_988_749_894_9;
    (((k as f64 * PHI).fract() * n as f64) as u64).min(n - 1)
}

/// The number of figures `run` writes for `sweep`: its maps, the power curve, the Pareto
/// front.
fn figures(sweep: &Sweep) -> usize {
    let power_curve = PowerCurves::new(sweep, MAX_CURVES).is_some();
    sweep.output.heatmaps.len() + usize::from(power_curve) + usize::from(sweep.mode.mission().is_some())
}

/// Times designs of `sweep` on the CPU path (see the module doc) and estimates its run.
pub fn estimate(sweep: &Sweep) -> Estimate {
    let n = sweep.len();
    let started = Instant::now();
    let (mut done, mut batch, mut rows_s) = (0u64, FIRST_BATCH, 0.0);
    while done < n && started.elapsed() < CALIBRATION {
        let size = batch.min(n - done);
        let results: Vec<_> = (done..done + size)
            .into_par_iter()
            .map_init(DesignScratch::default, |scratch, k| {
                let index = if size == n { k } else { spread(k, n) };
                (index, evaluate_index(sweep, index, scratch))
            })
            .collect();
        if sweep.output.points {
            let t = Instant::now();
            let mut w = csv::Writer::from_writer(std::io::sink());
            let mut record = Vec::new();
            for (index, r) in &results {
                fill_row(&mut record, sweep, *index, r, Precision::F64);
                let _ = w.write_record(&record);
            }
            let _ = w.flush();
            rows_s += t.elapsed().as_secs_f64();
        }
        done += size;
        batch *= 2;
    }
    let calibration_s = started.elapsed().as_secs_f64();
    let designs_per_s = done as f64 / (calibration_s - rows_s).max(1e-9);
    let per_row = rows_s / done.max(1) as f64;
    let run_s = n as f64 * (1.0 / designs_per_s + per_row) + figures(sweep) as f64 * FIGURE_S + FIXED_S;
    Estimate { designs: done, calibration_s, designs_per_s, run_s }
}

/// A duration in words: "0.4 s", "12 s", "4 min 12 s", "3 h 05 min".
pub fn duration(s: f64) -> String {
    let whole = s.round() as u64;
    match s {
        s if s < 10.0 => format!("{s:.1} s"),
        _ if whole < 60 => format!("{whole} s"),
        _ if whole < 3600 => format!("{} min {:02} s", whole / 60, whole % 60),
        _ => {
            let minutes = (s / 60.0).round() as u64;
            format!("{} h {:02} min", minutes / 60, minutes % 60)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_in_hours_minutes_and_seconds() {
        assert_eq!(duration(0.04), "0.0 s");
        assert_eq!(duration(0.44), "0.4 s");
        assert_eq!(duration(12.4), "12 s");
        assert_eq!(duration(252.0), "4 min 12 s");
        assert_eq!(duration(219_635.0), "61 h 01 min");
    }

    #[test]
    fn the_sample_covers_every_value_of_every_axis() {
        // 64 designs of a 16 x 64 grid: a stride of 16 would keep the last axis at one value.
        let seen: std::collections::BTreeSet<u64> = (0..64).map(|k| spread(k, 1024) % 16).collect();
        assert_eq!(seen.len(), 16);
        assert!((0..10_000).all(|k| spread(k, 7) < 7));
    }
}
