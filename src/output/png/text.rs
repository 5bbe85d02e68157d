//! Text with the embedded DejaVu Sans font: metrics, glyph layout (kerning included),
//! glyph outlines as paths, and the box a placed text covers. Both renderers draw the
//! same glyph outlines, so text looks the same in the PNG and the SVG on any machine,
//! with or without system fonts.

use super::canvas::{Path, Point, Rect};
use ab_glyph::{Font as _, FontRef, GlyphId, OutlineCurve};
use std::sync::OnceLock;

/// DejaVu Sans 2.37; licence in `assets/fonts/LICENSE-DejaVu.txt`.
const FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// The embedded font and the metrics the layout uses (font units).
pub struct Font {
    /// The parsed font.
    face: FontRef<'static>,
    /// Font units per em.
    units_per_em: f32,
    /// Height of a capital letter above the baseline.
    cap_height: f32,
}

/// The embedded font, parsed once.
pub fn font() -> &'static Font {
    static FONT: OnceLock<Font> = OnceLock::new();
    FONT.get_or_init(|| {
        let face = FontRef::try_from_slice(FONT_BYTES).expect("the embedded font parses");
        let units_per_em = face.units_per_em().expect("the embedded font is scalable");
        let cap_height = face.outline(face.glyph_id('H')).map_or(0.73 * units_per_em, |o| o.bounds.min.y);
        Font { face, units_per_em, cap_height }
    })
}

/// Where a text's anchor lies along its reading direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// The text starts at the anchor.
    Start,
    /// The text is centred on the anchor.
    Centre,
    /// The text ends at the anchor.
    End,
}

/// A line of text laid out: glyphs with their pen positions along the baseline.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Glyph ids with their pen position [font units].
    pub glyphs: Vec<(u16, f32)>,
    /// Advance width of the whole line [font units].
    pub advance: f32,
    /// Ink extent across the line: top (negative, above the baseline) and bottom [font
    /// units, y down]; zero for a text without ink.
    pub ink_y: (f32, f32),
    /// Ink extent along the line: first and last inked position [font units].
    pub ink_x: (f32, f32),
}

impl Font {
    /// Scale from font units to logical units at font size `size` (the em size).
    pub fn scale(&self, size: f32) -> f32 {
        size / self.units_per_em
    }

    /// Height of a capital letter at `size`.
    pub fn cap_height(&self, size: f32) -> f32 {
        self.cap_height * self.scale(size)
    }

    /// Lays `text` out on one line.
    pub fn layout(&self, text: &str) -> Layout {
        let mut glyphs = Vec::with_capacity(text.len());
        let mut pen = 0.0;
        let mut prev: Option<GlyphId> = None;
        let (mut top, mut bottom) = (0.0f32, 0.0f32);
        let (mut left, mut right) = (f32::INFINITY, f32::NEG_INFINITY);
        for c in text.chars() {
            let id = self.face.glyph_id(c);
            if let Some(p) = prev {
                pen += self.face.kern_unscaled(p, id);
            }
            if let Some(o) = self.face.outline(id) {
                // Bounds: min is (x_min, y_max), max is (x_max, y_min), y up.
                top = top.min(-o.bounds.min.y);
                bottom = bottom.max(-o.bounds.max.y);
                left = left.min(pen + o.bounds.min.x);
                right = right.max(pen + o.bounds.max.x);
            }
            glyphs.push((id.0, pen));
            pen += self.face.h_advance_unscaled(id);
            prev = Some(id);
        }
        let ink_x = if left <= right { (left, right) } else { (0.0, 0.0) };
        Layout { glyphs, advance: pen, ink_y: (top, bottom), ink_x }
    }

    /// Advance width of `text` at `size`.
    pub fn width(&self, text: &str, size: f32) -> f32 {
        self.layout(text).advance * self.scale(size)
    }

    /// The outline of glyph `id` in font units, y down (baseline at 0); `None` for a
    /// glyph without ink (a space).
    pub fn glyph_path(&self, id: u16) -> Option<Path> {
        let outline = self.face.outline(GlyphId(id))?;
        let flip = |p: ab_glyph::Point| Point { x: p.x, y: -p.y };
        let mut path = Path::new();
        let mut last: Option<Point> = None;
        for curve in &outline.curves {
            let (start, end) = match *curve {
                OutlineCurve::Line(a, b) | OutlineCurve::Quad(a, _, b) | OutlineCurve::Cubic(a, _, _, b) => {
                    (flip(a), flip(b))
                }
            };
            if last != Some(start) {
                if last.is_some() {
                    path.close();
                }
                path.move_to(start.x, start.y);
            }
            match *curve {
                OutlineCurve::Line(..) => path.line_to(end.x, end.y),
                OutlineCurve::Quad(_, c, _) => path.quad_to(flip(c), end),
                OutlineCurve::Cubic(_, c1, c2, _) => path.cubic_to(flip(c1), flip(c2), end),
            }
            last = Some(end);
        }
        path.close();
        Some(path)
    }
}

/// A text placed on the canvas: its layout, size, and the affine map from its layout
/// (font units, baseline at y = 0, y down) to the canvas.
#[derive(Clone, Debug)]
pub struct Placed {
    /// The text itself.
    pub text: String,
    /// Its glyphs.
    pub layout: Layout,
    /// Font size (em) in logical units.
    pub size: f32,
    /// Reading direction, degrees counter-clockwise from left-to-right.
    pub angle: f32,
    /// Canvas position of the start of the baseline.
    pub origin: Point,
}

impl Placed {
    /// Lays `text` out with its anchor at `(x, y)`: along the text as `align` says,
    /// across it the middle of a capital letter.
    pub fn new(text: &str, x: f32, y: f32, size: f32, align: Align, angle: f32) -> Self {
        let f = font();
        let layout = f.layout(text);
        let lead = match align {
            Align::Start => 0.0,
            Align::Centre => layout.advance / 2.0,
            Align::End => layout.advance,
        };
        let mut placed =
            Placed { text: text.to_string(), layout, size, angle, origin: Point { x: 0.0, y: 0.0 } };
        let o = placed.map(-lead, f.cap_height / 2.0);
        placed.origin = Point { x: x + o.x, y: y + o.y };
        placed
    }

    /// The affine map `[a, b, c, d, e, f]` from layout units to the canvas:
    /// `x' = a x + c y + e`, `y' = b x + d y + f`.
    pub fn matrix(&self) -> [f32; 6] {
        let s = font().scale(self.size);
        let (sin, cos) = self.angle.to_radians().sin_cos();
        [s * cos, -s * sin, s * sin, s * cos, self.origin.x, self.origin.y]
    }

    /// Maps a layout point (relative to the origin, without translation) to the canvas.
    fn map(&self, u: f32, v: f32) -> Point {
        let [a, b, c, d, _, _] = self.matrix();
        Point { x: a * u + c * v, y: b * u + d * v }
    }

    /// The axis-aligned box around the text's ink on the canvas.
    pub fn ink_box(&self) -> Rect {
        let (x0, x1) = self.layout.ink_x;
        let (y0, y1) = self.layout.ink_y;
        let corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)].map(|(u, v)| self.map(u, v));
        let mut r = Rect::empty();
        for p in corners {
            r = r.include(self.origin.x + p.x, self.origin.y + p.y);
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_are_plausible() {
        let f = font();
        assert_eq!(f.units_per_em, 2048.0);
        assert!((f.cap_height(10.0) - 7.29).abs() < 0.05, "{}", f.cap_height(10.0));
        assert!(f.width("0.05", 10.0) > 15.0 && f.width("0.05", 10.0) < 30.0);
        assert!(f.width("AV", 10.0) < f.width("A", 10.0) + f.width("V", 10.0), "kerning");
        assert!(f.glyph_path(f.face.glyph_id(' ').0).is_none());
        assert!(f.glyph_path(f.face.glyph_id('8').0).is_some());
    }

    #[test]
    fn anchors_and_boxes() {
        let t = Placed::new("H", 100.0, 50.0, 10.0, Align::Centre, 0.0);
        let b = t.ink_box();
        assert!(((b.x0 + b.x1) / 2.0 - 100.0).abs() < 0.5, "{b:?}");
        assert!(((b.y0 + b.y1) / 2.0 - 50.0).abs() < 0.1, "{b:?}");
        // Reading upwards: the box is tall and narrow, centred on the anchor.
        let up = Placed::new("Solidity", 20.0, 300.0, 12.0, Align::Centre, 90.0).ink_box();
        assert!(up.height() > 3.0 * up.width(), "{up:?}");
        assert!(((up.y0 + up.y1) / 2.0 - 300.0).abs() < 1.0, "{up:?}");
        let end = Placed::new("10", 50.0, 10.0, 10.0, Align::End, 0.0).ink_box();
        assert!(end.x1 <= 50.0 && end.x1 > 48.0, "{end:?}");
    }
}
