//! C81 tables (the first line ends in at least four whole numbers ML NL MD ND, in the
//! classic layout columns 31.. as 2-character fields): a CL block (a line of ML Mach
//! numbers, then NL rows `alpha cl(M1) .. cl(ML)`), then a CD block (MD, ND); a moment
//! block after them is ignored. Fields are 7 characters wide (continuation lines after
//! 9 values, as in the classic format) or separated by whitespace. Header counts beyond
//! the file's length are refused before anything is allocated for them.

use super::reader::Reader;
use crate::error::InputError;
use crate::model::table::{Curve, ReynoldsCurves, MAX_TABLE_MACHS};

/// ML NL MD ND of a C81 header line, or `None` when the line is not one.
pub(super) fn counts(line: &str) -> Option<[usize; 4]> {
    // Classic layout: the name in columns 1-30, then 2-character counts.
    if line.len() >= 38 && line.is_char_boundary(30) {
        let rest = line[30..].trim_end().as_bytes();
        let v: Option<Vec<usize>> =
            rest.chunks(2).map(|c| std::str::from_utf8(c).ok()?.trim().parse().ok()).collect();
        if let Some(v) = v.filter(|v| v.len() >= 4) {
            return Some([v[0], v[1], v[2], v[3]]);
        }
    }
    let t: Vec<&str> = line.split_whitespace().collect();
    let ints = t.iter().rev().take_while(|s| s.parse::<usize>().is_ok()).count();
    let take = if ints >= 6 {
        6
    } else if ints >= 4 {
        4
    } else {
        return None;
    };
    let v: Vec<usize> = t[t.len() - take..].iter().map(|s| s.parse().unwrap_or(0)).collect();
    Some([v[0], v[1], v[2], v[3]])
}

/// The numbers of a C81 line: whitespace-separated, else 7-character fields (which may
/// run together, e.g. `-0.0123-0.0456`).
fn numbers(r: &Reader, line: usize, text: &str) -> Result<Vec<f64>, InputError> {
    let ws: Vec<&str> = text.split_whitespace().collect();
    if ws.iter().all(|s| s.parse::<f64>().is_ok()) {
        return ws.iter().map(|s| r.number(line, s, "value")).collect();
    }
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    for c in chars.chunks(7) {
        let s: String = c.iter().collect();
        if !s.trim().is_empty() {
            out.push(r.number(line, &s, "value")?);
        }
    }
    Ok(out)
}

/// The lines of a C81 file from `k` on, read block by block.
struct Blocks<'a, 'r> {
    r: &'a Reader<'r>,
    lines: &'a [&'a str],
    /// The header line (0-based).
    first: usize,
    /// The next line to read (0-based).
    k: usize,
}

impl Blocks<'_, '_> {
    /// `want` values from one line and its continuation lines (after a full line of
    /// `full` values): (its line, the values).
    fn values(
        &mut self,
        coef: &str,
        want: usize,
        full: usize,
        what: &str,
    ) -> Result<(usize, Vec<f64>), InputError> {
        let (r, lines) = (self.r, self.lines);
        while self.k < lines.len() && lines[self.k].trim().is_empty() {
            self.k += 1;
        }
        let start = self.k + 1;
        if self.k >= lines.len() {
            return Err(r.err(start, format!("C81 {coef} block: the file ends before {what}")));
        }
        let mut v = numbers(r, start, lines[self.k])?;
        self.k += 1;
        let mut last = v.len();
        while v.len() < want && last == full && self.k < lines.len() {
            let more = numbers(r, self.k + 1, lines[self.k])?;
            last = more.len();
            v.extend(more);
            self.k += 1;
        }
        Ok((start, v))
    }

    /// One block (`CL` or `CD`) of `nm` Mach numbers and `na` angles: (the line of its
    /// first alpha row, its curves).
    fn block(&mut self, coef: &str, nm: usize, na: usize) -> Result<(usize, Vec<Curve>), InputError> {
        let (r, first) = (self.r, self.first);
        if nm < 1 || na < 2 {
            return Err(r.err(first + 1, format!("C81 header: the {coef} block needs at least one Mach number and two angles, found {nm} and {na}")));
        }
        // Each alpha row takes a line at least: counts beyond the file are refused
        // before anything is allocated for them.
        let left = self.lines.len().saturating_sub(self.k);
        if nm > MAX_TABLE_MACHS || na > left {
            return Err(r.err(first + 1, format!("C81 header: the {coef} block says {nm} Mach numbers and {na} angles; the file has {left} lines after line {} (and at most {MAX_TABLE_MACHS} Mach numbers)", self.k)));
        }
        let (line, machs) = self.values(coef, nm, 9, &format!("its line of {nm} Mach numbers"))?;
        if machs.len() != nm {
            let n = machs.len();
            return Err(r.err(
                line,
                format!("C81 {coef} block: the Mach line holds {n} numbers, the header says {nm}"),
            ));
        }
        for &m in &machs {
            r.check_values(line, Some(m), &[], &[])?;
        }
        if let Some(w) = machs.windows(2).find(|w| w[1] <= w[0]) {
            return Err(r.err(
                line,
                format!("C81 {coef} block: Mach numbers must increase ({} after {})", w[1], w[0]),
            ));
        }
        let mut alpha = Vec::with_capacity(na);
        let mut cols = vec![Vec::with_capacity(na); nm];
        let (mut prev, mut first_row) = (None, 0);
        for row in 0..na {
            let (line, v) = self.values(coef, nm + 1, 10, &format!("alpha row {} of {na}", row + 1))?;
            if v.len() != nm + 1 {
                return Err(r.err(line, format!("C81 {coef} block: alpha row {} holds {} values, expected alpha and {nm} (header counts)", row + 1, v.len())));
            }
            let a = r.degrees(v[0]);
            r.check_alpha(line, a, prev)?;
            let (cl, cd): (&[f64], &[f64]) = if coef == "CL" { (&v[1..], &[]) } else { (&[], &v[1..]) };
            r.check_values(line, None, cl, cd)?;
            if row == 0 {
                first_row = line;
            }
            prev = Some((a, line));
            alpha.push(a);
            for (c, &x) in cols.iter_mut().zip(&v[1..]) {
                c.push(x);
            }
        }
        let curves = machs
            .iter()
            .zip(cols)
            .map(|(&mach, values)| Curve { mach, alpha_deg: alpha.clone(), values })
            .collect();
        Ok((first_row, curves))
    }
}

/// Reads a C81 table: one set of curves (C81 gives no Reynolds number).
pub(super) fn read(r: &Reader, lines: &[&str]) -> Result<Vec<ReynoldsCurves>, InputError> {
    let first = lines
        .iter()
        .position(|l| !l.trim().is_empty())
        .ok_or_else(|| r.err(1, "the polar table is empty"))?;
    let c = counts(lines[first]).ok_or_else(|| {
        r.err(first + 1, "the first line is not a C81 header (a name, then the counts ML NL MD ND)")
    })?;
    let mut b = Blocks { r, lines, first, k: first + 1 };
    let (line, lift) = b.block("CL", c[0], c[1])?;
    let (_, drag) = b.block("CD", c[2], c[3])?;
    Ok(vec![ReynoldsCurves { re: None, line, lift, drag }])
}
