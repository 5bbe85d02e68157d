//! A blade given as a table (`[blade] table = "blade.csv"`): chord, twist and airfoil per
//! radial station, interpolated linearly in r/R between its rows, as AeroDyn's blade
//! file and CCBlade's `Section(r, chord, theta, af)` define a blade (docs/physics.md,
//! "Blade tables"). WGSL twin: `shaders/common/blade.wgsl`, which reads the same rows
//! from the base-values buffer (`gpu::blade`).

use std::path::PathBuf;

/// Largest number of rows of a blade table (the GPU path searches them in unrolled
/// halvings: `gpu::blade::BLADE_HALVINGS`).
pub const MAX_BLADE_ROWS: usize = 256;

/// The airfoils a station's section blends: `(1 - w)` of airfoil `a` and `w` of airfoil
/// `b` (indices into the sweep's airfoil tables; `w = 0` with one airfoil).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FoilBlend {
    /// Inboard airfoil.
    pub a: u32,
    /// Outboard airfoil.
    pub b: u32,
    /// Weight of `b`, 0..1.
    pub w: f64,
}

/// A blade table: rows at strictly increasing r/R.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeTable {
    /// The file it was read from.
    pub file: PathBuf,
    /// Radius r/R of each row, strictly increasing within 0..1.
    pub r: Vec<f64>,
    /// Chord c/R of each row (> 0).
    pub chord: Vec<f64>,
    /// Twist of each row [rad] (the pitch at zero collective, up to a constant: see
    /// [`BladeTable::twist_from_75`]).
    pub twist: Vec<f64>,
    /// Airfoil of each row: an index into `foil_names`.
    pub foil: Vec<u32>,
    /// The airfoils the rows name (`[airfoil.NAME]`), in the order of the sweep's
    /// airfoil tables; empty when the table has no airfoil column (the sweep's one
    /// polar everywhere).
    pub foil_names: Vec<String>,
}

impl BladeTable {
    /// Row `i` below `r` and the fraction `f` to row `i + 1`, clamped at the table's
    /// ends (a station inboard of the first row takes the first row, one outboard of the
    /// last row the last: documented, and noticed when a sweep's stations lie there).
    pub fn interval(&self, r: f64) -> (usize, f64) {
        let n = self.r.len();
        if r <= self.r[0] {
            return (0, 0.0);
        }
        if r >= self.r[n - 1] {
            return (n - 2, 1.0);
        }
        let i = self.r.partition_point(|&x| x <= r).clamp(1, n - 1) - 1;
        (i, ((r - self.r[i]) / (self.r[i + 1] - self.r[i])).clamp(0.0, 1.0))
    }

    /// Chord c/R at `r`.
    pub fn chord_at(&self, r: f64) -> f64 {
        let (i, f) = self.interval(r);
        self.chord[i] + f * (self.chord[i + 1] - self.chord[i])
    }

    /// Twist [rad] at `r`.
    pub fn twist_at(&self, r: f64) -> f64 {
        let (i, f) = self.interval(r);
        self.twist[i] + f * (self.twist[i + 1] - self.twist[i])
    }

    /// The table's twist at `r` relative to its twist at 0.75 R [rad]: what it adds to
    /// the pitch theta_75 + twist_deg (r - 0.75), so that the collective stays the pitch at
    /// 0.75 R.
    pub fn twist_from_75(&self, r: f64) -> f64 {
        self.twist_at(r) - self.twist_at(0.75)
    }

    /// The airfoils of the section at `r`, blended linearly between the rows around it
    /// (weight 0 where both rows name the same airfoil).
    pub fn foil_at(&self, r: f64) -> FoilBlend {
        let (i, f) = self.interval(r);
        let (a, b) = (self.foil[i], self.foil[i + 1]);
        if a == b || f == 0.0 {
            FoilBlend { a, b: a, w: 0.0 }
        } else {
            FoilBlend { a, b, w: f }
        }
    }

    /// The notice for stderr when a station of a blade from `root_cutout` to the tip in
    /// `stations` annuli lies outside the table's rows (it takes the nearest row).
    pub fn range_notice(&self, root_cutout: f64, stations: u32) -> Option<String> {
        let dr = (1.0 - root_cutout) / f64::from(stations);
        let (first, last) = (root_cutout + 0.5 * dr, 1.0 - 0.5 * dr);
        let (lo, hi) = (self.r[0], self.r[self.r.len() - 1]);
        (first < lo || last > hi).then(|| {
            format!(
                "notice: blade table {} spans r/R {lo}..{hi}; stations from {first:.4} to {last:.4} outside it take its nearest row's chord, twist and airfoil",
                self.file.display()
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blade() -> BladeTable {
        BladeTable {
            file: "b.csv".into(),
            r: vec![0.2, 0.6, 1.0],
            chord: vec![0.1, 0.08, 0.04],
            twist: vec![0.2, 0.1, 0.0],
            foil: vec![0, 0, 1],
            foil_names: vec!["root".into(), "tip".into()],
        }
    }

    #[test]
    fn rows_are_interpolated_linearly_and_clamped_at_the_ends() {
        let b = blade();
        assert!((b.chord_at(0.4) - 0.09).abs() < 1e-15);
        assert!((b.chord_at(0.8) - 0.06).abs() < 1e-15);
        assert_eq!(b.chord_at(0.1), 0.1);
        assert_eq!(b.chord_at(1.2), 0.04);
        assert!((b.twist_from_75(0.75)).abs() < 1e-15);
        assert!((b.twist_from_75(1.0) - (0.0 - 0.0625)).abs() < 1e-15);
    }

    #[test]
    fn airfoils_blend_between_rows_naming_different_ones() {
        let b = blade();
        assert_eq!(b.foil_at(0.4), FoilBlend { a: 0, b: 0, w: 0.0 });
        let m = b.foil_at(0.8);
        assert_eq!((m.a, m.b), (0, 1));
        assert!((m.w - 0.5).abs() < 1e-15);
        assert_eq!(b.foil_at(1.0), FoilBlend { a: 0, b: 1, w: 1.0 });
    }

    #[test]
    fn stations_outside_the_rows_are_noticed() {
        let b = blade();
        assert!(b.range_notice(0.2, 10).is_none());
        assert!(b.range_notice(0.1, 10).unwrap().contains("0.1450"));
    }
}
