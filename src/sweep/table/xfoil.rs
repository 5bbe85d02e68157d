//! XFOIL polar files (`PACC`) and XFLR5 polar exports, which share a layout: a header
//! block (the program's banner, `Calculated polar for: NAME`, the polar type `1 1
//! Reynolds number fixed  Mach number fixed`, `xtrf = ...`, `Mach = M  Re = R e 6  Ncrit
//! = N`), then the table header `alpha CL CD CDp CM Top_Xtr Bot_Xtr ...` and, in text
//! files, a dashed rule, then the rows (columns found by their names; XFLR5's CSV export
//! writes the header and rows comma-separated). The Reynolds number is the header's `R e
//! 6` (`R x 10^6`) for a fixed-Re polar, none for the polars whose Re varies with CL
//! (types 2 and 3, whose header gives Re sqrt(CL) or Re CL); the Mach number is the
//! header's. XFOIL writes the points in the order it computed them: the rows of a text
//! table are sorted by alpha, and a repeated angle keeps its first row (XFLR5's CSV
//! export, sorted by XFLR5, is read as CSV rows: alpha must increase).

use super::csv;
use super::reader::{Reader, Row, Rows};
use crate::error::InputError;
use crate::model::table::ReynoldsCurves;

/// The lower-case column names of a table header line (`alpha CL CD ...`, spaces or
/// commas), or `None` when `line` is not one.
fn header(line: &str) -> Option<Vec<String>> {
    let cols: Vec<String> = if line.contains(',') {
        line.split(',').map(|f| f.trim().to_ascii_lowercase()).collect()
    } else {
        line.split_whitespace().map(str::to_ascii_lowercase).collect()
    };
    let has = |n: &str| cols.iter().any(|c| c == n);
    (cols.first().is_some_and(|c| c == "alpha") && has("cl") && has("cd")).then_some(cols)
}

/// Whether `line` is a dashed rule (`------ -------- ...`).
fn is_rule(line: &str) -> bool {
    let t = line.trim();
    t.starts_with("---") && t.chars().all(|c| c == '-' || c.is_whitespace())
}

/// Whether some line is a table header `alpha CL CD ...` followed by a dashed rule.
pub(super) fn has_ruled_header(lines: &[&str]) -> bool {
    lines.windows(2).any(|w| header(w[0]).is_some() && is_rule(w[1]))
}

/// The number after `key =` in `line` (case-insensitive), spaces within it removed
/// (`1.000 e 6` is 1e6): `None` when `line` has no `key =`, `Some(None)` when what
/// follows is not a number.
fn value_after(line: &str, key: &str) -> Option<Option<f64>> {
    let low = line.to_ascii_lowercase();
    let mut from = 0;
    let at = loop {
        let i = from + low[from..].find(key)?;
        let word_start = i == 0 || !low.as_bytes()[i - 1].is_ascii_alphanumeric();
        let rest = low[i + key.len()..].trim_start();
        if word_start && rest.starts_with('=') {
            break low.len() - rest.len() + 1;
        }
        from = i + key.len();
    };
    let text: String = line[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || c.is_whitespace() || matches!(c, '.' | '+' | '-' | 'e' | 'E'))
        .filter(|c| !c.is_whitespace())
        .collect();
    Some(text.parse().ok())
}

/// Reads an XFOIL or XFLR5 polar.
pub(super) fn read(r: &Reader, lines: &[&str]) -> Result<Vec<ReynoldsCurves>, InputError> {
    let h = lines
        .iter()
        .position(|l| header(l).is_some())
        .ok_or_else(|| r.err(1, "no table header line `alpha CL CD ...`"))?;
    let (mut re, mut mach, mut re_fixed) = (None, 0.0, true);
    for (k, l) in lines[..h].iter().enumerate() {
        let line = k + 1;
        re_fixed &= !l.to_ascii_lowercase().contains("reynolds number ~");
        if let Some(m) = value_after(l, "mach") {
            mach = m.ok_or_else(|| r.err(line, "cannot read the Mach number after `Mach =`"))?;
        }
        if let Some(v) = value_after(l, "re") {
            let v = v.ok_or_else(|| r.err(line, "cannot read the Reynolds number after `Re =`"))?;
            re = r.re(line, v)?;
        }
    }
    let re = re.filter(|_| re_fixed);
    let cols = header(lines[h]).expect("a header line");
    if cols.iter().any(|c| c == "re") {
        return Err(r.err(h + 1, "a column of Reynolds numbers: this is a polar at a fixed angle (XFLR5 type 4), not one over alpha"));
    }
    if lines[h].contains(',') {
        return csv::table(r, &csv::records(r, lines, h)?, re, mach);
    }
    let find = |n: &str| cols.iter().position(|c| c == n).expect("a header names alpha, cl and cd");
    let (ia, il, id) = (find("alpha"), find("cl"), find("cd"));
    let need = 1 + ia.max(il).max(id);
    let mut points = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(h + 1) {
        let line = k + 1;
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.is_empty() || is_rule(l) {
            continue;
        }
        if t.len() < need {
            return Err(r.err(
                line,
                format!(
                    "the row has {} values; the header names alpha, CL and CD in the first {need}",
                    t.len()
                ),
            ));
        }
        points.push(Row {
            line,
            re,
            mach,
            alpha: r.alpha(line, t[ia])?,
            cl: r.number(line, t[il], "CL")?,
            cd: r.number(line, t[id], "CD")?,
        });
    }
    // In the order of the angles; a repeated angle keeps its first row.
    points.sort_by(|a, b| a.alpha.total_cmp(&b.alpha));
    points.dedup_by(|b, a| a.alpha == b.alpha);
    let mut rows = Rows::default();
    for p in points {
        rows.add(r, p)?;
    }
    rows.into_sets(r, h + 1)
}
