//! The PNG renderer: a [`Canvas`] drawn with `tiny-skia` at [`PNG_SCALE`] pixels per
//! logical unit, text from the embedded font's glyph outlines.

use super::canvas::{Canvas, Cells, Colour, Item, Path, Rect, Seg, Stroke, PNG_SCALE};
use super::text::{font, Placed};
use anyhow::{Context, Result};
use std::collections::BTreeMap;
use tiny_skia::{FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, StrokeDash, Transform};

/// Renders `canvas` and encodes it as an 8-bit RGBA PNG.
pub fn encode_png(canvas: &Canvas) -> Result<Vec<u8>> {
    let (w, h) = ((canvas.width * PNG_SCALE).round() as u32, (canvas.height * PNG_SCALE).round() as u32);
    let mut pixmap = Pixmap::new(w, h).context("allocating the pixmap")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let scale = Transform::from_scale(PNG_SCALE, PNG_SCALE);
    let mut glyphs = GlyphCache::default();
    for item in &canvas.items {
        match item {
            Item::Shape { path, fill, stroke } => {
                draw_shape(&mut pixmap, path, *fill, stroke.as_ref(), scale)
            }
            Item::Text { placed, colour } => draw_text(&mut pixmap, &mut glyphs, placed, *colour, scale),
            Item::Cells(cells) => draw_cells(&mut pixmap, cells, PNG_SCALE, (0.0, 0.0)),
        }
    }
    pixmap.encode_png().context("encoding the PNG")
}

/// The cells of `cells` inside `region`, drawn on a transparent pixmap of the region at
/// `scale` pixels per logical unit (the SVG embeds large grids this way).
pub fn cells_pixmap(cells: &Cells, region: Rect, scale: f32) -> Result<Pixmap> {
    let (w, h) = ((region.width() * scale).round() as u32, (region.height() * scale).round() as u32);
    let mut pixmap = Pixmap::new(w.max(1), h.max(1)).context("allocating the cell image")?;
    draw_cells(&mut pixmap, cells, scale, (region.x0 * scale, region.y0 * scale));
    Ok(pixmap)
}

/// A solid paint of `colour`.
fn paint(colour: Colour) -> Paint<'static> {
    let mut p = Paint::default();
    let [r, g, b] = colour.rgb;
    p.set_color_rgba8(r, g, b, (colour.alpha.clamp(0.0, 1.0) * 255.0).round() as u8);
    p.anti_alias = true;
    p
}

/// The `tiny-skia` path of `path`; `None` when it draws nothing.
fn skia_path(path: &Path) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    for seg in &path.segs {
        match *seg {
            Seg::Move(p) => pb.move_to(p.x, p.y),
            Seg::Line(p) => pb.line_to(p.x, p.y),
            Seg::Quad(c, p) => pb.quad_to(c.x, c.y, p.x, p.y),
            Seg::Cubic(c1, c2, p) => pb.cubic_to(c1.x, c1.y, c2.x, c2.y, p.x, p.y),
            Seg::Close => pb.close(),
        }
    }
    pb.finish()
}

/// Fills and strokes one path.
fn draw_shape(pixmap: &mut Pixmap, path: &Path, fill: Option<Colour>, stroke: Option<&Stroke>, t: Transform) {
    let Some(p) = skia_path(path) else {
        return;
    };
    if let Some(colour) = fill {
        pixmap.fill_path(&p, &paint(colour), FillRule::Winding, t, None);
    }
    if let Some(s) = stroke {
        let mut sk = tiny_skia::Stroke { width: s.width, ..tiny_skia::Stroke::default() };
        if s.round {
            sk.line_cap = LineCap::Round;
            sk.line_join = LineJoin::Round;
        }
        sk.dash = s.dash.and_then(|[on, off]| StrokeDash::new(vec![on, off], 0.0));
        pixmap.stroke_path(&p, &paint(s.colour), &sk, t, None);
    }
}

/// Glyph outlines as `tiny-skia` paths, built once per glyph.
#[derive(Default)]
struct GlyphCache(BTreeMap<u16, Option<tiny_skia::Path>>);

/// Draws a line of text from its glyph outlines.
fn draw_text(pixmap: &mut Pixmap, cache: &mut GlyphCache, placed: &Placed, rgb: [u8; 3], scale: Transform) {
    let [a, b, c, d, e, f] = placed.matrix();
    let paint = paint(Colour::opaque(rgb));
    for &(id, pen) in &placed.layout.glyphs {
        let glyph = cache.0.entry(id).or_insert_with(|| font().glyph_path(id).as_ref().and_then(skia_path));
        if let Some(path) = glyph {
            let t = Transform::from_row(a, b, c, d, e + a * pen, f + b * pen).post_concat(scale);
            pixmap.fill_path(path, &paint, FillRule::Winding, t, None);
        }
    }
}

/// Fills every cell as a rectangle snapped to whole pixels (no anti-aliasing, so that
/// neighbouring cells meet without a seam); `offset` is subtracted from pixel positions.
fn draw_cells(pixmap: &mut Pixmap, cells: &Cells, scale: f32, offset: (f32, f32)) {
    let nx = cells.cols.len().saturating_sub(1);
    let px = |v: f32, o: f32| (v * scale - o).round();
    for (j, pair) in cells.rows.windows(2).enumerate() {
        let (y0, y1) = (px(pair[0], offset.1), px(pair[1], offset.1));
        for (i, cols) in cells.cols.windows(2).enumerate() {
            let (x0, x1) = (px(cols[0], offset.0), px(cols[1], offset.0));
            if let Some(r) = tiny_skia::Rect::from_ltrb(x0.min(x1), y0.min(y1), x0.max(x1), y0.max(y1)) {
                let mut p = paint(Colour::opaque(cells.colours[j * nx + i]));
                p.anti_alias = false;
                pixmap.fill_rect(r, &p, Transform::identity(), None);
            }
        }
    }
}
