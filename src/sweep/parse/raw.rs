//! Stage 1 of the parser: the TOML document to a [`RawSweep`], every key read with its
//! type and its offset and nothing checked across keys (that is stage 2, `rules`,
//! `modes` and `output`).

use super::{Item, Parser, Table};
use crate::cpu::rotor::MAX_STATIONS;
use crate::error::InputError;
use crate::model::mode::ModeKind;
use crate::model::options::{ForwardInflow, TwistKind};
use crate::model::params::{Param, Section};
use crate::model::table::ReScaling;
use std::collections::BTreeMap;

/// A value read from the sweep file, with the offset of its text.
#[derive(Clone, Copy, Debug)]
pub(super) struct At<T> {
    pub(super) value: T,
    pub(super) at: usize,
}

/// The spellings of `[operating] tip_loss` (on or off).
const TIP_LOSS: &[(&str, bool)] = &[("prandtl", true), ("none", false)];

/// The top-level keys and tables.
const TOP_KEYS: &str = "name, mode, [rotor], [airfoil], [operating], [numerics], [mission], [output]";

/// The keys of `[numerics]`.
const NUMERICS_KEYS: &str = "radial_stations, azimuth_stations, small_angle";

/// Every key of a sweep file as read, before the checks across keys.
#[derive(Default)]
pub(super) struct RawSweep<'t, 'i> {
    pub(super) name: Option<String>,
    /// `mode` (hover when not given, at offset 0).
    pub(super) mode: Option<At<ModeKind>>,
    /// Each numeric parameter given: its values and their offset.
    pub(super) values: BTreeMap<Param, (Vec<f64>, usize)>,
    pub(super) twist_kind: Option<TwistKind>,
    pub(super) compressibility: Option<At<bool>>,
    /// `[airfoil] table`: the file as the sweep file names it.
    pub(super) table: Option<At<String>>,
    /// The end of `table`'s string in the text (its span is `table.at .. table_end`).
    pub(super) table_end: usize,
    pub(super) cd_offset: Option<At<f64>>,
    /// `[airfoil] re_scaling = { re_ref, exponent }`.
    pub(super) re_scaling: Option<At<ReScaling>>,
    /// `[airfoil] format` and `angle_unit` (key, value): the table reader's keys.
    pub(super) table_keys: Vec<(&'t str, &'t Item<'i>)>,
    pub(super) tip_loss: Option<bool>,
    pub(super) hub_loss: Option<bool>,
    pub(super) swirl: Option<At<bool>>,
    pub(super) inflow: Option<At<ForwardInflow>>,
    pub(super) radial_stations: Option<u32>,
    pub(super) azimuth_stations: Option<u32>,
    pub(super) small_angle: Option<At<bool>>,
    /// The `[output]` table (read in stage 3, `output`).
    pub(super) output: Option<&'t Item<'i>>,
    /// The `[mission]` table: the offset of its key, and the item (read with the mode).
    pub(super) mission: Option<(usize, &'t Item<'i>)>,
}

impl RawSweep<'_, '_> {
    /// Whether parameter `p` is given.
    pub(super) fn has(&self, p: Param) -> bool {
        self.values.contains_key(&p)
    }

    /// The offset of parameter `p` (0 when not given).
    pub(super) fn at(&self, p: Param) -> usize {
        self.values.get(&p).map_or(0, |v| v.1)
    }

    /// The mode, hover when not given.
    pub(super) fn mode_kind(&self) -> ModeKind {
        self.mode.map_or(ModeKind::Hover, |m| m.value)
    }

    /// The offset of `swirl = true`, if given so.
    pub(super) fn swirl_on_at(&self) -> Option<usize> {
        self.swirl.filter(|s| s.value).map(|s| s.at)
    }
}

/// The sweep-file key of parameter `p` (`operating.weight_n`).
pub(super) fn full_key(p: Param) -> String {
    format!("{}.{}", p.section().name(), p.key())
}

impl Parser<'_> {
    /// Reads every key of the document `root`.
    pub(super) fn read<'t, 'i>(&self, root: &'t Table<'i>) -> Result<RawSweep<'t, 'i>, InputError> {
        let mut raw = RawSweep::default();
        for (key, item) in root.iter() {
            let k = key.get_ref().as_ref();
            match k {
                "name" => raw.name = Some(self.string(item, "name")?.to_string()),
                "mode" => {
                    raw.mode = Some(At { value: self.spelled(item, "mode", "mode")?, at: item.span().start })
                }
                "rotor" => self.read_section(Section::Rotor, item, &mut raw)?,
                "airfoil" => self.read_section(Section::Airfoil, item, &mut raw)?,
                "operating" => self.read_section(Section::Operating, item, &mut raw)?,
                "numerics" => self.read_numerics(item, &mut raw)?,
                "output" => raw.output = Some(item),
                "mission" => raw.mission = Some((key.span().start, item)),
                _ => return Err(self.unknown(key, k, TOP_KEYS)),
            }
        }
        Ok(raw)
    }

    /// Reads the numeric section `section` (`[rotor]`, `[airfoil]`, `[operating]`): its
    /// parameters and its other keys.
    fn read_section<'t, 'i>(
        &self,
        section: Section,
        item: &'t Item<'i>,
        raw: &mut RawSweep<'t, 'i>,
    ) -> Result<(), InputError> {
        for (sub, value) in self.table(item, section.name())?.iter() {
            let sk = sub.get_ref().as_ref();
            let full = format!("{}.{sk}", section.name());
            if let Some(param) = Param::from_key(section, sk) {
                let values = self.values(value, &full, param)?;
                raw.values.insert(param, (values, value.span().start));
                continue;
            }
            let at = value.span().start;
            match (section, sk) {
                (Section::Rotor, "twist_kind") => raw.twist_kind = Some(self.spelled(value, &full, sk)?),
                (Section::Airfoil, "compressibility") => {
                    raw.compressibility = Some(At { value: self.boolean(value, &full)?, at })
                }
                (Section::Airfoil, "table") => {
                    let t = self.string(value, &full)?;
                    if t.trim().is_empty() {
                        return Err(self.err(
                            at,
                            &full,
                            "empty path: give the polar table file, relative to the sweep file's folder",
                        ));
                    }
                    raw.table = Some(At { value: t.to_string(), at });
                    raw.table_end = value.span().end;
                }
                (Section::Airfoil, "format" | "angle_unit") => raw.table_keys.push((sk, value)),
                (Section::Airfoil, "cd_offset") => {
                    raw.cd_offset = Some(At { value: self.number(value, &full)?, at })
                }
                (Section::Airfoil, "re_scaling") => {
                    raw.re_scaling = Some(At { value: self.re_scaling(value, &full)?, at })
                }
                (Section::Operating, "tip_loss") => {
                    raw.tip_loss = Some(self.choice(value, &full, sk, TIP_LOSS)?)
                }
                (Section::Operating, "hub_loss") => raw.hub_loss = Some(self.boolean(value, &full)?),
                (Section::Operating, "swirl") => {
                    raw.swirl = Some(At { value: self.boolean(value, &full)?, at })
                }
                (Section::Operating, "inflow") => {
                    raw.inflow = Some(At { value: self.spelled(value, &full, sk)?, at })
                }
                _ => return Err(self.unknown(sub, &full, &known_keys(section))),
            }
        }
        Ok(())
    }

    /// Reads `[numerics]`.
    fn read_numerics<'t, 'i>(
        &self,
        item: &'t Item<'i>,
        raw: &mut RawSweep<'t, 'i>,
    ) -> Result<(), InputError> {
        for (sub, value) in self.table(item, "numerics")?.iter() {
            let sk = sub.get_ref().as_ref();
            let full = format!("numerics.{sk}");
            match sk {
                "radial_stations" => {
                    raw.radial_stations = Some(self.integer(value, &full, 2, MAX_STATIONS as i64)? as u32)
                }
                "azimuth_stations" => {
                    raw.azimuth_stations = Some(self.integer(value, &full, 4, 1024)? as u32)
                }
                "small_angle" => {
                    raw.small_angle = Some(At { value: self.boolean(value, &full)?, at: value.span().start })
                }
                _ => return Err(self.unknown(sub, &full, NUMERICS_KEYS)),
            }
        }
        Ok(())
    }
}

/// The keys of a numeric section: its parameters, then its other keys.
fn known_keys(section: Section) -> String {
    let mut keys: Vec<&str> = Param::ALL.iter().filter(|p| p.section() == section).map(|p| p.key()).collect();
    keys.extend(match section {
        Section::Rotor => &["twist_kind"][..],
        Section::Airfoil => {
            &["compressibility", "table", "cd_offset", "re_scaling", "format", "angle_unit"][..]
        }
        Section::Operating => &["tip_loss", "hub_loss", "swirl", "inflow"][..],
    });
    keys.join(", ")
}
