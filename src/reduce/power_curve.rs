//! Forward flight along an `advance_ratio` axis: for every combination of the other axes
//! (a "curve"), the minimum-power advance ratio (best endurance) and the minimum-`CP/mu`
//! advance ratio (best range: the tangent from the origin to the power curve).

use crate::model::params::Param;
use crate::model::schema::DesignResult;
use crate::model::status::FAILED;
use crate::reduce::{Reducer, Scope};
use crate::sweep::Sweep;

/// The best design of one curve under one criterion.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Best {
    /// Criterion value (`power_kw`, or `cp / mu`).
    pub value: f64,
    /// Design index.
    pub index: u64,
}

/// The state of the power curves: the best designs of every curve.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurvesState {
    /// Per curve: the design of least `power_kw`.
    pub endurance: Vec<Option<Best>>,
    /// Per curve: the design of least `cp / mu` (mu > 0).
    pub range: Vec<Option<Best>>,
}

/// Best endurance and best range of every curve of a forward sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerCurves {
    /// Position of the `advance_ratio` axis among the sweep's axes.
    pub axis: usize,
    /// Designs per step of the `advance_ratio` axis (product of the later axes).
    pub stride: u64,
    /// Values of the `advance_ratio` axis.
    pub mu: Vec<f64>,
    /// Per curve: the design of least `power_kw`.
    pub endurance: Vec<Option<Best>>,
    /// Per curve: the design of least `cp / mu` (mu > 0).
    pub range: Vec<Option<Best>>,
}

/// Folds `candidate` into `slot`: the smaller value wins, ties go to the lower index.
fn keep_best(slot: &mut Option<Best>, candidate: Best) {
    let better = match slot {
        None => true,
        Some(b) => candidate.value < b.value || (candidate.value == b.value && candidate.index < b.index),
    };
    if better {
        *slot = Some(candidate);
    }
}

impl PowerCurves {
    /// The reducer of a forward sweep with an `advance_ratio` axis and at most
    /// `max_curves` curves (`None` otherwise).
    pub fn new(sweep: &Sweep, max_curves: u64) -> Option<PowerCurves> {
        if !matches!(sweep.mode, crate::model::mode::Mode::Forward(_)) {
            return None;
        }
        let (axis, a) = sweep.axis(Param::AdvanceRatio)?;
        let curves = sweep.len() / a.values.len() as u64;
        if curves > max_curves {
            return None;
        }
        let stride = sweep.axes[axis + 1..].iter().map(|a| a.values.len() as u64).product();
        Some(PowerCurves {
            axis,
            stride,
            mu: a.values.clone(),
            endurance: vec![None; curves as usize],
            range: vec![None; curves as usize],
        })
    }

    /// The curve of design `index` (its index with the `advance_ratio` digit removed).
    pub fn curve(&self, index: u64) -> usize {
        let n = self.mu.len() as u64;
        ((index / (self.stride * n)) * self.stride + index % self.stride) as usize
    }

    /// The design of curve `curve` at the `k`-th advance ratio.
    pub fn design(&self, curve: usize, k: usize) -> u64 {
        let (c, n) = (curve as u64, self.mu.len() as u64);
        (c / self.stride) * self.stride * n + k as u64 * self.stride + c % self.stride
    }

    /// The advance ratio of design `index`.
    pub fn mu_of(&self, sweep: &Sweep, index: u64) -> f64 {
        self.mu[sweep.axis_digit(index, self.axis)]
    }
}

impl Reducer for PowerCurves {
    type State = CurvesState;

    /// Adds one design (designs with a failure flag are left out).
    fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) {
        if r.status & FAILED != 0 || !r.power_kw.is_finite() {
            return;
        }
        let c = self.curve(index);
        keep_best(&mut self.endurance[c], Best { value: r.power_kw, index });
        let mu = self.mu[sweep.axis_digit(index, self.axis)];
        if mu > 0.0 && r.cp.is_finite() {
            keep_best(&mut self.range[c], Best { value: r.cp / mu, index });
        }
    }

    /// Curve by curve, the better of both (ties to the lower index).
    fn merge(&mut self, other: &CurvesState) {
        let pairs = self.endurance.iter_mut().zip(&other.endurance);
        for (slot, b) in pairs.chain(self.range.iter_mut().zip(&other.range)) {
            if let Some(b) = b {
                keep_best(slot, *b);
            }
        }
    }

    fn state(&self) -> CurvesState {
        CurvesState { endurance: self.endurance.clone(), range: self.range.clone() }
    }

    /// One entry per curve, each best design one of the scope's and on its curve, a best
    /// range at mu > 0.
    fn check(&self, sweep: &Sweep, other: &CurvesState, scope: &Scope) -> Result<(), String> {
        let n = self.endurance.len();
        if other.endurance.len() != n || other.range.len() != n {
            return Err(format!(
                "power curves: {} and {} entries, for {n} curves",
                other.endurance.len(),
                other.range.len()
            ));
        }
        for (bests, range) in [(&other.endurance, false), (&other.range, true)] {
            for (c, b) in bests.iter().enumerate() {
                let Some(b) = b else { continue };
                scope.design(b.index)?;
                if self.curve(b.index) != c || (range && self.mu_of(sweep, b.index) <= 0.0) {
                    return Err(format!("power curve {c}: design {} is not one of its designs", b.index));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_and_design_are_inverse() {
        let pc = PowerCurves {
            axis: 1,
            stride: 3,
            mu: vec![0.0, 0.1, 0.2, 0.3],
            endurance: vec![None; 6],
            range: vec![None; 6],
        };
        for index in 0..24u64 {
            let c = pc.curve(index);
            let k = ((index / 3) % 4) as usize;
            assert_eq!(pc.design(c, k), index);
        }
    }
}
