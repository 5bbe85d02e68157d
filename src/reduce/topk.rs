//! The best designs under the objective and constraints, ties broken by design index.

use crate::model::schema::DesignResult;
use crate::reduce::feasible::Constraints;
use crate::reduce::value::ValueSource;
use crate::reduce::{Reducer, Scope};
use crate::sweep::{OutputSpec, Sweep};

/// One ranked design.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ranked {
    /// Objective value.
    pub objective: f64,
    /// Design index.
    pub index: u64,
    /// Its result.
    pub result: DesignResult,
}

/// Keeps the `k` best feasible designs, best first. Its state is the ranking.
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

    /// Places `e` in the ranking unless `k` better ones are there.
    fn offer(&mut self, e: Ranked) {
        if self.best.len() == self.k {
            let last = self.best[self.k - 1];
            if !self.before((e.objective, e.index), (last.objective, last.index)) {
                return;
            }
        }
        let pos = self.best.partition_point(|b| self.before((b.objective, b.index), (e.objective, e.index)));
        self.best.insert(pos, e);
        self.best.truncate(self.k);
    }

    /// The ranking, best first.
    pub fn ranked(&self) -> &[Ranked] {
        &self.best
    }

    /// The state that designs `designs` alone reduce to (a device chunk's candidates).
    pub fn state_of(
        &self,
        sweep: &Sweep,
        designs: impl IntoIterator<Item = (u64, DesignResult)>,
    ) -> Vec<Ranked> {
        let mut alone = TopK {
            k: self.k,
            maximize: self.maximize,
            objective: self.objective,
            constraints: self.constraints.clone(),
            best: Vec::new(),
        };
        for (index, r) in designs {
            alone.add(sweep, index, &r);
        }
        alone.best
    }
}

impl Reducer for TopK {
    type State = Vec<Ranked>;

    fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) {
        if self.k == 0 {
            return;
        }
        if let Some(objective) = self.objective_if_feasible(sweep, index, r) {
            self.offer(Ranked { objective, index, result: *r });
        }
    }

    /// The `k` best of both rankings (the same whatever the order: ties go by index).
    fn merge(&mut self, other: &Vec<Ranked>) {
        if self.k == 0 {
            return;
        }
        for e in other {
            self.offer(*e);
        }
    }

    fn state(&self) -> Vec<Ranked> {
        self.best.clone()
    }

    /// At most `k` designs of the scope, best first, each feasible with the objective
    /// value its result gives.
    fn check(&self, sweep: &Sweep, other: &Vec<Ranked>, scope: &Scope) -> Result<(), String> {
        if other.len() > self.k {
            return Err(format!("{} ranked designs, more than output.top = {}", other.len(), self.k));
        }
        for (n, e) in other.iter().enumerate() {
            scope.design(e.index)?;
            if self.objective_if_feasible(sweep, e.index, &e.result).map(f64::to_bits)
                != Some(e.objective.to_bits())
            {
                return Err(format!(
                    "ranked design {}: not feasible, or not its objective {}",
                    e.index, e.objective
                ));
            }
            if n > 0 && !self.before((other[n - 1].objective, other[n - 1].index), (e.objective, e.index)) {
                return Err(format!("ranked design {}: out of order", e.index));
            }
        }
        Ok(())
    }
}
