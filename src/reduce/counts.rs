//! Counts of designs per status flag, and the range of every output column.

use crate::model::schema::DesignResult;
use crate::model::schema::COLUMNS;
use crate::model::status::{FAILED, FLAGS};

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

impl Counts {
    /// Folds in the counts of a disjoint set of designs.
    pub fn merge(&mut self, other: &Counts) {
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

    /// Adds one design.
    pub fn add(&mut self, r: &DesignResult) {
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
}
