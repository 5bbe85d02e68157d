//! The rotor disk of one forward-flight design as rotor engineers draw it: a value
//! (angle of attack, lift coefficient) over azimuth x radius as a polar picture seen from
//! above, the nose up: `psi = 0` downstream (at the bottom), the blade turning
//! anticlockwise, so the advancing side (`psi = 90`) on the right. The elements in
//! reverse flow are grey, the reverse-flow circle `r = -mu sin psi` dashed over them, the
//! root cut-out left blank; a colour bar (the heatmaps') and a legend under the disk.

use super::canvas::{Canvas, Colour, Path, Point, Rect, Stroke, TextStyle, FRAME, INK};
use super::colormap::ColourScale;
use super::figure::{blank, titles, HEIGHT, LEGEND_SIZE, MARGIN, TICK_SIZE, WIDTH};
use super::heatmap::bar;
use super::legend::{Entry, Key, Legend};
use super::text::Align;
use anyhow::{bail, Result};
use std::f32::consts::PI;

/// Fill of the elements in reverse flow.
pub const REVERSE_FLOW: [u8; 3] = [150, 150, 150];
/// Room for the azimuth labels around the disk.
const LABEL_ROOM: f32 = 34.0;
/// Stroke of the reverse-flow circle.
fn circle_stroke() -> Stroke {
    Stroke { width: 1.6, colour: Colour::opaque(INK), dash: Some([6.0, 4.0]), round: false }
}

/// Everything one disk picture shows.
#[derive(Clone, Copy, Debug)]
pub struct DiskPicture<'a> {
    /// Title, e.g. "Angle of attack over the disk of design 12".
    pub title: &'a str,
    /// Line under the title (the sweep's name); empty for none.
    pub subtitle: &'a str,
    /// Colour bar title with unit.
    pub value_label: &'a str,
    /// Advance ratio: the reverse-flow circle's diameter.
    pub mu: f64,
    /// Root cut-out r0 (the stations span r0..1 in equal annuli).
    pub root_cutout: f64,
    /// Number of stations.
    pub stations: usize,
    /// Number of azimuths, equally spaced from `psi = 0`.
    pub azimuths: usize,
    /// `cells[k * stations + j]`: the value at azimuth `k`, station `j`; `None` in reverse
    /// flow.
    pub cells: &'a [Option<f64>],
    /// The cells whose values span the colour scale (the others show its end colours).
    pub in_scale: &'a [bool],
}

/// The disk's centre and radius on the canvas.
#[derive(Clone, Copy, Debug)]
pub struct DiskFrame {
    /// Centre.
    pub cx: f32,
    /// Centre.
    pub cy: f32,
    /// Radius of the tip, r = 1.
    pub radius: f32,
}

impl DiskFrame {
    /// The canvas point of radius `r` (r/R) at azimuth `psi` [rad].
    pub fn point(&self, r: f64, psi: f64) -> Point {
        let (s, c) = (psi as f32).sin_cos();
        Point { x: self.cx + self.radius * r as f32 * s, y: self.cy + self.radius * r as f32 * c }
    }
}

/// Where the disk goes within `area` (leaving room for its labels).
pub fn disk_frame(area: Rect) -> DiskFrame {
    let radius = (0.5 * area.width().min(area.height()) - LABEL_ROOM).max(10.0);
    DiskFrame { cx: 0.5 * (area.x0 + area.x1), cy: 0.5 * (area.y0 + area.y1), radius }
}

/// The outline of the cell between radii `r0..r1` and azimuths `a0..a1` [rad].
fn sector(f: &DiskFrame, (r0, r1): (f64, f64), (a0, a1): (f64, f64)) -> Path {
    const STEPS: usize = 6;
    let at = |i: usize| a0 + (a1 - a0) * i as f64 / STEPS as f64;
    let mut pts: Vec<Point> = (0..=STEPS).map(|i| f.point(r1, at(i))).collect();
    pts.extend((0..=STEPS).rev().map(|i| f.point(r0, at(i))));
    Path::polygon(&pts)
}

/// Checks that the picture's parts agree in size.
fn validate(pic: &DiskPicture) -> Result<()> {
    let n = pic.stations * pic.azimuths;
    if n == 0 || pic.cells.len() != n || pic.in_scale.len() != n {
        bail!(
            "a disk picture of {} x {} elements has {} cells and {} scale flags",
            pic.azimuths,
            pic.stations,
            pic.cells.len(),
            pic.in_scale.len()
        );
    }
    Ok(())
}

/// The legend under the disk.
fn legend(pic: &DiskPicture) -> Legend {
    let mut entries = vec![Entry::new(Key::Line(circle_stroke(), None), "reverse-flow circle r = −μ sin ψ")];
    if pic.cells.iter().any(Option::is_none) {
        entries.push(Entry::new(Key::Swatch(REVERSE_FLOW), "reverse flow (UT < 0)"));
    }
    Legend { entries, title: None, size: LEGEND_SIZE }.fit_width(WIDTH - 2.0 * MARGIN)
}

/// Renders `pic` onto a new canvas.
pub fn render_disk(pic: &DiskPicture) -> Result<Canvas> {
    validate(pic)?;
    let mut canvas = blank();
    let top = titles(&mut canvas, pic.title, pic.subtitle);
    let legend = legend(pic);
    let legend_h = legend.rows_height(WIDTH - 2.0 * MARGIN);
    let legend_top = HEIGHT - MARGIN - legend_h;
    let bottom = legend_top - 8.0;
    let values = pic.cells.iter().zip(pic.in_scale).filter(|(_, &s)| s).filter_map(|(c, _)| *c);
    let scale = ColourScale::new(values, None);
    let first = disk_frame(Rect::new(MARGIN, top, WIDTH - MARGIN, bottom));
    let column =
        |f: &DiskFrame| Rect::new(f.cx - f.radius, f.cy - f.radius, f.cx + f.radius, f.cy + f.radius);
    let ticks = bar::ticks(&scale, column(&first));
    let frame = disk_frame(Rect::new(MARGIN, top, WIDTH - MARGIN - bar::width(&ticks), bottom));
    draw_cells(&mut canvas, pic, &frame, &scale);
    draw_guides(&mut canvas, pic, &frame);
    let plot = column(&frame);
    bar::draw(
        &mut canvas,
        &scale,
        &bar::ticks(&scale, plot),
        &[],
        plot.x1 + LABEL_ROOM,
        plot,
        pic.value_label,
    );
    legend.draw_rows(&mut canvas, WIDTH / 2.0, legend_top, WIDTH - 2.0 * MARGIN);
    Ok(canvas)
}

/// Fills every element's cell: its value's colour, or the reverse-flow grey.
fn draw_cells(canvas: &mut Canvas, pic: &DiskPicture, f: &DiskFrame, scale: &ColourScale) {
    let dr = (1.0 - pic.root_cutout) / pic.stations as f64;
    let dpsi = 2.0 * std::f64::consts::PI / pic.azimuths as f64;
    for k in 0..pic.azimuths {
        let psi = k as f64 * dpsi;
        for j in 0..pic.stations {
            let r0 = pic.root_cutout + j as f64 * dr;
            let rgb = pic.cells[k * pic.stations + j].map_or(REVERSE_FLOW, |v| scale.colour(Some(v)));
            // A hairline of the same colour closes the antialiasing seams between cells.
            let path = sector(f, (r0, r0 + dr), (psi - 0.5 * dpsi, psi + 0.5 * dpsi));
            canvas.shape(path, Colour::opaque(rgb), Stroke::solid(0.5, rgb));
        }
    }
}

/// The tip and root circles, rings at r/R 0.25, 0.5, 0.75, the reverse-flow circle, the
/// azimuth labels and the flight direction.
fn draw_guides(canvas: &mut Canvas, pic: &DiskPicture, f: &DiskFrame) {
    let ring = |r: f64| Path::circle(f.cx, f.cy, f.radius * r as f32);
    let faint = Stroke { width: 0.6, colour: Colour::with_alpha(INK, 0.35), dash: None, round: false };
    for r in [0.25, 0.5, 0.75] {
        if r > pic.root_cutout {
            canvas.stroke(ring(r), faint.clone());
            let p = f.point(r, PI as f64 * 0.75);
            canvas.text(&format!("{r}"), p.x + 2.0, p.y, TextStyle::new(TICK_SIZE * 0.85, Align::Start));
        }
    }
    canvas.shape(ring(pic.root_cutout), Colour::opaque([255, 255, 255]), Stroke::solid(0.8, FRAME));
    canvas.stroke(ring(1.0), Stroke::solid(1.0, FRAME));
    // r = -mu sin psi: the circle of diameter mu through the centre, on the retreating side.
    let half = 0.5 * pic.mu as f32 * f.radius;
    if half > 0.0 {
        canvas.stroke(Path::circle(f.cx - half, f.cy, half), circle_stroke());
    }
    let style = TextStyle::new(TICK_SIZE, Align::Centre);
    let gap = 0.5 * LABEL_ROOM;
    canvas.text("ψ = 0° (tail)", f.cx, f.cy + f.radius + gap, style);
    canvas.text("ψ = 180° (nose)", f.cx, f.cy - f.radius - gap, style);
    let side = TextStyle::new(TICK_SIZE, Align::Centre).angle(90.0);
    canvas.text("ψ = 90°, advancing", f.cx + f.radius + gap, f.cy, side);
    canvas.text("ψ = 270°, retreating", f.cx - f.radius - gap, f.cy, side);
    let arrow_x = f.cx + 0.72 * f.radius + gap;
    let mut arrow = Path::new();
    arrow.move_to(arrow_x, f.cy - 0.78 * f.radius);
    arrow.line_to(arrow_x, f.cy - 0.98 * f.radius);
    arrow.move_to(arrow_x - 4.0, f.cy - 0.93 * f.radius);
    arrow.line_to(arrow_x, f.cy - 0.98 * f.radius);
    arrow.line_to(arrow_x + 4.0, f.cy - 0.93 * f.radius);
    canvas.stroke(arrow, Stroke::solid(1.2, INK));
    canvas.text("flight", arrow_x, f.cy - 0.72 * f.radius, TextStyle::new(TICK_SIZE * 0.9, Align::Centre));
}
