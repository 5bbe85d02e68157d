//! Bounds across keys, checked once every key is within its own (`Param::range`): over
//! the whole grid (each bound is monotone in every key it reads, so the extreme values
//! of the axes find its worst design).
//!
//! - `|climb_speed_mps| <= 10 tip_speed_mps` ([`MAX_CLIMB_TIP_SPEEDS`]);
//! - `flat_plate_area_m2 <= pi radius_m^2` ([`MAX_FLAT_PLATE_OVER_DISK`]: an airframe's
//!   equivalent flat-plate area is about a hundredth of its rotor's disk);
//! - a trim target given as `weight_n` or `disk_loading_nm2` is, as a thrust
//!   coefficient `T / (rho pi R^2 (Omega R)^2)`, within the bounds of
//!   `thrust_coefficient` (1e-6 ..= 1) on every rotor and atmosphere of the grid;
//! - at most [`MAX_HEATMAPS`] heatmaps and line charts of at most [`MAX_MAP_CELLS`]
//!   cells each;
//! - the parametric drag polar `cd0 + cd1 alpha + cd2 alpha^2` is >= 0 wherever it is
//!   used: between the stall angles (at the nominal lift slope, where they are widest)
//!   and over the stall blend beyond them.

use super::raw::RawSweep;
use super::Parser;
use crate::cpu::polar::STALL_BLEND;
use crate::error::InputError;
use crate::model::atmosphere::isa;
use crate::model::params::{Param, ParamValues};
use crate::sweep::Axis;
use std::f64::consts::PI;

/// Largest climb (or descent) speed, in tip speeds.
pub const MAX_CLIMB_TIP_SPEEDS: f64 = 10.0;

/// Largest airframe flat-plate area, in disk areas `pi R^2`.
pub const MAX_FLAT_PLATE_OVER_DISK: f64 = 1.0;

/// Most `[[output.heatmap]]` and `[[output.plot]]` of a sweep, together.
pub const MAX_HEATMAPS: usize = 64;
/// Most cells of one heatmap (x values times y values).
pub const MAX_MAP_CELLS: usize = 1 << 22;

/// A value as a message shows it: plain, or in exponent form when very large or small.
pub fn shown(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The values a key takes over the grid (its default when not given).
fn values(raw: &RawSweep, base: &ParamValues, p: Param) -> Vec<f64> {
    raw.values.get(&p).map_or_else(|| vec![base[p.index()]], |v| v.0.clone())
}

fn lowest(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn highest(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

impl Parser<'_> {
    /// Refuses the map (heatmap or line chart, key `key`) at `at` when `count` maps are
    /// there already.
    pub(super) fn check_map_count(&self, count: usize, at: usize, key: &str) -> Result<(), InputError> {
        if count >= MAX_HEATMAPS {
            return Err(self.err(at, key, format!("more than {MAX_HEATMAPS} heatmaps and line charts")));
        }
        Ok(())
    }

    /// Refuses a map of axes `x` by `y` (`y` at `at`, key `key`) of more than
    /// [`MAX_MAP_CELLS`] cells.
    pub(super) fn check_map_cells(
        &self,
        axes: &[Axis],
        x: Param,
        y: Param,
        at: usize,
        key: &str,
    ) -> Result<(), InputError> {
        let len = |p: Param| axes.iter().find(|a| a.param == p).map_or(1, |a| a.values.len());
        let cells = len(x).saturating_mul(len(y));
        if cells > MAX_MAP_CELLS {
            return Err(self.err(
                at,
                key,
                format!("a {} x {} map holds {cells} cells, more than {MAX_MAP_CELLS}", len(x), len(y)),
            ));
        }
        Ok(())
    }

    /// Checks the bounds across keys (see the module docs). `table`: a tabulated polar
    /// replaces the parametric one (its drag is checked when it is read).
    pub(super) fn check_limits(
        &self,
        raw: &RawSweep,
        base: &ParamValues,
        table: bool,
    ) -> Result<(), InputError> {
        let at = |p: Param| raw.values.get(&p).map_or(0, |v| v.1);
        let climb = values(raw, base, Param::ClimbSpeedMps);
        let tip = lowest(&values(raw, base, Param::TipSpeedMps));
        let fastest = climb.iter().copied().fold(0.0, |m: f64, v| m.max(v.abs()));
        if fastest > MAX_CLIMB_TIP_SPEEDS * tip {
            return Err(self.err(
                at(Param::ClimbSpeedMps),
                "operating.climb_speed_mps",
                format!(
                    "climb speed {} m/s out of range: |climb_speed_mps| must be <= {MAX_CLIMB_TIP_SPEEDS} tip speeds ({} m/s at tip_speed_mps = {tip})",
                    shown(fastest),
                    MAX_CLIMB_TIP_SPEEDS * tip
                ),
            ));
        }
        if raw.values.contains_key(&Param::FlatPlateAreaM2) {
            let f = highest(&values(raw, base, Param::FlatPlateAreaM2));
            let r = lowest(&values(raw, base, Param::RadiusM));
            let disk = PI * r * r;
            if f > MAX_FLAT_PLATE_OVER_DISK * disk {
                return Err(self.err(
                    at(Param::FlatPlateAreaM2),
                    "operating.flat_plate_area_m2",
                    format!(
                        "flat_plate_area_m2 = {} out of range: the airframe's flat-plate area must be <= {MAX_FLAT_PLATE_OVER_DISK} disk area ({} m^2 at radius_m = {})",
                        shown(f),
                        shown(MAX_FLAT_PLATE_OVER_DISK * disk),
                        shown(r)
                    ),
                ));
            }
        }
        for target in [Param::WeightN, Param::DiskLoadingNm2] {
            if raw.values.contains_key(&target) {
                self.check_target(raw, base, target, at(target))?;
            }
        }
        if !table {
            self.check_drag(raw, base)?;
        }
        Ok(())
    }

    /// The trim target `target` (weight or disk loading) as a thrust coefficient, at
    /// both ends of the grid, against the bounds of `thrust_coefficient`.
    fn check_target(
        &self,
        raw: &RawSweep,
        base: &ParamValues,
        target: Param,
        offset: usize,
    ) -> Result<(), InputError> {
        let rho: Vec<f64> = if raw.values.contains_key(&Param::DensityKgm3) {
            values(raw, base, Param::DensityKgm3)
        } else {
            values(raw, base, Param::AltitudeM).iter().map(|&h| isa(h).0).collect()
        };
        let radius = values(raw, base, Param::RadiusM);
        let tip = values(raw, base, Param::TipSpeedMps);
        let t = values(raw, base, target);
        // T / (rho A V^2), with T = disk loading x A for a disk loading.
        let area = |r: f64| if target == Param::WeightN { PI * r * r } else { 1.0 };
        let ct = |t: f64, rho: f64, r: f64, v: f64| t / (rho * area(r) * v * v);
        let low = ct(lowest(&t), highest(&rho), highest(&radius), highest(&tip));
        let high = ct(highest(&t), lowest(&rho), lowest(&radius), lowest(&tip));
        let bounds = Param::ThrustCoefficient.range();
        for (ct, which, value) in [(high, "smallest", highest(&t)), (low, "largest", lowest(&t))] {
            if bounds.check(ct).is_err() {
                return Err(self.err(
                    offset,
                    &format!("operating.{}", target.key()),
                    format!(
                        "{} = {value} out of range: it is a thrust coefficient of {ct:.3e} on the {which} rotor of the grid \
                         (radius, tip speed, density), and a trim target must be a thrust coefficient {}",
                        target.key(),
                        bounds.phrase()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The parametric drag polar is >= 0 between the stall angles and over the blend.
    fn check_drag(&self, raw: &RawSweep, base: &ParamValues) -> Result<(), InputError> {
        let v = |p: Param| values(raw, base, p);
        let slope = lowest(&v(Param::LiftSlope));
        let (a0_lo, a0_hi) =
            (lowest(&v(Param::Alpha0Deg)).to_radians(), highest(&v(Param::Alpha0Deg)).to_radians());
        let lo = (a0_lo + lowest(&v(Param::ClMin)) / slope - STALL_BLEND).max(-PI);
        let hi = (a0_hi + highest(&v(Param::ClMax)) / slope + STALL_BLEND).min(PI);
        let (cd0, cd2) = (lowest(&v(Param::Cd0)), lowest(&v(Param::Cd2)));
        let (cd1_lo, cd1_hi) = (lowest(&v(Param::Cd1)), highest(&v(Param::Cd1)));
        // The least drag over the grid at alpha: cd1 at the end that lowers it.
        let drag = |a: f64| cd0 + if a >= 0.0 { cd1_lo * a } else { cd1_hi * a } + cd2 * a * a;
        // Its minimum on lo..=hi: at an end, at 0 (where cd1 changes end) or at the
        // vertex of either side's parabola.
        let mut angles = vec![lo, hi, 0.0];
        if cd2 > 0.0 {
            angles.extend([-cd1_lo / (2.0 * cd2), -cd1_hi / (2.0 * cd2)]);
        }
        let worst = angles
            .into_iter()
            .filter(|a| (lo..=hi).contains(a))
            .min_by(|a, b| drag(*a).total_cmp(&drag(*b)))
            .unwrap_or(lo);
        if drag(worst) < 0.0 {
            let key = [Param::Cd1, Param::Cd0, Param::Cd2]
                .into_iter()
                .find(|p| raw.values.contains_key(p))
                .unwrap_or(Param::Cd0);
            return Err(self.err(
                raw.values.get(&key).map_or(0, |g| g.1),
                &format!("airfoil.{}", key.key()),
                format!(
                    "the drag polar cd0 + cd1 alpha + cd2 alpha^2 is {:.3e} at alpha = {:.2} deg (cd0 = {cd0}, cd1 = {}, cd2 = {cd2}): drag must be >= 0 up to the stall blend ({:.1} .. {:.1} deg)",
                    drag(worst),
                    worst.to_degrees(),
                    if worst >= 0.0 { cd1_lo } else { cd1_hi },
                    lo.to_degrees(),
                    hi.to_degrees()
                ),
            ));
        }
        Ok(())
    }
}
