//! Marks shared by the pictures: data-point markers, the optimum star, hatching, and a
//! label in a box.

use super::canvas::{Canvas, Colour, Path, Point, Rect, Rgb, Stroke, TextStyle, FRAME, INK, WHITE};
use super::text::{font, Align};

/// Shape of a data-point marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A disc.
    Circle,
    /// A square.
    Square,
    /// A triangle pointing up.
    TriangleUp,
    /// A diamond.
    Diamond,
    /// A triangle pointing down.
    TriangleDown,
}

impl Marker {
    /// The shapes in the order series cycle through them.
    pub const CYCLE: [Marker; 5] =
        [Marker::Circle, Marker::Square, Marker::TriangleUp, Marker::Diamond, Marker::TriangleDown];

    /// The outline of the marker of size `r` (about its radius) at `(x, y)`.
    pub fn path(self, x: f32, y: f32, r: f32) -> Path {
        let p = |dx: f32, dy: f32| Point { x: x + dx, y: y + dy };
        match self {
            Marker::Circle => Path::circle(x, y, r),
            Marker::Square => {
                let s = 0.85 * r;
                Path::rect(Rect::new(x - s, y - s, x + s, y + s))
            }
            Marker::TriangleUp => Path::polygon(&[p(0.0, -1.15 * r), p(r, 0.75 * r), p(-r, 0.75 * r)]),
            Marker::TriangleDown => Path::polygon(&[p(0.0, 1.15 * r), p(r, -0.75 * r), p(-r, -0.75 * r)]),
            Marker::Diamond => {
                Path::polygon(&[p(0.0, -1.2 * r), p(0.9 * r, 0.0), p(0.0, 1.2 * r), p(-0.9 * r, 0.0)])
            }
        }
    }

    /// Draws the marker filled with `fill`, outlined a little darker.
    pub fn draw(self, canvas: &mut Canvas, x: f32, y: f32, r: f32, fill: Rgb) {
        let edge = fill.map(|c| (f32::from(c) * 0.6) as u8);
        canvas.shape(self.path(x, y, r), Colour::opaque(fill), Stroke::solid(0.8, edge));
    }
}

/// Draws the optimum star: white, outlined in black, outer radius `r`.
pub fn star(canvas: &mut Canvas, x: f32, y: f32, r: f32) {
    let stroke =
        Stroke { width: (r / 7.0).clamp(0.9, 1.4), colour: Colour::opaque(INK), dash: None, round: true };
    canvas.shape(Path::star(x, y, r), Colour::opaque(WHITE), stroke);
}

/// Spacing of hatch lines, perpendicular to them.
pub const HATCH_SPACING: f32 = 5.0;
/// Colour of hatch lines.
pub const HATCH_INK: Colour = Colour::with_alpha([40, 40, 40], 0.75);

/// The hatch lines ("/", rising to the right) of `rects`: one family of lines across
/// the whole canvas clipped to each rectangle, so neighbouring rectangles join up.
pub fn hatch_lines(rects: &[Rect], spacing: f32) -> Path {
    let step = spacing * std::f32::consts::SQRT_2;
    let mut path = Path::new();
    for r in rects {
        // Lines x + y = c (y down: they rise to the right).
        let (first, last) = (((r.x0 + r.y0) / step).ceil() as i64, ((r.x1 + r.y1) / step).floor() as i64);
        for k in first..=last {
            let c = k as f32 * step;
            let (xa, xb) = ((c - r.y1).max(r.x0), (c - r.y0).min(r.x1));
            if xb - xa > 1e-3 {
                path.move_to(xa, c - xa);
                path.line_to(xb, c - xb);
            }
        }
    }
    path
}

/// Draws `rects` washed lighter and hatched.
pub fn hatch(canvas: &mut Canvas, rects: &[Rect]) {
    let mut wash = Path::new();
    for r in rects {
        wash.extend(Path::rect(*r));
    }
    canvas.fill(wash, Colour::with_alpha(WHITE, 0.45));
    let stroke = Stroke { width: 0.7, colour: HATCH_INK, dash: None, round: false };
    canvas.stroke(hatch_lines(rects, HATCH_SPACING), stroke);
}

/// Writes `text` at font size `size` in a white box with a thin dark border, the box
/// `r` (from [`label_box`]).
pub fn boxed_text(canvas: &mut Canvas, text: &str, r: Rect, size: f32) {
    canvas.shape(Path::rect(r), Colour::with_alpha(WHITE, 0.9), Stroke::solid(0.6, FRAME));
    let cy = (r.y0 + r.y1) / 2.0;
    canvas.text(text, (r.x0 + r.x1) / 2.0, cy, TextStyle::new(size, Align::Centre));
}

/// Width and height of the box [`boxed_text`] draws around `text` at `size`.
pub fn label_box(text: &str, size: f32) -> (f32, f32) {
    (font().width(text, size) + 0.9 * size, 1.6 * size)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::png::canvas::Seg;

    #[test]
    fn hatch_lines_stay_inside_and_join_across_neighbours() {
        let (a, b) = (Rect::new(0.0, 0.0, 20.0, 20.0), Rect::new(20.0, 0.0, 40.0, 20.0));
        let path = hatch_lines(&[a, b], 5.0);
        let ends: Vec<Point> = path
            .segs
            .iter()
            .filter_map(|s| match s {
                Seg::Move(p) | Seg::Line(p) => Some(*p),
                _ => None,
            })
            .collect();
        assert!(ends.len() >= 2 * 8, "{} ends", ends.len());
        let inside = Rect::new(0.0, 0.0, 40.0, 20.0).inflate(1e-3);
        assert!(ends.iter().all(|p| inside.contains(&Rect::new(p.x, p.y, p.x, p.y))));
        // Every line that ends on the shared edge x = 20 continues from the same point.
        let on_edge: Vec<&Point> = ends.iter().filter(|p| (p.x - 20.0).abs() < 1e-3).collect();
        for p in &on_edge {
            let twins = on_edge.iter().filter(|q| (q.y - p.y).abs() < 1e-3).count();
            assert!(twins == 2 || p.y.abs() < 1e-3 || (p.y - 20.0).abs() < 1e-3, "{p:?}");
        }
    }
}
