//! Heatmap PNG renderer for two-parameter slices of a sweep.
//!
//! Pure Rust and self-contained: shapes are drawn with `tiny-skia`, text with
//! `ab_glyph` and the embedded DejaVu Sans font (`assets/fonts/`), so a picture
//! renders identically on any machine, with or without system fonts.

use std::path::Path;

pub mod pareto;
pub mod power_curve;
mod xy;

use ab_glyph::{point, Font, FontRef, GlyphId, PxScale, ScaleFont};
use anyhow::{bail, Context, Result};
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// DejaVu Sans 2.37; licence in `assets/fonts/LICENSE-DejaVu.txt`.
const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

const WIDTH: u32 = 1000;
const HEIGHT: u32 = 750;

const TITLE_SIZE: f32 = 22.0;
const AXIS_TITLE_SIZE: f32 = 17.0;
const TICK_SIZE: f32 = 15.0;
const LEGEND_SIZE: f32 = 15.0;

const WHITE: [u8; 3] = [255, 255, 255];
const BLACK: [u8; 3] = [0, 0, 0];
const INK: [u8; 3] = [34, 34, 34];
const FRAME: [u8; 3] = [90, 90, 90];
/// Colour of cells without a valid design.
const NO_DESIGN: [u8; 3] = [214, 214, 214];

/// Everything one heatmap picture shows.
pub struct HeatmapPicture<'a> {
    /// Title above the map, e.g. "Figure of merit, max over taper".
    pub title: &'a str,
    /// Horizontal axis title, e.g. "twist_deg [deg]".
    pub x_label: &'a str,
    /// Vertical axis title, e.g. "solidity [-]".
    pub y_label: &'a str,
    /// Colour bar title, e.g. "figure_of_merit [-]".
    pub value_label: &'a str,
    /// Column values, in sweep order; each is one equal-width column.
    pub x_values: &'a [f64],
    /// Row values, in sweep order; each is one equal-height row, the first at the bottom.
    pub y_values: &'a [f64],
    /// Row-major values, `cells[iy * x_values.len() + ix]`; `None` (or a
    /// non-finite value) means no valid design there.
    pub cells: &'a [Option<f64>],
    /// `(ix, iy)` of the optimum design, marked with a star labelled "optimum".
    pub marker: Option<(usize, usize)>,
}

/// Renders `pic` to a PNG file at `path` (1000 x 750 px).
pub fn write_heatmap_png(path: &Path, pic: &HeatmapPicture) -> Result<()> {
    let pixmap = render(pic)?;
    let bytes = pixmap.encode_png().context("encoding the heatmap PNG")?;
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// Draws the whole picture into a fresh pixmap.
fn render(pic: &HeatmapPicture) -> Result<Pixmap> {
    let (nx, ny) = (pic.x_values.len(), pic.y_values.len());
    if nx == 0 || ny == 0 {
        bail!("heatmap needs at least one x and one y value (got {nx} x {ny})");
    }
    if pic.cells.len() != nx * ny {
        bail!("heatmap has {} cells, expected {nx} x {ny} = {}", pic.cells.len(), nx * ny);
    }
    if let Some((ix, iy)) = pic.marker {
        if ix >= nx || iy >= ny {
            bail!("heatmap marker ({ix}, {iy}) lies outside the {nx} x {ny} grid");
        }
    }
    let font = FontRef::try_from_slice(FONT_BYTES).context("loading the embedded font")?;
    let pixmap = Pixmap::new(WIDTH, HEIGHT).context("allocating the heatmap pixmap")?;
    let mut canvas = Canvas { pixmap, font };
    canvas.pixmap.fill(tiny_skia::Color::WHITE);

    let scale = ColourScale::of(pic.cells);
    let labels = Labels::new(pic, &scale);
    let layout = Layout::new(&canvas.font, &labels, nx, ny);

    draw_cells(&mut canvas, pic, &scale, &layout);
    draw_axes(&mut canvas, pic, &labels, &layout);
    draw_colour_bar(&mut canvas, pic, &scale, &labels, &layout);
    if scale.range.is_none() {
        let (cx, cy) = layout.plot_centre();
        canvas.boxed_text("no valid design in this slice", cx, cy, Align::Centre, TICK_SIZE);
    }
    if let Some((ix, iy)) = pic.marker {
        draw_marker(&mut canvas, &layout, ix, iy);
    }
    draw_legend(&mut canvas, pic, &labels);
    Ok(canvas.pixmap)
}

/// The viridis colour map (CC0, van der Walt, Smith and Firing), sampled at
/// 33 evenly spaced points; linear interpolation in between stays within
/// 2/255 of the full 256-entry table.
const VIRIDIS: [[u8; 3]; 33] = [
    [68, 1, 84],
    [71, 13, 96],
    [72, 24, 106],
    [72, 35, 116],
    [71, 45, 123],
    [69, 54, 129],
    [66, 64, 134],
    [63, 73, 137],
    [59, 82, 139],
    [55, 90, 141],
    [51, 99, 141],
    [47, 106, 142],
    [44, 114, 142],
    [41, 122, 142],
    [38, 129, 142],
    [35, 137, 142],
    [33, 144, 140],
    [31, 152, 139],
    [31, 159, 136],
    [33, 166, 133],
    [40, 174, 128],
    [49, 181, 123],
    [62, 188, 116],
    [76, 194, 108],
    [93, 201, 99],
    [110, 206, 88],
    [130, 211, 76],
    [150, 216, 63],
    [171, 220, 50],
    [192, 223, 36],
    [213, 226, 26],
    [234, 229, 26],
    [253, 231, 37],
];

/// Viridis colour at `t` in [0, 1] (clamped; NaN gives the low end).
fn viridis(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let pos = t * (VIRIDIS.len() - 1) as f64;
    let i = (pos.floor() as usize).min(VIRIDIS.len() - 2);
    let f = pos - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    std::array::from_fn(|k| (f64::from(a[k]) * (1.0 - f) + f64::from(b[k]) * f).round() as u8)
}

/// Maps cell values to colours.
struct ColourScale {
    /// Min and max of the finite cells; `None` when there is none.
    range: Option<(f64, f64)>,
}

impl ColourScale {
    /// The scale spanning the finite values of `cells`.
    fn of(cells: &[Option<f64>]) -> Self {
        let range =
            cells.iter().filter_map(|&c| finite(c)).fold(None, |acc: Option<(f64, f64)>, v| match acc {
                None => Some((v, v)),
                Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
            });
        ColourScale { range }
    }

    /// Position of `v` on the scale, 0 at the minimum, 1 at the maximum;
    /// 0.5 when all values are equal.
    fn fraction(&self, v: f64) -> f64 {
        match self.range {
            Some((lo, hi)) if hi - lo > 0.0 && (hi - lo).is_finite() => (v - lo) / (hi - lo),
            _ => 0.5,
        }
    }

    /// Colour of a cell.
    fn colour(&self, cell: Option<f64>) -> [u8; 3] {
        finite(cell).map_or(NO_DESIGN, |v| viridis(self.fraction(v)))
    }
}

/// The value of a cell if it holds a finite number.
fn finite(cell: Option<f64>) -> Option<f64> {
    cell.filter(|v| v.is_finite())
}

/// Formats `v` compactly: 4 significant digits, scientific notation outside
/// [1e-3, 1e5), and enough decimals to tell apart values `resolution` apart.
fn format_number(v: f64, resolution: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.3e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    let mut decimals = (3 - a.log10().floor() as i32).max(0);
    if resolution > 0.0 && resolution.is_finite() {
        // One more decimal where the step needs it (0.25 needs two, 0.1 one).
        let d = (-resolution.log10()).ceil() as i32;
        let scaled = resolution * 10f64.powi(d);
        let exact = (scaled - scaled.round()).abs() <= 1e-6 * scaled;
        decimals = decimals.max(if exact { d } else { d + 1 });
    }
    let s = format!("{v:.*}", decimals.clamp(0, 6) as usize);
    match trim_zeros(&s) {
        "-0" => "0".to_string(),
        t => t.to_string(),
    }
}

/// Drops trailing zeros (and a trailing point) after a decimal point.
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Labels for axis values: each gets enough digits to differ from the
/// nearest other value, so close values never print alike.
fn axis_labels(values: &[f64]) -> Vec<String> {
    let mut distinct: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    values
        .iter()
        .map(|&v| {
            let gap = match distinct.binary_search_by(|d| d.total_cmp(&v)) {
                Ok(i) => {
                    let below = i.checked_sub(1).map(|j| v - distinct[j]);
                    let above = distinct.get(i + 1).map(|d| d - v);
                    below.into_iter().chain(above).fold(f64::INFINITY, f64::min)
                }
                Err(_) => 0.0,
            };
            format_number(v, gap)
        })
        .collect()
}

/// A "nice" step (1, 2 or 5 times a power of ten) giving about 4-6 ticks over `span`.
fn nice_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    let m = raw / power;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * power
}

/// All text labels of the picture, formatted once (their widths drive the layout).
struct Labels {
    /// One label per x value.
    x: Vec<String>,
    /// One label per y value.
    y: Vec<String>,
    /// Colour bar ticks: value, label, and whether it is the min or max itself.
    bar: Vec<(f64, String, bool)>,
}

impl Labels {
    /// Formats the axis values and the colour bar ticks of `pic`.
    fn new(pic: &HeatmapPicture, scale: &ColourScale) -> Self {
        let mut bar = Vec::new();
        if let Some((lo, hi)) = scale.range {
            let span = hi - lo;
            if span > 0.0 && span.is_finite() {
                let step = nice_step(span);
                bar.push((lo, format_number(lo, step / 10.0), true));
                bar.push((hi, format_number(hi, step / 10.0), true));
                let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
                for k in first..=last {
                    let v = k as f64 * step;
                    bar.push((v, format_number(v, step), false));
                }
            } else {
                bar.push((lo, format_number(lo, 0.0), true));
            }
        }
        Labels { x: axis_labels(pic.x_values), y: axis_labels(pic.y_values), bar }
    }
}

/// Pixel geometry of the picture.
struct Layout {
    /// Plot area: left, top, right, bottom edges (exclusive right/bottom).
    plot: [i32; 4],
    /// Columns and rows of the grid.
    nx: usize,
    ny: usize,
    /// Colour bar: left and right edges (it spans the plot's height).
    bar: [i32; 2],
    /// Horizontal centre of the rotated colour bar title.
    bar_title_x: f32,
    /// Horizontal centre of the rotated y axis title.
    y_title_x: f32,
    /// Every how many columns / rows an axis label is drawn.
    x_step: usize,
    y_step: usize,
}

impl Layout {
    /// Sizes the margins around the plot to fit `labels`.
    fn new(font: &FontRef, labels: &Labels, nx: usize, ny: usize) -> Self {
        let widest = |texts: &mut dyn Iterator<Item = &String>| {
            texts.map(|t| text_width(font, TICK_SIZE, t)).fold(0.0f32, f32::max)
        };
        let y_label_w = widest(&mut labels.y.iter());
        let bar_label_w = widest(&mut labels.bar.iter().map(|b| &b.1));
        let x_label_w = widest(&mut labels.x.iter());

        let y_title_x = 24.0;
        let left = (y_title_x + 10.0 + 14.0 + y_label_w + 10.0).ceil() as i32;
        let right_margin = 24.0 + 10.0 + 14.0 + bar_label_w + 9.0 + 24.0 + 30.0;
        let right = WIDTH as i32 - right_margin.ceil() as i32;
        let (top, bottom) = (64, HEIGHT as i32 - 104);
        let bar_left = right + 30;
        let bar_right = bar_left + 24;
        let bar_title_x = bar_right as f32 + 9.0 + bar_label_w + 14.0 + 10.0;

        let cell_w = (right - left) as f32 / nx as f32;
        let cell_h = (bottom - top) as f32 / ny as f32;
        let x_step = (((x_label_w + 14.0) / cell_w).ceil() as usize).max(1);
        let y_step = (((TICK_SIZE * 1.25) / cell_h).ceil() as usize).max(1);
        Layout {
            plot: [left, top, right, bottom],
            nx,
            ny,
            bar: [bar_left, bar_right],
            bar_title_x,
            y_title_x,
            x_step,
            y_step,
        }
    }

    /// Left edge of column `ix` (`ix == nx` gives the right edge of the plot).
    fn col_edge(&self, ix: usize) -> i32 {
        let [left, _, right, _] = self.plot;
        left + ((right - left) as f64 * ix as f64 / self.nx as f64).round() as i32
    }

    /// Bottom edge of row `iy` (`iy == ny` gives the top edge of the plot).
    fn row_edge(&self, iy: usize) -> i32 {
        let [_, top, _, bottom] = self.plot;
        bottom - ((bottom - top) as f64 * iy as f64 / self.ny as f64).round() as i32
    }

    /// Centre of cell `(ix, iy)` in pixels.
    fn cell_centre(&self, ix: usize, iy: usize) -> (f32, f32) {
        let x = (self.col_edge(ix) + self.col_edge(ix + 1)) as f32 / 2.0;
        let y = (self.row_edge(iy) + self.row_edge(iy + 1)) as f32 / 2.0;
        (x, y)
    }

    /// Width and height of one cell in pixels (fractional).
    fn cell_size(&self) -> (f32, f32) {
        let [left, top, right, bottom] = self.plot;
        ((right - left) as f32 / self.nx as f32, (bottom - top) as f32 / self.ny as f32)
    }

    /// Centre of the plot area.
    fn plot_centre(&self) -> (f32, f32) {
        let [left, top, right, bottom] = self.plot;
        ((left + right) as f32 / 2.0, (top + bottom) as f32 / 2.0)
    }
}

/// Fills one rectangle per cell.
fn draw_cells(canvas: &mut Canvas, pic: &HeatmapPicture, scale: &ColourScale, layout: &Layout) {
    for iy in 0..layout.ny {
        for ix in 0..layout.nx {
            let colour = scale.colour(pic.cells[iy * layout.nx + ix]);
            let (x0, x1) = (layout.col_edge(ix), layout.col_edge(ix + 1));
            let (y0, y1) = (layout.row_edge(iy + 1), layout.row_edge(iy));
            canvas.rect(x0 as f32, y0 as f32, x1 as f32, y1 as f32, colour);
        }
    }
}

/// Draws the frame, ticks, tick labels, axis titles and the title.
fn draw_axes(canvas: &mut Canvas, pic: &HeatmapPicture, labels: &Labels, layout: &Layout) {
    let [left, top, right, bottom] = layout.plot.map(|v| v as f32);
    canvas.frame(left, top, right, bottom, FRAME);
    let (cell_w, cell_h) = layout.cell_size();

    let tick = TextStyle::new(TICK_SIZE, Align::Centre, Direction::Horizontal);
    for (ix, label) in labels.x.iter().enumerate() {
        let (cx, _) = layout.cell_centre(ix, 0);
        let major = ix % layout.x_step == 0;
        if major || cell_w >= 6.0 {
            let len = if major { 6.0 } else { 3.0 };
            canvas.rect(cx.floor(), bottom, cx.floor() + 1.0, bottom + len, FRAME);
        }
        if major {
            canvas.text(label, cx, bottom + 18.0, tick);
        }
    }
    let tick = TextStyle::new(TICK_SIZE, Align::End, Direction::Horizontal);
    for (iy, label) in labels.y.iter().enumerate() {
        let (_, cy) = layout.cell_centre(0, iy);
        let major = iy % layout.y_step == 0;
        if major || cell_h >= 6.0 {
            let len = if major { 6.0 } else { 3.0 };
            canvas.rect(left - len, cy.floor(), left, cy.floor() + 1.0, FRAME);
        }
        if major {
            canvas.text(label, left - 10.0, cy, tick);
        }
    }

    let x_title = TextStyle::new(AXIS_TITLE_SIZE, Align::Centre, Direction::Horizontal);
    let x_title = x_title.fit(&canvas.font, pic.x_label, right - left);
    canvas.text(pic.x_label, (left + right) / 2.0, bottom + 48.0, x_title);
    let y_title = TextStyle::new(AXIS_TITLE_SIZE, Align::Centre, Direction::Up);
    let y_title = y_title.fit(&canvas.font, pic.y_label, bottom - top);
    canvas.text(pic.y_label, layout.y_title_x, (top + bottom) / 2.0, y_title);
    let title = TextStyle::new(TITLE_SIZE, Align::Centre, Direction::Horizontal);
    let title = title.fit(&canvas.font, pic.title, WIDTH as f32 - 40.0);
    canvas.text(pic.title, WIDTH as f32 / 2.0, 30.0, title);
}

/// Draws the colour bar beside the plot with its ticks and title.
fn draw_colour_bar(
    canvas: &mut Canvas,
    pic: &HeatmapPicture,
    scale: &ColourScale,
    labels: &Labels,
    layout: &Layout,
) {
    let [_, top, _, bottom] = layout.plot;
    let [bar_left, bar_right] = layout.bar.map(|v| v as f32);
    let height = (bottom - top) as f32;
    for py in top..bottom {
        let colour = match scale.range {
            Some(_) => viridis(f64::from(bottom - 1 - py) / f64::from((bottom - top - 1).max(1))),
            None => NO_DESIGN,
        };
        canvas.rect(bar_left, py as f32, bar_right, py as f32 + 1.0, colour);
    }
    canvas.frame(bar_left, top as f32, bar_right, bottom as f32, FRAME);

    // Tick position: min at the bottom, max at the top, one value in the middle.
    let y_of = |v: f64| bottom as f32 - scale.fraction(v) as f32 * height;
    let min_gap = TICK_SIZE * 1.3;
    let ends: Vec<f32> = labels.bar.iter().filter(|b| b.2).map(|b| y_of(b.0)).collect();
    let style = TextStyle::new(TICK_SIZE, Align::Start, Direction::Horizontal);
    for (v, label, is_end) in &labels.bar {
        let y = y_of(*v);
        if !is_end && ends.iter().any(|e| (e - y).abs() < min_gap) {
            continue;
        }
        let ty = y.clamp(top as f32, bottom as f32 - 1.0).floor();
        canvas.rect(bar_right, ty, bar_right + 5.0, ty + 1.0, FRAME);
        canvas.text(label, bar_right + 9.0, ty + 0.5, style);
    }

    let title = TextStyle::new(AXIS_TITLE_SIZE, Align::Centre, Direction::Up);
    let title = title.fit(&canvas.font, pic.value_label, height);
    canvas.text(pic.value_label, layout.bar_title_x, (top + bottom) as f32 / 2.0, title);
}

/// Radius of the optimum star for cells of the given size.
fn star_radius(cell_w: f32, cell_h: f32) -> f32 {
    (0.42 * cell_w.min(cell_h)).clamp(9.0, 16.0)
}

/// Marks the optimum cell with a white star and an "optimum" tag beside it.
fn draw_marker(canvas: &mut Canvas, layout: &Layout, ix: usize, iy: usize) {
    let (cx, cy) = layout.cell_centre(ix, iy);
    let (cell_w, cell_h) = layout.cell_size();
    let r = star_radius(cell_w, cell_h);
    canvas.star(cx, cy, r);

    let [left, top, right, bottom] = layout.plot.map(|v| v as f32);
    let w = text_width(&canvas.font, TICK_SIZE, "optimum") + 10.0;
    let h = TICK_SIZE + 8.0;
    let gap = r + 6.0;
    let (x, align) = if cx + gap + w <= right - 2.0 || cx - gap - w < left + 2.0 {
        (cx + gap, Align::Start)
    } else {
        (cx - gap, Align::End)
    };
    let y = cy.clamp(top + h / 2.0 + 2.0, bottom - h / 2.0 - 2.0);
    canvas.boxed_text("optimum", x, y, align, TICK_SIZE);
}

/// Draws the legend row at the bottom: the no-design swatch and the optimum star.
fn draw_legend(canvas: &mut Canvas, pic: &HeatmapPicture, labels: &Labels) {
    let mut entries = vec![(LegendKey::Swatch, "no valid design".to_string())];
    if let Some((ix, iy)) = pic.marker {
        let nx = pic.x_values.len();
        let at = format!("{} = {}, {} = {}", pic.x_label, labels.x[ix], pic.y_label, labels.y[iy]);
        let text = match finite(pic.cells[iy * nx + ix]) {
            Some(v) => {
                format!("optimum (objective, constraints) at {at}; cell value {}", format_number(v, 0.0))
            }
            None => format!("optimum (objective, constraints) at {at}"),
        };
        entries.push((LegendKey::Star, text));
    }

    let (key_w, key_gap, entry_gap) = (16.0, 7.0, 36.0);
    let widths: Vec<f32> =
        entries.iter().map(|(_, t)| key_w + key_gap + text_width(&canvas.font, LEGEND_SIZE, t)).collect();
    let total = widths.iter().sum::<f32>() + entry_gap * (entries.len() - 1) as f32;
    let size = LEGEND_SIZE * (WIDTH as f32 - 40.0).min(total) / total;
    let shrink = size / LEGEND_SIZE;
    let cy = HEIGHT as f32 - 24.0;
    let mut x = (WIDTH as f32 - total * shrink) / 2.0;
    let style = TextStyle::new(size, Align::Start, Direction::Horizontal);
    for ((key, text), w) in entries.iter().zip(&widths) {
        let half = key_w * shrink / 2.0;
        match key {
            LegendKey::Swatch => {
                let (x0, y0) = (x.round(), (cy - half).round());
                let side = (2.0 * half).round();
                canvas.rect(x0, y0, x0 + side, y0 + side, NO_DESIGN);
                canvas.frame(x0, y0, x0 + side, y0 + side, FRAME);
            }
            LegendKey::Star => canvas.star(x + half, cy, half + 1.0),
        }
        canvas.text(text, x + (key_w + key_gap) * shrink, cy, style);
        x += (w + entry_gap) * shrink;
    }
}

/// What a legend entry shows in front of its text.
enum LegendKey {
    /// A square in the no-design grey.
    Swatch,
    /// The optimum star.
    Star,
}

/// Where a text's anchor lies along its reading direction.
#[derive(Clone, Copy)]
enum Align {
    /// The text starts at the anchor.
    Start,
    /// The text is centred on the anchor.
    Centre,
    /// The text ends at the anchor.
    End,
}

/// Reading direction of a text.
#[derive(Clone, Copy)]
enum Direction {
    /// Left to right.
    Horizontal,
    /// Bottom to top (rotated 90 degrees counter-clockwise).
    Up,
}

/// How a text is drawn.
#[derive(Clone, Copy)]
struct TextStyle {
    /// Font size in pixels.
    size: f32,
    /// Anchor position along the text.
    align: Align,
    /// Reading direction.
    direction: Direction,
    /// Text colour.
    colour: [u8; 3],
}

impl TextStyle {
    /// A dark text style.
    fn new(size: f32, align: Align, direction: Direction) -> Self {
        TextStyle { size, align, direction, colour: INK }
    }

    /// Shrinks the font so that `text` is at most `max_len` pixels long.
    fn fit(self, font: &FontRef, text: &str, max_len: f32) -> Self {
        let len = text_width(font, self.size, text);
        if len <= max_len {
            self
        } else {
            TextStyle { size: self.size * max_len / len, ..self }
        }
    }
}

/// Advance width of `text` at `size` pixels, kerning included.
fn text_width(font: &FontRef, size: f32, text: &str) -> f32 {
    let font = font.as_scaled(PxScale::from(size));
    let mut prev: Option<GlyphId> = None;
    let mut width = 0.0;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            width += font.kern(p, id);
        }
        width += font.h_advance(id);
        prev = Some(id);
    }
    width
}

/// A pixmap with the font to write on it.
struct Canvas {
    pixmap: Pixmap,
    font: FontRef<'static>,
}

impl Canvas {
    /// Fills the axis-aligned rectangle from (x0, y0) to (x1, y1), no anti-aliasing.
    fn rect(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, colour: [u8; 3]) {
        if let Some(rect) = Rect::from_ltrb(x0, y0, x1, y1) {
            let mut paint = solid(colour);
            paint.anti_alias = false;
            self.pixmap.fill_rect(rect, &paint, Transform::identity(), None);
        }
    }

    /// Draws a 1 px outline just inside the rectangle from (x0, y0) to (x1, y1).
    fn frame(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, colour: [u8; 3]) {
        self.rect(x0, y0, x1, y0 + 1.0, colour);
        self.rect(x0, y1 - 1.0, x1, y1, colour);
        self.rect(x0, y0, x0 + 1.0, y1, colour);
        self.rect(x1 - 1.0, y0, x1, y1, colour);
    }

    /// Draws a white five-pointed star with a black outline, outer radius `r`.
    fn star(&mut self, cx: f32, cy: f32, r: f32) {
        let mut pb = PathBuilder::new();
        for k in 0..10 {
            let radius = if k % 2 == 0 { r } else { 0.45 * r };
            let angle = std::f32::consts::PI * (k as f32 / 5.0 - 0.5);
            let (x, y) = (cx + radius * angle.cos(), cy + radius * angle.sin());
            if k == 0 {
                pb.move_to(x, y);
            } else {
                pb.line_to(x, y);
            }
        }
        pb.close();
        if let Some(path) = pb.finish() {
            let id = Transform::identity();
            self.pixmap.fill_path(&path, &solid(WHITE), FillRule::Winding, id, None);
            let stroke = Stroke { width: (r / 7.0).clamp(1.5, 2.5), ..Stroke::default() };
            self.pixmap.stroke_path(&path, &solid(BLACK), &stroke, id, None);
        }
    }

    /// Writes `text` horizontally in a white box with a dark border; the box is
    /// vertically centred on `y` and placed along x by `align`.
    fn boxed_text(&mut self, text: &str, x: f32, y: f32, align: Align, size: f32) {
        let (pad, h) = (5.0, size + 8.0);
        let w = text_width(&self.font, size, text) + 2.0 * pad;
        let x0 = match align {
            Align::Start => x,
            Align::Centre => x - w / 2.0,
            Align::End => x - w,
        }
        .round();
        let y0 = (y - h / 2.0).round();
        self.rect(x0, y0, x0 + w.ceil(), y0 + h, WHITE);
        self.frame(x0, y0, x0 + w.ceil(), y0 + h, INK);
        let style = TextStyle::new(size, Align::Start, Direction::Horizontal);
        self.text(text, x0 + pad, y0 + h / 2.0, style);
    }

    /// Writes `text`; (x, y) is the anchor along the text (see [`Align`]) and
    /// the middle of the line across it.
    fn text(&mut self, text: &str, x: f32, y: f32, style: TextStyle) {
        let Canvas { pixmap, font } = self;
        let scale = PxScale::from(style.size);
        let scaled = font.as_scaled(scale);
        let width = text_width(font, style.size, text);
        let lead = match style.align {
            Align::Start => 0.0,
            Align::Centre => width / 2.0,
            Align::End => width,
        };
        let across = (scaled.ascent() + scaled.descent()) / 2.0;
        let (ox, oy) = match style.direction {
            Direction::Horizontal => ((x - lead).round() as i32, (y + across).round() as i32),
            Direction::Up => ((x + across).round() as i32, (y + lead).round() as i32),
        };
        let mut pen = 0.0;
        let mut prev: Option<GlyphId> = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            prev = Some(id);
            let glyph = id.with_scale_and_position(scale, point(pen, 0.0));
            pen += scaled.h_advance(id);
            let Some(outline) = font.outline_glyph(glyph) else {
                continue;
            };
            let bounds = outline.px_bounds();
            let (bx, by) = (bounds.min.x as i32, bounds.min.y as i32);
            outline.draw(|gx, gy, coverage| {
                let (u, v) = (bx + gx as i32, by + gy as i32);
                let (px, py) = match style.direction {
                    Direction::Horizontal => (ox + u, oy + v),
                    Direction::Up => (ox + v, oy - u),
                };
                blend(pixmap, px, py, style.colour, coverage);
            });
        }
    }
}

/// An opaque solid paint.
fn solid(colour: [u8; 3]) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(colour[0], colour[1], colour[2], 255);
    paint
}

/// Blends `colour` with opacity `alpha` over the (opaque) pixel at (x, y).
fn blend(pixmap: &mut Pixmap, x: i32, y: i32, colour: [u8; 3], alpha: f32) {
    let (w, h) = (pixmap.width() as i32, pixmap.height() as i32);
    if x < 0 || y < 0 || x >= w || y >= h {
        return;
    }
    let a = alpha.clamp(0.0, 1.0);
    let i = 4 * (y * w + x) as usize;
    let data = pixmap.data_mut();
    for k in 0..3 {
        let mixed = f32::from(data[i + k]) * (1.0 - a) + f32::from(colour[k]) * a;
        data[i + k] = mixed.round() as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unique scratch directory for one test.
    fn scratch_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("rotorsweep-png-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Decodes an RGBA PNG, returning width, height and pixels.
    fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
        let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
        let mut reader = png::Decoder::new(file).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgba);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.line_size * info.height as usize);
        (info.width, info.height, buf)
    }

    /// The RGB colour of pixel (x, y) of a decoded picture.
    fn pixel(pixels: &[u8], x: f32, y: f32) -> [u8; 3] {
        let i = 4 * (y as usize * WIDTH as usize + x as usize);
        [pixels[i], pixels[i + 1], pixels[i + 2]]
    }

    /// Renders `pic` into a scratch dir and decodes it back.
    fn round_trip(name: &str, pic: &HeatmapPicture) -> Vec<u8> {
        let dir = scratch_dir(name);
        let path = dir.join("map.png");
        write_heatmap_png(&path, pic).unwrap();
        let (w, h, pixels) = decode(&path);
        assert_eq!((w, h), (WIDTH, HEIGHT));
        std::fs::remove_dir_all(&dir).unwrap();
        pixels
    }

    /// Layout of `pic` as the renderer computes it.
    fn layout_of(pic: &HeatmapPicture) -> Layout {
        let font = FontRef::try_from_slice(FONT_BYTES).unwrap();
        let scale = ColourScale::of(pic.cells);
        let labels = Labels::new(pic, &scale);
        Layout::new(&font, &labels, pic.x_values.len(), pic.y_values.len())
    }

    #[test]
    fn bump_with_gaps_and_marker() {
        let xs: Vec<f64> = (0..25).map(|i| -10.0 + 1.25 * i as f64).collect();
        let ys: Vec<f64> = (0..15).map(|i| 0.02 * 1.2f64.powi(i)).collect();
        let mut cells = Vec::new();
        for iy in 0..15 {
            for ix in 0..25 {
                let (dx, dy) = (ix as f64 - 15.0, iy as f64 - 8.0);
                let v = 0.4 + 0.35 * (-(dx * dx / 40.0 + dy * dy / 15.0)).exp();
                let invalid = (ix < 4 && iy > 10) || (ix, iy) == (20, 2);
                cells.push(if invalid { None } else { Some(v) });
            }
        }
        cells[3 * 25 + 22] = Some(f64::NAN);
        let pic = HeatmapPicture {
            title: "Figure of merit, max over taper",
            x_label: "twist_deg [deg]",
            y_label: "solidity [-]",
            value_label: "figure_of_merit [-]",
            x_values: &xs,
            y_values: &ys,
            cells: &cells,
            marker: Some((15, 8)),
        };
        let pixels = round_trip("bump", &pic);
        let layout = layout_of(&pic);
        let scale = ColourScale::of(&cells);

        let (cx, cy) = layout.cell_centre(15, 8);
        let centre = pixel(&pixels, cx, cy);
        for (ix, iy) in [(15, 8), (15, 7), (15, 9)] {
            let (nx, ny) = layout.cell_centre(ix, iy);
            let colour = scale.colour(cells[iy * 25 + ix]);
            assert_ne!(centre, colour, "marker centre looks like cell ({ix}, {iy})");
            if iy != 8 {
                assert_eq!(pixel(&pixels, nx, ny), colour, "cell ({ix}, {iy})");
            }
        }
        assert!(centre.iter().all(|&c| c > 200), "marker centre {centre:?} is not white");
        for (ix, iy) in [(20, 2), (22, 3), (0, 14)] {
            let (x, y) = layout.cell_centre(ix, iy);
            assert_eq!(pixel(&pixels, x, y), NO_DESIGN, "cell ({ix}, {iy})");
        }
    }

    #[test]
    fn all_cells_invalid() {
        let cells = vec![None; 12];
        let pic = HeatmapPicture {
            title: "nothing valid",
            x_label: "a",
            y_label: "b",
            value_label: "c",
            x_values: &[1.0, 2.0, 3.0, 4.0],
            y_values: &[0.1, 0.2, 0.3],
            cells: &cells,
            marker: None,
        };
        let pixels = round_trip("none", &pic);
        let (x, y) = layout_of(&pic).cell_centre(0, 0);
        assert_eq!(pixel(&pixels, x, y), NO_DESIGN);
    }

    #[test]
    fn single_value_per_axis() {
        let pic = HeatmapPicture {
            title: "one design",
            x_label: "twist_deg [deg]",
            y_label: "solidity [-]",
            value_label: "figure_of_merit [-]",
            x_values: &[8.0],
            y_values: &[0.1],
            cells: &[Some(0.71)],
            marker: Some((0, 0)),
        };
        round_trip("single", &pic);
    }

    #[test]
    fn equal_values_use_the_middle_colour() {
        let cells = vec![Some(2.5); 6];
        let pic = HeatmapPicture {
            title: "flat",
            x_label: "x",
            y_label: "y",
            value_label: "v",
            x_values: &[1.0, 2.0, 3.0],
            y_values: &[5.0, 6.0],
            cells: &cells,
            marker: None,
        };
        let pixels = round_trip("flat", &pic);
        let (x, y) = layout_of(&pic).cell_centre(2, 1);
        assert_eq!(pixel(&pixels, x, y), viridis(0.5));
    }

    #[test]
    fn rejects_mismatched_cells() {
        let pic = HeatmapPicture {
            title: "",
            x_label: "",
            y_label: "",
            value_label: "",
            x_values: &[1.0, 2.0],
            y_values: &[1.0],
            cells: &[Some(1.0)],
            marker: None,
        };
        assert!(render(&pic).is_err());
    }

    #[test]
    fn many_values_are_thinned_apart() {
        let xs: Vec<f64> = (0..300).map(|i| 1000.0 + 0.5 * i as f64).collect();
        let ys: Vec<f64> = (0..200).map(|i| 1e-4 * 1.05f64.powi(i)).collect();
        let cells = vec![Some(1.0); xs.len() * ys.len()];
        let pic = HeatmapPicture {
            title: "dense",
            x_label: "x",
            y_label: "y",
            value_label: "v",
            x_values: &xs,
            y_values: &ys,
            cells: &cells,
            marker: Some((299, 199)),
        };
        let layout = layout_of(&pic);
        let font = FontRef::try_from_slice(FONT_BYTES).unwrap();
        let (cell_w, cell_h) = layout.cell_size();
        let widest =
            xs.iter().map(|&v| text_width(&font, TICK_SIZE, &format_number(v, 0.5))).fold(0.0, f32::max);
        assert!(layout.x_step as f32 * cell_w >= widest + 4.0);
        assert!(layout.y_step as f32 * cell_h >= TICK_SIZE);
        round_trip("dense", &pic);
    }

    #[test]
    fn numbers_are_compact() {
        assert_eq!(format_number(0.0, 0.0), "0");
        assert_eq!(format_number(12.0, 0.0), "12");
        assert_eq!(format_number(0.123456, 0.0), "0.1235");
        assert_eq!(format_number(-3.25, 0.0), "-3.25");
        assert_eq!(format_number(12345.6, 0.0), "12346");
        assert_eq!(format_number(123456.0, 0.0), "1.235e5");
        assert_eq!(format_number(0.00012, 0.0), "1.2e-4");
        assert_eq!(format_number(0.1 + 0.2, 0.1), "0.3");
        assert_eq!(format_number(1000.25, 0.25), "1000.25");
        assert_eq!(format_number(-0.00001, 0.1), "-1e-5");
        assert_eq!(format_number(f64::INFINITY, 0.0), "inf");
    }

    #[test]
    fn axis_labels_tell_close_values_apart() {
        let labels = axis_labels(&[0.1, 0.10001, 0.2, 0.2]);
        assert_eq!(labels, ["0.1", "0.10001", "0.2", "0.2"]);
        let log: Vec<f64> = (0..5).map(|i| 1e-4 * 10f64.powi(i)).collect();
        assert_eq!(axis_labels(&log), ["1e-4", "0.001", "0.01", "0.1", "1"]);
        assert_eq!(axis_labels(&[1.4226651, 1.0110612]), ["1.423", "1.011"]);
    }

    #[test]
    fn colour_map_ends() {
        assert_eq!(viridis(0.0), VIRIDIS[0]);
        assert_eq!(viridis(1.0), VIRIDIS[32]);
        assert_eq!(viridis(f64::NAN), VIRIDIS[0]);
        assert_eq!(viridis(7.0), VIRIDIS[32]);
    }
}
