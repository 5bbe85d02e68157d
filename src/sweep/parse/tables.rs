//! `[airfoil] table = "FILE"`: where the file is (beside the sweep file, or the copy a
//! shard folder carries), reading it, and `cd_offset`.

use super::Parser;
use crate::error::InputError;
use crate::model::table::PolarTable;
use crate::sweep::files::{read_limited, sha256_hex, text, MAX_TABLE_BYTES};
use crate::sweep::InputFile;
use std::path::Path;

/// Bounds of `[airfoil] cd_offset`.
pub const CD_OFFSET_BOUNDS: (f64, f64) = (-1.0, 1.0);

impl Parser<'_> {
    /// Reads the polar table `file` (as the sweep file writes it, at offset `at`), with
    /// `cd_offset` (value, offset) added to its drag.
    pub(super) fn polar_table(
        &self,
        file: &str,
        at: usize,
        cd_offset: Option<(f64, usize)>,
    ) -> Result<(PolarTable, InputFile), InputError> {
        let key = "airfoil.table";
        let path = match self.tables {
            Some(copies) => copies.get(file).cloned().ok_or_else(|| {
                self.err(at, key, format!("no copy of the polar table {file} beside this sweep file"))
            })?,
            None => self.path.parent().unwrap_or(Path::new("")).join(file),
        };
        let offset = match cd_offset {
            Some((v, off)) if !(CD_OFFSET_BOUNDS.0..=CD_OFFSET_BOUNDS.1).contains(&v) => {
                return Err(self.err(
                    off,
                    "airfoil.cd_offset",
                    format!(
                        "value {v} out of range: cd_offset must be >= {} and <= {}",
                        CD_OFFSET_BOUNDS.0, CD_OFFSET_BOUNDS.1
                    ),
                ))
            }
            Some((v, _)) => v,
            None => 0.0,
        };
        let bytes = read_limited(&path, MAX_TABLE_BYTES, false).map_err(|why| {
            self.err(at, key, format!("cannot read the polar table {}: {why}", path.display()))
        })?;
        let sha256 = sha256_hex(&bytes);
        let text = text(bytes).ok_or_else(|| InputError::file(&path, "the polar table is not UTF-8 text"))?;
        let table = crate::sweep::table::parse_table(&path, &text, offset)?;
        Ok((table, InputFile { key: key.into(), given: file.into(), path, sha256 }))
    }
}
