//! The Pareto-front picture of mission mode: hover figure of merit against cruise
//! power, every point of the front, the attainable boundary as a staircase, both ends
//! labelled with their design index, the optimum starred when it lies on the front, and
//! a legend where it covers no data.

use super::canvas::{Canvas, Path, Point, Rect, Stroke};
use super::figure::{blank, titles, HEIGHT, LEGEND_SIZE, MARGIN, WIDTH};
use super::legend::{Entry, Key, Legend};
use super::marks::{boxed_text, label_box, star, Marker};
use super::place::{beside, legend_spots, Occupied};
use super::ticks::padded;
use super::xy::{Axes, AxisSpec};
use anyhow::{bail, Result};

/// What the Pareto picture shows.
#[derive(Clone, Copy, Debug)]
pub struct ParetoPicture<'a> {
    /// Title line.
    pub title: &'a str,
    /// Line under the title; empty for none.
    pub subtitle: &'a str,
    /// Horizontal axis title (cruise power, with its definition and unit).
    pub x_label: &'a str,
    /// Vertical axis title, e.g. "Hover figure of merit".
    pub y_label: &'a str,
    /// The front: (cruise power in kW, figure of merit, design index), by increasing power.
    pub points: &'a [(f64, f64, u64)],
    /// Position in `points` of the optimum (row 1 of `optimum.csv`), when on the front.
    pub optimum: Option<usize>,
    /// Legend text of the optimum's star, e.g. "Optimum by min mission power".
    pub optimum_legend: &'a str,
}

/// Colour of the front's points.
const POINT: [u8; 3] = [31, 119, 180];
/// Colour of the staircase.
const STAIR: [u8; 3] = [140, 140, 140];

/// Renders `pic` onto a new canvas.
pub fn render_pareto(pic: &ParetoPicture) -> Result<Canvas> {
    let n = pic.points.len();
    if n == 0 || pic.optimum.is_some_and(|k| k >= n) {
        bail!("a Pareto picture needs at least one point (and the optimum among them)");
    }
    if pic.points.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
        bail!("a Pareto picture needs finite points");
    }
    let range = |f: fn(&(f64, f64, u64)) -> f64, pad: f64| {
        let lo = pic.points.iter().map(f).fold(f64::INFINITY, f64::min);
        let hi = pic.points.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        padded(lo, hi, pad)
    };
    // More room above and below: the ends' labels go there.
    let ((x0, x1), (y0, y1)) = (range(|p| p.0, 0.06), range(|p| p.1, 0.1));
    let mut canvas = blank();
    let top = titles(&mut canvas, pic.title, pic.subtitle);
    let area = Rect::new(MARGIN, top, WIDTH - MARGIN - 8.0, HEIGHT - MARGIN);
    let axes = Axes::new(area, AxisSpec::linear(x0, x1, pic.x_label), AxisSpec::linear(y0, y1, pic.y_label));
    axes.draw_grid(&mut canvas);
    let pt = |p: &(f64, f64, u64)| Point { x: axes.px(p.0), y: axes.py(p.1) };
    // The attainable boundary: the best figure of merit at up to a given cruise power
    // steps up at each point of the front, and holds to the right edge after the last.
    let mut stair = vec![pt(&pic.points[0])];
    for w in pic.points.windows(2) {
        stair.push(Point { x: axes.px(w[1].0), y: axes.py(w[0].1) });
        stair.push(pt(&w[1]));
    }
    stair.push(Point { x: axes.plot.x1, y: axes.py(pic.points[n - 1].1) });
    canvas.stroke(Path::polyline(&stair), Stroke::solid(1.2, STAIR));
    let mut occupied = Occupied::new();
    occupied.add_polyline(&stair, 2.0);
    let radius = if n > 60 { 2.5 } else { 3.5 };
    for p in pic.points {
        let q = pt(p);
        Marker::Circle.draw(&mut canvas, q.x, q.y, radius, POINT);
        occupied.add(Rect::centred(q.x, q.y, 2.0 * radius + 2.0, 2.0 * radius + 2.0));
    }
    if let Some(k) = pic.optimum {
        let q = pt(&pic.points[k]);
        star(&mut canvas, q.x, q.y, 8.0);
        occupied.add(Rect::centred(q.x, q.y, 18.0, 18.0));
    }
    let bounds = axes.plot.inflate(-3.0);
    let (first, last) = (pic.points[0], pic.points[n - 1]);
    let mut ends = vec![(first, format!("least cruise power: design {}", first.2), true)];
    if n > 1 {
        ends.push((last, format!("best hover FM: design {}", last.2), false));
    }
    for (p, text, rightwards) in ends {
        let q = pt(&p);
        let (w, h) = label_box(&text, LEGEND_SIZE);
        // Reaching inwards from the point: the first under it (the dominated region, where
        // no point lies), the last over it (no design has a better figure of merit);
        // else anywhere beside it.
        let x0 = if rightwards { q.x - 6.0 } else { q.x + 6.0 - w };
        let gap = radius + 4.0;
        let under = Rect::new(x0, q.y + gap, x0 + w, q.y + gap + h);
        let over = Rect::new(x0, q.y - gap - h, x0 + w, q.y - gap);
        let mut spots = if rightwards { vec![under, over] } else { vec![over, under] };
        spots.extend(beside(q.x, q.y, radius + 6.0, w, h));
        if let Some(r) =
            occupied.take_first(spots.clone(), bounds).or_else(|| occupied.take_best(spots, bounds))
        {
            boxed_text(&mut canvas, &text, r, LEGEND_SIZE);
        }
    }
    axes.draw(&mut canvas);
    draw_legend(&mut canvas, pic, &axes, &mut occupied);
    Ok(canvas)
}

/// The legend of the points, the staircase and the star, where it covers the least.
fn draw_legend(canvas: &mut Canvas, pic: &ParetoPicture, axes: &Axes, occupied: &mut Occupied) {
    let mut entries = vec![
        Entry::new(Key::Marker(Marker::Circle, POINT), "Pareto-optimal design"),
        Entry::new(Key::Line(Stroke::solid(1.2, STAIR), None), "best hover FM within a cruise power"),
    ];
    if pic.optimum.is_some() {
        entries.push(Entry::new(Key::Star, pic.optimum_legend));
    }
    let legend = Legend { entries, title: None, size: LEGEND_SIZE }.fit_width(0.8 * axes.plot.width());
    let (w, h) = legend.box_size();
    // Lower right first: the dominated region.
    let mut spots = legend_spots(axes.plot, w, h, 6.0);
    spots.swap(0, 3);
    if let Some(r) = occupied.take_best(spots, axes.plot) {
        legend.draw_box(canvas, r);
    }
}
