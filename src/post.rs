//! The post-reduction stage, between the reducers and the writers: the reducers have
//! chosen designs (the optimum, the curves' best designs, ...), and some outputs show more
//! of a chosen design than its reduced state holds. This stage re-evaluates those designs
//! with **the run's own evaluator** (a GPU run's on the GPU, in f32, so that every output
//! of a run shows the same numbers) and hands the results to the writers, which never
//! evaluate anything themselves.
//!
//! What it re-evaluates ([`Reevaluated`]):
//! - `best_curve`: every design of the optimum's power curve along `advance_ratio`
//!   (forward sweeps with power curves): `power_curve.png` and `best_design_curve` in
//!   `summary.json` ([`crate::output::power_curve`]).
//!
//! - `stations`: the spanwise loads of every design of `optimum.csv` and the disk of the
//!   best forward design (`stations.csv`, `disk_<value>.png`; [`crate::output::stations`]).
//!   These come from **the CPU reference twin** of the run's evaluator, whatever the
//!   backend ([`spanwise`]): the GPU kernels reduce each design to its integrals and hold
//!   no per-station output, so a GPU run's stations are the f64 reference's, which
//!   integrate to the design's CT and CP within the f32 tolerance of the GPU's numbers.
//!
//! Other outputs of chosen designs that need more than their reduced state belong here
//! too, as fields of [`Reevaluated`].
//!
//! A shard merge has no evaluator: power curves are reduced in unsharded runs only, and
//! it gets only the CPU twin's parts ([`reevaluate_merged`]), the same as an unsharded
//! run's.

mod spanwise;

pub use spanwise::spanwise;

use crate::eval::Evaluator;
use crate::model::schema::DesignResult;
use crate::model::stations::Spanwise;
use crate::reduce::power_curve::PowerCurves;
use crate::reduce::Reducers;
use crate::sweep::Sweep;

/// What the stage re-evaluated, for the writers.
#[derive(Debug, Default)]
pub struct Reevaluated {
    /// The power curve of the optimum design, when the run has power curves and an
    /// optimum.
    pub best_curve: Option<BestCurve>,
    /// The spanwise loads of the designs of `optimum.csv` (CPU twin; `None` only in
    /// [`Reevaluated::default`]).
    pub stations: Option<Spanwise>,
}

/// The designs of the optimum's power curve, re-evaluated.
#[derive(Debug)]
pub struct BestCurve {
    /// The optimum design (row 1 of `optimum.csv`).
    pub best: u64,
    /// Its curve, as [`PowerCurves`] numbers them.
    pub curve: usize,
    /// Every design of the curve, by increasing advance ratio: index and result.
    pub designs: Vec<(u64, DesignResult)>,
}

/// Re-evaluates on `evaluator` (the run's) what the writers of `reducers` need.
pub fn reevaluate(
    sweep: &Sweep,
    reducers: &Reducers,
    evaluator: &mut dyn Evaluator,
) -> anyhow::Result<Reevaluated> {
    let best = reducers.topk.ranked().first().map(|r| r.index);
    let best_curve = match (&reducers.curves, best) {
        (Some(curves), Some(best)) => Some(best_curve(sweep, curves, best, evaluator)?),
        _ => None,
    };
    Ok(Reevaluated { best_curve, stations: Some(spanwise(sweep, reducers)) })
}

/// What a shard merge's writers get: the parts that need no evaluator (the stations).
pub fn reevaluate_merged(sweep: &Sweep, reducers: &Reducers) -> Reevaluated {
    Reevaluated { best_curve: None, stations: Some(spanwise(sweep, reducers)) }
}

/// The power curve of design `best`: the designs of its curve, re-evaluated.
fn best_curve(
    sweep: &Sweep,
    curves: &PowerCurves,
    best: u64,
    evaluator: &mut dyn Evaluator,
) -> anyhow::Result<BestCurve> {
    let curve = curves.curve(best);
    let indices: Vec<u64> = (0..curves.mu.len()).map(|k| curves.design(curve, k)).collect();
    let results = evaluate_designs(evaluator, sweep, &indices)?;
    Ok(BestCurve { best, curve, designs: indices.into_iter().zip(results).collect() })
}

/// The results of designs `indices` (increasing) of `sweep` on `evaluator`, in the same
/// order: each run of consecutive indices is one `evaluate` call.
fn evaluate_designs(
    evaluator: &mut dyn Evaluator,
    sweep: &Sweep,
    indices: &[u64],
) -> anyhow::Result<Vec<DesignResult>> {
    let mut out = Vec::with_capacity(indices.len());
    let mut rest = indices;
    while let Some(&start) = rest.first() {
        let run = rest.iter().zip(start..).take_while(|(&i, want)| i == *want).count();
        evaluator.evaluate(sweep, start..start + run as u64, &mut |_, results| {
            out.extend_from_slice(results);
            Ok(())
        })?;
        rest = &rest[run..];
    }
    Ok(out)
}
