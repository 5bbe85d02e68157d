//! Colour maps and the scale from values to colours: viridis for quantities of one
//! sign, a diverging blue-white-red map centred on zero for quantities that change
//! sign, chosen from the data unless the caller says.

use super::canvas::Rgb;

/// Colour of cells without a valid design.
pub const NO_DESIGN: Rgb = [200, 200, 200];

/// The viridis colour map (CC0, van der Walt, Smith and Firing), sampled at 33 evenly
/// spaced points; linear interpolation in between stays within 2/255 of the full
/// 256-entry table.
const VIRIDIS: [Rgb; 33] = [
    [68, 1, 84],
    [71, 13, 96],
    [72, 24, 106],
    [72, 35, 116],
    [71, 45, 123],
    [69, 54, 129],
    [66, 64, 134],
    [63, 73, 137],
    [59, 82, 139],
    [55, 90, 141],
    [51, 99, 141],
    [47, 106, 142],
    [44, 114, 142],
    [41, 122, 142],
    [38, 129, 142],
    [35, 137, 142],
    [33, 144, 140],
    [31, 152, 139],
    [31, 159, 136],
    [33, 166, 133],
    [40, 174, 128],
    [49, 181, 123],
    [62, 188, 116],
    [76, 194, 108],
    [93, 201, 99],
    [110, 206, 88],
    [130, 211, 76],
    [150, 216, 63],
    [171, 220, 50],
    [192, 223, 36],
    [213, 226, 26],
    [234, 229, 26],
    [253, 231, 37],
];

/// ColorBrewer's 11-class RdBu (Cynthia Brewer, Apache-2.0), reversed: dark blue for
/// the most negative, white at the centre, dark red for the most positive (matplotlib's
/// `RdBu_r`).
const RDBU_R: [Rgb; 11] = [
    [5, 48, 97],
    [33, 102, 172],
    [67, 147, 195],
    [146, 197, 222],
    [209, 229, 240],
    [247, 247, 247],
    [253, 219, 199],
    [244, 165, 130],
    [214, 96, 77],
    [178, 24, 43],
    [103, 0, 31],
];

/// Which colour map a picture uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourMap {
    /// Viridis, low to high (perceptually uniform).
    Sequential,
    /// Blue-white-red, white at zero, symmetric about it.
    Diverging,
}

impl ColourMap {
    /// The map suited to values from `lo` to `hi`: diverging when they change sign.
    pub fn for_range(lo: f64, hi: f64) -> Self {
        if lo < 0.0 && hi > 0.0 {
            ColourMap::Diverging
        } else {
            ColourMap::Sequential
        }
    }

    /// The colour at `t` in [0, 1] (clamped; NaN gives the low end).
    pub fn sample(self, t: f64) -> Rgb {
        let table: &[Rgb] = match self {
            ColourMap::Sequential => &VIRIDIS,
            ColourMap::Diverging => &RDBU_R,
        };
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let pos = t * (table.len() - 1) as f64;
        let i = (pos.floor() as usize).min(table.len() - 2);
        let f = pos - i as f64;
        let (a, b) = (table[i], table[i + 1]);
        std::array::from_fn(|k| (f64::from(a[k]) * (1.0 - f) + f64::from(b[k]) * f).round() as u8)
    }
}

/// Maps values to colours over a range.
#[derive(Clone, Copy, Debug)]
pub struct ColourScale {
    /// The map.
    pub map: ColourMap,
    /// The values shown, lowest and highest (`None` when there is none).
    pub range: Option<(f64, f64)>,
}

impl ColourScale {
    /// The scale spanning the finite values of `values`, with `map` or, when `None`,
    /// the map [`ColourMap::for_range`] picks.
    pub fn new(values: impl Iterator<Item = f64>, map: Option<ColourMap>) -> Self {
        let range = values.filter(|v| v.is_finite()).fold(None, |acc: Option<(f64, f64)>, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        });
        let map = map
            .unwrap_or_else(|| range.map_or(ColourMap::Sequential, |(lo, hi)| ColourMap::for_range(lo, hi)));
        ColourScale { map, range }
    }

    /// Position of `v` on the map: for the sequential map 0 at the minimum and 1 at the
    /// maximum (0.5 when all values are equal); for the diverging map 0.5 at zero and
    /// 0 / 1 at minus / plus the largest magnitude.
    pub fn fraction(&self, v: f64) -> f64 {
        let Some((lo, hi)) = self.range else {
            return 0.5;
        };
        match self.map {
            ColourMap::Sequential if hi > lo && (hi - lo).is_finite() => (v - lo) / (hi - lo),
            ColourMap::Sequential => 0.5,
            ColourMap::Diverging => {
                let half = lo.abs().max(hi.abs());
                if half > 0.0 && half.is_finite() {
                    0.5 + 0.5 * v / half
                } else {
                    0.5
                }
            }
        }
    }

    /// The colour of a cell: its value's, or [`NO_DESIGN`] without a finite value.
    pub fn colour(&self, cell: Option<f64>) -> Rgb {
        match cell.filter(|v| v.is_finite()) {
            Some(v) => self.map.sample(self.fraction(v)),
            None => NO_DESIGN,
        }
    }
}

/// Dark ink for lines and text drawn over a light `background`, light ink over a dark
/// one (relative luminance below 0.4).
pub fn contrast_ink(background: Rgb) -> Rgb {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let [r, g, b] = background.map(lin);
    let luminance = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    if luminance < 0.18 {
        [250, 250, 250]
    } else {
        [20, 20, 20]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_ends_and_centre() {
        assert_eq!(ColourMap::Sequential.sample(0.0), VIRIDIS[0]);
        assert_eq!(ColourMap::Sequential.sample(1.0), VIRIDIS[32]);
        assert_eq!(ColourMap::Sequential.sample(f64::NAN), VIRIDIS[0]);
        assert_eq!(ColourMap::Sequential.sample(7.0), VIRIDIS[32]);
        assert_eq!(ColourMap::Diverging.sample(0.5), RDBU_R[5]);
    }

    #[test]
    fn the_map_is_chosen_from_the_data() {
        let signed = ColourScale::new([-2.0, 0.5, 1.0].into_iter(), None);
        assert_eq!(signed.map, ColourMap::Diverging);
        assert_eq!(signed.colour(Some(0.0)), RDBU_R[5], "zero is white");
        assert_eq!(signed.colour(Some(-2.0)), RDBU_R[0], "the largest magnitude is the darkest");
        assert!(signed.fraction(1.0) < 0.76 && signed.fraction(1.0) > 0.74);
        let positive = ColourScale::new([0.2, 0.7].into_iter(), None);
        assert_eq!(positive.map, ColourMap::Sequential);
        assert_eq!(positive.colour(Some(0.7)), VIRIDIS[32]);
        assert_eq!(positive.colour(None), NO_DESIGN);
        let forced = ColourScale::new([-1.0, 1.0].into_iter(), Some(ColourMap::Sequential));
        assert_eq!(forced.colour(Some(-1.0)), VIRIDIS[0]);
        assert_eq!(ColourScale::new([3.0, 3.0].into_iter(), None).fraction(3.0), 0.5);
    }

    #[test]
    fn ink_contrasts_with_its_background() {
        assert_eq!(contrast_ink(VIRIDIS[0]), [250, 250, 250]);
        assert_eq!(contrast_ink(VIRIDIS[32]), [20, 20, 20]);
        assert_eq!(contrast_ink(RDBU_R[5]), [20, 20, 20]);
        assert_eq!(contrast_ink(RDBU_R[0]), [250, 250, 250]);
    }
}
