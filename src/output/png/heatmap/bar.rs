//! The colour bar beside a heatmap: the map over the values shown, nice ticks, the
//! contour levels as lines across it, and its title.

use crate::output::png::canvas::{snap, Canvas, Cells, Colour, Path, Rect, Stroke, TextStyle, FRAME};
use crate::output::png::colormap::{contrast_ink, ColourScale, NO_DESIGN};
use crate::output::png::figure::{LABEL_SIZE, TICK_SIZE};
use crate::output::png::text::{font, Align};
use crate::output::png::ticks::{Scale, Tick};

/// Gap between the plot and the bar.
pub const GAP: f32 = 14.0;
/// Width of the bar.
const BAR: f32 = 14.0;
/// Tick length.
const TICK: f32 = 3.5;
/// Gap between a tick and its label.
const TICK_GAP: f32 = 3.0;
/// Steps of the bar's gradient.
const STEPS: usize = 256;

/// The bar's value scale, along the plot's height.
fn scale(colours: &ColourScale, plot: Rect) -> Option<Scale> {
    colours.range.map(|(lo, hi)| Scale::linear(lo, hi, plot.y1, plot.y0))
}

/// The bar's ticks for a plot of `plot`'s height.
pub fn ticks(colours: &ColourScale, plot: Rect) -> Vec<Tick> {
    scale(colours, plot).map_or_else(Vec::new, |s| s.fitted_ticks(9, TICK_SIZE, false))
}

/// Width from the plot's right edge to the end of the bar's title.
pub fn width(ticks: &[Tick]) -> f32 {
    let widest = ticks.iter().map(|t| font().width(&t.label, TICK_SIZE)).fold(0.0f32, f32::max);
    GAP + BAR + TICK + TICK_GAP + widest + 0.6 * LABEL_SIZE + 1.2 * LABEL_SIZE
}

/// Draws the bar at `x` beside `plot`, its ticks, lines at the contour `levels`, and
/// the title `label`.
pub fn draw(
    canvas: &mut Canvas,
    colours: &ColourScale,
    ticks: &[Tick],
    levels: &[&Tick],
    x: f32,
    plot: Rect,
    label: &str,
) {
    let bar = Rect::new(x, plot.y0, x + BAR, plot.y1);
    let (rows, colours_of): (Vec<f32>, Vec<[u8; 3]>) = match colours.range {
        Some((lo, hi)) => {
            let rows = (0..=STEPS).map(|k| bar.y1 - bar.height() * k as f32 / STEPS as f32).collect();
            let c =
                (0..STEPS).map(|k| colours.colour(Some(lo + (hi - lo) * (k as f64 + 0.5) / STEPS as f64)));
            (rows, c.collect())
        }
        None => (vec![bar.y1, bar.y0], vec![NO_DESIGN]),
    };
    canvas.cells(Cells { cols: vec![bar.x0, bar.x1], rows, colours: colours_of });
    for l in levels {
        let mut line = Path::new();
        line.move_to(bar.x0, snap(l.pos));
        line.line_to(bar.x1, snap(l.pos));
        let ink = contrast_ink(colours.colour(Some(l.value)));
        canvas.stroke(
            line,
            Stroke { width: 0.8, colour: Colour::with_alpha(ink, 0.75), dash: None, round: false },
        );
    }
    canvas.stroke(Path::rect(bar), Stroke::solid(0.8, FRAME));
    let mut marks = Path::new();
    let style = TextStyle::new(TICK_SIZE, Align::Start);
    for t in ticks {
        marks.move_to(bar.x1, snap(t.pos));
        marks.line_to(bar.x1 + TICK, snap(t.pos));
        canvas.text(&t.label, bar.x1 + TICK + TICK_GAP, t.pos, style);
    }
    canvas.stroke(marks, Stroke::solid(0.8, FRAME));
    let widest = ticks.iter().map(|t| font().width(&t.label, TICK_SIZE)).fold(0.0f32, f32::max);
    let title_x = bar.x1 + TICK + TICK_GAP + widest + 0.6 * LABEL_SIZE + 0.5 * LABEL_SIZE;
    let size = LABEL_SIZE.min(LABEL_SIZE * bar.height() / font().width(label, LABEL_SIZE).max(1e-3));
    canvas.text(label, title_x, (bar.y0 + bar.y1) / 2.0, TextStyle::new(size, Align::Centre).angle(90.0));
}
