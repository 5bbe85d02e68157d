//! Stage 2 of the parser, the rules of each mode: what `mode = "hover"` refuses, the
//! settings and checks of `mode = "forward"`, and `mode = "mission"` (`mission`).

use super::raw::{full_key, RawSweep};
use super::Parser;
use crate::error::InputError;
use crate::model::mode::{Mode, ModeKind};
use crate::model::options::{Control, ForwardInflow, ForwardSettings};
use crate::model::params::Param;

/// Azimuth stations when `[numerics] azimuth_stations` is not given.
pub(super) const DEFAULT_AZIMUTH_STATIONS: u32 = 36;

impl Parser<'_> {
    /// The mode with its settings, after its rules (`control`: how the collective is set).
    pub(super) fn mode(&self, raw: &RawSweep, control: Control) -> Result<Mode, InputError> {
        let mode_at = raw.mode.map_or(0, |m| m.at);
        self.zero_thrust_rules(raw)?;
        let mode = match raw.mode_kind() {
            ModeKind::Hover => {
                self.hover_rules(raw)?;
                Mode::Hover
            }
            ModeKind::Forward => Mode::Forward(self.forward_settings(raw, mode_at)?),
            ModeKind::Mission => return Ok(Mode::Mission(self.mission(raw, mode_at, control)?)),
        };
        if let Some((at, _)) = raw.mission {
            return Err(self.err(at, "mission", "the [mission] table applies to mode \"mission\" only"));
        }
        if mode == Mode::Hover {
            self.forward_only_params(raw)?;
        }
        Ok(mode)
    }

    /// A zero thrust target (`thrust_coefficient = 0`) is a hover point: the forward
    /// trim scales its tolerances with the target, and propulsive trim (`tan alpha_tpp =
    /// (D + H) / W`, the cruise points of a mission) has no disk angle without a weight.
    fn zero_thrust_rules(&self, raw: &RawSweep) -> Result<(), InputError> {
        match raw.values.get(&Param::ThrustCoefficient) {
            Some((values, offset)) if raw.mode_kind() != ModeKind::Hover && values.contains(&0.0) => Err(self.err(
                *offset,
                "operating.thrust_coefficient",
                "a zero thrust target is a hover point (mode \"hover\"); forward flight and missions need thrust_coefficient > 0",
            )),
            _ => Ok(()),
        }
    }

    /// Hover refuses the inflow model of forward flight.
    fn hover_rules(&self, raw: &RawSweep) -> Result<(), InputError> {
        match raw.inflow {
            Some(i) => Err(self.err(
                i.at,
                "operating.inflow",
                "applies to forward flight only; mode \"hover\" is axial flight",
            )),
            None => Ok(()),
        }
    }

    /// Hover refuses the parameters of forward flight (an advance ratio of 0 is hover).
    fn forward_only_params(&self, raw: &RawSweep) -> Result<(), InputError> {
        for p in [Param::AdvanceRatio, Param::FlatPlateAreaM2, Param::DiskAngleDeg] {
            if let Some((values, offset)) = raw.values.get(&p) {
                if p != Param::AdvanceRatio || values.iter().any(|&v| v != 0.0) {
                    return Err(self.err(
                        *offset,
                        &full_key(p),
                        "applies to forward flight only; mode \"hover\" is axial flight",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The settings of forward flight shared by `mode = "forward"` and a mission's
    /// cruise points (`propulsive`: trimmed from `flat_plate_area_m2`).
    pub(super) fn forward_of(&self, raw: &RawSweep, propulsive: bool) -> ForwardSettings {
        ForwardSettings {
            inflow: raw.inflow.map_or(ForwardInflow::Bemt, |i| i.value),
            azimuth_stations: raw.azimuth_stations.unwrap_or(DEFAULT_AZIMUTH_STATIONS),
            propulsive,
        }
    }

    /// The settings of `mode = "forward"` (`mode_at`: the offset of the mode's value), with
    /// its checks: one of `disk_angle_deg` and `flat_plate_area_m2`; no swirl and no descent
    /// (hover-only models).
    fn forward_settings(&self, raw: &RawSweep, mode_at: usize) -> Result<ForwardSettings, InputError> {
        let angle = raw.values.get(&Param::DiskAngleDeg);
        let area = raw.values.get(&Param::FlatPlateAreaM2);
        let propulsive = match (angle, area) {
            (Some(_), None) => false,
            (None, Some(_)) => true,
            (Some(_), Some((_, off))) => {
                return Err(self.err(*off, "operating.flat_plate_area_m2", "give only one of disk_angle_deg (disk angle given) and flat_plate_area_m2 (propulsive trim)"))
            }
            (None, None) => {
                return Err(self.err(mode_at, "operating.flat_plate_area_m2", "mode \"forward\" needs the disk angle: give flat_plate_area_m2 (propulsive trim) or disk_angle_deg in [operating]"))
            }
        };
        if propulsive {
            if let Some((_, off)) = raw.values.get(&Param::CollectiveDeg) {
                return Err(self.err(*off, "operating.collective_deg", "propulsive trim (flat_plate_area_m2) balances the airframe's weight: give a thrust target (thrust_coefficient, weight_n or disk_loading_nm2), or disk_angle_deg with collective_deg"));
            }
        }
        if let Some(off) = raw.swirl_on_at() {
            return Err(self.err(
                off,
                "operating.swirl",
                "swirl (wake rotation) is a hover-mode option; forward flight has no swirl model",
            ));
        }
        if let Some((values, off)) = raw.values.get(&Param::ClimbSpeedMps) {
            if values.iter().any(|&v| v < 0.0) {
                return Err(self.err(*off, "operating.climb_speed_mps", "descent is modelled in mode \"hover\" only (vortex ring state); forward flight takes climb_speed_mps >= 0"));
            }
        }
        Ok(self.forward_of(raw, propulsive))
    }
}
