//! The power-curve PNG of forward flight: power against advance ratio for one design,
//! the breakdown stacked (induced, profile, parasite), best endurance and best range
//! marked. Uses the heatmap renderer's canvas, font and tick rules.

use super::xy::XyPlot;
use super::LEGEND_SIZE;
use super::{solid, trim_zeros, Align, Canvas, Direction, TextStyle, FONT_BYTES, HEIGHT, INK, WIDTH};
use ab_glyph::FontRef;
use anyhow::{bail, Context, Result};
use std::path::Path;
use tiny_skia::{FillRule, PathBuilder, Pixmap, Stroke, Transform};

/// What the power-curve picture shows.
pub struct PowerCurvePicture<'a> {
    /// Title line.
    pub title: &'a str,
    /// Advance ratios, increasing.
    pub mu: &'a [f64],
    /// Induced (plus climb) power [kW] at each advance ratio.
    pub induced_kw: &'a [f64],
    /// Profile power [kW].
    pub profile_kw: &'a [f64],
    /// Parasite (propulsive) power [kW]; parts below zero are drawn as zero in the stack
    /// and lower the total line.
    pub parasite_kw: &'a [f64],
    /// Index of the best-endurance (minimum power) point.
    pub endurance: usize,
    /// Index of the best-range (minimum power / mu) point.
    pub range: usize,
}

const INDUCED: [u8; 3] = [68, 114, 196];
const PROFILE: [u8; 3] = [112, 173, 71];
const PARASITE: [u8; 3] = [237, 125, 49];

/// Renders `pic` to a PNG file at `path` (1000 x 750 px).
pub fn write_power_curve_png(path: &Path, pic: &PowerCurvePicture) -> Result<()> {
    let n = pic.mu.len();
    if n < 2 || [pic.induced_kw.len(), pic.profile_kw.len(), pic.parasite_kw.len()].iter().any(|&l| l != n) {
        bail!("a power curve needs at least two points and one value of each part per point");
    }
    let font = FontRef::try_from_slice(FONT_BYTES).context("loading the embedded font")?;
    let pixmap = Pixmap::new(WIDTH, HEIGHT).context("allocating the power-curve pixmap")?;
    let mut canvas = Canvas { pixmap, font };
    canvas.pixmap.fill(tiny_skia::Color::WHITE);
    // Stacked parts, each clamped at zero for the drawing.
    let parts = [pic.induced_kw, pic.profile_kw, pic.parasite_kw];
    let mut stacks = vec![vec![0.0f64; n]; 4];
    for k in 0..3 {
        for i in 0..n {
            stacks[k + 1][i] = stacks[k][i] + parts[k][i].max(0.0);
        }
    }
    // The total line is the true sum (a negative part lowers it below the stack).
    let total: Vec<f64> = (0..n).map(|i| parts.iter().map(|p| p[i]).sum()).collect();
    let y_max = total.iter().chain(&stacks[3]).copied().fold(0.0f64, f64::max) * 1.1;
    let x_max = pic.mu[n - 1];
    if !(y_max > 0.0 && x_max > 0.0) {
        bail!("a power curve needs positive power and advance ratios");
    }
    let plot = XyPlot {
        left: 110.0,
        top: 64.0,
        right: WIDTH as f32 - 230.0,
        bottom: HEIGHT as f32 - 104.0,
        x: (0.0, x_max),
        y: (0.0, y_max),
    };
    let (top, right) = (plot.top, plot.right);
    let px = |mu: f64| plot.px(mu);
    let py = |p: f64| plot.py(p);
    for k in (0..3).rev() {
        let mut pb = PathBuilder::new();
        pb.move_to(px(pic.mu[0]), py(stacks[k][0]));
        for (&mu, &p) in pic.mu.iter().zip(&stacks[k + 1]) {
            pb.line_to(px(mu), py(p));
        }
        for (&mu, &p) in pic.mu.iter().zip(&stacks[k]).rev() {
            pb.line_to(px(mu), py(p));
        }
        pb.close();
        if let Some(path) = pb.finish() {
            let colour = [INDUCED, PROFILE, PARASITE][k];
            canvas.pixmap.fill_path(&path, &solid(colour), FillRule::Winding, Transform::identity(), None);
        }
    }
    let stroke = |width: f32| Stroke { width, ..Stroke::default() };
    let mut pb = PathBuilder::new();
    pb.move_to(px(pic.mu[0]), py(total[0]));
    for (&mu, &p) in pic.mu.iter().zip(&total).skip(1) {
        pb.line_to(px(mu), py(p));
    }
    if let Some(path) = pb.finish() {
        canvas.pixmap.stroke_path(&path, &solid(INK), &stroke(2.5), Transform::identity(), None);
    }
    // Best range: the tangent from the origin through its point.
    let (mr, pr) = (pic.mu[pic.range], total[pic.range]);
    if mr > 0.0 {
        let slope = pr / mr;
        let end = x_max.min(y_max / slope);
        let mut pb = PathBuilder::new();
        pb.move_to(px(0.0), py(0.0));
        pb.line_to(px(end), py(slope * end));
        if let Some(path) = pb.finish() {
            let dash = Stroke {
                width: 1.5,
                dash: tiny_skia::StrokeDash::new(vec![8.0, 6.0], 0.0),
                ..Stroke::default()
            };
            canvas.pixmap.stroke_path(&path, &solid(INK), &dash, Transform::identity(), None);
        }
    }
    for (i, label) in [(pic.endurance, "best endurance"), (pic.range, "best range")] {
        let (x, y) = (px(pic.mu[i]), py(total[i]));
        canvas.star(x, y, 11.0);
        canvas.boxed_text(
            &format!("{label}, mu = {}", trim_zeros(&format!("{:.3}", pic.mu[i]))),
            x,
            y - 30.0,
            Align::Centre,
            LEGEND_SIZE,
        );
    }
    plot.draw_axes(&mut canvas, pic.title, "advance ratio mu [-]", "shaft power [kW]");
    // Legend.
    let legend = TextStyle::new(LEGEND_SIZE, Align::Start, Direction::Horizontal);
    let lx = right + 24.0;
    for (k, (colour, name)) in
        [(PARASITE, "parasite"), (PROFILE, "profile"), (INDUCED, "induced + climb")].iter().enumerate()
    {
        let y = top + 20.0 + 30.0 * k as f32;
        canvas.rect(lx, y - 9.0, lx + 18.0, y + 9.0, *colour);
        canvas.text(name, lx + 26.0, y, legend);
    }
    let y = top + 20.0 + 90.0;
    canvas.rect(lx, y - 1.5, lx + 18.0, y + 1.5, INK);
    canvas.text("total", lx + 26.0, y, legend);
    let bytes = canvas.pixmap.encode_png().context("encoding the power-curve PNG")?;
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}
