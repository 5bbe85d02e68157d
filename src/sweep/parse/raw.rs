//! Stage 1 of the parser: the TOML document to a [`RawSweep`], every key read with its
//! type and its offset and nothing checked across keys (that is stage 2, `rules`,
//! `modes` and `output`).

use super::{Item, Parser, Table};
use crate::cpu::rotor::MAX_STATIONS;
use crate::error::InputError;
use crate::model::mode::ModeKind;
use crate::model::options::{ForwardInflow, TwistKind};
use crate::model::params::{Param, Section};
use crate::model::table::{ReScaling, MAX_TABLE_RES};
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
const TOP_KEYS: &str =
    "name, mode, [rotor], [blade], [airfoil], [operating], [numerics], [mission], [output]";

/// The keys of an `[airfoil.NAME]` table.
const FOIL_KEYS: &str = "table, format, angle_unit, cd_offset, re_scaling";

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
    /// `[airfoil] table`: the files as the sweep file names them.
    pub(super) table: Option<Files>,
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
    /// `[blade] table`: the file as the sweep file names it, and the end of its string.
    pub(super) blade: Option<(At<String>, usize)>,
    /// The `[airfoil.NAME]` tables, in the order of the sweep file.
    pub(super) foils: Vec<RawFoil<'t, 'i>>,
}

/// The files of a `table` key: each name as the sweep file gives it (with its offset)
/// and the end of its string (the span `at .. end` is the string, quotes included).
pub(super) type Files = Vec<(At<String>, usize)>;

/// One `[airfoil.NAME]` table as read: a polar table file and its reader's keys.
pub(super) struct RawFoil<'t, 'i> {
    /// NAME.
    pub(super) name: String,
    /// The offset of its key.
    pub(super) at: usize,
    /// `table`: its files.
    pub(super) table: Option<Files>,
    pub(super) cd_offset: Option<At<f64>>,
    pub(super) re_scaling: Option<At<ReScaling>>,
    /// `format` and `angle_unit` (key, value).
    pub(super) keys: Vec<(&'t str, &'t Item<'i>)>,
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

    /// Whether the polar is tabulated: `[airfoil] table`, or `[airfoil.NAME]` tables.
    pub(super) fn tabulated(&self) -> bool {
        self.table.is_some() || !self.foils.is_empty()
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
                "blade" => self.read_blade(item, &mut raw)?,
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
            if section == Section::Airfoil
                && matches!(value.get_ref(), toml::de::DeValue::Table(_))
                && sk != "re_scaling"
            {
                raw.foils.push(self.read_foil(sk, sub.span().start, value)?);
                continue;
            }
            match (section, sk) {
                (Section::Rotor, "twist_kind") => raw.twist_kind = Some(self.spelled(value, &full, sk)?),
                (Section::Airfoil, "compressibility") => {
                    raw.compressibility = Some(At { value: self.boolean(value, &full)?, at })
                }
                (Section::Airfoil, "table") => raw.table = Some(self.polar_files(value, &full)?),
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

    /// Reads `[blade]`: its `table`.
    fn read_blade<'t, 'i>(&self, item: &'t Item<'i>, raw: &mut RawSweep<'t, 'i>) -> Result<(), InputError> {
        for (sub, value) in self.table(item, "blade")?.iter() {
            match sub.get_ref().as_ref() {
                "table" => raw.blade = Some(self.file_key(value, "blade.table", "blade table")?),
                k => return Err(self.unknown(sub, &format!("blade.{k}"), "table")),
            }
        }
        if raw.blade.is_none() {
            return Err(self.err(
                item.span().start,
                "blade",
                "give `table`, the blade table file (r_R, c_R, twist_deg[, airfoil])",
            ));
        }
        Ok(())
    }

    /// Reads `[airfoil.NAME]` (`name`, its key at offset `at`).
    fn read_foil<'t, 'i>(
        &self,
        name: &str,
        at: usize,
        item: &'t Item<'i>,
    ) -> Result<RawFoil<'t, 'i>, InputError> {
        let mut foil = RawFoil {
            name: name.to_string(),
            at,
            table: None,
            cd_offset: None,
            re_scaling: None,
            keys: Vec::new(),
        };
        for (sub, value) in self.table(item, &format!("airfoil.{name}"))?.iter() {
            let sk = sub.get_ref().as_ref();
            let full = format!("airfoil.{name}.{sk}");
            let at = value.span().start;
            match sk {
                "table" => foil.table = Some(self.polar_files(value, &full)?),
                "format" | "angle_unit" => foil.keys.push((sk, value)),
                "cd_offset" => foil.cd_offset = Some(At { value: self.number(value, &full)?, at }),
                "re_scaling" => foil.re_scaling = Some(At { value: self.re_scaling(value, &full)?, at }),
                _ => return Err(self.unknown(sub, &full, FOIL_KEYS)),
            }
        }
        if foil.table.is_none() {
            return Err(self.err(
                at,
                &format!("airfoil.{name}"),
                "give `table`, the airfoil's polar table file",
            ));
        }
        Ok(foil)
    }

    /// The polar table files of `table` at key `full`: one file, or a list of files of one
    /// Reynolds number each, read as one table interpolated in Re.
    fn polar_files(&self, value: &Item, full: &str) -> Result<Files, InputError> {
        let what = "polar table";
        match value.get_ref() {
            toml::de::DeValue::Array(items) => {
                if items.is_empty() || items.len() > MAX_TABLE_RES {
                    return Err(self.err(
                        value.span().start,
                        full,
                        format!("give 1 to {MAX_TABLE_RES} polar table files, one Reynolds number each"),
                    ));
                }
                items.iter().map(|i| self.file_key(i, full, what)).collect()
            }
            _ => Ok(vec![self.file_key(value, full, what)?]),
        }
    }

    /// A file name (`what`: a blade or polar table) at key `full`: the string and the end
    /// of its span.
    fn file_key(&self, value: &Item, full: &str, what: &str) -> Result<(At<String>, usize), InputError> {
        let t = self.string(value, full)?;
        if t.trim().is_empty() {
            return Err(self.err(
                value.span().start,
                full,
                format!("empty path: give the {what} file, relative to the sweep file's folder"),
            ));
        }
        Ok((At { value: t.to_string(), at: value.span().start }, value.span().end))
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
            &["compressibility", "table", "cd_offset", "re_scaling", "format", "angle_unit", "[airfoil.NAME]"]
                [..]
        }
        Section::Operating => &["tip_loss", "hub_loss", "swirl", "inflow"][..],
    });
    keys.join(", ")
}
