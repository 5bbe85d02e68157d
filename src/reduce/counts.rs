//! Counts of designs per status flag, and the range of every output column (a
//! [`Reducer`] that is its own state).

use crate::model::schema::DesignResult;
use crate::model::schema::COLUMNS;
use crate::model::status::{FAILED, FLAGS};
use crate::reduce::{Reducer, Scope};
use crate::sweep::Sweep;

/// Designs per status and min/max of each output column over designs that did not fail.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Counts {
    /// Designs seen.
    pub total: u64,
    /// Designs with no flag.
    pub ok: u64,
    /// Designs per flag, in `FLAGS` order.
    pub per_flag: Vec<u64>,
    /// Designs with a failure flag (`FAILED`).
    pub failed: u64,
    /// (min, max) of each column of `schema::COLUMNS` over designs that did not fail.
    pub ranges: Vec<Option<(f64, f64)>>,
}

impl Default for Counts {
    fn default() -> Self {
        Counts {
            total: 0,
            ok: 0,
            per_flag: vec![0; FLAGS.len()],
            failed: 0,
            ranges: vec![None; COLUMNS.len()],
        }
    }
}

impl Reducer for Counts {
    type State = Counts;

    /// Counts one design.
    fn add(&mut self, _: &Sweep, _: u64, r: &DesignResult) {
        self.total += 1;
        if r.status == 0 {
            self.ok += 1;
        }
        for (n, (bit, _)) in self.per_flag.iter_mut().zip(FLAGS) {
            if r.status & bit != 0 {
                *n += 1;
            }
        }
        if r.status & FAILED != 0 {
            self.failed += 1;
            return;
        }
        for (range, col) in self.ranges.iter_mut().zip(COLUMNS.iter()) {
            if let Some(v) = (col.get)(r).filter(|v| v.is_finite()) {
                *range = Some(match *range {
                    None => (v, v),
                    Some((lo, hi)) => (lo.min(v), hi.max(v)),
                });
            }
        }
    }

    /// Adds up the counts; ranges take the least minimum and the largest maximum.
    fn merge(&mut self, other: &Counts) {
        self.total += other.total;
        self.ok += other.ok;
        self.failed += other.failed;
        for (a, b) in self.per_flag.iter_mut().zip(&other.per_flag) {
            *a += b;
        }
        for (a, b) in self.ranges.iter_mut().zip(&other.ranges) {
            *a = match (*a, *b) {
                (None, x) | (x, None) => x,
                (Some((l1, h1)), Some((l2, h2))) => Some((l1.min(l2), h1.max(h2))),
            };
        }
    }

    fn state(&self) -> Counts {
        self.clone()
    }

    /// The counts of exactly `scope.designs` designs, with this rotorsweep's flags and
    /// columns, and ordered ranges.
    fn check(&self, _: &Sweep, c: &Counts, scope: &Scope) -> Result<(), String> {
        let designs = scope.designs;
        if c.total != designs {
            return Err(format!("counts: {} designs, its ranges hold {designs}", c.total));
        }
        if c.ok > designs || c.failed > designs || c.per_flag.iter().any(|&n| n > designs) {
            return Err(format!("counts: more designs per status than its {designs}"));
        }
        if c.per_flag.len() != FLAGS.len() || c.ranges.len() != COLUMNS.len() {
            return Err("counts: not the flags and columns of this rotorsweep".into());
        }
        if c.ranges.iter().flatten().any(|&(lo, hi)| lo > hi) {
            return Err("counts: a column range whose minimum exceeds its maximum".into());
        }
        Ok(())
    }
}
