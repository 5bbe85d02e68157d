//! The line chart (`[[output.plot]]`): one x axis, one y axis, several labelled series
//! with a marker at each data point (a missing value breaks the line), nice ticks, and a
//! legend inside the plot where it covers no data, else beside it.

use super::canvas::{Canvas, Colour, Path, Point, Rect, Rgb, Stroke};
use super::colormap::ColourMap;
use super::figure::{blank, titles, HEIGHT, LEGEND_SIZE, MARGIN, WIDTH};
use super::legend::{Entry, Key, Legend};
use super::marks::Marker;
use super::place::{legend_spots, Occupied};
use super::ticks::padded;
use super::xy::{Axes, AxisSpec};
use anyhow::{bail, Result};

/// One series: its name in the legend and its points.
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    /// Legend text, e.g. "0.08".
    pub name: &'a str,
    /// Points `(x, y)` in drawing order; a `None` y is a gap (the line breaks there).
    pub points: &'a [(f64, Option<f64>)],
}

/// Everything a line chart shows.
#[derive(Clone, Copy, Debug)]
pub struct LineChart<'a> {
    /// Title line.
    pub title: &'a str,
    /// Line under the title; empty for none.
    pub subtitle: &'a str,
    /// Horizontal axis title with unit, e.g. "Thrust coefficient CT".
    pub x_label: &'a str,
    /// Vertical axis title with unit, e.g. "Figure of merit".
    pub y_label: &'a str,
    /// Title of the legend (what tells the series apart, e.g. "Solidity"); empty for
    /// none.
    pub legend_title: &'a str,
    /// The series.
    pub series: &'a [Series<'a>],
}

/// matplotlib's tab10 colour cycle.
const TAB10: [Rgb; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

/// Colour and marker of series `k` of `n`: tab10 and the marker cycle for up to ten
/// series, viridis by position (they are usually ordered values) for more.
fn look(k: usize, n: usize) -> (Rgb, Marker) {
    let colour = if n <= TAB10.len() {
        TAB10[k]
    } else {
        ColourMap::Sequential.sample(0.9 * k as f64 / (n - 1) as f64)
    };
    (colour, Marker::CYCLE[(k + k / TAB10.len()) % Marker::CYCLE.len()])
}

/// Marker size for a series of `n` points: smaller where they crowd.
fn marker_size(n: usize) -> f32 {
    match n {
        0..=30 => 3.2,
        31..=80 => 2.2,
        _ => 1.5,
    }
}

/// The finite points of a series.
fn finite<'a>(s: &'a Series) -> impl Iterator<Item = (f64, f64)> + 'a {
    s.points.iter().filter_map(|&(x, y)| y.map(|y| (x, y))).filter(|(x, y)| x.is_finite() && y.is_finite())
}

/// The pieces of a series' line on the canvas (split at gaps).
fn pieces(s: &Series, axes: &Axes) -> Vec<Vec<Point>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in s.points {
        match y.filter(|y| y.is_finite() && x.is_finite()) {
            Some(y) => out.last_mut().expect("one piece").push(Point { x: axes.px(x), y: axes.py(y) }),
            None if out.last().is_some_and(|p| !p.is_empty()) => out.push(Vec::new()),
            None => {}
        }
    }
    out.retain(|p| !p.is_empty());
    out
}

/// The data of the chart as boxes a legend must not cover.
fn occupancy(chart: &LineChart, axes: &Axes) -> Occupied {
    let mut o = Occupied::new();
    for s in chart.series {
        for piece in pieces(s, axes) {
            o.add_polyline(&piece, 3.0);
        }
    }
    o
}

/// The smallest and largest of `values`, `None` when there are none.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |r, v| Some(r.map_or((v, v), |(lo, hi): (f64, f64)| (lo.min(v), hi.max(v)))))
}

/// Renders `chart` onto a new canvas. The x axis spans every point given; where no value
/// is finite (every design of the chart failed) the axes are drawn empty.
pub fn render_line_chart(chart: &LineChart) -> Result<Canvas> {
    let xs = chart.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).filter(|x| x.is_finite());
    let Some((x0, x1)) = extent(xs) else { bail!("a line chart needs at least one point") };
    let (y0, y1) = extent(chart.series.iter().flat_map(finite).map(|p| p.1)).unwrap_or((0.0, 1.0));
    let ((x0, x1), (y0, y1)) = (padded(x0, x1, 0.04), padded(y0, y1, 0.06));
    let mut canvas = blank();
    let top = titles(&mut canvas, chart.title, chart.subtitle);
    let n = chart.series.len();
    let entries = chart
        .series
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let (colour, marker) = look(k, n);
            Entry::new(Key::Line(Stroke::solid(1.5, colour), Some((marker, colour))), s.name)
        })
        .collect();
    let title = (!chart.legend_title.is_empty()).then(|| chart.legend_title.to_string());
    let mut legend = Legend { entries, title, size: LEGEND_SIZE }.fit_width(0.3 * WIDTH);
    let layout = |right: f32| {
        let area = Rect::new(MARGIN, top, right, HEIGHT - MARGIN);
        Axes::new(area, AxisSpec::linear(x0, x1, chart.x_label), AxisSpec::linear(y0, y1, chart.y_label))
    };
    let mut axes = layout(WIDTH - MARGIN - 8.0);
    let (w, h) = legend.box_size();
    if h > axes.plot.height() {
        legend.size *= axes.plot.height() / h;
    }
    let (w, h) = if h > axes.plot.height() { legend.box_size() } else { (w, h) };
    let spots = legend_spots(axes.plot, w, h, 6.0);
    let occupied = occupancy(chart, &axes);
    let inside = spots.into_iter().find(|r| occupied.is_free(r));
    let spot = inside.unwrap_or_else(|| {
        // Beside the plot, at its top.
        axes = layout(WIDTH - MARGIN - w - 10.0);
        Rect::new(axes.plot.x1 + 10.0, axes.plot.y0, axes.plot.x1 + 10.0 + w, axes.plot.y0 + h)
    });
    axes.draw_grid(&mut canvas);
    for (k, s) in chart.series.iter().enumerate() {
        let (colour, marker) = look(k, n);
        let stroke = Stroke { width: 1.5, colour: Colour::opaque(colour), dash: None, round: true };
        for piece in pieces(s, &axes) {
            if piece.len() > 1 {
                canvas.stroke(Path::polyline(&piece), stroke.clone());
            }
            let size = marker_size(s.points.len());
            for p in &piece {
                marker.draw(&mut canvas, p.x, p.y, size, colour);
            }
        }
    }
    axes.draw(&mut canvas);
    legend.draw_box(&mut canvas, spot);
    Ok(canvas)
}
