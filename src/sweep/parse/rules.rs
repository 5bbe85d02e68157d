//! Stage 2 of the parser, the rules every mode shares: the required keys, the thrust
//! target (trim or fixed collective), the atmosphere's source, and the polar's keys (a
//! tabulated polar replaces the parametric one).

use super::raw::{full_key, RawSweep};
use super::Parser;
use crate::error::InputError;
use crate::model::options::{AtmosphereSource, Control, TwistKind};
use crate::model::params::{Param, Section};

impl Parser<'_> {
    /// Refuses a sweep without one of the keys every design needs (the solidity but
    /// with a blade table, whose chord gives it).
    pub(super) fn check_required(&self, raw: &RawSweep) -> Result<(), InputError> {
        for p in [Param::RadiusM, Param::Blades, Param::Solidity, Param::TipSpeedMps] {
            let optional = p == Param::Solidity && raw.blade.is_some();
            if !raw.has(p) && !optional {
                return Err(InputError {
                    file: self.path.to_path_buf(),
                    position: None,
                    key: Some(full_key(p)),
                    message: format!(
                        "missing required key `{}` in [{}] ({})",
                        p.key(),
                        p.section().name(),
                        p.doc()
                    ),
                });
            }
        }
        Ok(())
    }

    /// How the collective is set: trimmed to the one thrust target given, or given.
    pub(super) fn control(&self, raw: &RawSweep) -> Result<Control, InputError> {
        let targets: Vec<Param> =
            [Param::ThrustCoefficient, Param::WeightN, Param::DiskLoadingNm2, Param::CollectiveDeg]
                .into_iter()
                .filter(|&p| raw.has(p))
                .collect();
        match targets.as_slice() {
            [] => Err(InputError {
                file: self.path.to_path_buf(),
                position: None,
                key: Some("operating.thrust_coefficient".into()),
                message: "missing thrust target: give one of thrust_coefficient, weight_n, disk_loading_nm2 (trim) or collective_deg (no trim) in [operating]".into(),
            }),
            [Param::CollectiveDeg] => Ok(Control::FixedCollective),
            [p] => Ok(Control::Trim(*p)),
            [first, second, ..] => Err(self.err(
                raw.at(*second),
                &full_key(*second),
                format!(
                    "give only one of thrust_coefficient, weight_n, disk_loading_nm2, collective_deg: `{}` is also given",
                    first.key()
                ),
            )),
        }
    }

    /// Where density and speed of sound come from: ISA at `altitude_m`, or both given
    /// (with `viscosity_pa_s` optionally: only beside a given density).
    pub(super) fn atmosphere(&self, raw: &RawSweep) -> Result<AtmosphereSource, InputError> {
        if raw.has(Param::ViscosityPaS) && !raw.has(Param::DensityKgm3) {
            return Err(self.err(
                raw.at(Param::ViscosityPaS),
                "operating.viscosity_pa_s",
                "viscosity_pa_s belongs to a given atmosphere: give density_kgm3 and sound_speed_mps too (ISA at altitude_m has Sutherland's viscosity)",
            ));
        }
        match (raw.has(Param::DensityKgm3), raw.has(Param::SoundSpeedMps)) {
            (false, false) => Ok(AtmosphereSource::Isa),
            (true, true) if raw.has(Param::AltitudeM) => Err(self.err(
                raw.at(Param::AltitudeM),
                "operating.altitude_m",
                "give either altitude_m (ISA) or density_kgm3 with sound_speed_mps, not both",
            )),
            (true, true) => Ok(AtmosphereSource::Explicit),
            (true, false) => Err(self.err(
                raw.at(Param::DensityKgm3),
                "operating.density_kgm3",
                "density_kgm3 needs sound_speed_mps too",
            )),
            (false, true) => Err(self.err(
                raw.at(Param::SoundSpeedMps),
                "operating.sound_speed_mps",
                "sound_speed_mps needs density_kgm3 too",
            )),
        }
    }

    /// `[blade]` and `[airfoil.NAME]`: named airfoils only with a blade table and without
    /// `[airfoil] table` or its reader's keys; a blade table not with ideal twist.
    pub(super) fn check_blade_keys(&self, raw: &RawSweep) -> Result<(), InputError> {
        if let Some(foil) = raw.foils.first() {
            let key = format!("airfoil.{}", foil.name);
            if raw.blade.is_none() {
                return Err(self.err(
                    foil.at,
                    &key,
                    "named airfoils need a blade table to place them: give [blade] table",
                ));
            }
            if let Some(t) = raw.table.as_ref().and_then(|t| t.first()) {
                return Err(self.err(
                    t.0.at,
                    "airfoil.table",
                    "with [airfoil.NAME] tables, each gives its own `table` (remove this one)",
                ));
            }
            let shared = raw.table_keys.first().map(|(k, i)| (*k, i.span().start));
            let shared = shared
                .or(raw.cd_offset.map(|c| ("cd_offset", c.at)))
                .or(raw.re_scaling.map(|c| ("re_scaling", c.at)));
            if let Some((k, at)) = shared {
                return Err(self.err(
                    at,
                    &format!("airfoil.{k}"),
                    format!("with [airfoil.NAME] tables, give `{k}` in each of them"),
                ));
            }
        }
        if let (Some((b, _)), Some(TwistKind::Ideal)) = (&raw.blade, raw.twist_kind) {
            return Err(self.err(b.at, "blade.table", "a blade table gives its own twist; remove `twist_kind = \"ideal\"` (twist_deg adds linear twist to it)"));
        }
        Ok(())
    }

    /// The polar's keys: the reader's keys only with `table`; beside `table`, none of the
    /// parametric polar's keys, `compressibility` or the textbook small-angle mode.
    pub(super) fn check_polar_keys(&self, raw: &RawSweep) -> Result<(), InputError> {
        if !raw.tabulated() {
            self.table_keys_without_table(&raw.table_keys)?;
            if let Some(c) = raw.cd_offset {
                return Err(self.err(
                    c.at,
                    "airfoil.cd_offset",
                    "applies to a tabulated polar only: give `table` too",
                ));
            }
            if let Some(c) = &raw.re_scaling {
                return Err(self.err(
                    c.at,
                    "airfoil.re_scaling",
                    "applies to a tabulated polar only: give `table` too",
                ));
            }
            return Ok(());
        }
        if let Some((&p, (_, off))) = raw.values.iter().find(|(p, _)| p.section() == Section::Airfoil) {
            return Err(self.err(
                *off,
                &full_key(p),
                format!(
                    "`{}` belongs to the parametric polar; with `table` the tabulated polar gives lift and drag (remove one of them)",
                    p.key()
                ),
            ));
        }
        if let Some(c) = raw.compressibility {
            return Err(self.err(
                c.at,
                "airfoil.compressibility",
                "with `table` the table's Mach numbers give the compressibility (remove one of them)",
            ));
        }
        if let Some(s) = raw.small_angle.filter(|s| s.value) {
            return Err(self.err(
                s.at,
                "numerics.small_angle",
                "the textbook small-angle mode needs the parametric polar, not `table`",
            ));
        }
        Ok(())
    }
}
