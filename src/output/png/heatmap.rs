//! The heatmap picture of a two-parameter slice: cells at their parameters' true
//! positions (linear or log axes, nice ticks), a colour bar (viridis, or a diverging map
//! for values that change sign), labelled contour lines, the constraint-violating cells
//! hatched, the optimum starred, and a legend under the axes.

use super::canvas::{Canvas, Cells, Colour, Path, Point, Rect, Stroke, TextStyle};
use super::colormap::{contrast_ink, ColourMap, ColourScale};
use super::contour::{contour, label_line, thin, Labelled};
use super::figure::{blank, titles, HEIGHT, LEGEND_SIZE, MARGIN, WIDTH};
use super::legend::{Entry, Key, Legend};
use super::marks::{boxed_text, hatch, label_box, star};
use super::place::{beside, Occupied};
use super::text::Align;
use super::ticks::Tick;
use super::xy::{Axes, AxisSpec};
use anyhow::{bail, Result};

pub(super) mod bar;
mod cell_axis;

use cell_axis::CellAxis;

/// Font size of contour labels.
const CONTOUR_SIZE: f32 = 9.0;
/// Shortest contour line drawn (shorter ones are specks at a corner of the data).
const MIN_CONTOUR: f32 = 6.0;
/// Most labels of one contour level.
const MAX_LABELS: usize = 3;

/// The optimum design's cell, starred, and its legend text.
#[derive(Clone, Copy, Debug)]
pub struct Marker<'a> {
    /// Column (index into `x_values`).
    pub ix: usize,
    /// Row (index into `y_values`).
    pub iy: usize,
    /// Legend text, e.g. "Optimum (max figure of merit within the constraints)".
    pub legend: &'a str,
}

/// Cells where no design meets the constraints, hatched, and the legend saying which.
#[derive(Clone, Copy, Debug)]
pub struct Mask<'a> {
    /// One flag per cell, laid out like `cells`; `true`: no feasible design there.
    pub cells: &'a [bool],
    /// Legend text, e.g. "CT/σ above 0.12 (constraint ct_over_sigma_max)".
    pub legend: &'a str,
}

/// Everything one heatmap picture shows.
#[derive(Clone, Copy, Debug)]
pub struct HeatmapPicture<'a> {
    /// Title, e.g. "Figure of merit, max over taper".
    pub title: &'a str,
    /// Line under the title (e.g. the sweep's name); empty for none.
    pub subtitle: &'a str,
    /// Horizontal axis title with unit, e.g. "Twist, deg".
    pub x_label: &'a str,
    /// Vertical axis title with unit, e.g. "Solidity".
    pub y_label: &'a str,
    /// Colour bar title with unit, e.g. "Figure of merit".
    pub value_label: &'a str,
    /// Column values in sweep order (any order; placed by value).
    pub x_values: &'a [f64],
    /// Row values in sweep order.
    pub y_values: &'a [f64],
    /// Row-major values, `cells[iy * x_values.len() + ix]`; `None` (or a non-finite
    /// value) means no valid design there.
    pub cells: &'a [Option<f64>],
    /// The optimum, starred.
    pub marker: Option<Marker<'a>>,
    /// The cells that break the constraints, hatched.
    pub mask: Option<Mask<'a>>,
    /// The colour map; `None` picks it from the data (diverging when the values change
    /// sign).
    pub colour_map: Option<ColourMap>,
}

/// The picture's geometry and data in plotting order.
struct Plan<'a> {
    /// The picture.
    pic: &'a HeatmapPicture<'a>,
    /// Columns, sorted by value.
    xa: CellAxis,
    /// Rows, sorted by value.
    ya: CellAxis,
    /// The axes.
    axes: Axes,
    /// Values to colours.
    scale: ColourScale,
    /// Colour bar ticks.
    bar_ticks: Vec<Tick>,
    /// Left edge of the colour bar.
    bar_x: f32,
    /// The legend under the axes.
    legend: Legend,
    /// The y of the legend's top.
    legend_top: f32,
}

impl<'a> Plan<'a> {
    /// The value of the cell at sorted position `(i, j)`.
    fn cell(&self, i: usize, j: usize) -> Option<f64> {
        self.pic.cells[self.ya.order[j] * self.xa.len() + self.xa.order[i]].filter(|v| v.is_finite())
    }

    /// The canvas rectangle of the cell at sorted position `(i, j)`.
    fn cell_rect(&self, i: usize, j: usize) -> Rect {
        let (x0, x1) = (self.axes.px(self.xa.edges[i]), self.axes.px(self.xa.edges[i + 1]));
        let (y0, y1) = (self.axes.py(self.ya.edges[j]), self.axes.py(self.ya.edges[j + 1]));
        Rect::new(x0, y0, x1, y1)
    }

    /// The canvas positions of the cell centres: columns and rows.
    fn centres(&self) -> (Vec<f32>, Vec<f32>) {
        let cx = self.xa.centres.iter().map(|&v| self.axes.px(v)).collect();
        let cy = self.ya.centres.iter().map(|&v| self.axes.py(v)).collect();
        (cx, cy)
    }
}

/// The canvas point of grid position `(i, j)` (fractional, between the cell centres
/// `cx`, `cy`).
fn grid_point((cx, cy): &(Vec<f32>, Vec<f32>), i: f64, j: f64) -> Point {
    let lerp = |c: &[f32], t: f64| {
        let k = (t.floor() as usize).min(c.len().saturating_sub(2));
        let f = (t - k as f64) as f32;
        c[k] + f * (c.get(k + 1).copied().unwrap_or(c[k]) - c[k])
    };
    Point { x: lerp(cx, i), y: lerp(cy, j) }
}

/// Checks that the picture's parts agree in size.
fn validate(pic: &HeatmapPicture) -> Result<()> {
    let (nx, ny) = (pic.x_values.len(), pic.y_values.len());
    if nx == 0 || ny == 0 {
        bail!("a heatmap needs at least one x and one y value (got {nx} x {ny})");
    }
    if pic.cells.len() != nx * ny {
        bail!("a heatmap has {} cells, expected {nx} x {ny} = {}", pic.cells.len(), nx * ny);
    }
    if let Some(m) = pic.marker {
        if m.ix >= nx || m.iy >= ny {
            bail!("heatmap marker ({}, {}) lies outside the {nx} x {ny} grid", m.ix, m.iy);
        }
    }
    if let Some(m) = pic.mask {
        if m.cells.len() != nx * ny {
            bail!("a heatmap mask has {} cells, expected {}", m.cells.len(), nx * ny);
        }
    }
    Ok(())
}

/// The legend under the axes: the star, the no-design grey and the hatching, each when
/// the picture shows it.
fn legend(pic: &HeatmapPicture) -> Legend {
    let mut entries = Vec::new();
    if let Some(m) = pic.marker {
        entries.push(Entry::new(Key::Star, m.legend));
    }
    if pic.mask.is_some_and(|m| m.cells.iter().any(|&b| b)) {
        entries.push(Entry::new(Key::Hatch, pic.mask.map_or("", |m| m.legend)));
    }
    if pic.cells.iter().any(|c| !c.is_some_and(f64::is_finite)) {
        entries.push(Entry::new(Key::NoDesign, "no valid design"));
    }
    Legend { entries, title: None, size: LEGEND_SIZE }.fit_width(WIDTH - 2.0 * MARGIN)
}

/// The axis of the cells `a`, titled `title`.
fn spec<'s>(a: &'s CellAxis, title: &'s str) -> AxisSpec<'s> {
    AxisSpec { lo: a.edges[0], hi: a.edges[a.len()], log: a.log, categories: a.categories.as_deref(), title }
}

/// Lays the picture out.
fn plan<'a>(pic: &'a HeatmapPicture<'a>, canvas: &mut Canvas) -> Plan<'a> {
    let top = titles(canvas, pic.title, pic.subtitle);
    let legend = legend(pic);
    let legend_h = legend.rows_height(WIDTH - 2.0 * MARGIN);
    let legend_top = HEIGHT - MARGIN - legend_h;
    let bottom = if legend_h > 0.0 { legend_top - 8.0 } else { HEIGHT - MARGIN };
    let (xa, ya) = (CellAxis::new(pic.x_values), CellAxis::new(pic.y_values));
    let scale = ColourScale::new(pic.cells.iter().filter_map(|c| *c), pic.colour_map);
    // The plot's height does not depend on its width: lay out once to learn it, size
    // the colour bar's labels, then lay out for good.
    let area = |right: f32| Rect::new(MARGIN, top, right, bottom);
    let first = Axes::new(area(WIDTH - MARGIN), spec(&xa, pic.x_label), spec(&ya, pic.y_label));
    let bar_ticks = bar::ticks(&scale, first.plot);
    let right = WIDTH - MARGIN - bar::width(&bar_ticks);
    let axes = Axes::new(area(right), spec(&xa, pic.x_label), spec(&ya, pic.y_label));
    let bar_x = axes.plot.x1 + bar::GAP;
    Plan { pic, xa, ya, axes, scale, bar_ticks, bar_x, legend, legend_top }
}

/// Renders `pic` onto a new canvas.
pub fn render_heatmap(pic: &HeatmapPicture) -> Result<Canvas> {
    validate(pic)?;
    let mut canvas = blank();
    let plan = plan(pic, &mut canvas);
    draw_cells(&mut canvas, &plan);
    if let Some(mask) = pic.mask {
        draw_mask(&mut canvas, &plan, mask.cells);
    }
    let mut occupied = Occupied::new();
    let marker = pic.marker.map(|m| marker_spot(&plan, m, &mut occupied));
    let levels: Vec<&Tick> = plan.bar_ticks.iter().filter(|t| is_inside(&plan.scale, t.value)).collect();
    draw_contours(&mut canvas, &plan, &levels, &mut occupied);
    plan.axes.draw(&mut canvas);
    bar::draw(
        &mut canvas,
        &plan.scale,
        &plan.bar_ticks,
        &levels,
        plan.bar_x,
        plan.axes.plot,
        pic.value_label,
    );
    if let Some((x, y, r, label)) = marker {
        star(&mut canvas, x, y, r);
        if let Some(b) = label {
            boxed_text(&mut canvas, "optimum", b, LEGEND_SIZE);
        }
    }
    if plan.scale.range.is_none() {
        let p = plan.axes.plot;
        let (w, h) = label_box("no valid design in this slice", LEGEND_SIZE);
        let r = Rect::centred((p.x0 + p.x1) / 2.0, (p.y0 + p.y1) / 2.0, w, h);
        boxed_text(&mut canvas, "no valid design in this slice", r, LEGEND_SIZE);
    }
    plan.legend.draw_rows(&mut canvas, WIDTH / 2.0, plan.legend_top, WIDTH - 2.0 * MARGIN);
    Ok(canvas)
}

/// Whether `v` lies strictly inside the scale's range (a contour level).
fn is_inside(scale: &ColourScale, v: f64) -> bool {
    scale.range.is_some_and(|(lo, hi)| {
        let tol = 1e-9 * (hi - lo);
        v > lo + tol && v < hi - tol
    })
}

/// Fills the cells.
fn draw_cells(canvas: &mut Canvas, plan: &Plan) {
    let (nx, ny) = (plan.xa.len(), plan.ya.len());
    let mut colours = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            colours.push(plan.scale.colour(plan.cell(i, j)));
        }
    }
    let cols = plan.xa.edges.iter().map(|&e| plan.axes.px(e)).collect();
    let rows = plan.ya.edges.iter().map(|&e| plan.axes.py(e)).collect();
    canvas.cells(Cells { cols, rows, colours });
}

/// Washes and hatches the masked cells (runs of neighbours in a row as one rectangle).
fn draw_mask(canvas: &mut Canvas, plan: &Plan, mask: &[bool]) {
    let (nx, ny) = (plan.xa.len(), plan.ya.len());
    let masked = |i: usize, j: usize| mask[plan.ya.order[j] * nx + plan.xa.order[i]];
    let mut rects = Vec::new();
    for j in 0..ny {
        let mut i = 0;
        while i < nx {
            if !masked(i, j) {
                i += 1;
                continue;
            }
            let start = i;
            while i < nx && masked(i, j) {
                i += 1;
            }
            let (a, b) = (plan.cell_rect(start, j), plan.cell_rect(i - 1, j));
            rects.push(Rect::new(a.x0.min(b.x0), a.y0, a.x1.max(b.x1), a.y1));
        }
    }
    if !rects.is_empty() {
        hatch(canvas, &rects);
    }
}

/// Where the optimum star goes, its radius, and the box of its "optimum" label (when
/// it fits in the plot); both are taken in `occupied`.
fn marker_spot(plan: &Plan, m: Marker, occupied: &mut Occupied) -> (f32, f32, f32, Option<Rect>) {
    let (i, j) = (plan.xa.rank[m.ix], plan.ya.rank[m.iy]);
    let cell = plan.cell_rect(i, j);
    let (x, y) = ((cell.x0 + cell.x1) / 2.0, (cell.y0 + cell.y1) / 2.0);
    let r = (0.42 * cell.width().min(cell.height())).clamp(6.0, 10.0);
    occupied.add(Rect::centred(x, y, 2.0 * r, 2.0 * r).inflate(1.0));
    let (w, h) = label_box("optimum", LEGEND_SIZE);
    let label = occupied.take_first(beside(x, y, r, w, h), plan.axes.plot.inflate(-2.0));
    (x, y, r, label)
}

/// Draws the contour lines at `levels` with inline labels clear of `occupied`; each
/// level in dark or light ink, whichever reads over its own colour.
fn draw_contours(canvas: &mut Canvas, plan: &Plan, levels: &[&Tick], occupied: &mut Occupied) {
    let (nx, ny) = (plan.xa.len(), plan.ya.len());
    let z: Vec<Option<f64>> = (0..nx * ny).map(|k| plan.cell(k % nx, k / nx)).collect();
    let bounds = plan.axes.plot.inflate(-2.0);
    let centres = plan.centres();
    for level in levels {
        let ink = contrast_ink(plan.scale.colour(Some(level.value)));
        let stroke = Stroke { width: 0.8, colour: Colour::with_alpha(ink, 0.75), dash: None, round: true };
        let style = TextStyle::new(CONTOUR_SIZE, Align::Centre).colour(ink);
        let mut lines: Vec<(Vec<Point>, bool)> = contour(&z, nx, ny, level.value)
            .into_iter()
            .map(|l| {
                (thin(l.points.iter().map(|&(i, j)| grid_point(&centres, i, j)).collect(), 0.75), l.closed)
            })
            .filter(|(pts, _)| length(pts) >= MIN_CONTOUR)
            .collect();
        // Longest first: labels go where they are easiest to read.
        lines.sort_by(|a, b| length(&b.0).total_cmp(&length(&a.0)));
        let mut path = Path::new();
        let mut labels = 0;
        for (line, closed) in &lines {
            let labelled = if labels < MAX_LABELS {
                label_line(line, *closed, &level.label, CONTOUR_SIZE, bounds, occupied)
            } else {
                Labelled { pieces: vec![line.clone()], labels: Vec::new() }
            };
            for piece in &labelled.pieces {
                path.extend(Path::polyline(piece));
            }
            for (p, angle) in labelled.labels {
                canvas.text(&level.label, p.x, p.y, style.angle(angle));
                labels += 1;
            }
        }
        canvas.stroke(path, stroke);
    }
}

/// Length of a polyline.
fn length(pts: &[Point]) -> f32 {
    pts.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y)).sum()
}
