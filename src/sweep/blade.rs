//! The reader of `[blade] table = "blade.csv"`: CSV (`sweep::files::csv_records`), a BOM
//! and `#` comment lines allowed, fields trimmed. The first non-comment line is the
//! header, naming (case-insensitive, in any order, other columns ignored):
//! `r_R` (or `r/R`) the radius over the rotor radius, `c_R` (or `c/R`) the chord over
//! the rotor radius, `twist_deg` the section's twist [deg], and optionally `airfoil`,
//! the name of an `[airfoil.NAME]` table. Rows at strictly increasing r/R within 0..1,
//! at least two and at most `MAX_BLADE_ROWS`; 0 < c/R <= 1; |twist| <= 90 deg.

use crate::error::InputError;
use crate::model::blade::{BladeTable, MAX_BLADE_ROWS};
use crate::sweep::files::csv_records;
use std::path::Path;

/// Names of the radius column.
const R: [&str; 3] = ["r_r", "r/r", "r_over_r"];
/// Names of the chord column.
const CHORD: [&str; 3] = ["c_r", "c/r", "chord_over_r"];
/// Names of the twist column.
const TWIST: [&str; 2] = ["twist_deg", "twist"];
/// Name of the airfoil column.
const AIRFOIL: &str = "airfoil";

/// An error of file `path` at `line`.
fn at_line(path: &Path, line: usize, msg: String) -> InputError {
    InputError { position: Some((line, 1)), ..InputError::file(path, msg) }
}

/// Reads the blade table `text` of file `path`. `foils` are the names of the sweep's
/// `[airfoil.NAME]` tables, in order: the airfoil column must name only these, and is
/// required when there are any (and refused when there are none).
pub fn parse_blade(path: &Path, text: &str, foils: &[String]) -> Result<BladeTable, InputError> {
    let err = |line: usize, msg: String| at_line(path, line, msg);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let records = csv_records(text).map_err(|(line, m)| err(line, m))?;
    let Some((head_line, head)) = records.first() else {
        return Err(InputError::file(
            path,
            "the blade table is empty: give a header line r_R, c_R, twist_deg[, airfoil] and its rows",
        ));
    };
    let names: Vec<String> = head.iter().map(|f| f.trim_matches('"').trim().to_ascii_lowercase()).collect();
    let column = |wanted: &[&str]| names.iter().position(|n| wanted.contains(&n.as_str()));
    let (Some(ir), Some(ic), Some(it)) = (column(&R), column(&CHORD), column(&TWIST)) else {
        return Err(err(
            *head_line,
            "the header line must name r_R, c_R and twist_deg (and airfoil, with [airfoil.NAME] tables)"
                .into(),
        ));
    };
    let ia = column(&[AIRFOIL]);
    match (ia, foils.is_empty()) {
        (None, false) => {
            return Err(err(
                *head_line,
                format!(
                    "no airfoil column, but the sweep names airfoils {}: add an airfoil column naming them",
                    foils.join(", ")
                ),
            ))
        }
        (Some(_), true) => {
            return Err(err(
                *head_line,
                "an airfoil column needs an [airfoil.NAME] table for each name it gives".into(),
            ))
        }
        _ => {}
    }
    let rows = &records[1..];
    if rows.len() < 2 || rows.len() > MAX_BLADE_ROWS {
        return Err(err(
            *head_line,
            format!(
                "the blade table holds {} rows; give at least 2 and at most {MAX_BLADE_ROWS}",
                rows.len()
            ),
        ));
    }
    let mut b = BladeTable {
        file: path.to_path_buf(),
        r: Vec::new(),
        chord: Vec::new(),
        twist: Vec::new(),
        foil: Vec::new(),
        foil_names: foils.to_vec(),
    };
    for (line, rec) in rows {
        let field = |i: usize, what: &str| -> Result<f64, InputError> {
            let f = rec.get(i).unwrap_or("");
            f.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(*line, format!("{what} `{f}` is not a number")))
        };
        let (r, c, t) = (field(ir, "r_R")?, field(ic, "c_R")?, field(it, "twist_deg")?);
        if !(0.0..=1.0).contains(&r) || b.r.last().is_some_and(|&p| r <= p) {
            return Err(err(*line, format!("r_R {r}: the radii must increase strictly within 0..1")));
        }
        if !(c > 0.0 && c <= 1.0) {
            return Err(err(
                *line,
                format!("c_R {c} out of range: the chord over the radius must be > 0 and <= 1"),
            ));
        }
        if t.abs() > 90.0 {
            return Err(err(*line, format!("twist_deg {t} out of range: at most 90 deg either way")));
        }
        let foil = match ia {
            None => 0,
            Some(i) => {
                let name = rec.get(i).unwrap_or("");
                foils.iter().position(|f| f == name).ok_or_else(|| {
                    err(
                        *line,
                        format!(
                            "airfoil `{name}` has no [airfoil.{name}] table; the sweep gives {}",
                            foils.join(", ")
                        ),
                    )
                })? as u32
            }
        };
        b.r.push(r);
        b.chord.push(c);
        b.twist.push(t.to_radians());
        b.foil.push(foil);
    }
    if let Some(unused) = foils.iter().enumerate().find(|(i, _)| !b.foil.contains(&(*i as u32))) {
        return Err(InputError::file(
            path,
            format!(
                "no row names airfoil `{}` of [airfoil.{}]: name it or remove its table",
                unused.1, unused.1
            ),
        ));
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, foils: &[&str]) -> Result<BladeTable, InputError> {
        let foils: Vec<String> = foils.iter().map(|s| s.to_string()).collect();
        parse_blade(Path::new("b.csv"), text, &foils)
    }

    #[test]
    fn a_table_with_bom_comments_and_airfoils_is_read() {
        let b = read(
            "\u{feff}# a blade\nR/R, c/R, twist_deg, airfoil\n0.2, 0.1, 10, root\n# mid\n1.0, 0.05, 2, tip\n",
            &["root", "tip"],
        )
        .unwrap();
        assert_eq!(b.r, vec![0.2, 1.0]);
        assert_eq!(b.chord, vec![0.1, 0.05]);
        assert!((b.twist[0] - 10f64.to_radians()).abs() < 1e-15);
        assert_eq!(b.foil, vec![0, 1]);
    }

    #[test]
    fn bad_tables_name_their_line() {
        let e = read("r_R,c_R,twist_deg\n0.5,0.1,0\n0.4,0.1,0\n", &[]).unwrap_err().to_string();
        assert!(e.starts_with("b.csv:3:1:") && e.contains("increase strictly"), "{e}");
        let e = read("r_R,c_R,twist_deg,airfoil\n0.2,0.1,0,a\n1,0.1,0,b\n", &["a"]).unwrap_err().to_string();
        assert!(e.contains("b.csv:3:1:") && e.contains("[airfoil.b]"), "{e}");
        let e = read("r_R,c_R,twist_deg\n0.2,0.1,0\n1,0.1,0\n", &["a"]).unwrap_err().to_string();
        assert!(e.contains("no airfoil column"), "{e}");
        let e = read("r_R,chord,twist_deg\n0.2,0.1,0\n1,0.1,0\n", &[]).unwrap_err().to_string();
        assert!(e.contains("b.csv:1:1:") && e.contains("c_R"), "{e}");
        let e = read("r_R,c_R,twist_deg\n0.2,0,0\n1,0.1,0\n", &[]).unwrap_err().to_string();
        assert!(e.contains("b.csv:2:1:") && e.contains("c_R 0"), "{e}");
        let e =
            read("r_R,c_R,twist_deg,airfoil\n0.2,0.1,0,a\n1,0.1,0,a\n", &["a", "b"]).unwrap_err().to_string();
        assert!(e.contains("`b`"), "{e}");
    }
}
