//! What every picture shares: its size, font sizes, and the title block.

use super::canvas::{Canvas, TextStyle};
use super::text::{font, Align};

/// Width of a figure in logical units (the SVG's pixels; the PNG has twice as many).
pub const WIDTH: f32 = 800.0;
/// Height of a figure in logical units.
pub const HEIGHT: f32 = 600.0;
/// Margin kept free at the figure's edges.
pub const MARGIN: f32 = 12.0;

/// Font size of the title.
pub const TITLE_SIZE: f32 = 14.0;
/// Font size of the subtitle.
pub const SUBTITLE_SIZE: f32 = 11.0;
/// Font size of axis titles.
pub const LABEL_SIZE: f32 = 12.0;
/// Font size of tick labels.
pub const TICK_SIZE: f32 = 10.5;
/// Font size of legends and labels on the data.
pub const LEGEND_SIZE: f32 = 10.0;
/// Colour of the subtitle.
pub const SUBTITLE_INK: [u8; 3] = [90, 90, 90];

/// A blank figure.
pub fn blank() -> Canvas {
    Canvas::new(WIDTH, HEIGHT)
}

/// Draws the title and, when not empty, the subtitle under it, both centred and shrunk
/// to fit the width; returns the y below them.
pub fn titles(canvas: &mut Canvas, title: &str, subtitle: &str) -> f32 {
    let max = WIDTH - 2.0 * MARGIN;
    let fit = |text: &str, size: f32| size.min(size * max / font().width(text, size).max(1e-3));
    let mut y = MARGIN + 0.6 * TITLE_SIZE;
    canvas.text(title, WIDTH / 2.0, y, TextStyle::new(fit(title, TITLE_SIZE), Align::Centre));
    y += 0.5 * TITLE_SIZE;
    if !subtitle.is_empty() {
        y += 0.6 * TITLE_SIZE;
        let style = TextStyle::new(fit(subtitle, SUBTITLE_SIZE), Align::Centre).colour(SUBTITLE_INK);
        canvas.text(subtitle, WIDTH / 2.0, y, style);
        y += 0.5 * SUBTITLE_SIZE;
    }
    y + 0.9 * TITLE_SIZE
}
