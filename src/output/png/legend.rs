//! Legends: entries of a key (swatch, hatch, line, marker, star) and a text, drawn as a
//! framed box (inside a plot, where it covers no data) or as centred rows under it.

use super::canvas::{Canvas, Colour, Path, Rect, Rgb, Stroke, TextStyle, FRAME, WHITE};
use super::colormap::NO_DESIGN;
use super::marks::{hatch_lines, star, Marker, HATCH_INK};
use super::text::{font, Align};

/// What an entry shows before its text.
#[derive(Clone, Debug, PartialEq)]
pub enum Key {
    /// The optimum star.
    Star,
    /// A filled square.
    Swatch(Rgb),
    /// A square of the no-design grey.
    NoDesign,
    /// A hatched square.
    Hatch,
    /// A line, with a marker on it or not.
    Line(Stroke, Option<(Marker, Rgb)>),
    /// A marker alone.
    Marker(Marker, Rgb),
}

/// One entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Its key.
    pub key: Key,
    /// Its text.
    pub text: String,
}

impl Entry {
    /// An entry of `key` and `text`.
    pub fn new(key: Key, text: impl Into<String>) -> Self {
        Entry { key, text: text.into() }
    }
}

/// A legend: entries at one font size, with an optional title.
#[derive(Clone, Debug)]
pub struct Legend {
    /// Its entries, in order.
    pub entries: Vec<Entry>,
    /// A title above the entries (boxed legends only).
    pub title: Option<String>,
    /// Font size.
    pub size: f32,
}

impl Legend {
    /// Width of a key.
    fn key_width(&self) -> f32 {
        2.0 * self.size
    }

    /// Width of one entry: key, gap, text.
    fn entry_width(&self, e: &Entry) -> f32 {
        self.key_width() + 0.6 * self.size + font().width(&e.text, self.size)
    }

    /// Height of one line of the legend.
    fn line_height(&self) -> f32 {
        1.55 * self.size
    }

    /// The legend with its font shrunk so that no entry (nor the title) is wider than
    /// `max_width` (every width is proportional to the font size).
    pub fn fit_width(mut self, max_width: f32) -> Self {
        let title = self.title.as_deref().map_or(0.0, |t| font().width(t, self.size));
        let widest = self.entries.iter().map(|e| self.entry_width(e)).fold(title, f32::max);
        if widest > max_width {
            self.size *= max_width / widest;
        }
        self
    }

    /// Width and height of the framed box.
    pub fn box_size(&self) -> (f32, f32) {
        let pad = 0.6 * self.size;
        let mut w = self.entries.iter().map(|e| self.entry_width(e)).fold(0.0f32, f32::max);
        let mut lines = self.entries.len() as f32;
        if let Some(t) = &self.title {
            w = w.max(font().width(t, self.size));
            lines += 1.0;
        }
        (w + 2.0 * pad, lines * self.line_height() + pad)
    }

    /// Draws the framed legend in `r` (of [`Legend::box_size`]).
    pub fn draw_box(&self, canvas: &mut Canvas, r: Rect) {
        let pad = 0.6 * self.size;
        canvas.shape(Path::rect(r), Colour::with_alpha(WHITE, 0.85), Stroke::solid(0.6, [204, 204, 204]));
        let mut y = r.y0 + pad / 2.0 + self.line_height() / 2.0;
        if let Some(t) = &self.title {
            canvas.text(t, (r.x0 + r.x1) / 2.0, y, TextStyle::new(self.size, Align::Centre));
            y += self.line_height();
        }
        for e in &self.entries {
            self.draw_entry(canvas, e, r.x0 + pad, y);
            y += self.line_height();
        }
    }

    /// The entries in rows of at most `max_width`, each row a list of entry indices.
    fn rows(&self, max_width: f32) -> Vec<Vec<usize>> {
        let gap = 1.8 * self.size;
        let mut rows: Vec<Vec<usize>> = Vec::new();
        let mut width = f32::INFINITY;
        for (k, e) in self.entries.iter().enumerate() {
            let w = self.entry_width(e);
            match rows.last_mut() {
                Some(row) if width + gap + w <= max_width => {
                    row.push(k);
                    width += gap + w;
                }
                _ => {
                    rows.push(vec![k]);
                    width = w;
                }
            }
        }
        rows
    }

    /// Height of the rows [`Legend::draw_rows`] draws within `max_width`.
    pub fn rows_height(&self, max_width: f32) -> f32 {
        self.rows(max_width).len() as f32 * self.line_height()
    }

    /// Draws the entries in centred rows of at most `max_width`, centred on `cx`, the
    /// first row's top at `top`.
    pub fn draw_rows(&self, canvas: &mut Canvas, cx: f32, top: f32, max_width: f32) {
        let gap = 1.8 * self.size;
        for (r, row) in self.rows(max_width).iter().enumerate() {
            let widths: Vec<f32> = row.iter().map(|&k| self.entry_width(&self.entries[k])).collect();
            let total = widths.iter().sum::<f32>() + gap * (row.len() - 1) as f32;
            let mut x = cx - total / 2.0;
            let y = top + (r as f32 + 0.5) * self.line_height();
            for (&k, w) in row.iter().zip(&widths) {
                self.draw_entry(canvas, &self.entries[k], x, y);
                x += w + gap;
            }
        }
    }

    /// Draws one entry with its key's left edge at `x`, centred on `y`.
    fn draw_entry(&self, canvas: &mut Canvas, e: &Entry, x: f32, y: f32) {
        let (kw, s) = (self.key_width(), self.size);
        let cx = x + kw / 2.0;
        let square = Rect::centred(cx, y, 1.1 * s, 1.1 * s);
        match &e.key {
            Key::Star => star(canvas, cx, y, 0.72 * s),
            Key::Swatch(rgb) => {
                canvas.shape(Path::rect(square), Colour::opaque(*rgb), Stroke::solid(0.5, FRAME))
            }
            Key::NoDesign => {
                canvas.shape(Path::rect(square), Colour::opaque(NO_DESIGN), Stroke::solid(0.5, FRAME))
            }
            Key::Hatch => {
                canvas.shape(Path::rect(square), Colour::opaque(WHITE), Stroke::solid(0.5, FRAME));
                let stroke = Stroke { width: 0.7, colour: HATCH_INK, dash: None, round: false };
                canvas.stroke(hatch_lines(&[square], 0.3 * s), stroke);
            }
            Key::Line(stroke, marker) => {
                let mut line = Path::new();
                line.move_to(x, y);
                line.line_to(x + kw, y);
                canvas.stroke(line, stroke.clone());
                if let Some((m, rgb)) = marker {
                    m.draw(canvas, cx, y, 0.3 * s, *rgb);
                }
            }
            Key::Marker(m, rgb) => m.draw(canvas, cx, y, 0.35 * s, *rgb),
        }
        canvas.text(&e.text, x + kw + 0.6 * s, y, TextStyle::new(s, Align::Start));
    }
}
