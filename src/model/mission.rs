//! `mode = "mission"`: each design hovers at its weight (the sweep's thrust target) and
//! flies level at one or more cruise advance ratios, trimmed to the same weight with
//! propulsive trim (`flat_plate_area_m2`). The `[mission]` table of the sweep file gives
//! the cruise advance ratios and the time spent in hover and at each cruise point.
//!
//! Weights are times (any unit: hours, minutes, fractions of the mission), normalised by
//! their sum, so the mission-weighted power is the time-weighted mean shaft power:
//!
//! - `cruise_power_kw = sum_k w_k P_k / sum_k w_k` over the cruise points;
//! - `mission_power_kw = (w_h P_h + sum_k w_k P_k) / (w_h + sum_k w_k)`,
//!
//! `P_h` the hover power, `P_k` the power at cruise point `k`. Mission energy is
//! `mission_power_kw` times the mission's duration.

use crate::model::options::ForwardSettings;
use crate::model::schema::{DesignResult, MissionOutputs};
use crate::model::status::cruise_flags;

/// Most cruise points a mission may have (each adds a `cruiseK_power_kw` column).
pub const MAX_CRUISE_POINTS: usize = 4;

/// Largest time weight (`hover_weight`, each of `cruise_weights`): the weighted sums stay
/// far from overflow whatever the powers.
pub const MAX_WEIGHT: f64 = 1e6;

/// One cruise condition of a mission.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CruisePoint {
    /// Advance ratio mu of the level flight.
    pub advance_ratio: f64,
    /// Time spent at it (relative to the other weights).
    pub weight: f64,
}

/// The `[mission]` table, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    /// Time spent in hover (relative to the cruise weights).
    pub hover_weight: f64,
    /// The cruise points, in the order of `cruise_advance_ratios` (1 to [`MAX_CRUISE_POINTS`]).
    pub cruise: Vec<CruisePoint>,
    /// How the cruise points are evaluated (always propulsive trim).
    pub forward: ForwardSettings,
}

impl Mission {
    /// The cruise-weighted mean of the cruise points' powers `cruise_kw` (one per point).
    pub fn cruise_power_kw(&self, cruise_kw: &[f64]) -> f64 {
        let (sum, weights) = self
            .cruise
            .iter()
            .zip(cruise_kw)
            .fold((0.0, 0.0), |(s, w), (c, p)| (s + c.weight * p, w + c.weight));
        sum / weights
    }

    /// A mission design's result from its hover condition `hover` and its cruise points
    /// `cruise` (one forward-flight result per entry of [`Mission::cruise`], in order): the
    /// hover outputs, with the cruise points' flags added to the status and their powers and
    /// the weighted means in `mission`. Both evaluation paths combine their results here.
    pub fn combine(&self, mut hover: DesignResult, cruise: &[DesignResult]) -> DesignResult {
        let mut cruise_kw = [0.0; MAX_CRUISE_POINTS];
        let mut out = MissionOutputs::default();
        for (k, (kw, f)) in cruise_kw.iter_mut().zip(cruise).enumerate() {
            hover.status |= cruise_flags(f.status);
            *kw = f.power_kw;
            out.set_cruise_point(k, f.power_kw);
        }
        let n = self.cruise.len();
        out.cruise_power_kw = self.cruise_power_kw(&cruise_kw[..n]);
        out.mission_power_kw = self.mission_power_kw(hover.power_kw, &cruise_kw[..n]);
        hover.mission = Some(out);
        hover
    }

    /// The time-weighted mean power of the mission: hover at `hover_kw`, the cruise points
    /// at `cruise_kw`.
    pub fn mission_power_kw(&self, hover_kw: f64, cruise_kw: &[f64]) -> f64 {
        let (sum, weights) = self
            .cruise
            .iter()
            .zip(cruise_kw)
            .fold((self.hover_weight * hover_kw, self.hover_weight), |(s, w), (c, p)| {
                (s + c.weight * p, w + c.weight)
            });
        sum / weights
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::options::ForwardInflow;

    #[test]
    fn weights_are_normalised_times() {
        let m = Mission {
            hover_weight: 1.0,
            cruise: vec![
                CruisePoint { advance_ratio: 0.2, weight: 2.0 },
                CruisePoint { advance_ratio: 0.3, weight: 1.0 },
            ],
            forward: ForwardSettings { inflow: ForwardInflow::Bemt, azimuth_stations: 24, propulsive: true },
        };
        assert_eq!(m.cruise_power_kw(&[600.0, 900.0]), 700.0);
        assert_eq!(m.mission_power_kw(1200.0, &[600.0, 900.0]), 825.0);
    }
}
