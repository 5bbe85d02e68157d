//! What the readers of every format share: the file's lines, numbers and their bounds,
//! angles in the file's unit, and rows gathered into curves per (Reynolds number, Mach
//! number). Every error names the file, the line, and the format the file is read as.

use super::AngleUnit;
use crate::error::InputError;
use crate::model::table::{Curve, ReynoldsCurves, TABLE_CD_MAX, TABLE_CL_MAX, TABLE_MACH_MAX, TABLE_RE_MAX};
use std::path::Path;

/// Angles read in radians that lie this little beyond +-180 deg (a rounded +-pi, such as
/// 3.1416) are taken as +-180 deg [deg].
pub const RAD_EDGE_TOLERANCE_DEG: f64 = 0.05;

/// The reader of one table file.
pub(super) struct Reader<'a> {
    /// The file, named in errors.
    pub path: &'a Path,
    /// `[airfoil] cd_offset`, added to every drag value.
    pub cd_offset: f64,
    /// The unit of the file's angles.
    pub unit: AngleUnit,
    /// The format and how it was chosen, in words (`AeroDyn`), for messages.
    pub label: String,
}

impl Reader<'_> {
    /// An error at `line`: `FILE:LINE:1: (read as LABEL) msg`.
    pub fn err(&self, line: usize, msg: impl Into<String>) -> InputError {
        InputError {
            file: self.path.to_path_buf(),
            position: Some((line.max(1), 1)),
            key: None,
            message: format!("(read as {}) {}", self.label, msg.into()),
        }
    }

    /// A finite number (surrounding whitespace and double quotes ignored).
    pub fn number(&self, line: usize, field: &str, what: &str) -> Result<f64, InputError> {
        let f = field.trim().trim_matches('"');
        let v: f64 = f.parse().map_err(|_| self.err(line, format!("{what} `{f}` is not a number")))?;
        if !v.is_finite() {
            return Err(self.err(line, format!("{what} `{f}` is not a finite number")));
        }
        Ok(v)
    }

    /// An angle of attack in the file's unit, as degrees (see [`Reader::degrees`]).
    pub fn alpha(&self, line: usize, field: &str) -> Result<f64, InputError> {
        Ok(self.degrees(self.number(line, field, "alpha")?))
    }

    /// An angle in the file's unit as degrees: radians converted, a rounded +-pi within
    /// `RAD_EDGE_TOLERANCE_DEG` of +-180 deg taken as +-180 deg.
    pub fn degrees(&self, a: f64) -> f64 {
        match self.unit {
            AngleUnit::Deg => a,
            AngleUnit::Rad => {
                let d = a.to_degrees();
                if d.abs() > 180.0 && d.abs() <= 180.0 + RAD_EDGE_TOLERANCE_DEG {
                    180f64.copysign(d)
                } else {
                    d
                }
            }
        }
    }

    /// A Reynolds number as a file gives it: `None` for 0 (none given), else within
    /// 0..`TABLE_RE_MAX`.
    pub fn re(&self, line: usize, v: f64) -> Result<Option<f64>, InputError> {
        if v == 0.0 {
            return Ok(None);
        }
        if !(v > 0.0 && v <= TABLE_RE_MAX) {
            return Err(self.err(line, format!("Reynolds number {v} is outside 0..{TABLE_RE_MAX:e}")));
        }
        Ok(Some(v))
    }

    /// The bounds of a row's Mach number, lift and drag (drag with `cd_offset` added).
    pub fn check_values(
        &self,
        line: usize,
        mach: Option<f64>,
        cl: &[f64],
        cd: &[f64],
    ) -> Result<(), InputError> {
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

    /// An angle [deg] within -180..180, above the previous one `prev` (angle, line).
    pub fn check_alpha(&self, line: usize, a: f64, prev: Option<(f64, usize)>) -> Result<(), InputError> {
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

/// The lines of `text`, split at `\n`, `\r\n` or a lone `\r` (old Mac files), without a
/// trailing empty line (as `str::lines`).
pub(super) fn split_lines(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        match rest.find(['\n', '\r']) {
            Some(i) => {
                out.push(&rest[..i]);
                let skip = if rest[i..].starts_with("\r\n") { 2 } else { 1 };
                rest = &rest[i + skip..];
            }
            None => {
                out.push(rest);
                rest = "";
            }
        }
    }
    out
}

/// One row of a table: alpha [deg], cl and cd at a (Reynolds number, Mach number).
pub(super) struct Row {
    /// The line of the file.
    pub line: usize,
    /// Reynolds number, where the file gives one.
    pub re: Option<f64>,
    /// Mach number.
    pub mach: f64,
    /// Angle of attack [deg].
    pub alpha: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
}

/// The rows of one (Reynolds number, Mach number).
struct Group {
    re: Option<f64>,
    mach: f64,
    /// Line of the first row.
    line: usize,
    /// (line, alpha [deg], cl, cd).
    rows: Vec<(usize, f64, f64, f64)>,
}

/// Rows gathered per (Reynolds number, Mach number), in the order they first appear.
#[derive(Default)]
pub(super) struct Rows {
    groups: Vec<Group>,
}

impl Rows {
    /// Adds a row, checking its bounds and that alpha increases within its (Re, Mach).
    pub fn add(&mut self, r: &Reader, row: Row) -> Result<(), InputError> {
        let Row { line, re, mach, alpha, cl, cd } = row;
        let k = match self.groups.iter().position(|g| g.re == re && g.mach == mach) {
            Some(k) => k,
            None => {
                self.groups.push(Group { re, mach, line, rows: Vec::new() });
                self.groups.len() - 1
            }
        };
        let prev = self.groups[k].rows.last().map(|x| (x.1, x.0));
        r.check_alpha(line, alpha, prev)?;
        r.check_values(line, Some(mach), &[cl], &[cd])?;
        self.groups[k].rows.push((line, alpha, cl, cd));
        Ok(())
    }

    /// The curves, one set per Reynolds number (in order of first appearance); each
    /// (Re, Mach) needs two rows at least (`header_line` is named when there are none).
    pub fn into_sets(self, r: &Reader, header_line: usize) -> Result<Vec<ReynoldsCurves>, InputError> {
        if self.groups.is_empty() {
            return Err(r.err(header_line, "fewer than two rows: the table needs at least two angles"));
        }
        let mut sets: Vec<ReynoldsCurves> = Vec::new();
        for g in self.groups {
            if g.rows.len() < 2 {
                let at = g.re.map_or(String::new(), |re| format!(" and Reynolds number {re:e}"));
                return Err(r.err(
                    g.line,
                    format!(
                        "fewer than two rows at Mach {}{at}: the table needs at least two angles",
                        g.mach
                    ),
                ));
            }
            let alpha_deg: Vec<f64> = g.rows.iter().map(|x| x.1).collect();
            let lift = Curve {
                mach: g.mach,
                alpha_deg: alpha_deg.clone(),
                values: g.rows.iter().map(|x| x.2).collect(),
            };
            let drag = Curve { mach: g.mach, alpha_deg, values: g.rows.iter().map(|x| x.3).collect() };
            match sets.iter_mut().find(|s| s.re == g.re) {
                Some(s) => {
                    s.lift.push(lift);
                    s.drag.push(drag);
                }
                None => {
                    sets.push(ReynoldsCurves { re: g.re, line: g.line, lift: vec![lift], drag: vec![drag] })
                }
            }
        }
        Ok(sets)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_split_at_every_line_end() {
        assert_eq!(split_lines("a\nb\r\nc\rd\n"), vec!["a", "b", "c", "d"]);
        assert_eq!(split_lines("a\n\nb"), vec!["a", "", "b"]);
        assert_eq!(split_lines("a\r\r\nb\n"), vec!["a", "", "b"]);
        assert!(split_lines("").is_empty());
    }

    #[test]
    fn radians_convert_and_a_rounded_pi_is_the_edge() {
        let r = Reader { path: Path::new("t"), cd_offset: 0.0, unit: AngleUnit::Rad, label: "t".into() };
        assert_eq!(r.alpha(1, "3.1416").unwrap(), 180.0);
        assert_eq!(r.alpha(1, "-3.1415926535897931").unwrap(), -180.0);
        assert!((r.alpha(1, "0.5").unwrap() - 0.5f64.to_degrees()).abs() < 1e-15);
        assert!(r.alpha(1, "3.2").unwrap() > 183.0);
    }
}
