//! A figure as a list of drawing items in logical units (one unit is one SVG pixel and
//! [`PNG_SCALE`] PNG pixels), rendered by [`super::raster`] to PNG and by [`super::svg`]
//! to SVG: the two files show the same drawing.

use super::text::{Align, Placed};
use anyhow::{Context, Result};
use std::ffi::OsString;

/// PNG pixels per logical unit.
pub const PNG_SCALE: f32 = 2.0;

/// An RGB colour.
pub type Rgb = [u8; 3];

/// A colour with opacity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Colour {
    /// Red, green, blue.
    pub rgb: Rgb,
    /// Opacity, 0 (transparent) to 1 (opaque).
    pub alpha: f32,
}

impl Colour {
    /// An opaque colour.
    pub const fn opaque(rgb: Rgb) -> Self {
        Colour { rgb, alpha: 1.0 }
    }

    /// `rgb` at opacity `alpha`.
    pub const fn with_alpha(rgb: Rgb, alpha: f32) -> Self {
        Colour { rgb, alpha }
    }
}

/// A point in logical units, y down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Horizontal position.
    pub x: f32,
    /// Vertical position (down).
    pub y: f32,
}

/// An axis-aligned rectangle, `x0 <= x1`, `y0 <= y1` (an empty one has `x0 > x1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f32,
    /// Top edge.
    pub y0: f32,
    /// Right edge.
    pub x1: f32,
    /// Bottom edge.
    pub y1: f32,
}

impl Rect {
    /// The rectangle between two corners.
    pub fn new(x0: f32, y0: f32, x1: f32, y1: f32) -> Self {
        Rect { x0: x0.min(x1), y0: y0.min(y1), x1: x0.max(x1), y1: y0.max(y1) }
    }

    /// The empty rectangle (the neutral element of [`Rect::include`]).
    pub fn empty() -> Self {
        Rect { x0: f32::INFINITY, y0: f32::INFINITY, x1: f32::NEG_INFINITY, y1: f32::NEG_INFINITY }
    }

    /// The rectangle of `width` x `height` centred on `(x, y)`.
    pub fn centred(x: f32, y: f32, width: f32, height: f32) -> Self {
        Rect::new(x - width / 2.0, y - height / 2.0, x + width / 2.0, y + height / 2.0)
    }

    /// Grown to include the point `(x, y)`.
    pub fn include(self, x: f32, y: f32) -> Self {
        Rect { x0: self.x0.min(x), y0: self.y0.min(y), x1: self.x1.max(x), y1: self.y1.max(y) }
    }

    /// Grown by `d` on every side.
    pub fn inflate(self, d: f32) -> Self {
        Rect { x0: self.x0 - d, y0: self.y0 - d, x1: self.x1 + d, y1: self.y1 + d }
    }

    /// Width.
    pub fn width(&self) -> f32 {
        self.x1 - self.x0
    }

    /// Height.
    pub fn height(&self) -> f32 {
        self.y1 - self.y0
    }

    /// Whether the two rectangles share interior points.
    pub fn intersects(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `o` lies wholly inside.
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }
}

/// One step of a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Seg {
    /// Starts a subpath.
    Move(Point),
    /// A straight line.
    Line(Point),
    /// A quadratic Bézier curve (control, end).
    Quad(Point, Point),
    /// A cubic Bézier curve (controls, end).
    Cubic(Point, Point, Point),
    /// Closes the subpath.
    Close,
}

/// A path of lines and curves.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Path {
    /// Its steps.
    pub segs: Vec<Seg>,
}

impl Path {
    /// An empty path.
    pub fn new() -> Self {
        Path::default()
    }

    /// Starts a subpath at `(x, y)`.
    pub fn move_to(&mut self, x: f32, y: f32) {
        self.segs.push(Seg::Move(Point { x, y }));
    }

    /// A line to `(x, y)`.
    pub fn line_to(&mut self, x: f32, y: f32) {
        self.segs.push(Seg::Line(Point { x, y }));
    }

    /// A quadratic curve to `end`.
    pub fn quad_to(&mut self, c: Point, end: Point) {
        self.segs.push(Seg::Quad(c, end));
    }

    /// A cubic curve to `end`.
    pub fn cubic_to(&mut self, c1: Point, c2: Point, end: Point) {
        self.segs.push(Seg::Cubic(c1, c2, end));
    }

    /// Closes the current subpath.
    pub fn close(&mut self) {
        self.segs.push(Seg::Close);
    }

    /// An open polyline through `points`.
    pub fn polyline(points: &[Point]) -> Self {
        let mut p = Path::new();
        for (k, q) in points.iter().enumerate() {
            if k == 0 {
                p.move_to(q.x, q.y);
            } else {
                p.line_to(q.x, q.y);
            }
        }
        p
    }

    /// A closed polygon through `points`.
    pub fn polygon(points: &[Point]) -> Self {
        let mut p = Path::polyline(points);
        p.close();
        p
    }

    /// The outline of `r`.
    pub fn rect(r: Rect) -> Self {
        let pts = [(r.x0, r.y0), (r.x1, r.y0), (r.x1, r.y1), (r.x0, r.y1)].map(|(x, y)| Point { x, y });
        Path::polygon(&pts)
    }

    /// A circle of radius `r` around `(cx, cy)` (four cubic arcs).
    pub fn circle(cx: f32, cy: f32, r: f32) -> Self {
        let k = 0.552_284_8 * r;
        let p = |x: f32, y: f32| Point { x: cx + x, y: cy + y };
        let mut path = Path::new();
        path.move_to(cx + r, cy);
        path.cubic_to(p(r, k), p(k, r), p(0.0, r));
        path.cubic_to(p(-k, r), p(-r, k), p(-r, 0.0));
        path.cubic_to(p(-r, -k), p(-k, -r), p(0.0, -r));
        path.cubic_to(p(k, -r), p(r, -k), p(r, 0.0));
        path.close();
        path
    }

    /// A five-pointed star of outer radius `r` around `(cx, cy)`, one point up.
    pub fn star(cx: f32, cy: f32, r: f32) -> Self {
        let pts: Vec<Point> = (0..10)
            .map(|k| {
                let radius = if k % 2 == 0 { r } else { 0.45 * r };
                let angle = std::f32::consts::PI * (k as f32 / 5.0 - 0.5);
                Point { x: cx + radius * angle.cos(), y: cy + radius * angle.sin() }
            })
            .collect();
        Path::polygon(&pts)
    }

    /// Appends the subpaths of `other`.
    pub fn extend(&mut self, other: Path) {
        self.segs.extend(other.segs);
    }

    /// Whether the path draws nothing.
    pub fn is_empty(&self) -> bool {
        self.segs.iter().all(|s| matches!(s, Seg::Move(_) | Seg::Close))
    }
}

/// How a line is stroked.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// Width in logical units.
    pub width: f32,
    /// Colour.
    pub colour: Colour,
    /// Dash pattern: on and off lengths; `None` is solid.
    pub dash: Option<[f32; 2]>,
    /// Round joins and caps (else miter joins and butt caps).
    pub round: bool,
}

impl Stroke {
    /// A solid opaque stroke with miter joins.
    pub fn solid(width: f32, rgb: Rgb) -> Self {
        Stroke { width, colour: Colour::opaque(rgb), dash: None, round: false }
    }
}

/// A grid of coloured cells: column `i` spans `cols[i]..cols[i + 1]`, row `j` spans
/// `rows[j]..rows[j + 1]` (in either order), colours row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Cells {
    /// Column edges, one more than columns.
    pub cols: Vec<f32>,
    /// Row edges, one more than rows.
    pub rows: Vec<f32>,
    /// `colours[j * columns + i]`.
    pub colours: Vec<Rgb>,
}

/// One thing drawn.
#[derive(Clone, Debug)]
pub enum Item {
    /// A path, filled and/or stroked.
    Shape {
        /// The outline.
        path: Path,
        /// Fill colour (non-zero winding).
        fill: Option<Colour>,
        /// Outline stroke.
        stroke: Option<Stroke>,
    },
    /// A line of text.
    Text {
        /// The glyphs placed.
        placed: Placed,
        /// Colour.
        colour: Rgb,
    },
    /// A grid of cells, drawn without anti-aliasing (no seams between cells).
    Cells(Cells),
}

/// How a text is drawn.
#[derive(Clone, Copy, Debug)]
pub struct TextStyle {
    /// Font size (em) in logical units.
    pub size: f32,
    /// Anchor position along the text.
    pub align: Align,
    /// Reading direction, degrees counter-clockwise.
    pub angle: f32,
    /// Colour.
    pub colour: Rgb,
}

impl TextStyle {
    /// Horizontal dark text.
    pub fn new(size: f32, align: Align) -> Self {
        TextStyle { size, align, angle: 0.0, colour: INK }
    }

    /// The same style reading at `angle` degrees counter-clockwise.
    pub fn angle(self, angle: f32) -> Self {
        TextStyle { angle, ..self }
    }

    /// The same style in `colour`.
    pub fn colour(self, colour: Rgb) -> Self {
        TextStyle { colour, ..self }
    }
}

/// Text colour.
pub const INK: Rgb = [26, 26, 26];
/// Colour of frames and tick marks.
pub const FRAME: Rgb = [38, 38, 38];
/// White.
pub const WHITE: Rgb = [255, 255, 255];

/// A figure: its size and what is drawn on it, in drawing order.
pub struct Canvas {
    /// Width in logical units.
    pub width: f32,
    /// Height in logical units.
    pub height: f32,
    /// The items, back to front.
    pub items: Vec<Item>,
}

impl Canvas {
    /// An empty white canvas.
    pub fn new(width: f32, height: f32) -> Self {
        Canvas { width, height, items: Vec::new() }
    }

    /// Fills `path`.
    pub fn fill(&mut self, path: Path, colour: Colour) {
        self.items.push(Item::Shape { path, fill: Some(colour), stroke: None });
    }

    /// Strokes `path`.
    pub fn stroke(&mut self, path: Path, stroke: Stroke) {
        self.items.push(Item::Shape { path, fill: None, stroke: Some(stroke) });
    }

    /// Fills and strokes `path`.
    pub fn shape(&mut self, path: Path, fill: Colour, stroke: Stroke) {
        self.items.push(Item::Shape { path, fill: Some(fill), stroke: Some(stroke) });
    }

    /// Draws a grid of cells.
    pub fn cells(&mut self, cells: Cells) {
        self.items.push(Item::Cells(cells));
    }

    /// Writes `text` anchored at `(x, y)` (see [`Placed::new`]); returns its ink box.
    pub fn text(&mut self, text: &str, x: f32, y: f32, style: TextStyle) -> Rect {
        let placed = Placed::new(text, x, y, style.size, style.align, style.angle);
        let ink = placed.ink_box();
        self.items.push(Item::Text { placed, colour: style.colour });
        ink
    }

    /// The ink boxes of every text drawn, with the text.
    pub fn text_boxes(&self) -> Vec<(String, Rect)> {
        self.items
            .iter()
            .filter_map(|i| match i {
                Item::Text { placed, .. } if !placed.text.trim().is_empty() => {
                    Some((placed.text.clone(), placed.ink_box()))
                }
                _ => None,
            })
            .collect()
    }

    /// Writes the figure as `<stem>.png` and `<stem>.svg`.
    pub fn save(&self, stem: &std::path::Path) -> Result<()> {
        let file = |ext: &str| {
            let mut name = OsString::from(stem.as_os_str());
            name.push(".");
            name.push(ext);
            std::path::PathBuf::from(name)
        };
        let png = super::raster::encode_png(self).context("rendering the PNG")?;
        let path = file("png");
        std::fs::write(&path, png).with_context(|| format!("writing {}", path.display()))?;
        let svg = super::svg::to_svg(self).context("rendering the SVG")?;
        let path = file("svg");
        std::fs::write(&path, svg).with_context(|| format!("writing {}", path.display()))
    }
}

/// Rounds a logical coordinate to the nearest PNG pixel edge, so that a line of an
/// even number of PNG pixels' width centred there is crisp.
pub fn snap(v: f32) -> f32 {
    (v * PNG_SCALE).round() / PNG_SCALE
}
