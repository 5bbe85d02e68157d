//! Readers of the polar-table formats of `[airfoil] table = "..."`. Every error is one
//! [`InputError`] naming the table file and the line at fault.
//!
//! Formats, told apart by their text:
//! - **CSV** (some line among the first 20 holds a comma): optional lines before a header
//!   line whose first field starts with `alpha`; columns `alpha_deg` (or `alpha`), `cl`,
//!   `cd`, optional `mach` (case-insensitive; other columns ignored). Rows for several
//!   Mach numbers give a Mach x alpha table. XFOIL's CSV as airfoiltools publishes it
//!   (`Alpha,Cl,Cd,Cdp,Cm,Top_Xtr,Bot_Xtr` after a few header lines) reads as it is.
//! - **C81** (the first line ends in at least four whole numbers ML NL MD ND, in the
//!   classic layout columns 31.. as 2-character fields): a CL block (a line of ML Mach
//!   numbers, then NL rows `alpha cl(M1) .. cl(ML)`), then a CD block (MD, ND); a moment
//!   block after them is ignored. Fields are 7 characters wide (continuation lines after
//!   9 values, as in the classic format) or separated by whitespace.
//! - **Text** (anything else), the format of CCBlade's airfoil files: a name line, a
//!   Reynolds number line, a Mach number line, then rows `alpha_deg cl cd [cm ...]`.
//!
//! Angles are in degrees, strictly increasing within each Mach number, within -180..180;
//! Mach numbers within 0..10, |cl| <= 10, and 0 <= cd <= 10 with `cd_offset` added
//! (negative drag is refused). Header counts (C81) beyond the file's length are refused
//! before anything is allocated for them.

use crate::error::InputError;
use crate::model::table::{Curve, PolarTable, MAX_TABLE_MACHS, TABLE_CD_MAX, TABLE_CL_MAX, TABLE_MACH_MAX};
use std::path::Path;

struct Reader<'a> {
    path: &'a Path,
    /// `[airfoil] cd_offset`, added to every drag value.
    cd_offset: f64,
}

impl Reader<'_> {
    fn err(&self, line: usize, msg: impl Into<String>) -> InputError {
        InputError {
            file: self.path.to_path_buf(),
            position: Some((line, 1)),
            key: None,
            message: msg.into(),
        }
    }

    fn number(&self, line: usize, field: &str, what: &str) -> Result<f64, InputError> {
        let f = field.trim().trim_matches('"');
        let v: f64 = f.parse().map_err(|_| self.err(line, format!("{what} `{f}` is not a number")))?;
        if !v.is_finite() {
            return Err(self.err(line, format!("{what} `{f}` is not a finite number")));
        }
        Ok(v)
    }

    /// The bounds of a row's Mach number, lift and drag (drag with `cd_offset` added).
    fn check_values(&self, line: usize, mach: Option<f64>, cl: &[f64], cd: &[f64]) -> Result<(), InputError> {
        if let Some(m) = mach.filter(|m| !(0.0..=TABLE_MACH_MAX).contains(m)) {
            return Err(self.err(line, format!("Mach number {m} is outside 0..{TABLE_MACH_MAX}")));
        }
        if let Some(c) = cl.iter().find(|c| c.abs() > TABLE_CL_MAX) {
            return Err(self.err(line, format!("cl {c} is outside -{TABLE_CL_MAX}..{TABLE_CL_MAX}")));
        }
        for &c in cd {
            let with = c + self.cd_offset;
            if with < 0.0 {
                let offset = if self.cd_offset != 0.0 {
                    format!(" with cd_offset = {} ({with})", self.cd_offset)
                } else {
                    String::new()
                };
                return Err(self.err(line, format!("cd {c} is negative{offset}: drag must be >= 0")));
            }
            if with > TABLE_CD_MAX {
                return Err(self.err(line, format!("cd {with} is above {TABLE_CD_MAX}")));
            }
        }
        Ok(())
    }

    fn check_alpha(&self, line: usize, a: f64, prev: Option<(f64, usize)>) -> Result<(), InputError> {
        if !(-180.0..=180.0).contains(&a) {
            return Err(self.err(line, format!("alpha {a} deg is outside -180..180")));
        }
        if let Some((p, at)) = prev {
            if a <= p {
                return Err(self.err(line, format!("alpha must increase: {a} deg after {p} deg (line {at})")));
            }
        }
        Ok(())
    }
}

/// Parses polar-table text (`path` names it in errors).
pub fn parse_table(path: &Path, text: &str, cd_offset: f64) -> Result<PolarTable, InputError> {
    let r = Reader { path, cd_offset };
    let lines: Vec<&str> = text.lines().collect();
    let first = lines
        .iter()
        .position(|l| !l.trim().is_empty())
        .ok_or_else(|| r.err(1, "the polar table is empty"))?;
    let (format, lift, drag) = if lines.iter().take(20).any(|l| l.contains(',')) {
        let (l, d) = csv(&r, &lines)?;
        ("CSV", l, d)
    } else if let Some(counts) = c81_counts(lines[first]) {
        let (l, d) = c81(&r, &lines, first, counts)?;
        ("C81", l, d)
    } else {
        let (l, d) = text_format(&r, &lines, first)?;
        ("text", l, d)
    };
    PolarTable::build(path.to_path_buf(), format, lift, drag, cd_offset)
        .map_err(|m| InputError::file(path, m))
}

/// Rows grouped by Mach number, in order of first appearance: (mach, first line, rows
/// of (line, alpha, cl, cd)).
type Groups = Vec<(f64, usize, Vec<(usize, f64, f64, f64)>)>;

fn curves(r: &Reader, groups: Groups, header_line: usize) -> Result<(Vec<Curve>, Vec<Curve>), InputError> {
    if groups.is_empty() {
        return Err(r.err(header_line, "fewer than two rows: the table needs at least two angles"));
    }
    let (mut lift, mut drag) = (Vec::new(), Vec::new());
    for (mach, line, rows) in groups {
        if rows.len() < 2 {
            return Err(r.err(
                line,
                format!("fewer than two rows at Mach {mach}: the table needs at least two angles"),
            ));
        }
        let alpha_deg: Vec<f64> = rows.iter().map(|x| x.1).collect();
        lift.push(Curve { mach, alpha_deg: alpha_deg.clone(), values: rows.iter().map(|x| x.2).collect() });
        drag.push(Curve { mach, alpha_deg, values: rows.iter().map(|x| x.3).collect() });
    }
    Ok((lift, drag))
}

fn add_row(
    r: &Reader,
    groups: &mut Groups,
    line: usize,
    mach: f64,
    a: f64,
    cl: f64,
    cd: f64,
) -> Result<(), InputError> {
    let k = match groups.iter().position(|g| g.0 == mach) {
        Some(k) => k,
        None => {
            groups.push((mach, line, Vec::new()));
            groups.len() - 1
        }
    };
    let prev = groups[k].2.last().map(|x| (x.1, x.0));
    r.check_alpha(line, a, prev)?;
    r.check_values(line, Some(mach), &[cl], &[cd])?;
    groups[k].2.push((line, a, cl, cd));
    Ok(())
}

fn csv(r: &Reader, lines: &[&str]) -> Result<(Vec<Curve>, Vec<Curve>), InputError> {
    let name = |f: &str| f.trim().trim_matches('"').to_ascii_lowercase();
    let header = lines
        .iter()
        .position(|l| l.split(',').any(|f| name(f).starts_with("alpha")))
        .ok_or_else(|| r.err(1, "missing columns: no header line naming alpha_deg, cl and cd"))?;
    let hl = header + 1;
    let cols: Vec<String> = lines[header].split(',').map(name).collect();
    let find = |names: &[&str]| cols.iter().position(|c| names.contains(&c.as_str()));
    let alpha = find(&["alpha_deg", "alpha"]).ok_or_else(|| r.err(hl, "missing column `alpha_deg`"))?;
    let cl = find(&["cl"]).ok_or_else(|| r.err(hl, "missing column `cl`"))?;
    let cd = find(&["cd"]).ok_or_else(|| r.err(hl, "missing column `cd`"))?;
    let mach = find(&["mach"]);
    let need = 1 + [Some(alpha), Some(cl), Some(cd), mach].into_iter().flatten().max().unwrap_or(0);
    let mut groups: Groups = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(header + 1) {
        let line = k + 1;
        if l.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split(',').collect();
        if f.len() < need {
            return Err(
                r.err(line, format!("the row has {} fields; the header names {need} or more", f.len()))
            );
        }
        let m = match mach {
            Some(i) => r.number(line, f[i], "mach")?,
            None => 0.0,
        };
        let a = r.number(line, f[alpha], "alpha")?;
        let vl = r.number(line, f[cl], "cl")?;
        let vd = r.number(line, f[cd], "cd")?;
        add_row(r, &mut groups, line, m, a, vl, vd)?;
    }
    curves(r, groups, hl)
}

fn text_format(r: &Reader, lines: &[&str], first: usize) -> Result<(Vec<Curve>, Vec<Curve>), InputError> {
    let single = |k: usize, what: &str| -> Result<f64, InputError> {
        let l = lines.get(k).ok_or_else(|| r.err(k + 1, format!("missing the {what} line (text format: name, Reynolds number, Mach number, then alpha_deg cl cd rows)")))?;
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() != 1 {
            return Err(r.err(k + 1, format!("expected the {what} line (one number; text format: name, Reynolds number, Mach number, then alpha_deg cl cd rows)")));
        }
        r.number(k + 1, t[0], what)
    };
    single(first + 1, "Reynolds number")?;
    let mach = single(first + 2, "Mach number")?;
    let mut groups: Groups = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(first + 3) {
        let line = k + 1;
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.is_empty() {
            continue;
        }
        if t.len() < 3 {
            return Err(r.err(
                line,
                format!("missing columns: the row has {} values, expected alpha_deg cl cd", t.len()),
            ));
        }
        let a = r.number(line, t[0], "alpha")?;
        let vl = r.number(line, t[1], "cl")?;
        let vd = r.number(line, t[2], "cd")?;
        add_row(r, &mut groups, line, mach, a, vl, vd)?;
    }
    curves(r, groups, first + 3)
}

/// ML NL MD ND of a C81 header line, or `None` when the line is not one.
fn c81_counts(line: &str) -> Option<[usize; 4]> {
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
fn c81_numbers(r: &Reader, line: usize, text: &str) -> Result<Vec<f64>, InputError> {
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

fn c81(
    r: &Reader,
    lines: &[&str],
    first: usize,
    counts: [usize; 4],
) -> Result<(Vec<Curve>, Vec<Curve>), InputError> {
    let mut k = first + 1;
    let mut block = |coef: &str, nm: usize, na: usize| -> Result<Vec<Curve>, InputError> {
        if nm < 1 || na < 2 {
            return Err(r.err(first + 1, format!("C81 header: the {coef} block needs at least one Mach number and two angles, found {nm} and {na}")));
        }
        // Each alpha row takes a line at least: counts beyond the file are refused
        // before anything is allocated for them.
        if nm > MAX_TABLE_MACHS || na > lines.len().saturating_sub(k) {
            return Err(r.err(first + 1, format!("C81 header: the {coef} block says {nm} Mach numbers and {na} angles; the file has {} lines after line {k} (and at most {MAX_TABLE_MACHS} Mach numbers)", lines.len().saturating_sub(k))));
        }
        // `want` values from one line and its continuation lines (after a full line).
        let mut read = |want: usize, full: usize, what: String| -> Result<(usize, Vec<f64>), InputError> {
            while k < lines.len() && lines[k].trim().is_empty() {
                k += 1;
            }
            let start = k + 1;
            if k >= lines.len() {
                return Err(r.err(start, format!("C81 {coef} block: the file ends before {what}")));
            }
            let mut v = c81_numbers(r, start, lines[k])?;
            k += 1;
            let mut last = v.len();
            while v.len() < want && last == full && k < lines.len() {
                let more = c81_numbers(r, k + 1, lines[k])?;
                last = more.len();
                v.extend(more);
                k += 1;
            }
            Ok((start, v))
        };
        let (line, machs) = read(nm, 9, format!("its line of {nm} Mach numbers"))?;
        if machs.len() != nm {
            return Err(r.err(
                line,
                format!(
                    "C81 {coef} block: the Mach line holds {} numbers, the header says {nm}",
                    machs.len()
                ),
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
        let mut prev = None;
        for row in 0..na {
            let (line, v) = read(nm + 1, 10, format!("alpha row {} of {na}", row + 1))?;
            if v.len() != nm + 1 {
                return Err(r.err(line, format!("C81 {coef} block: alpha row {} holds {} values, expected alpha and {nm} (header counts)", row + 1, v.len())));
            }
            r.check_alpha(line, v[0], prev)?;
            let (cl, cd): (&[f64], &[f64]) = if coef == "CL" { (&v[1..], &[]) } else { (&[], &v[1..]) };
            r.check_values(line, None, cl, cd)?;
            prev = Some((v[0], line));
            alpha.push(v[0]);
            for (c, &x) in cols.iter_mut().zip(&v[1..]) {
                c.push(x);
            }
        }
        Ok(machs
            .iter()
            .zip(cols)
            .map(|(&mach, values)| Curve { mach, alpha_deg: alpha.clone(), values })
            .collect())
    };
    let lift = block("CL", counts[0], counts[1])?;
    let drag = block("CD", counts[2], counts[3])?;
    Ok((lift, drag))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::polar::table_polar;

    fn parse(text: &str) -> Result<PolarTable, InputError> {
        parse_table(Path::new("polar.dat"), text, 0.0)
    }

    fn fault(text: &str, line: usize, needle: &str) {
        let e = parse(text).expect_err("a bad table is refused").to_string();
        assert!(e.starts_with(&format!("polar.dat:{line}:")), "{e}");
        assert!(e.contains(needle), "{e}");
        assert!(!e.contains('\n'));
    }

    const CSV: &str = "alpha_deg,cl,cd\n-10,-1.0,0.02\n0,0.0,0.01\n10,1.0,0.02\n";

    #[test]
    fn csv_exact_at_nodes_and_linear_between() {
        let t = parse(CSV).unwrap();
        assert_eq!(t.format, "CSV");
        for (a, cl, cd) in [(-10.0, -1.0, 0.02), (0.0, 0.0, 0.01), (10.0, 1.0, 0.02)] {
            let s = table_polar(&t, f64::to_radians(a), 0.3);
            assert!((s.cl - cl).abs() < 1e-12 && (s.cd - cd).abs() < 1e-12, "{a}: {s:?}");
        }
        let s = table_polar(&t, 2.5f64.to_radians(), 0.0);
        assert!((s.cl - 0.25).abs() < 1e-12 && (s.cd - 0.0125).abs() < 1e-12, "{s:?}");
        assert!(t.extended);
    }

    #[test]
    fn csv_with_mach_interpolates_linearly_in_mach_and_clamps() {
        let text = "mach,alpha_deg,cl,cd\n0.2,-180,0,0.02\n0.2,180,0,0.02\n0.6,-180,0,0.04\n0.6,0,0.4,0.03\n0.6,180,0,0.04\n";
        let t = parse(text).unwrap();
        assert_eq!(t.mach, vec![0.2, 0.6]);
        assert!(!t.extended);
        let at = |m: f64| table_polar(&t, 0.0, m);
        assert!((at(0.4).cl - 0.2).abs() < 1e-12 && (at(0.4).cd - 0.025).abs() < 1e-12);
        assert!((at(0.0).cl - 0.0).abs() < 1e-12 && (at(0.9).cl - 0.4).abs() < 1e-12);
    }

    #[test]
    fn xfoil_csv_reads_as_published() {
        let p =
            concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/airfoils/naca0015_xfoil_re200k_ncrit5.csv");
        let Ok(text) = std::fs::read_to_string(p) else { return };
        let t = parse(&text).unwrap();
        let s = table_polar(&t, 7f64.to_radians(), 0.1);
        assert!(s.cl > 0.6 && s.cl < 1.0 && !s.stalled, "{s:?}");
        assert!(t.extended && t.stall_hi[0].to_degrees() > 10.0);
    }

    #[test]
    fn text_format_reads_the_ccblade_file() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/polars/naca0012v2.txt"))
                .unwrap();
        let t = parse(&text).unwrap();
        assert_eq!(t.format, "text");
        assert!(!t.extended);
        // Nodes of the file: 180 0.0 0.001 and -174.92857142857144 0.25007462966349114 0.005166086475097268.
        let s = table_polar(&t, std::f64::consts::PI, 0.0);
        assert!((s.cl - 0.0).abs() < 1e-12 && (s.cd - 0.001).abs() < 1e-12);
        let s = table_polar(&t, (-174.92857142857144f64).to_radians(), 0.5);
        assert!((s.cl - 0.25007462966349114).abs() < 1e-12 && (s.cd - 0.005166086475097268).abs() < 1e-12);
        assert!(s.stalled);
        assert!((t.nominal.lift_slope - 6.0).abs() < 1.0, "{:?}", t.nominal);
    }

    const C81_WS: &str = "TEST AIRFOIL 2 3 2 3\n0.3 0.6\n-180 0.0 0.0\n0 0.1 0.2\n180 0.0 0.0\n0.3 0.6\n-180 0.02 0.03\n0 0.01 0.02\n180 0.02 0.03\n";

    #[test]
    fn c81_whitespace_and_fixed_width() {
        let t = parse(C81_WS).unwrap();
        assert_eq!(t.format, "C81");
        assert_eq!(t.mach, vec![0.3, 0.6]);
        let s = table_polar(&t, 0.0, 0.45);
        assert!((s.cl - 0.15).abs() < 1e-12 && (s.cd - 0.015).abs() < 1e-12, "{s:?}");
        // Classic layout: name in 30 columns, I2 counts, F7 fields that run together.
        let f7 = |v: &[f64]| v.iter().map(|x| format!("{x:7.4}")).collect::<String>();
        let mut text = format!("{:<30}{:>2}{:>2}{:>2}{:>2}\n", "NACA 0012 C81", 2, 3, 2, 3);
        text += &format!("       {}\n", f7(&[0.3, 0.6]));
        for row in [[-180.0, -0.0123, -0.0456], [0.0, 0.1, 0.2], [180.0, 0.0, 0.0]] {
            text += &format!("{:7.1}{}\n", row[0], f7(&row[1..]));
        }
        text += &format!("       {}\n", f7(&[0.3, 0.6]));
        for row in [[-180.0, 0.0123, 0.0456], [0.0, 0.01, 0.02], [180.0, 0.02, 0.03]] {
            text += &format!("{:7.1}{}\n", row[0], f7(&row[1..]));
        }
        let t = parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(t.format, "C81");
        // (-180 deg wraps to +180: just above it.)
        let s = table_polar(&t, -std::f64::consts::PI + 1e-12, 0.6);
        assert!((s.cl + 0.0456).abs() < 1e-9 && (s.cd - 0.0456).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn c81_continuation_lines_after_nine_values() {
        let machs: Vec<f64> = (0..11).map(|i| 0.1 * f64::from(i)).collect();
        let f7 = |v: &[f64]| v.iter().map(|x| format!("{x:7.3}")).collect::<String>();
        let mut text = format!("{:<30}{:>2}{:>2}{:>2}{:>2}\n", "WIDE", 11, 2, 11, 2);
        for _ in 0..2 {
            text += &format!("       {}\n       {}\n", f7(&machs[..9]), f7(&machs[9..]));
            for a in [-180.0, 180.0] {
                text += &format!("{a:7.1}{}\n       {}\n", f7(&machs[..9]), f7(&machs[9..]));
            }
        }
        let t = parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(t.mach.len(), 11);
        assert!((table_polar(&t, 0.0, 0.55).cl - 0.55).abs() < 1e-6);
    }

    #[test]
    fn bad_tables_name_file_and_line() {
        fault("alpha_deg,cl,cd\n0,0.0,0.01\n-5,0.1,0.02\n", 3, "alpha must increase");
        fault("alpha_deg,cl,cd\n0,0.0,0.01\n5,NaN,0.02\n", 3, "not a finite number");
        fault("alpha_deg,cl\n0,0.0\n5,0.5\n", 1, "missing column `cd`");
        fault("x,y\n1,2\n", 1, "missing columns");
        fault("alpha_deg,cl,cd\n0,0.0,0.01\n", 2, "fewer than two rows");
        fault("naca\n1e6\n0.0\n0 0.0\n", 4, "missing columns");
        fault("naca\n1e6\n0.0\n0 0 0.01\n-1 0 0.01\n", 5, "alpha must increase");
        // A C81 block with the wrong count: the header says 3 rows of CL, the file has 2.
        fault("T 2 3 2 3\n0.3 0.6\n-180 0.0 0.0\n180 0.0 0.0\n0.3 0.6\n", 5, "C81 CL block");
        fault("T 2 2 2 2\n0.3 0.6\n-180 0.0 0.0\n180 0.0\n", 4, "alpha row 2 holds 2 values");
        // Counts beyond the file's length, negative or absurd values.
        fault("T 2 99999999999 2 3\n0.3 0.6\n-180 0.0 0.0\n", 1, "the file has 2 lines");
        fault("T 100 3 2 3\n0.3 0.6\n", 1, "at most 64 Mach numbers");
        fault("alpha_deg,cl,cd\n0,0.0,-0.01\n5,0.5,0.02\n", 2, "cd -0.01 is negative");
        fault("alpha_deg,cl,cd\n0,0.0,0.01\n5,1e6,0.02\n", 3, "cl 1000000 is outside");
        fault("alpha_deg,cl,cd,mach\n0,0.0,0.01,-1\n5,0.5,0.02,-1\n", 2, "Mach number -1");
        fault("T 1 2 1 2\n0.3\n-180 0.0\n180 0.0\n0.3\n-180 -0.02\n180 0.0\n", 6, "cd -0.02 is negative");
        let e = parse_table(Path::new("polar.dat"), CSV, -0.015).unwrap_err().to_string();
        assert!(e.starts_with("polar.dat:3:") && e.contains("with cd_offset = -0.015"), "{e}");
    }

    #[test]
    fn sweep_keys_of_a_table() {
        use crate::sweep::parse::parse_str;
        let sweep = |airfoil: &str, numerics: &str| {
            let text = format!("[rotor]\nradius_m = 1.0\nblades = 3\nsolidity = 0.08\ntip_speed_mps = 150.0\n[airfoil]\n{airfoil}\n[operating]\ncollective_deg = 8.0\n[numerics]\n{numerics}\n");
            parse_str(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/t.toml")), &text)
        };
        // Relative to the sweep file's folder; nominal values stand in for the keys.
        let s = sweep("table = \"polars/naca0012v2.txt\"\ncd_offset = 0.014", "").unwrap();
        let t = s.table.as_ref().unwrap();
        assert!(
            (s.base[crate::model::params::Param::LiftSlope.index()] - t.nominal.lift_slope).abs() < 1e-15
        );
        assert!(!s.options.compressibility);
        assert!((table_polar(t, 0.0, 0.0).cd - (0.0072009427609759 + 0.014)).abs() < 1e-9);
        let d = s.design(0);
        assert!(d.table.is_some());
        for (airfoil, numerics, needle) in [
            ("table = \"polars/naca0012v2.txt\"\ncd0 = 0.01", "", "airfoil.cd0"),
            ("table = \"polars/naca0012v2.txt\"\ncompressibility = true", "", "airfoil.compressibility"),
            ("table = \"polars/naca0012v2.txt\"", "small_angle = true", "numerics.small_angle"),
            ("table = \"polars/missing.csv\"", "", "no such file"),
            ("cd_offset = 0.01", "", "applies to a tabulated polar only"),
        ] {
            let e = sweep(airfoil, numerics).expect_err(needle).to_string();
            assert!(e.contains(needle) && e.contains("t.toml:"), "{e}");
        }
    }
}
