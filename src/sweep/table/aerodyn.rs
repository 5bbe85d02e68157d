//! AeroDyn v15 AirfoilInfo files (OpenFAST): lines `VALUE KEYWORD ! description`,
//! comment lines starting with `!`. `NumTabs` tables follow the file's header lines
//! (`InterpOrd`, `NonDimArea`, `NumCoords`, ...: ignored); each table has its `Re` line
//! (the Reynolds number in millions), `UserProp` (or `Ctrl`) and `InclUAdata` lines and
//! the unsteady-aerodynamics coefficients (all ignored), then `NumAlf` and that many rows
//! `alpha cl cd [cm ...]` (comment lines among them are skipped). The columns are those
//! of AeroDyn's defaults (`InCol_Alfa, InCol_Cl, InCol_Cd = 1, 2, 3` of its primary
//! input file). Each table is one set of curves at its Reynolds number (Mach 0: the
//! format has none); two tables at the same Reynolds number (differing by `UserProp`
//! only) are refused.

use super::reader::{Reader, Row, Rows};
use crate::error::InputError;
use crate::model::table::ReynoldsCurves;

/// The value and keyword of a keyword line (`VALUE KEYWORD ...`; a value may be quoted,
/// `"DEFAULT"` or `@"file"`), or `None` for a comment, a blank line or a lone value.
fn keyword_line(line: &str) -> Option<(&str, &str)> {
    let t = line.trim_start();
    if t.starts_with('!') {
        return None;
    }
    let (value, rest) = match t.strip_prefix("@\"").or_else(|| t.strip_prefix('"')) {
        Some(q) => {
            let end = q.find('"')?;
            (&q[..end], &q[end + 1..])
        }
        None => t.split_at(t.find(char::is_whitespace)?),
    };
    Some((value, rest.split_whitespace().next()?))
}

/// Whether `line` is a keyword line of `key` (case-insensitive).
pub(super) fn is_keyword(line: &str, key: &str) -> bool {
    keyword_line(line).is_some_and(|(_, k)| k.eq_ignore_ascii_case(key))
}

/// The next keyword line of `key` from line `*k` on (0-based), before any line of
/// `stop`: (its line, 1-based, and value); `*k` moves past it.
fn find<'t>(lines: &[&'t str], k: &mut usize, key: &str, stop: &str) -> Option<(usize, &'t str)> {
    while *k < lines.len() {
        let l = lines[*k];
        *k += 1;
        if let Some((value, kw)) = keyword_line(l) {
            if kw.eq_ignore_ascii_case(key) {
                return Some((*k, value));
            }
            if kw.eq_ignore_ascii_case(stop) {
                *k -= 1;
                return None;
            }
        }
    }
    None
}

/// A count (`NumTabs`, `NumAlf`): a whole number >= 1 and at most `most`.
fn count(r: &Reader, line: usize, value: &str, key: &str, most: usize) -> Result<usize, InputError> {
    let n: usize =
        value.parse().map_err(|_| r.err(line, format!("{key} `{value}` is not a whole number >= 1")))?;
    if n < 1 || n > most {
        return Err(
            r.err(line, format!("{key} = {n}: must be >= 1, and the file has {most} lines after this one"))
        );
    }
    Ok(n)
}

/// Reads an AeroDyn AirfoilInfo file: one set of curves per table.
pub(super) fn read(r: &Reader, lines: &[&str]) -> Result<Vec<ReynoldsCurves>, InputError> {
    let mut k = 0;
    let (at, v) = find(lines, &mut k, "NumTabs", "NumAlf")
        .ok_or_else(|| r.err(1, "no `NumTabs` line (the number of airfoil tables in the file)"))?;
    let tables = count(r, at, v, "NumTabs", lines.len() - k)?;
    let mut sets: Vec<ReynoldsCurves> = Vec::new();
    for t in 1..=tables {
        let Some((re_at, re_v)) = find(lines, &mut k, "Re", "NumAlf") else {
            return Err(r.err(
                k.min(lines.len()),
                format!("table {t} of NumTabs = {tables} has no `Re` line (the Reynolds number in millions)"),
            ));
        };
        // The Reynolds number in millions.
        let re = r.re(re_at, r.number(re_at, re_v, "Re")? * 1e6)?;
        if let Some(p) = sets.iter().position(|s| s.re == re) {
            return Err(r.err(re_at, format!("table {t} has the Reynolds number of table {} ({re_v} million): tables that differ by UserProp only are not read", p + 1)));
        }
        let Some((na_at, na_v)) = find(lines, &mut k, "NumAlf", "Re") else {
            return Err(r.err(
                re_at,
                format!("table {t} of NumTabs = {tables} has no `NumAlf` line after its `Re` line"),
            ));
        };
        let na = count(r, na_at, na_v, "NumAlf", lines.len() - k)?;
        let mut rows = Rows::default();
        let mut got = 0;
        while got < na {
            let Some(l) = lines.get(k) else {
                return Err(r.err(
                    lines.len(),
                    format!("table {t}: the file ends after {got} of the NumAlf = {na} rows of line {na_at}"),
                ));
            };
            k += 1;
            let tok: Vec<&str> = l.split('!').next().unwrap_or("").split_whitespace().collect();
            if tok.is_empty() {
                continue;
            }
            got += 1;
            if tok.len() < 3 {
                return Err(r.err(
                    k,
                    format!(
                        "row {got} of NumAlf = {na} (line {na_at}) holds {} values; expected alpha cl cd",
                        tok.len()
                    ),
                ));
            }
            let row = Row {
                line: k,
                re,
                mach: 0.0,
                alpha: r.alpha(k, tok[0])?,
                cl: r.number(k, tok[1], "cl")?,
                cd: r.number(k, tok[2], "cd")?,
            };
            rows.add(r, row)?;
        }
        sets.extend(rows.into_sets(r, na_at)?);
    }
    Ok(sets)
}
