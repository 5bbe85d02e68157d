//! The power-curve picture of forward flight: power against advance ratio for one
//! design, the breakdown stacked (induced, profile, parasite), the total as a line,
//! best endurance and best range starred (the range tangent from the origin dashed),
//! and a legend where it covers no data.

use super::canvas::{Canvas, Colour, Path, Point, Rect, Stroke, INK};
use super::figure::{blank, titles, HEIGHT, LEGEND_SIZE, MARGIN, WIDTH};
use super::legend::{Entry, Key, Legend};
use super::marks::{boxed_text, label_box, star};
use super::place::{beside, legend_spots, Occupied};
use super::ticks::format_value;
use super::xy::{Axes, AxisSpec};
use anyhow::{bail, Result};

/// What the power-curve picture shows.
#[derive(Clone, Copy, Debug)]
pub struct PowerCurvePicture<'a> {
    /// Title line.
    pub title: &'a str,
    /// Line under the title; empty for none.
    pub subtitle: &'a str,
    /// Horizontal axis title, e.g. "Advance ratio μ".
    pub x_label: &'a str,
    /// Vertical axis title, e.g. "Shaft power, kW".
    pub y_label: &'a str,
    /// Advance ratios, increasing.
    pub mu: &'a [f64],
    /// Induced (plus climb) power in kW at each advance ratio.
    pub induced_kw: &'a [f64],
    /// Profile power in kW.
    pub profile_kw: &'a [f64],
    /// Parasite (propulsive) power in kW; parts below zero are drawn as zero in the stack
    /// and lower the total line.
    pub parasite_kw: &'a [f64],
    /// Index of the best-endurance (minimum power) point.
    pub endurance: usize,
    /// Index of the best-range (minimum power / mu) point.
    pub range: usize,
}

/// Colours of the stacked parts: induced, profile, parasite (matplotlib's tab10).
const PARTS: [[u8; 3]; 3] = [[31, 119, 180], [44, 160, 44], [255, 127, 14]];
/// Opacity of the stacked parts.
const PART_ALPHA: f32 = 0.75;

/// Checks the picture's parts agree.
fn validate(pic: &PowerCurvePicture) -> Result<()> {
    let n = pic.mu.len();
    if n < 2 || [pic.induced_kw.len(), pic.profile_kw.len(), pic.parasite_kw.len()].iter().any(|&l| l != n) {
        bail!("a power curve needs at least two points and one value of each part per point");
    }
    if pic.endurance >= n || pic.range >= n {
        bail!("a power curve's best points must be among its points");
    }
    Ok(())
}

/// Renders `pic` onto a new canvas.
pub fn render_power_curve(pic: &PowerCurvePicture) -> Result<Canvas> {
    validate(pic)?;
    let n = pic.mu.len();
    let parts = [pic.induced_kw, pic.profile_kw, pic.parasite_kw];
    // Stacked parts, each clamped at zero for the drawing.
    let mut stacks = vec![vec![0.0f64; n]; 4];
    for k in 0..3 {
        for i in 0..n {
            stacks[k + 1][i] = stacks[k][i] + parts[k][i].max(0.0);
        }
    }
    // The total line is the true sum (a negative part lowers it below the stack).
    let total: Vec<f64> = (0..n).map(|i| parts.iter().map(|p| p[i]).sum()).collect();
    let y_max = total.iter().chain(&stacks[3]).copied().fold(0.0f64, f64::max) * 1.08;
    let x_max = pic.mu[n - 1];
    if !(y_max > 0.0 && x_max > 0.0 && y_max.is_finite()) {
        bail!("a power curve needs positive power and advance ratios");
    }
    let mut canvas = blank();
    let top = titles(&mut canvas, pic.title, pic.subtitle);
    let area = Rect::new(MARGIN, top, WIDTH - MARGIN - 8.0, HEIGHT - MARGIN);
    let axes =
        Axes::new(area, AxisSpec::linear(0.0, x_max, pic.x_label), AxisSpec::linear(0.0, y_max, pic.y_label));
    axes.draw_grid(&mut canvas);
    let pt = |mu: f64, p: f64| Point { x: axes.px(mu), y: axes.py(p) };
    for k in (0..3).rev() {
        let mut outline: Vec<Point> = pic.mu.iter().zip(&stacks[k + 1]).map(|(&m, &p)| pt(m, p)).collect();
        outline.extend(pic.mu.iter().zip(&stacks[k]).rev().map(|(&m, &p)| pt(m, p)));
        canvas.fill(Path::polygon(&outline), Colour::with_alpha(PARTS[k], PART_ALPHA));
    }
    let line: Vec<Point> = pic.mu.iter().zip(&total).map(|(&m, &p)| pt(m, p)).collect();
    canvas.stroke(
        Path::polyline(&line),
        Stroke { width: 1.8, colour: Colour::opaque(INK), dash: None, round: true },
    );
    let mut occupied = Occupied::new();
    // The stack covers everything under the total.
    for w in line.windows(2) {
        occupied.add(Rect::new(w[0].x, w[0].y.min(w[1].y), w[1].x, axes.plot.y1));
    }
    occupied.add_polyline(&line, 3.0);
    let tangent = range_tangent(pic, &total, &axes, x_max, y_max);
    if let Some(t) = &tangent {
        let dash = Stroke { width: 1.1, colour: Colour::opaque(INK), dash: Some([5.0, 3.5]), round: false };
        canvas.stroke(Path::polyline(t), dash);
        occupied.add_polyline(t, 2.0);
    }
    let bounds = axes.plot.inflate(-3.0);
    for i in [pic.endurance, pic.range] {
        let p = pt(pic.mu[i], total[i]);
        occupied.add(Rect::centred(p.x, p.y, 16.0, 16.0));
        star(&mut canvas, p.x, p.y, 7.0);
    }
    for (i, name) in [(pic.endurance, "best endurance"), (pic.range, "best range")] {
        let p = pt(pic.mu[i], total[i]);
        let text = format!("{name}, μ = {}", format_value(pic.mu[i]));
        let (w, h) = label_box(&text, LEGEND_SIZE);
        let mut spots = beside(p.x, p.y, 9.0, w, h);
        spots.rotate_left(2); // above first: the curve's stack lies below
        if let Some(r) =
            occupied.take_first(spots.clone(), bounds).or_else(|| occupied.take_best(spots, bounds))
        {
            boxed_text(&mut canvas, &text, r, LEGEND_SIZE);
        }
    }
    axes.draw(&mut canvas);
    draw_legend(&mut canvas, &axes, tangent.is_some(), &mut occupied);
    Ok(canvas)
}

/// The best-range tangent from the origin through the best-range point, to the plot's
/// edge; `None` at zero advance ratio.
fn range_tangent(
    pic: &PowerCurvePicture,
    total: &[f64],
    axes: &Axes,
    x_max: f64,
    y_max: f64,
) -> Option<Vec<Point>> {
    let (mr, pr) = (pic.mu[pic.range], total[pic.range]);
    if mr <= 0.0 {
        return None;
    }
    let slope = pr / mr;
    let end = if slope > 0.0 { x_max.min(y_max / slope) } else { x_max };
    Some(vec![Point { x: axes.px(0.0), y: axes.py(0.0) }, Point { x: axes.px(end), y: axes.py(slope * end) }])
}

/// The legend of the parts, the total, the tangent and the stars, where it covers the
/// least.
fn draw_legend(canvas: &mut Canvas, axes: &Axes, tangent: bool, occupied: &mut Occupied) {
    let mut entries = vec![
        Entry::new(Key::Swatch(blend(PARTS[2])), "parasite"),
        Entry::new(Key::Swatch(blend(PARTS[1])), "profile"),
        Entry::new(Key::Swatch(blend(PARTS[0])), "induced + climb"),
        Entry::new(Key::Line(Stroke::solid(1.8, INK), None), "total"),
    ];
    if tangent {
        let dash = Stroke { width: 1.1, colour: Colour::opaque(INK), dash: Some([5.0, 3.5]), round: false };
        entries.push(Entry::new(Key::Line(dash, None), "best-range tangent"));
    }
    let legend = Legend { entries, title: None, size: LEGEND_SIZE }.fit_width(0.8 * axes.plot.width());
    let (w, h) = legend.box_size();
    let spots = legend_spots(axes.plot, w, h, 6.0);
    if let Some(r) = occupied.take_best(spots, axes.plot) {
        legend.draw_box(canvas, r);
    }
}

/// `rgb` at [`PART_ALPHA`] over white, as the stack shows it.
fn blend(rgb: [u8; 3]) -> [u8; 3] {
    rgb.map(|c| (f32::from(c) * PART_ALPHA + 255.0 * (1.0 - PART_ALPHA)).round() as u8)
}
