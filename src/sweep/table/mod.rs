//! Readers of the polar-table formats of `[airfoil] table = "..."`. Every error is one
//! [`InputError`] naming the table file, the line at fault and the format the file was
//! read as (`FILE:LINE:1: (read as AeroDyn) ...`).
//!
//! Formats (one module each; the module docs give the layouts): CSV, CCBlade /
//! CCBlade.jl text, AeroDyn v15 AirfoilInfo, XFOIL polar files, XFLR5 polar exports
//! (text and CSV), C81. `[airfoil] format` names one; otherwise [`detect`] tells them
//! apart by their content, testing these signatures in order:
//! 1. **XFLR5**: the first non-blank line starts with `xflr5` (or `QFLR5`), the
//!    program's banner;
//! 2. **XFOIL**: a line `Calculated polar for: ...`, or the banner `XFOIL Version ...`,
//!    or a table header `alpha CL CD ...` followed by a dashed rule;
//! 3. **AeroDyn**: a keyword line `NumTabs` or `NumAlf` (`VALUE KEYWORD ! ...`) among
//!    the first `AERODYN_HEAD_LINES` lines;
//! 4. **CSV**: a comma-separated header line naming `alpha_deg` (or `alpha`), `cl` and
//!    `cd` among the first `HEAD_LINES` non-blank lines;
//! 5. **C81**: the first non-blank line ends in the counts ML NL MD ND;
//! 6. **CCBlade**: a name line, up to two lines of one number, then a row of three
//!    numbers or more.
//!
//! With no signature the file is read as CSV when a comma appears in its first
//! `HEAD_LINES` lines after the first one, else as CCBlade text, and its errors say so.
//!
//! Angles are in degrees unless `angle_unit = "rad"` ([`AngleUnit`]; radians are
//! converted on reading, a rounded +-pi taken as +-180 deg). A table read in degrees
//! whose angles all lie within +-`RADIANS_TRAP_DEG` is refused: it is in radians
//! (CCBlade.jl writes radians by default), and read as degrees every design would
//! stall. Angles strictly increasing within each (Reynolds number, Mach number) (XFOIL
//! files excepted: sorted), within -180..180 deg; Mach numbers within 0..10, Reynolds
//! numbers within 0..1e10 (0: none given), |cl| <= 10, and 0 <= cd <= 10 with
//! `cd_offset` added (negative drag is refused).

use crate::error::InputError;
use crate::model::spelling::Spelled;
use crate::model::table::{PolarCurves, PolarTable, ReynoldsCurves};
use reader::{split_lines, Reader};
use std::path::Path;

mod aerodyn;
mod c81;
mod ccblade;
mod csv;
mod reader;
mod xfoil;

/// Non-blank lines at the top of a file where the XFLR5, XFOIL and CSV signatures are
/// looked for (and lines where a comma makes CSV the format of last resort).
pub const HEAD_LINES: usize = 40;
/// Lines at the top of a file where AeroDyn's `NumTabs` or `NumAlf` keyword line is
/// looked for (its header and unsteady-aerodynamics block come before `NumAlf`).
pub const AERODYN_HEAD_LINES: usize = 400;
/// A table read in degrees whose angles all lie within +-this is refused as radians.
pub const RADIANS_TRAP_DEG: f64 = 3.2;

/// A polar-table format (`[airfoil] format`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    /// Comma-separated values with a header line (`sweep::table::csv`).
    Csv,
    /// CCBlade / CCBlade.jl airfoil text.
    CCBlade,
    /// OpenFAST AeroDyn v15 AirfoilInfo.
    AeroDyn,
    /// XFOIL polar file (`PACC`).
    Xfoil,
    /// XFLR5 polar export (text or CSV).
    Xflr5,
    /// C81 table.
    C81,
}

impl TableFormat {
    /// Its name in words (messages, `PolarTable::format`).
    pub fn name(self) -> &'static str {
        match self {
            TableFormat::Csv => "CSV",
            TableFormat::CCBlade => "CCBlade",
            TableFormat::AeroDyn => "AeroDyn",
            TableFormat::Xfoil => "XFOIL",
            TableFormat::Xflr5 => "XFLR5",
            TableFormat::C81 => "C81",
        }
    }
}

/// The unit of a table's angles of attack (`[airfoil] angle_unit`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AngleUnit {
    /// Degrees (the default).
    #[default]
    Deg,
    /// Radians, converted to degrees on reading.
    Rad,
}

impl Spelled for AngleUnit {
    const SPELLINGS: &'static [(&'static str, Self)] = &[("deg", AngleUnit::Deg), ("rad", AngleUnit::Rad)];
}

impl Spelled for TableFormat {
    /// The values of `[airfoil] format`.
    const SPELLINGS: &'static [(&'static str, Self)] = &[
        ("csv", TableFormat::Csv),
        ("ccblade", TableFormat::CCBlade),
        ("aerodyn", TableFormat::AeroDyn),
        ("xfoil", TableFormat::Xfoil),
        ("xflr5", TableFormat::Xflr5),
        ("c81", TableFormat::C81),
    ];
}

/// How a table file is read: the `[airfoil]` keys beside `table`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ReadOptions {
    /// The format (`[airfoil] format`), or `None` to detect it from the text.
    pub format: Option<TableFormat>,
    /// The unit of the file's angles (`[airfoil] angle_unit`).
    pub angle_unit: AngleUnit,
    /// `[airfoil] cd_offset`, added to every drag value.
    pub cd_offset: f64,
}

/// The format whose signature `text` has (see the module docs), or `None`.
pub fn detect(text: &str) -> Option<TableFormat> {
    detect_lines(&split_lines(text.strip_prefix('\u{feff}').unwrap_or(text)))
}

/// [`detect`] on the file's lines.
fn detect_lines(lines: &[&str]) -> Option<TableFormat> {
    let head: Vec<&str> = lines.iter().map(|l| l.trim()).filter(|l| !l.is_empty()).take(HEAD_LINES).collect();
    let lower: Vec<String> = head.iter().map(|l| l.to_ascii_lowercase()).collect();
    if lower.first().is_some_and(|l| l.starts_with("xflr5") || l.starts_with("qflr5")) {
        return Some(TableFormat::Xflr5);
    }
    if lower
        .iter()
        .any(|l| l.starts_with("calculated polar for") || (l.contains("xfoil") && l.contains("version")))
        || xfoil::has_ruled_header(&head)
    {
        return Some(TableFormat::Xfoil);
    }
    let keyword = |l: &&str| aerodyn::is_keyword(l, "NumTabs") || aerodyn::is_keyword(l, "NumAlf");
    if lines.iter().take(AERODYN_HEAD_LINES).any(keyword) {
        return Some(TableFormat::AeroDyn);
    }
    if head.iter().any(|l| csv::is_header(l)) {
        return Some(TableFormat::Csv);
    }
    if lines.iter().find(|l| !l.trim().is_empty()).is_some_and(|l| c81::counts(l).is_some()) {
        return Some(TableFormat::C81);
    }
    ccblade::has_signature(lines).then_some(TableFormat::CCBlade)
}

/// Reads the curves of table text at every Reynolds number (`path` names it in errors).
pub fn read_curves(path: &Path, text: &str, options: &ReadOptions) -> Result<PolarCurves, InputError> {
    let lines = split_lines(text.strip_prefix('\u{feff}').unwrap_or(text));
    if lines.iter().all(|l| l.trim().is_empty()) {
        return Err(InputError {
            file: path.to_path_buf(),
            position: Some((1, 1)),
            key: None,
            message: "the polar table is empty".into(),
        });
    }
    let (format, label) = match options.format {
        Some(f) => (f, format!("{}, as `format = \"{}\"` says", f.name(), f.key())),
        None => match detect_lines(&lines) {
            Some(f) => (f, f.name().to_string()),
            None => {
                // Commas past the first line (a CCBlade name line may hold some).
                let first = lines.iter().position(|l| !l.trim().is_empty()).unwrap_or(0);
                let comma = lines.iter().take(HEAD_LINES).skip(first + 1).any(|l| l.contains(','));
                let f = if comma { TableFormat::Csv } else { TableFormat::CCBlade };
                (f, format!("{}: no format's signature found", f.name()))
            }
        },
    };
    let r = Reader { path, cd_offset: options.cd_offset, unit: options.angle_unit, label };
    let sets = match format {
        TableFormat::Csv => csv::read(&r, &lines)?,
        TableFormat::CCBlade => ccblade::read(&r, &lines)?,
        TableFormat::AeroDyn => aerodyn::read(&r, &lines)?,
        TableFormat::Xfoil | TableFormat::Xflr5 => xfoil::read(&r, &lines)?,
        TableFormat::C81 => c81::read(&r, &lines)?,
    };
    if options.angle_unit == AngleUnit::Deg && all_within(&sets, RADIANS_TRAP_DEG) {
        return Err(r.err(sets[0].line, format!("every angle lies within -{RADIANS_TRAP_DEG}..{RADIANS_TRAP_DEG} deg, as in a table in radians (CCBlade.jl writes radians by default): give `angle_unit = \"rad\"` in [airfoil] (a table in degrees must reach beyond +-{RADIANS_TRAP_DEG} deg)")));
    }
    Ok(PolarCurves { file: path.to_path_buf(), format: format.name(), sets })
}

/// Whether every angle of every curve lies within +-`limit` deg.
fn all_within(sets: &[ReynoldsCurves], limit: f64) -> bool {
    sets.iter()
        .flat_map(|s| s.lift.iter().chain(&s.drag))
        .flat_map(|c| &c.alpha_deg)
        .all(|a| a.abs() <= limit)
}

/// Reads polar-table text into the evaluated table ([`PolarCurves::table`]: one
/// Reynolds number; several are refused at the line where the second one begins).
pub fn parse_table(path: &Path, text: &str, options: &ReadOptions) -> Result<PolarTable, InputError> {
    let curves = read_curves(path, text, options)?;
    curves.table(options.cd_offset).map_err(|m| {
        let line = curves.sets.get(1).or(curves.sets.first()).map_or(1, |s| s.line);
        InputError {
            file: path.to_path_buf(),
            position: Some((line, 1)),
            key: None,
            message: format!("(read as {}) {m}", curves.format),
        }
    })
}

#[cfg(test)]
mod tests;
