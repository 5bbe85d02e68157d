//! The Pareto front of mission mode: the feasible designs (no failure flag, every
//! `[output]` constraint met) that no other feasible design dominates in hover figure of
//! merit (larger is better) and cruise power (`cruise_power_kw`, smaller is better).
//!
//! A design dominates another when it is at least as good in both and better in one.
//! Designs at the same point (equal figure of merit and cruise power) are one point of
//! the front: the lowest design index stands for them. The front is therefore the set
//! of minimal elements of a strict partial order, the same whatever the order the
//! designs come in (a sharded run merges to the same front); memory is bounded by the
//! front's size.

use crate::model::schema::DesignResult;
use crate::reduce::feasible::Constraints;
use crate::reduce::{Reducer, Scope};
use crate::sweep::Sweep;

/// One design on the front, with what it carries (its result).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrontPoint<T> {
    /// Hover figure of merit.
    pub figure_of_merit: f64,
    /// Cruise power [kW].
    pub cruise_power_kw: f64,
    /// Design index.
    pub index: u64,
    /// What the point carries.
    pub item: T,
}

impl<T> FrontPoint<T> {
    /// Whether this point keeps `other` off the front: it dominates it, or it is the same
    /// point with a lower design index.
    pub fn beats<U>(&self, other: &FrontPoint<U>) -> bool {
        let (fm, kw) = (self.figure_of_merit, self.cruise_power_kw);
        let (ofm, okw) = (other.figure_of_merit, other.cruise_power_kw);
        if fm == ofm && kw == okw {
            self.index < other.index
        } else {
            fm >= ofm && kw <= okw
        }
    }
}

/// The non-dominated points offered so far, by increasing cruise power (and so by
/// increasing figure of merit).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ParetoFront<T> {
    points: Vec<FrontPoint<T>>,
}

impl<T> Default for ParetoFront<T> {
    fn default() -> Self {
        ParetoFront { points: Vec::new() }
    }
}

impl<T> ParetoFront<T> {
    /// Offers `p`: it joins the front unless a point of the front beats it, and removes
    /// the points it beats.
    pub fn insert(&mut self, p: FrontPoint<T>) {
        // The front rises in both coordinates, so of the points with no more cruise power
        // than `p` the last has the most figure of merit: it beats `p` if any does.
        let at_most = self.points.partition_point(|q| q.cruise_power_kw <= p.cruise_power_kw);
        if at_most > 0 && self.points[at_most - 1].beats(&p) {
            return;
        }
        self.points.retain(|q| !p.beats(q));
        let at = self.points.partition_point(|q| q.cruise_power_kw < p.cruise_power_kw);
        self.points.insert(at, p);
    }

    /// The front, by increasing cruise power.
    pub fn points(&self) -> &[FrontPoint<T>] {
        &self.points
    }
}

/// The streaming reducer of a mission sweep: designs in, the front of their results out.
pub struct ParetoReducer {
    constraints: Constraints,
    front: ParetoFront<DesignResult>,
}

impl ParetoReducer {
    /// The reducer of a mission sweep (`None` for any other mode).
    pub fn new(sweep: &Sweep) -> Option<ParetoReducer> {
        sweep.mode.mission()?;
        Some(ParetoReducer { constraints: Constraints::new(&sweep.output), front: ParetoFront::default() })
    }

    /// The front so far.
    pub fn front(&self) -> &ParetoFront<DesignResult> {
        &self.front
    }
}

impl Reducer for ParetoReducer {
    type State = ParetoFront<DesignResult>;

    /// Offers design `index` (result `r`); infeasible designs and designs without a
    /// figure of merit are left out.
    fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) {
        if !self.constraints.admit(sweep, index, r) {
            return;
        }
        let (Some(figure_of_merit), Some(m)) = (r.figure_of_merit, r.mission) else { return };
        if figure_of_merit.is_finite() && m.cruise_power_kw.is_finite() {
            self.front.insert(FrontPoint {
                figure_of_merit,
                cruise_power_kw: m.cruise_power_kw,
                index,
                item: *r,
            });
        }
    }

    /// Offers every point of the other front (the front of the union: the minimal set
    /// does not depend on the order).
    fn merge(&mut self, other: &ParetoFront<DesignResult>) {
        for p in other.points() {
            self.front.insert(p.clone());
        }
    }

    fn state(&self) -> ParetoFront<DesignResult> {
        self.front.clone()
    }

    /// Feasible designs of the scope, at the point their results give, by strictly
    /// increasing cruise power and figure of merit (none dominating another).
    fn check(&self, sweep: &Sweep, other: &ParetoFront<DesignResult>, scope: &Scope) -> Result<(), String> {
        let points = other.points();
        for (n, p) in points.iter().enumerate() {
            scope.design(p.index)?;
            let r = &p.item;
            let at = (r.figure_of_merit, r.mission.map(|m| m.cruise_power_kw));
            if !self.constraints.admit(sweep, p.index, r)
                || at != (Some(p.figure_of_merit), Some(p.cruise_power_kw))
            {
                return Err(format!("front point {}: not feasible, or not at its result's point", p.index));
            }
            let prev = n.checked_sub(1).map(|k| &points[k]);
            if prev.is_some_and(|q| {
                !(q.cruise_power_kw < p.cruise_power_kw && q.figure_of_merit < p.figure_of_merit)
            }) {
                return Err(format!("front point {}: out of order, or dominated", p.index));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn point(fm: f64, kw: f64, index: u64) -> FrontPoint<()> {
        FrontPoint { figure_of_merit: fm, cruise_power_kw: kw, index, item: () }
    }

    #[test]
    fn front_is_the_minimal_set_in_any_order() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..50 {
            // Coarse values, so that ties and equal points occur.
            let mut all: Vec<FrontPoint<()>> = (0..60)
                .map(|i| {
                    point(rng.random_range(0..12) as f64 / 10.0, rng.random_range(0..12) as f64 * 50.0, i)
                })
                .collect();
            let expected: Vec<u64> =
                all.iter().filter(|p| !all.iter().any(|q| q.beats(*p))).map(|p| p.index).collect();
            for _ in 0..3 {
                let mut front = ParetoFront::default();
                for p in &all {
                    front.insert(p.clone());
                }
                let mut got: Vec<u64> = front.points().iter().map(|p| p.index).collect();
                let kw: Vec<f64> = front.points().iter().map(|p| p.cruise_power_kw).collect();
                assert!(kw.windows(2).all(|w| w[0] < w[1]), "sorted by cruise power: {kw:?}");
                got.sort();
                assert_eq!(got, expected);
                all.reverse();
                all.swap(0, rng.random_range(0..60));
            }
        }
    }

    #[test]
    fn equal_points_keep_the_lowest_index() {
        let mut front = ParetoFront::default();
        for p in [point(0.7, 500.0, 9), point(0.7, 500.0, 3), point(0.7, 500.0, 5), point(0.6, 500.0, 1)] {
            front.insert(p);
        }
        assert_eq!(front.points().iter().map(|p| p.index).collect::<Vec<_>>(), vec![3]);
    }
}
