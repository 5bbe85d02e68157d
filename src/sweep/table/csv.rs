//! CSV tables, read with the `csv` crate: `#` lines are comments, fields are trimmed and
//! may be quoted. Lines before the header line are a preamble (the XFOIL CSV that
//! airfoiltools.com publishes has a few): a two-field line `Reynolds number,N` (or
//! `Re,N`) gives the Reynolds number and `Mach,M` the Mach number of every row. The
//! header line is the first whose fields name `alpha_deg` (or `alpha`), `cl` and `cd`
//! (case-insensitive; other columns are ignored); optional `re` (or `reynolds`) and
//! `mach` columns give each row's Reynolds and Mach numbers, over the preamble's.

use super::reader::{Reader, Row, Rows};
use crate::error::InputError;
use crate::model::table::ReynoldsCurves;
use crate::sweep::files::csv_records;
use ::csv::StringRecord;

/// Names of the angle column.
const ALPHA: [&str; 2] = ["alpha_deg", "alpha"];
/// Names of the Reynolds-number column and preamble key.
const RE: [&str; 3] = ["re", "reynolds", "reynolds number"];
/// Names of the Mach-number column and preamble key.
const MACH: [&str; 2] = ["mach", "mach number"];

/// A header field as compared: trimmed, unquoted, lower case.
fn name(f: &str) -> String {
    f.trim().trim_matches('"').trim().to_ascii_lowercase()
}

/// Whether `line` is a CSV header line: comma-separated fields naming alpha, cl and cd.
pub(super) fn is_header(line: &str) -> bool {
    let f: Vec<String> = line.split(',').map(name).collect();
    let has = |names: &[&str]| f.iter().any(|c| names.contains(&c.as_str()));
    f.len() >= 3 && has(&ALPHA) && has(&["cl"]) && has(&["cd"])
}

/// The non-empty records of `lines[from..]`, each with its line (1-based).
pub(super) fn records(
    r: &Reader,
    lines: &[&str],
    from: usize,
) -> Result<Vec<(usize, StringRecord)>, InputError> {
    let recs = csv_records(&lines[from..].join("\n")).map_err(|(line, m)| r.err(from + line, m))?;
    Ok(recs.into_iter().map(|(line, rec)| (from + line, rec)).collect())
}

/// Reads a CSV table.
pub(super) fn read(r: &Reader, lines: &[&str]) -> Result<Vec<ReynoldsCurves>, InputError> {
    let recs = records(r, lines, 0)?;
    let h = recs
        .iter()
        .position(|(_, rec)| rec.iter().any(|f| name(f).starts_with("alpha")))
        .ok_or_else(|| r.err(1, "missing columns: no header line naming alpha_deg, cl and cd"))?;
    let (mut re, mut mach) = (None, 0.0);
    for (line, rec) in &recs[..h] {
        if rec.len() == 2 {
            let key = name(&rec[0]);
            if RE.contains(&key.as_str()) {
                re = r.re(*line, r.number(*line, &rec[1], "Reynolds number")?)?;
            } else if MACH.contains(&key.as_str()) {
                mach = r.number(*line, &rec[1], "Mach number")?;
            }
        }
    }
    table(r, &recs[h..], re, mach)
}

/// The rows under the header record `recs[0]`, at Reynolds number `re` and Mach number
/// `mach` unless their columns say otherwise.
pub(super) fn table(
    r: &Reader,
    recs: &[(usize, StringRecord)],
    re: Option<f64>,
    mach: f64,
) -> Result<Vec<ReynoldsCurves>, InputError> {
    let (hl, header) = (recs[0].0, &recs[0].1);
    let cols: Vec<String> = header.iter().map(name).collect();
    let find = |names: &[&str]| cols.iter().position(|c| names.contains(&c.as_str()));
    let alpha = find(&ALPHA).ok_or_else(|| r.err(hl, "missing column `alpha_deg`"))?;
    let cl = find(&["cl"]).ok_or_else(|| r.err(hl, "missing column `cl`"))?;
    let cd = find(&["cd"]).ok_or_else(|| r.err(hl, "missing column `cd`"))?;
    let (re_col, mach_col) = (find(&RE), find(&MACH));
    let need =
        1 + [Some(alpha), Some(cl), Some(cd), re_col, mach_col].into_iter().flatten().max().unwrap_or(0);
    let mut rows = Rows::default();
    for (line, f) in &recs[1..] {
        let line = *line;
        if f.len() < need {
            return Err(
                r.err(line, format!("the row has {} fields; the header names {need} or more", f.len()))
            );
        }
        let re = match re_col {
            Some(i) => r.re(line, r.number(line, &f[i], "re")?)?,
            None => re,
        };
        let mach = match mach_col {
            Some(i) => r.number(line, &f[i], "mach")?,
            None => mach,
        };
        let row = Row {
            line,
            re,
            mach,
            alpha: r.alpha(line, &f[alpha])?,
            cl: r.number(line, &f[cl], "cl")?,
            cd: r.number(line, &f[cd], "cd")?,
        };
        rows.add(r, row)?;
    }
    rows.into_sets(r, hl)
}
