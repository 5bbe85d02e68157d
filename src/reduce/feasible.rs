//! Feasibility of a design for `optimum.csv` and the Pareto front: no failure flag, and
//! every `[output] constraints` bound met.

use crate::model::schema::DesignResult;
use crate::model::status::FAILED;
use crate::reduce::value::ValueSource;
use crate::sweep::{OutputSpec, Sweep};

/// The constraints of a sweep's `[output]`, resolved.
#[derive(Clone)]
pub struct Constraints {
    /// Value, upper bound (`true`) or lower bound, bound.
    bounds: Vec<(ValueSource, bool, f64)>,
}

impl Constraints {
    /// The constraints of `spec`.
    pub fn new(spec: &OutputSpec) -> Constraints {
        Constraints {
            bounds: spec
                .constraints
                .iter()
                .map(|c| (ValueSource::resolve(&c.column), c.is_max, c.bound))
                .collect(),
        }
    }

    /// Whether design `index` (result `r`) is feasible: no failure flag, and every
    /// constraint met (a constraint on an empty value is not met).
    pub fn admit(&self, sweep: &Sweep, index: u64, r: &DesignResult) -> bool {
        r.status & FAILED == 0
            && self.bounds.iter().all(|(src, is_max, bound)| {
                src.value(sweep, index, r).is_some_and(|v| if *is_max { v <= *bound } else { v >= *bound })
            })
    }
}
