//! The SVG renderer: a [`Canvas`] written as SVG 1.1. Text is drawn from the embedded
//! font's glyph outlines (each glyph defined once, placed with `<use>`), so the file
//! needs no installed font; each text's string is kept in its group's `aria-label`.
//! Grids of more than [`MAX_VECTOR_CELLS`] cells are embedded as one PNG image.

use super::canvas::{Canvas, Cells, Colour, Item, Path, Rect, Seg, Stroke, PNG_SCALE};
use super::raster::cells_pixmap;
use super::text::font;
use anyhow::{Context, Result};
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// Most cells a grid may have to be written as one rectangle each.
pub const MAX_VECTOR_CELLS: usize = 20_000;

/// The SVG document of `canvas`.
pub fn to_svg(canvas: &Canvas) -> Result<String> {
    let mut out = String::new();
    let (w, h) = (num(canvas.width), num(canvas.height));
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" \
         version=\"1.1\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">"
    );
    let inked = write_glyph_defs(&mut out, canvas);
    let _ = writeln!(out, "<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>");
    for item in &canvas.items {
        match item {
            Item::Shape { path, fill, stroke } => write_shape(&mut out, path, *fill, stroke.as_ref()),
            Item::Text { placed, colour } => {
                let m = placed.matrix().map(num).join(" ");
                let _ = write!(
                    out,
                    "<g aria-label=\"{}\" fill=\"{}\" transform=\"matrix({m})\">",
                    escape(&placed.text),
                    hex(*colour)
                );
                for &(id, pen) in &placed.layout.glyphs {
                    if inked.contains(&id) {
                        let _ = write!(out, "<use xlink:href=\"#g{id}\" x=\"{}\"/>", num(pen));
                    }
                }
                out.push_str("</g>\n");
            }
            Item::Cells(cells) => write_cells(&mut out, cells)?,
        }
    }
    out.push_str("</svg>\n");
    Ok(out)
}

/// Defines every glyph the texts use, in glyph order; returns those with ink.
fn write_glyph_defs(out: &mut String, canvas: &Canvas) -> BTreeSet<u16> {
    let used: BTreeSet<u16> = canvas
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Text { placed, .. } => Some(placed.layout.glyphs.iter().map(|g| g.0)),
            _ => None,
        })
        .flatten()
        .collect();
    let mut inked = BTreeSet::new();
    out.push_str("<defs>\n");
    for id in used {
        if let Some(path) = font().glyph_path(id) {
            let _ = writeln!(out, "<path id=\"g{id}\" d=\"{}\"/>", path_data(&path));
            inked.insert(id);
        }
    }
    out.push_str("</defs>\n");
    inked
}

/// One `<path>` element.
fn write_shape(out: &mut String, path: &Path, fill: Option<Colour>, stroke: Option<&Stroke>) {
    if path.is_empty() {
        return;
    }
    let _ = write!(out, "<path d=\"{}\"", path_data(path));
    match fill {
        Some(c) => {
            let _ = write!(out, " fill=\"{}\"", hex(c.rgb));
            if c.alpha < 1.0 {
                let _ = write!(out, " fill-opacity=\"{}\"", num(c.alpha));
            }
        }
        None => out.push_str(" fill=\"none\""),
    }
    if let Some(s) = stroke {
        let _ = write!(out, " stroke=\"{}\" stroke-width=\"{}\"", hex(s.colour.rgb), num(s.width));
        if s.colour.alpha < 1.0 {
            let _ = write!(out, " stroke-opacity=\"{}\"", num(s.colour.alpha));
        }
        if let Some([on, off]) = s.dash {
            let _ = write!(out, " stroke-dasharray=\"{} {}\"", num(on), num(off));
        }
        if s.round {
            out.push_str(" stroke-linejoin=\"round\" stroke-linecap=\"round\"");
        }
    }
    out.push_str("/>\n");
}

/// A grid of cells: one rectangle each, or one embedded image for a large grid.
fn write_cells(out: &mut String, cells: &Cells) -> Result<()> {
    let nx = cells.cols.len().saturating_sub(1);
    let ny = cells.rows.len().saturating_sub(1);
    let bounds =
        |e: &[f32]| e.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let ((x0, x1), (y0, y1)) = (bounds(&cells.cols), bounds(&cells.rows));
    if nx * ny > MAX_VECTOR_CELLS {
        let region = Rect::new(x0, y0, x1, y1);
        let png = cells_pixmap(cells, region, PNG_SCALE)?.encode_png().context("encoding the cell image")?;
        let _ = writeln!(
            out,
            "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
             xlink:href=\"data:image/png;base64,{}\"/>",
            num(x0),
            num(y0),
            num(region.width()),
            num(region.height()),
            base64(&png)
        );
        return Ok(());
    }
    out.push_str("<g shape-rendering=\"crispEdges\">\n");
    for (j, r) in cells.rows.windows(2).enumerate() {
        for (i, c) in cells.cols.windows(2).enumerate() {
            let rect = Rect::new(c[0], r[0], c[1], r[1]);
            let _ = writeln!(
                out,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
                num(rect.x0),
                num(rect.y0),
                num(rect.width()),
                num(rect.height()),
                hex(cells.colours[j * nx + i])
            );
        }
    }
    out.push_str("</g>\n");
    Ok(())
}

/// The `d` attribute of a path.
fn path_data(path: &Path) -> String {
    let mut d = String::new();
    for seg in &path.segs {
        let _ = match *seg {
            Seg::Move(p) => write!(d, "M{} {}", num(p.x), num(p.y)),
            Seg::Line(p) => write!(d, "L{} {}", num(p.x), num(p.y)),
            Seg::Quad(c, p) => write!(d, "Q{} {} {} {}", num(c.x), num(c.y), num(p.x), num(p.y)),
            Seg::Cubic(a, b, p) => {
                write!(d, "C{} {} {} {} {} {}", num(a.x), num(a.y), num(b.x), num(b.y), num(p.x), num(p.y))
            }
            Seg::Close => write!(d, "Z"),
        };
    }
    d
}

/// A number with at most three decimals, without trailing zeros.
fn num(v: f32) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// `#rrggbb`.
fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// Escapes text for an attribute value.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.0001), "0");
        assert_eq!(num(12.3456), "12.346");
        assert_eq!(num(-2.5), "-2.5");
    }
}
