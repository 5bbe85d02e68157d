//! The Pareto-front PNG of mission mode: hover figure of merit against cruise power,
//! every point of the front, the attainable boundary as a staircase, both ends labelled
//! with their design index and the optimum starred when it lies on the front. Uses the
//! heatmap renderer's canvas, font and tick rules.

use super::xy::XyPlot;
use super::{solid, Align, Canvas, Direction, TextStyle, FONT_BYTES, HEIGHT, INK, LEGEND_SIZE, WIDTH};
use ab_glyph::FontRef;
use anyhow::{bail, Context, Result};
use std::path::Path;
use tiny_skia::{FillRule, PathBuilder, Pixmap, Stroke, Transform};

/// What the Pareto picture shows.
pub struct ParetoPicture<'a> {
    /// Title line.
    pub title: &'a str,
    /// Horizontal axis title (cruise power, with its definition and unit).
    pub x_label: &'a str,
    /// The front: (cruise power [kW], figure of merit, design index), by increasing power.
    pub points: &'a [(f64, f64, u64)],
    /// Position in `points` of the optimum (row 1 of `optimum.csv`), when on the front.
    pub optimum: Option<usize>,
    /// The objective the optimum is best by, e.g. `min:mission_power_kw`.
    pub objective: &'a str,
}

const POINT: [u8; 3] = [68, 114, 196];
const STAIR: [u8; 3] = [150, 150, 150];

/// The plotted range of `values`: their span padded by 6 % on each side (a single value
/// gets 5 % of its magnitude, or 1e-3, either way).
fn padded_range(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(f64::NEG_INFINITY, f64::max);
    let pad = if hi > lo { 0.06 * (hi - lo) } else { (0.05 * lo.abs()).max(1e-3) };
    (lo - pad, hi + pad)
}

/// Renders `pic` to a PNG file at `path` (1000 x 750 px).
pub fn write_pareto_png(path: &Path, pic: &ParetoPicture) -> Result<()> {
    let n = pic.points.len();
    if n == 0 || pic.optimum.is_some_and(|k| k >= n) {
        bail!("a Pareto picture needs at least one point (and the optimum among them)");
    }
    if pic.points.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
        bail!("a Pareto picture needs finite points");
    }
    let font = FontRef::try_from_slice(FONT_BYTES).context("loading the embedded font")?;
    let pixmap = Pixmap::new(WIDTH, HEIGHT).context("allocating the Pareto pixmap")?;
    let mut canvas = Canvas { pixmap, font };
    canvas.pixmap.fill(tiny_skia::Color::WHITE);
    let plot = XyPlot {
        left: 110.0,
        top: 64.0,
        right: WIDTH as f32 - 40.0,
        bottom: HEIGHT as f32 - 104.0,
        x: padded_range(pic.points.iter().map(|p| p.0)),
        y: padded_range(pic.points.iter().map(|p| p.1)),
    };
    let (right, bottom) = (plot.right, plot.bottom);
    let px = |kw: f64| plot.px(kw);
    let py = |fm: f64| plot.py(fm);
    // The attainable boundary: the best figure of merit at up to a given cruise power
    // steps up at each point of the front, and holds to the right edge after the last.
    let mut pb = PathBuilder::new();
    pb.move_to(px(pic.points[0].0), py(pic.points[0].1));
    for w in pic.points.windows(2) {
        pb.line_to(px(w[1].0), py(w[0].1));
        pb.line_to(px(w[1].0), py(w[1].1));
    }
    pb.line_to(right, py(pic.points[n - 1].1));
    if let Some(path) = pb.finish() {
        let stroke = Stroke { width: 1.5, ..Stroke::default() };
        canvas.pixmap.stroke_path(&path, &solid(STAIR), &stroke, Transform::identity(), None);
    }
    let radius = if n > 60 { 3.5 } else { 5.0 };
    for p in pic.points {
        if let Some(path) = PathBuilder::from_circle(px(p.0), py(p.1), radius) {
            let id = Transform::identity();
            canvas.pixmap.fill_path(&path, &solid(POINT), FillRule::Winding, id, None);
            let stroke = Stroke { width: 1.0, ..Stroke::default() };
            canvas.pixmap.stroke_path(&path, &solid(INK), &stroke, id, None);
        }
    }
    if let Some(k) = pic.optimum {
        canvas.star(px(pic.points[k].0), py(pic.points[k].1), 11.0);
    }
    // The two ends: least cruise power (right of it) and best figure of merit (left of
    // it), below the point where there is room (the dominated region), else above.
    let (first, last) = (pic.points[0], pic.points[n - 1]);
    let label_y = |y: f32| if y + 50.0 < bottom { y + 32.0 } else { y - 32.0 };
    canvas.boxed_text(
        &format!("least cruise power: design {}", first.2),
        px(first.0) + 12.0,
        label_y(py(first.1)),
        Align::Start,
        LEGEND_SIZE,
    );
    if n > 1 {
        canvas.boxed_text(
            &format!("best hover FM: design {}", last.2),
            px(last.0) - 12.0,
            label_y(py(last.1)),
            Align::End,
            LEGEND_SIZE,
        );
    }
    plot.draw_axes(&mut canvas, pic.title, pic.x_label, "hover figure of merit [-]");
    // Legend, in the lower right corner (the dominated region).
    let legend = TextStyle::new(LEGEND_SIZE, Align::End, Direction::Horizontal);
    let (lx, ly) = (right - 16.0, bottom - 20.0);
    canvas.text("grey line: the best hover FM within a cruise power", lx, ly, legend);
    if pic.optimum.is_some() {
        let text = format!("star: the optimum by {} (optimum.csv row 1)", pic.objective);
        canvas.text(&text, lx, ly - 24.0, legend);
    }
    let bytes = canvas.pixmap.encode_png().context("encoding the Pareto PNG")?;
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}
