//! `mode = "mission"` in the sweep file: the `[mission]` table and the checks of the
//! `[operating]` keys a mission needs (see `model::mission`).

use super::raw::RawSweep;
use super::{Item, Parser};
use crate::error::InputError;
use crate::model::mission::{CruisePoint, Mission, MAX_CRUISE_POINTS, MAX_WEIGHT};
use crate::model::options::Control;
use crate::model::params::Param;
use toml::de::DeValue;

/// The keys of `[mission]`.
const KEYS: &str = "cruise_advance_ratios, hover_weight, cruise_weights";

impl Parser<'_> {
    /// The settings of `mode = "mission"` (`mode_at`: the offset of the mode's value),
    /// with its checks: a thrust target (the weight hover and cruise trim to),
    /// `flat_plate_area_m2` (propulsive trim of the cruise points), no `disk_angle_deg`,
    /// no `advance_ratio` (the cruise points give it), no climb, no swirl.
    pub(super) fn mission(
        &self,
        raw: &RawSweep,
        mode_at: usize,
        control: Control,
    ) -> Result<Mission, InputError> {
        let at = |p: Param| raw.values.get(&p).map(|v| v.1);
        if let (Control::FixedCollective, Some(off)) = (control, at(Param::CollectiveDeg)) {
            return Err(self.err(off, "operating.collective_deg", "mode \"mission\" trims hover and cruise to the weight: give weight_n (or thrust_coefficient, disk_loading_nm2) instead of collective_deg"));
        }
        if at(Param::FlatPlateAreaM2).is_none() {
            return Err(self.err(mode_at, "operating.flat_plate_area_m2", "mode \"mission\" flies its cruise points in propulsive trim: give flat_plate_area_m2 in [operating]"));
        }
        if let Some(off) = at(Param::DiskAngleDeg) {
            return Err(self.err(off, "operating.disk_angle_deg", "mode \"mission\" trims its cruise points propulsively from flat_plate_area_m2; remove disk_angle_deg"));
        }
        if let Some(off) = at(Param::AdvanceRatio) {
            return Err(self.err(off, "operating.advance_ratio", "in mode \"mission\" the cruise advance ratios are [mission] cruise_advance_ratios; remove advance_ratio"));
        }
        if let Some((values, off)) = raw.values.get(&Param::ClimbSpeedMps) {
            if values.iter().any(|&v| v != 0.0) {
                return Err(self.err(
                    *off,
                    "operating.climb_speed_mps",
                    "mode \"mission\" is hover and level cruise: climb_speed_mps must be 0",
                ));
            }
        }
        if let Some(off) = raw.swirl_on_at() {
            return Err(self.err(
                off,
                "operating.swirl",
                "swirl (wake rotation) is a hover-mode option; the cruise points of mode \"mission\" have no swirl model",
            ));
        }
        let missing = |at: usize| {
            self.err(
                at,
                "mission.cruise_advance_ratios",
                "mode \"mission\" needs [mission] cruise_advance_ratios = [...] (one to four advance ratios)",
            )
        };
        let Some((_, item)) = raw.mission else { return Err(missing(mode_at)) };
        let table = self.table(item, "mission")?;
        let (mut ratios, mut hover_weight, mut weights) = (None, 1.0, None);
        for (key, value) in table.iter() {
            let k = key.get_ref().as_ref();
            let full = format!("mission.{k}");
            match k {
                "cruise_advance_ratios" => {
                    ratios = Some((self.number_list(value, &full)?, value.span().start))
                }
                "hover_weight" => hover_weight = self.weight(value, &full)?,
                "cruise_weights" => {
                    let list = self.number_list(value, &full)?;
                    for (w, off) in &list {
                        self.check_weight(*w, *off, &full)?;
                    }
                    weights = Some((list, value.span().start));
                }
                _ => return Err(self.unknown(key, &full, KEYS)),
            }
        }
        let Some((ratios, ratios_at)) = ratios else { return Err(missing(item.span().start)) };
        let key = "mission.cruise_advance_ratios";
        if ratios.len() > MAX_CRUISE_POINTS {
            return Err(self.err(
                ratios_at,
                key,
                format!("{} cruise points: at most {MAX_CRUISE_POINTS}", ratios.len()),
            ));
        }
        for (mu, off) in &ratios {
            if !(*mu > 0.0 && *mu <= 1.0) {
                return Err(self.err(
                    *off,
                    key,
                    format!("advance ratio {mu} out of range: must be > 0 and <= 1"),
                ));
            }
        }
        let weights: Vec<f64> = match weights {
            None => vec![1.0; ratios.len()],
            Some((list, off)) => {
                let key = "mission.cruise_weights";
                if list.len() != ratios.len() {
                    return Err(self.err(
                        off,
                        key,
                        format!(
                            "{} weight(s) for {} cruise point(s): give one per entry of cruise_advance_ratios",
                            list.len(),
                            ratios.len()
                        ),
                    ));
                }
                if list.iter().all(|w| w.0 == 0.0) {
                    return Err(self.err(off, key, "every cruise weight is 0: cruise_power_kw is their weighted mean, give at least one positive weight"));
                }
                list.into_iter().map(|w| w.0).collect()
            }
        };
        Ok(Mission {
            hover_weight,
            cruise: ratios
                .iter()
                .zip(weights)
                .map(|(&(advance_ratio, _), weight)| CruisePoint { advance_ratio, weight })
                .collect(),
            forward: self.forward_of(raw, true),
        })
    }

    /// A number or a non-empty list of numbers, each with its offset.
    fn number_list(&self, item: &Item, key: &str) -> Result<Vec<(f64, usize)>, InputError> {
        match item.get_ref() {
            DeValue::Array(list) if list.is_empty() => {
                Err(self.err(item.span().start, key, "empty list: give at least one value"))
            }
            DeValue::Array(list) => list.iter().map(|v| Ok((self.number(v, key)?, v.span().start))).collect(),
            _ => Ok(vec![(self.number(item, key)?, item.span().start)]),
        }
    }

    /// A time weight: a number in `0..=MAX_WEIGHT`.
    fn weight(&self, item: &Item, key: &str) -> Result<f64, InputError> {
        let w = self.number(item, key)?;
        self.check_weight(w, item.span().start, key)?;
        Ok(w)
    }

    fn check_weight(&self, w: f64, at: usize, key: &str) -> Result<(), InputError> {
        if !(0.0..=MAX_WEIGHT).contains(&w) {
            return Err(self.err(
                at,
                key,
                format!("weight {w} out of range: must be >= 0 and <= {MAX_WEIGHT:e} (a time)"),
            ));
        }
        Ok(())
    }
}
