//! Reducers fed by every evaluated design: counts, ranges, top-k, heatmap envelopes,
//! power curves and the Pareto front of mission mode.
//!
//! Every reducer is a [`Reducer`]: designs go in one at a time (`add`, on the host), and
//! what it has reduced is a plain, serializable state that another reducer of the same
//! sweep folds in (`merge`) exactly as if it had been fed those designs itself. The three
//! ways results come together all go through `merge`: a chunk reduced on the device
//! (`gpu::reduce` makes its reduced data a [`ReducersState`]), the shards of a sweep
//! (`shard` stores each shard's state and `merge` merges them), and the tests' halves of a
//! grid. Merging is exact and order-free: ties go to the lower design index and means sum
//! in fixed point.

pub mod counts;
pub mod feasible;
pub mod heatmap;
pub mod pareto;
pub mod power_curve;
pub mod topk;
pub mod value;

use crate::model::schema::DesignResult;
use crate::sweep::Sweep;
use counts::Counts;
use heatmap::{HeatmapAccumulator, HeatmapState};
use pareto::{ParetoFront, ParetoReducer};
use power_curve::{CurvesState, PowerCurves};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use topk::{Ranked, TopK};

/// The designs a state read from elsewhere (a shard folder) may speak of.
pub struct Scope<'a> {
    /// How many designs were reduced into it.
    pub designs: u64,
    /// Whether a design index is one of them.
    pub owns: &'a dyn Fn(u64) -> bool,
}

impl Scope<'_> {
    /// `Ok` when design `index` is one of the scope's.
    pub fn design(&self, index: u64) -> Result<(), String> {
        if (self.owns)(index) {
            Ok(())
        } else {
            Err(format!("design {index} is not one of this shard"))
        }
    }
}

/// A reduction of evaluated designs whose result is a state that merges.
pub trait Reducer {
    /// What it has reduced: all that its writers and a merge need, serializable exactly
    /// (numbers round-trip through JSON).
    type State: Clone + PartialEq + std::fmt::Debug + Serialize + DeserializeOwned;

    /// Offers design `index` of `sweep` with result `r`.
    fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult);

    /// Folds in the state of a disjoint set of designs of the same sweep, as if they had
    /// been added here (in any order). A state read from elsewhere must pass
    /// [`Reducer::check`] first.
    fn merge(&mut self, other: &Self::State);

    /// The state so far.
    fn state(&self) -> Self::State;

    /// Whether `other` is a state this reducer could have made of the designs of `scope`
    /// (its shape, its design indices, its values against their results); the error says
    /// what is wrong.
    fn check(&self, sweep: &Sweep, other: &Self::State, scope: &Scope) -> Result<(), String>;
}

/// Every reducer of a run, fed design by design (host) or merged chunk by chunk with what
/// the device reduced (`gpu::reduce`), or shard by shard (`shard::merge`).
pub struct Reducers {
    /// Status counts and ranges.
    pub counts: Counts,
    /// The best feasible designs.
    pub topk: TopK,
    /// Heatmap envelopes, in `output.heatmaps` order.
    pub maps: Vec<HeatmapAccumulator>,
    /// Best endurance and best range along `advance_ratio` (forward sweeps, when asked).
    pub curves: Option<PowerCurves>,
    /// The Pareto front of hover figure of merit against cruise power (mission sweeps).
    pub pareto: Option<ParetoReducer>,
}

/// The state of every reducer of a run ([`Reducers`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReducersState {
    /// Status counts and ranges.
    pub counts: Counts,
    /// The ranking, best first.
    pub topk: Vec<Ranked>,
    /// Each heatmap's cells.
    pub maps: Vec<HeatmapState>,
    /// The power curves' best designs, when the run has power curves.
    pub curves: Option<CurvesState>,
    /// The Pareto front, in mission sweeps.
    pub pareto: Option<ParetoFront<DesignResult>>,
}

impl Reducers {
    /// Empty reducers for `sweep`; power curves (at most `max_curves`) when `curves`.
    pub fn new(sweep: &Sweep, curves: bool, max_curves: u64) -> Reducers {
        Reducers {
            counts: Counts::default(),
            topk: TopK::new(&sweep.output),
            maps: sweep.output.heatmaps.iter().map(|h| HeatmapAccumulator::new(sweep, h)).collect(),
            curves: if curves { PowerCurves::new(sweep, max_curves) } else { None },
            pareto: ParetoReducer::new(sweep),
        }
    }
}

/// `Ok` when an optional part is there in both or in neither.
fn same_parts<A, B>(what: &str, mine: &Option<A>, other: &Option<B>) -> Result<(), String> {
    match (mine.is_some(), other.is_some()) {
        (true, false) => Err(format!("no {what}, which this sweep reduces")),
        (false, true) => Err(format!("{what}, which this sweep does not reduce")),
        _ => Ok(()),
    }
}

impl Reducer for Reducers {
    type State = ReducersState;

    fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) {
        self.counts.add(sweep, index, r);
        self.topk.add(sweep, index, r);
        for m in &mut self.maps {
            m.add(sweep, index, r);
        }
        if let Some(c) = &mut self.curves {
            c.add(sweep, index, r);
        }
        if let Some(p) = &mut self.pareto {
            p.add(sweep, index, r);
        }
    }

    /// Merges part by part; a part `other` lacks (a device chunk's power curves and
    /// front, which the device never reduces alongside) merges nothing.
    fn merge(&mut self, other: &ReducersState) {
        self.counts.merge(&other.counts);
        self.topk.merge(&other.topk);
        for (m, s) in self.maps.iter_mut().zip(&other.maps) {
            m.merge(s);
        }
        if let (Some(c), Some(s)) = (&mut self.curves, &other.curves) {
            c.merge(s);
        }
        if let (Some(p), Some(s)) = (&mut self.pareto, &other.pareto) {
            p.merge(s);
        }
    }

    fn state(&self) -> ReducersState {
        ReducersState {
            counts: self.counts.state(),
            topk: self.topk.state(),
            maps: self.maps.iter().map(Reducer::state).collect(),
            curves: self.curves.as_ref().map(Reducer::state),
            pareto: self.pareto.as_ref().map(Reducer::state),
        }
    }

    /// Every part checked; the same heatmaps and optional parts as this sweep's.
    fn check(&self, sweep: &Sweep, other: &ReducersState, scope: &Scope) -> Result<(), String> {
        self.counts.check(sweep, &other.counts, scope)?;
        self.topk.check(sweep, &other.topk, scope)?;
        if other.maps.len() != self.maps.len() {
            return Err(format!("{} heatmaps, the sweep has {}", other.maps.len(), self.maps.len()));
        }
        for (k, (m, s)) in self.maps.iter().zip(&other.maps).enumerate() {
            m.check(sweep, s, scope).map_err(|e| format!("heatmap {k}: {e}"))?;
        }
        same_parts("power curves", &self.curves, &other.curves)?;
        if let (Some(c), Some(s)) = (&self.curves, &other.curves) {
            c.check(sweep, s, scope)?;
        }
        same_parts("Pareto front", &self.pareto, &other.pareto)?;
        if let (Some(p), Some(s)) = (&self.pareto, &other.pareto) {
            p.check(sweep, s, scope)?;
        }
        Ok(())
    }
}
