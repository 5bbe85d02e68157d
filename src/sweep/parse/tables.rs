//! `[airfoil] table = "FILE"` (or one per `[airfoil.NAME]`) and `[blade] table`: where
//! the files are (beside the sweep file, or the copies a shard folder carries), reading
//! them, and the keys of the polar reader: `cd_offset`, `format` and `angle_unit`, and
//! the drag scaling of a single-Re table, `re_scaling`.

use super::raw::{At, Files, RawSweep};
use super::{Item, Parser};
use crate::error::InputError;
use crate::model::blade::BladeTable;
use crate::model::params::{Param, ParamValues};
use crate::model::table::{PolarCurves, PolarTable, ReScaling, TABLE_RE_MAX};
use crate::sweep::blade::parse_blade;
use crate::sweep::files::{read_limited, sha256_hex, text, MAX_TABLE_BYTES};
use crate::sweep::table::{read_curves, AngleUnit, ReadOptions, TableFormat};
use crate::sweep::InputFile;
use std::path::Path;
use std::sync::Arc;

/// Bounds of `[airfoil] cd_offset`.
pub const CD_OFFSET_BOUNDS: (f64, f64) = (-1.0, 1.0);
/// Bounds of `re_scaling`'s `exponent`.
pub const RE_EXPONENT_BOUNDS: (f64, f64) = (0.0, 1.0);

/// The tables a sweep read: its polar (all its airfoils on one grid), its blade table,
/// and the files read.
type LoadedTables = (Option<Arc<PolarTable>>, Option<Arc<BladeTable>>, Vec<InputFile>);

impl Parser<'_> {
    /// Refuses the reader's keys `keys` (`[airfoil] format`, `angle_unit`: key, value)
    /// in a sweep without `table`.
    pub(super) fn table_keys_without_table(&self, keys: &[(&str, &Item)]) -> Result<(), InputError> {
        match keys.first() {
            Some((k, item)) => Err(self.err(
                item.span().start,
                &format!("airfoil.{k}"),
                "applies to a tabulated polar only: give `table` too",
            )),
            None => Ok(()),
        }
    }

    /// `re_scaling = { re_ref, exponent }` (both required; `re_ref` > 0 and at most
    /// `TABLE_RE_MAX`, `exponent` within `RE_EXPONENT_BOUNDS`).
    pub(super) fn re_scaling(&self, item: &Item, key: &str) -> Result<ReScaling, InputError> {
        let t = self.table(item, key)?;
        let (mut re_ref, mut exponent) = (None, None);
        for (k, v) in t.iter() {
            let name = k.get_ref().as_ref();
            let full = format!("{key}.{name}");
            let x = self.number(v, &full)?;
            match name {
                "re_ref" if x > 0.0 && x <= TABLE_RE_MAX => re_ref = Some(x),
                "re_ref" => {
                    return Err(self.err(
                        v.span().start,
                        &full,
                        format!("value {x} out of range: re_ref must be > 0 and <= {TABLE_RE_MAX:e}"),
                    ))
                }
                "exponent" if (RE_EXPONENT_BOUNDS.0..=RE_EXPONENT_BOUNDS.1).contains(&x) => exponent = Some(x),
                "exponent" => {
                    return Err(self.err(
                        v.span().start,
                        &full,
                        format!(
                            "value {x} out of range: exponent must be >= {} and <= {} (0.5 laminar, about 0.2 turbulent)",
                            RE_EXPONENT_BOUNDS.0, RE_EXPONENT_BOUNDS.1
                        ),
                    ))
                }
                _ => return Err(self.unknown(k, &full, "re_ref, exponent")),
            }
        }
        match (re_ref, exponent) {
            (Some(re_ref), Some(exponent)) => Ok(ReScaling { re_ref, exponent }),
            _ => Err(self.err(
                item.span().start,
                key,
                "give both re_ref and exponent: re_scaling = { re_ref = 1e6, exponent = 0.2 } scales cd by (re_ref / Re)^exponent",
            )),
        }
    }

    /// The reader's options: `format` and `angle_unit` from `keys` (key, value, under
    /// `prefix`: `airfoil` or `airfoil.NAME`), with `cd_offset`.
    fn read_options(
        &self,
        prefix: &str,
        keys: &[(&str, &Item)],
        cd_offset: f64,
    ) -> Result<ReadOptions, InputError> {
        let mut options = ReadOptions { cd_offset, ..ReadOptions::default() };
        for &(k, item) in keys {
            let key = format!("{prefix}.{k}");
            if k == "format" {
                options.format = Some(self.spelled::<TableFormat>(item, &key, k)?);
            } else {
                options.angle_unit = self.spelled::<AngleUnit>(item, &key, k)?;
            }
        }
        Ok(options)
    }

    /// Reads the tables the sweep names, once it is valid: the polar table, or the
    /// tables of the `[airfoil.NAME]`s on one grid (their nominal lift slope, zero-lift
    /// angle and stall lifts, of the first, stand in for the parametric polar's in
    /// `base`: the closed-form starting guesses of the solvers use them), and the blade
    /// table (its first radius is the root cut-out where the sweep gives none). Returns
    /// the tables and the files read.
    pub(super) fn load_tables(
        &self,
        raw: &RawSweep,
        base: &mut ParamValues,
    ) -> Result<LoadedTables, InputError> {
        let mut inputs = Vec::new();
        let mut polars = Vec::new();
        if let Some(files) = &raw.table {
            let t = self.foil_table(
                "airfoil",
                files,
                raw.cd_offset,
                raw.re_scaling,
                &raw.table_keys,
                &mut inputs,
            )?;
            polars.push(t);
        }
        for foil in &raw.foils {
            let key = format!("airfoil.{}", foil.name);
            let files = foil.table.as_ref().expect("read_foil requires table");
            polars.push(self.foil_table(
                &key,
                files,
                foil.cd_offset,
                foil.re_scaling,
                &foil.keys,
                &mut inputs,
            )?);
        }
        let table = match polars.as_slice() {
            [] => None,
            [_] => polars.pop(),
            _ => {
                let at = raw.foils[0].at;
                let t = PolarTable::merge(&polars)
                    .map_err(|e| self.err(at, &format!("airfoil.{}", raw.foils[0].name), e))?;
                Some(t)
            }
        };
        if let Some(t) = &table {
            base[Param::LiftSlope.index()] = t.nominal.lift_slope;
            base[Param::Alpha0Deg.index()] = t.nominal.alpha0.to_degrees();
            base[Param::ClMax.index()] = t.nominal.cl_max;
            base[Param::ClMin.index()] = t.nominal.cl_min;
        }
        let blade = match &raw.blade {
            Some(given) => {
                let names: Vec<String> = raw.foils.iter().map(|f| f.name.clone()).collect();
                let key = "blade.table";
                let (input, text) = self.read_input(given, key, "blade table")?;
                let b = parse_blade(&input.path, &text, &names)?;
                if !raw.has(Param::RootCutout) {
                    let range = Param::RootCutout.range();
                    if range.check(b.r[0]).is_err() {
                        return Err(self.err(
                            given.0.at,
                            key,
                            format!(
                                "the blade table's first r/R {} is no root cut-out (it must be {}): give [rotor] root_cutout",
                                b.r[0],
                                range.phrase()
                            ),
                        ));
                    }
                    base[Param::RootCutout.index()] = b.r[0];
                }
                inputs.push(input);
                Some(Arc::new(b))
            }
            None => None,
        };
        Ok((table.map(Arc::new), blade, inputs))
    }

    /// Reads the polar table of `[key]` (`file` and the end of its string), with its
    /// `cd_offset`, `re_scaling` and reader's keys, into `inputs`.
    fn foil_table(
        &self,
        key: &str,
        files: &Files,
        cd_offset: Option<At<f64>>,
        re_scaling: Option<At<ReScaling>>,
        keys: &[(&str, &Item)],
        inputs: &mut Vec<InputFile>,
    ) -> Result<PolarTable, InputError> {
        let (mut t, read) = self.polar_table(&format!("{key}.table"), files, cd_offset, keys)?;
        if let Some(s) = &re_scaling {
            if t.re.len() > 1 {
                return Err(self.err(
                    s.at,
                    &format!("{key}.re_scaling"),
                    format!(
                        "applies to a table of one Reynolds number; {} holds {} and is interpolated in Re (remove re_scaling)",
                        files[0].0.value,
                        t.re.len()
                    ),
                ));
            }
            t.re_scaling = Some(s.value);
        }
        inputs.extend(read);
        Ok(t)
    }

    /// Reads the file `file` (as the sweep file writes it, with the end of its string, at
    /// key `key`; beside the sweep file or its shard folder's copy): the account of it for
    /// the output folder and its text (`what` names it in errors).
    fn read_input(
        &self,
        (file, end): &(At<String>, usize),
        key: &str,
        what: &str,
    ) -> Result<(InputFile, String), InputError> {
        let (given, at) = (&file.value, file.at);
        let path = match self.tables {
            Some(copies) => copies.get(given).cloned().ok_or_else(|| {
                self.err(at, key, format!("no copy of the {what} {given} beside this sweep file"))
            })?,
            None => self.path.parent().unwrap_or(Path::new("")).join(given),
        };
        let bytes = read_limited(&path, MAX_TABLE_BYTES, false)
            .map_err(|why| self.err(at, key, format!("cannot read the {what} {}: {why}", path.display())))?;
        let sha256 = sha256_hex(&bytes);
        let text =
            text(bytes).ok_or_else(|| InputError::file(&path, format!("the {what} is not UTF-8 text")))?;
        Ok((InputFile { key: key.into(), given: given.clone(), path, sha256, span: at..*end }, text))
    }

    /// Reads the polar table of `files` (as the sweep file writes them at key `key`),
    /// with `cd_offset` (value, offset) added to its drag and the reader's keys `keys`:
    /// one file, or several of one Reynolds number each, one table interpolated in Re.
    fn polar_table(
        &self,
        key: &str,
        files: &Files,
        cd_offset: Option<At<f64>>,
        keys: &[(&str, &Item)],
    ) -> Result<(PolarTable, Vec<InputFile>), InputError> {
        let offset = match cd_offset {
            Some(At { value: v, at: off }) if !(CD_OFFSET_BOUNDS.0..=CD_OFFSET_BOUNDS.1).contains(&v) => {
                return Err(self.err(
                    off,
                    &key.replace(".table", ".cd_offset"),
                    format!(
                        "value {v} out of range: cd_offset must be >= {} and <= {}",
                        CD_OFFSET_BOUNDS.0, CD_OFFSET_BOUNDS.1
                    ),
                ))
            }
            Some(c) => c.value,
            None => 0.0,
        };
        let prefix = key.trim_end_matches(".table");
        let options = self.read_options(prefix, keys, offset)?;
        let mut inputs = Vec::with_capacity(files.len());
        let mut texts = Vec::with_capacity(files.len());
        for file in files {
            let (input, text) = self.read_input(file, key, "polar table")?;
            texts.push((input.path.clone(), text));
            inputs.push(input);
        }
        if let [(path, text)] = texts.as_slice() {
            return Ok((crate::sweep::table::parse_table(path, text, &options)?, inputs));
        }
        let mut all: Option<PolarCurves> = None;
        let mut extended = Vec::new();
        for (path, text) in &texts {
            let c = read_curves(path, text, &options)?;
            if c.sets.iter().flat_map(|s| s.lift.iter().chain(&s.drag)).any(|c| !c.is_full_circle()) {
                extended.push(path.clone());
            }
            if c.sets.len() != 1 || c.sets[0].re.is_none() {
                let line = c.sets.get(1).or(c.sets.first()).map_or(1, |s| s.line);
                return Err(InputError {
                    position: Some((line, 1)),
                    ..InputError::file(
                        path,
                        format!(
                            "(read as {}) a file of a `table` list gives one table at one Reynolds number; this one gives {} table(s){}",
                            c.format,
                            c.sets.len(),
                            if c.sets.len() == 1 { " without a Reynolds number" } else { "" }
                        ),
                    )
                });
            }
            match &mut all {
                None => all = Some(c),
                Some(a) => a.sets.extend(c.sets),
            }
        }
        let all = all.expect("a list of two files or more");
        let mut table = all
            .table(offset)
            .map_err(|m| self.err(files[0].0.at, key, format!("the files of the list as one table: {m}")))?;
        table.extended_files = extended;
        Ok((table, inputs))
    }
}
