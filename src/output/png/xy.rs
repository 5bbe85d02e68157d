//! The axes of a picture: a plot rectangle sized to leave room for the tick labels and
//! axis titles, the scales mapping data onto it, ticks at nice values, the frame, light
//! grid lines and the axis titles.

use super::canvas::{snap, Canvas, Colour, Path, Rect, Stroke, TextStyle, FRAME};
use super::figure::{LABEL_SIZE, TICK_SIZE};
use super::text::{font, Align};
use super::ticks::{Scale, Tick};

/// Length of a tick mark, outwards.
const TICK_LEN: f32 = 3.5;
/// Length of a minor tick mark (log axes).
const MINOR_LEN: f32 = 2.0;
/// Gap between a tick mark and its label.
const TICK_GAP: f32 = 3.0;
/// Most ticks on an axis.
const MAX_TICKS: usize = 9;

/// What one axis shows.
#[derive(Clone, Copy, Debug)]
pub struct AxisSpec<'a> {
    /// Value at the low end (left, bottom).
    pub lo: f64,
    /// Value at the high end.
    pub hi: f64,
    /// Logarithmic.
    pub log: bool,
    /// Labels of positions 0, 1, 2, ... when the axis shows categories (positions
    /// `lo..hi` are then indices), instead of numbers.
    pub categories: Option<&'a [String]>,
    /// Axis title.
    pub title: &'a str,
}

impl<'a> AxisSpec<'a> {
    /// A linear numeric axis from `lo` to `hi`.
    pub fn linear(lo: f64, hi: f64, title: &'a str) -> Self {
        AxisSpec { lo, hi, log: false, categories: None, title }
    }
}

/// Laid-out axes.
#[derive(Clone, Debug)]
pub struct Axes {
    /// The plot rectangle (data area).
    pub plot: Rect,
    /// Horizontal scale.
    pub x: Scale,
    /// Vertical scale.
    pub y: Scale,
    /// Ticks of the x axis.
    pub x_ticks: Vec<Tick>,
    /// Ticks of the y axis.
    pub y_ticks: Vec<Tick>,
    /// The x axis title.
    x_title: String,
    /// The y axis title.
    y_title: String,
    /// The area the axes fill, labels included.
    area: Rect,
}

/// Ticks of `scale` at the indices of `labels` (every 1st, 2nd, 5th, 10th... one),
/// the densest whose labels keep apart.
fn category_ticks(scale: &Scale, labels: &[String], along: bool) -> Vec<Tick> {
    let f = font();
    let extent = |t: &str| if along { f.width(t, TICK_SIZE) } else { f.cap_height(TICK_SIZE) };
    let steps = (0..12).flat_map(|e| [1usize, 2, 5].map(|m| m * 10usize.pow(e)));
    for step in steps {
        let ticks: Vec<Tick> = (0..labels.len())
            .step_by(step)
            .map(|k| Tick { value: k as f64, pos: scale.pos(k as f64), label: labels[k].clone() })
            .collect();
        let fits = ticks.windows(2).all(|w| {
            (w[1].pos - w[0].pos).abs() - (extent(&w[0].label) + extent(&w[1].label)) / 2.0 >= 0.5 * TICK_SIZE
        });
        if fits {
            return ticks;
        }
    }
    Vec::new()
}

/// The ticks of an axis.
fn axis_ticks(scale: &Scale, spec: &AxisSpec, along: bool) -> Vec<Tick> {
    match spec.categories {
        Some(labels) => category_ticks(scale, labels, along),
        None => scale.fitted_ticks(MAX_TICKS, TICK_SIZE, along),
    }
}

impl Axes {
    /// Lays the axes out in `area`: the plot takes what the tick labels and axis
    /// titles leave.
    pub fn new(area: Rect, x: AxisSpec, y: AxisSpec) -> Self {
        let f = font();
        let tick_text = TICK_LEN + TICK_GAP;
        let bottom = area.y1 - (tick_text + 1.15 * TICK_SIZE + 0.5 * TICK_SIZE + 1.2 * LABEL_SIZE);
        let top = area.y0;
        let y_scale = Scale { lo: y.lo, hi: y.hi, p0: bottom, p1: top, log: y.log };
        let y_ticks = axis_ticks(&y_scale, &y, false);
        let widest = y_ticks.iter().map(|t| f.width(&t.label, TICK_SIZE)).fold(0.0f32, f32::max);
        let left = (area.x0 + 1.2 * LABEL_SIZE + 0.5 * TICK_SIZE + widest + tick_text).ceil();
        let x_scale = Scale { lo: x.lo, hi: x.hi, p0: left, p1: area.x1, log: x.log };
        let x_ticks = axis_ticks(&x_scale, &x, true);
        Axes {
            plot: Rect::new(left, top, area.x1, bottom.floor()),
            x: x_scale,
            y: y_scale,
            x_ticks,
            y_ticks,
            x_title: x.title.to_string(),
            y_title: y.title.to_string(),
            area,
        }
    }

    /// Horizontal position of `v`.
    pub fn px(&self, v: f64) -> f32 {
        self.x.pos(v)
    }

    /// Vertical position of `v`.
    pub fn py(&self, v: f64) -> f32 {
        self.y.pos(v)
    }

    /// Light grid lines at the ticks (drawn under the data).
    pub fn draw_grid(&self, canvas: &mut Canvas) {
        let mut grid = Path::new();
        let p = self.plot;
        for t in &self.x_ticks {
            grid.move_to(snap(t.pos), p.y0);
            grid.line_to(snap(t.pos), p.y1);
        }
        for t in &self.y_ticks {
            grid.move_to(p.x0, snap(t.pos));
            grid.line_to(p.x1, snap(t.pos));
        }
        canvas.stroke(grid, Stroke::solid(0.5, [224, 224, 224]));
    }

    /// The frame, tick marks, tick labels and axis titles (drawn over the data).
    pub fn draw(&self, canvas: &mut Canvas) {
        let p = self.plot;
        canvas.stroke(Path::rect(p), Stroke::solid(1.0, FRAME));
        let mut marks = Path::new();
        let style = TextStyle::new(TICK_SIZE, Align::Centre);
        let label_y = p.y1 + TICK_LEN + TICK_GAP + 0.6 * TICK_SIZE;
        for t in &self.x_ticks {
            marks.move_to(snap(t.pos), p.y1);
            marks.line_to(snap(t.pos), p.y1 + TICK_LEN);
            canvas.text(&t.label, t.pos, label_y, style);
        }
        let style = TextStyle::new(TICK_SIZE, Align::End);
        for t in &self.y_ticks {
            marks.move_to(p.x0, snap(t.pos));
            marks.line_to(p.x0 - TICK_LEN, snap(t.pos));
            canvas.text(&t.label, p.x0 - TICK_LEN - TICK_GAP, t.pos, style);
        }
        for x in self.x.minor_ticks() {
            marks.move_to(snap(x), p.y1);
            marks.line_to(snap(x), p.y1 + MINOR_LEN);
        }
        for y in self.y.minor_ticks() {
            marks.move_to(p.x0, snap(y));
            marks.line_to(p.x0 - MINOR_LEN, snap(y));
        }
        canvas.stroke(marks, Stroke { width: 0.8, colour: Colour::opaque(FRAME), dash: None, round: false });
        let fit = |text: &str, room: f32| {
            LABEL_SIZE.min(LABEL_SIZE * room / font().width(text, LABEL_SIZE).max(1e-3))
        };
        let x_title_y = self.area.y1 - 0.5 * LABEL_SIZE;
        let size = fit(&self.x_title, p.width());
        canvas.text(&self.x_title, (p.x0 + p.x1) / 2.0, x_title_y, TextStyle::new(size, Align::Centre));
        let size = fit(&self.y_title, p.height());
        let style = TextStyle::new(size, Align::Centre).angle(90.0);
        canvas.text(&self.y_title, self.area.x0 + 0.5 * LABEL_SIZE, (p.y0 + p.y1) / 2.0, style);
    }
}
