//! The best designs under the objective and constraints, ties broken by design index.

use crate::model::schema::DesignResult;
use crate::reduce::feasible::Constraints;
use crate::reduce::value::ValueSource;
use crate::sweep::{OutputSpec, Sweep};

/// One ranked design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ranked {
    /// Objective value.
    pub objective: f64,
    /// Design index.
    pub index: u64,
    /// Its result.
    pub result: DesignResult,
}

/// Keeps the `k` best feasible designs, best first.
pub struct TopK {
    k: usize,
    maximize: bool,
    objective: ValueSource,
    constraints: Constraints,
    best: Vec<Ranked>,
}

impl TopK {
    /// An empty ranking for the sweep's `[output]` settings.
    pub fn new(spec: &OutputSpec) -> TopK {
        TopK {
            k: spec.top,
            maximize: spec.maximize,
            objective: ValueSource::resolve(&spec.objective),
            constraints: Constraints::new(spec),
            best: Vec::new(),
        }
    }

    /// Whether `a` ranks before `b`.
    fn before(&self, a: (f64, u64), b: (f64, u64)) -> bool {
        if a.0 != b.0 {
            (a.0 > b.0) == self.maximize
        } else {
            a.1 < b.1
        }
    }

    /// Whether a design is feasible: no failure flag, constraints met, objective defined.
    pub fn objective_if_feasible(&self, sweep: &Sweep, index: u64, r: &DesignResult) -> Option<f64> {
        if !self.constraints.admit(sweep, index, r) {
            return None;
        }
        self.objective.value(sweep, index, r)
    }

    /// Offers one design.
    pub fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) {
        if self.k == 0 {
            return;
        }
        let Some(obj) = self.objective_if_feasible(sweep, index, r) else { return };
        if self.best.len() == self.k {
            let last = self.best[self.k - 1];
            if !self.before((obj, index), (last.objective, last.index)) {
                return;
            }
        }
        let pos = self.best.partition_point(|e| self.before((e.objective, e.index), (obj, index)));
        self.best.insert(pos, Ranked { objective: obj, index, result: *r });
        self.best.truncate(self.k);
    }

    /// The ranking, best first.
    pub fn ranked(&self) -> &[Ranked] {
        &self.best
    }
}
