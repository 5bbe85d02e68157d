//! The Pareto-front PNG of mission mode: hover figure of merit against cruise power,
//! every point of the front, the attainable boundary as a staircase, both ends labelled
//! with their design index and the optimum starred when it lies on the front. Uses the
//! heatmap renderer's canvas, font and tick rules.

use super::{
    format_number, nice_step, solid, Align, Canvas, Direction, TextStyle, FONT_BYTES, FRAME, HEIGHT, INK,
    WIDTH,
};
use super::{AXIS_TITLE_SIZE, LEGEND_SIZE, TICK_SIZE, TITLE_SIZE};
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

/// Tick values, multiples of a nice step, within `lo..=hi`, labelled.
fn ticks(lo: f64, hi: f64) -> Vec<(f64, String)> {
    let step = nice_step(hi - lo);
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            (v, format_number(v, step))
        })
        .collect()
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
    let (x_lo, x_hi) = padded_range(pic.points.iter().map(|p| p.0));
    let (y_lo, y_hi) = padded_range(pic.points.iter().map(|p| p.1));
    let (left, top, right, bottom) = (110.0f32, 64.0f32, WIDTH as f32 - 40.0, HEIGHT as f32 - 104.0);
    let px = |kw: f64| left + (right - left) * ((kw - x_lo) / (x_hi - x_lo)) as f32;
    let py = |fm: f64| bottom - (bottom - top) * ((fm - y_lo) / (y_hi - y_lo)) as f32;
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
    // Axes, ticks, titles.
    canvas.frame(left, top, right, bottom, FRAME);
    let tick = TextStyle::new(TICK_SIZE, Align::Centre, Direction::Horizontal);
    for (v, t) in ticks(x_lo, x_hi) {
        canvas.rect(px(v) - 0.5, bottom, px(v) + 0.5, bottom + 6.0, FRAME);
        canvas.text(&t, px(v), bottom + 18.0, tick);
    }
    let ytick = TextStyle::new(TICK_SIZE, Align::End, Direction::Horizontal);
    for (v, t) in ticks(y_lo, y_hi) {
        canvas.rect(left - 6.0, py(v) - 0.5, left, py(v) + 0.5, FRAME);
        canvas.text(&t, left - 10.0, py(v), ytick);
    }
    let title = TextStyle::new(TITLE_SIZE, Align::Centre, Direction::Horizontal).fit(
        &canvas.font,
        pic.title,
        WIDTH as f32 - 40.0,
    );
    canvas.text(pic.title, WIDTH as f32 / 2.0, 32.0, title);
    let axis = TextStyle::new(AXIS_TITLE_SIZE, Align::Centre, Direction::Horizontal).fit(
        &canvas.font,
        pic.x_label,
        right - left,
    );
    canvas.text(pic.x_label, (left + right) / 2.0, bottom + 52.0, axis);
    let up = TextStyle::new(AXIS_TITLE_SIZE, Align::Centre, Direction::Up);
    canvas.text("hover figure of merit [-]", 30.0, (top + bottom) / 2.0, up);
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
