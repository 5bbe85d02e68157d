//! CCBlade and CCBlade.jl airfoil files: a name line (free text: commas, `#` and all),
//! a Reynolds number line and a Mach number line (one number each), then rows `alpha cl
//! cd [cm ...]` separated by spaces or tabs. This is what CCBlade.jl's `write_af` writes
//! (angles in radians unless told otherwise, `%.17g` numbers, tabs) and reads with
//! `AlphaAF(file)`. Older CCBlade files have no Reynolds and Mach lines: the rows follow
//! the name line; with a single one-number line it is the Reynolds number.

use super::reader::{Reader, Row, Rows};
use crate::error::InputError;
use crate::model::table::ReynoldsCurves;

/// The number of values of a line whose whitespace-separated tokens are all numbers (0
/// when one is not).
fn numbers(line: &str) -> usize {
    let t: Vec<&str> = line.split_whitespace().collect();
    if t.iter().all(|s| s.parse::<f64>().is_ok()) {
        t.len()
    } else {
        0
    }
}

/// The first non-blank line.
fn first_line(lines: &[&str]) -> Option<usize> {
    lines.iter().position(|l| !l.trim().is_empty())
}

/// Whether the text has the CCBlade layout: after the name line, up to two lines of
/// one number, then a row of three numbers or more.
pub(super) fn has_signature(lines: &[&str]) -> bool {
    let Some(first) = first_line(lines) else { return false };
    let n = |k: usize| lines.get(first + k).map_or(0, |l| numbers(l));
    (1..=3).find(|&k| n(k) != 1).is_some_and(|k| n(k) >= 3)
}

/// Reads a CCBlade table.
pub(super) fn read(r: &Reader, lines: &[&str]) -> Result<Vec<ReynoldsCurves>, InputError> {
    let first = first_line(lines).ok_or_else(|| r.err(1, "the polar table is empty"))?;
    // The Reynolds number and Mach number lines, those that are there.
    let mut k = first + 1;
    let mut singles = Vec::new();
    while singles.len() < 2 {
        let Some(l) = lines.get(k) else { break };
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() != 1 {
            break;
        }
        let what = ["Reynolds number", "Mach number"][singles.len()];
        singles.push((k + 1, r.number(k + 1, t[0], what)?));
        k += 1;
    }
    let re = match singles.first() {
        Some(&(line, v)) => r.re(line, v)?,
        None => None,
    };
    let mach = singles.get(1).map_or(0.0, |s| s.1);
    let mut rows = Rows::default();
    for (j, l) in lines.iter().enumerate().skip(k) {
        let line = j + 1;
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.is_empty() {
            continue;
        }
        if t.len() < 3 {
            return Err(r.err(
                line,
                format!("missing columns: the row has {} values, expected alpha cl cd (after a name line, a Reynolds number line and a Mach number line)", t.len()),
            ));
        }
        let row = Row {
            line,
            re,
            mach,
            alpha: r.alpha(line, t[0])?,
            cl: r.number(line, t[1], "cl")?,
            cd: r.number(line, t[2], "cd")?,
        };
        rows.add(r, row)?;
    }
    rows.into_sets(r, k + 1)
}
