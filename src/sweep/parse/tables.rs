//! `[airfoil] table = "FILE"`: where the file is (beside the sweep file, or the copy a
//! shard folder carries), reading it, and the keys of its reader: `cd_offset`, `format`
//! and `angle_unit`, and the drag scaling of a single-Re table, `re_scaling`.

use super::raw::{At, RawSweep};
use super::{Item, Parser};
use crate::error::InputError;
use crate::model::params::{Param, ParamValues};
use crate::model::table::{PolarTable, ReScaling, TABLE_RE_MAX};
use crate::sweep::files::{read_limited, sha256_hex, text, MAX_TABLE_BYTES};
use crate::sweep::table::{AngleUnit, ReadOptions, TableFormat};
use crate::sweep::InputFile;
use std::path::Path;
use std::sync::Arc;

/// Bounds of `[airfoil] cd_offset`.
pub const CD_OFFSET_BOUNDS: (f64, f64) = (-1.0, 1.0);
/// Bounds of `re_scaling`'s `exponent`.
pub const RE_EXPONENT_BOUNDS: (f64, f64) = (0.0, 1.0);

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

    /// The reader's options: `format` and `angle_unit` from `keys` (key, value), with
    /// `cd_offset`.
    fn read_options(&self, keys: &[(&str, &Item)], cd_offset: f64) -> Result<ReadOptions, InputError> {
        let mut options = ReadOptions { cd_offset, ..ReadOptions::default() };
        for &(k, item) in keys {
            let key = format!("airfoil.{k}");
            if k == "format" {
                options.format = Some(self.spelled::<TableFormat>(item, &key, k)?);
            } else {
                options.angle_unit = self.spelled::<AngleUnit>(item, &key, k)?;
            }
        }
        Ok(options)
    }

    /// Reads the tables the sweep names, once it is valid: the polar table (its nominal
    /// lift slope, zero-lift angle and stall lifts stand in for the parametric polar's in
    /// `base`: the closed-form starting guesses of the solvers use them). Returns the
    /// table and the files read.
    pub(super) fn load_tables(
        &self,
        raw: &RawSweep,
        base: &mut ParamValues,
    ) -> Result<(Option<Arc<PolarTable>>, Vec<InputFile>), InputError> {
        let Some(file) = &raw.table else { return Ok((None, Vec::new())) };
        let (mut t, mut input) = self.polar_table(&file.value, file.at, raw.cd_offset, &raw.table_keys)?;
        input.span = file.at..raw.table_end;
        if let Some(s) = &raw.re_scaling {
            if t.re.len() > 1 {
                return Err(self.err(
                    s.at,
                    "airfoil.re_scaling",
                    format!(
                        "applies to a table of one Reynolds number; {} holds {} and is interpolated in Re (remove re_scaling)",
                        file.value,
                        t.re.len()
                    ),
                ));
            }
            t.re_scaling = Some(s.value);
        }
        base[Param::LiftSlope.index()] = t.nominal.lift_slope;
        base[Param::Alpha0Deg.index()] = t.nominal.alpha0.to_degrees();
        base[Param::ClMax.index()] = t.nominal.cl_max;
        base[Param::ClMin.index()] = t.nominal.cl_min;
        Ok((Some(Arc::new(t)), vec![input]))
    }

    /// Reads the polar table `file` (as the sweep file writes it, at offset `at`), with
    /// `cd_offset` (value, offset) added to its drag and the reader's keys `keys`.
    fn polar_table(
        &self,
        file: &str,
        at: usize,
        cd_offset: Option<At<f64>>,
        keys: &[(&str, &Item)],
    ) -> Result<(PolarTable, InputFile), InputError> {
        let key = "airfoil.table";
        let path = match self.tables {
            Some(copies) => copies.get(file).cloned().ok_or_else(|| {
                self.err(at, key, format!("no copy of the polar table {file} beside this sweep file"))
            })?,
            None => self.path.parent().unwrap_or(Path::new("")).join(file),
        };
        let offset = match cd_offset {
            Some(At { value: v, at: off }) if !(CD_OFFSET_BOUNDS.0..=CD_OFFSET_BOUNDS.1).contains(&v) => {
                return Err(self.err(
                    off,
                    "airfoil.cd_offset",
                    format!(
                        "value {v} out of range: cd_offset must be >= {} and <= {}",
                        CD_OFFSET_BOUNDS.0, CD_OFFSET_BOUNDS.1
                    ),
                ))
            }
            Some(c) => c.value,
            None => 0.0,
        };
        let options = self.read_options(keys, offset)?;
        let bytes = read_limited(&path, MAX_TABLE_BYTES, false).map_err(|why| {
            self.err(at, key, format!("cannot read the polar table {}: {why}", path.display()))
        })?;
        let sha256 = sha256_hex(&bytes);
        let text = text(bytes).ok_or_else(|| InputError::file(&path, "the polar table is not UTF-8 text"))?;
        let table = crate::sweep::table::parse_table(&path, &text, &options)?;
        Ok((table, InputFile { key: key.into(), given: file.into(), path, sha256, span: at..at }))
    }
}
