//! The frame of an x-y picture (power curve, Pareto front): data ranges mapped onto the
//! plot rectangle, ticks at nice steps, the frame with its tick marks and labels, the
//! title and the axis titles.

use super::{
    format_number, nice_step, Align, Canvas, Direction, TextStyle, AXIS_TITLE_SIZE, FRAME, TICK_SIZE,
    TITLE_SIZE, WIDTH,
};

/// A plot rectangle [px] and the data ranges it shows.
pub(super) struct XyPlot {
    /// Left edge [px].
    pub left: f32,
    /// Top edge [px].
    pub top: f32,
    /// Right edge [px].
    pub right: f32,
    /// Bottom edge [px].
    pub bottom: f32,
    /// Horizontal data range (left, right edge).
    pub x: (f64, f64),
    /// Vertical data range (bottom, top edge).
    pub y: (f64, f64),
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

impl XyPlot {
    /// Pixel column of data value `v`.
    pub fn px(&self, v: f64) -> f32 {
        self.left + (self.right - self.left) * ((v - self.x.0) / (self.x.1 - self.x.0)) as f32
    }

    /// Pixel row of data value `v`.
    pub fn py(&self, v: f64) -> f32 {
        self.bottom - (self.bottom - self.top) * ((v - self.y.0) / (self.y.1 - self.y.0)) as f32
    }

    /// Draws the frame, the ticks of both axes, the title and the axis titles.
    pub fn draw_axes(&self, canvas: &mut Canvas, title: &str, x_label: &str, y_label: &str) {
        let (left, top, right, bottom) = (self.left, self.top, self.right, self.bottom);
        canvas.frame(left, top, right, bottom, FRAME);
        let tick = TextStyle::new(TICK_SIZE, Align::Centre, Direction::Horizontal);
        for (v, t) in ticks(self.x.0, self.x.1) {
            let x = self.px(v);
            canvas.rect(x - 0.5, bottom, x + 0.5, bottom + 6.0, FRAME);
            canvas.text(&t, x, bottom + 18.0, tick);
        }
        let ytick = TextStyle::new(TICK_SIZE, Align::End, Direction::Horizontal);
        for (v, t) in ticks(self.y.0, self.y.1) {
            let y = self.py(v);
            canvas.rect(left - 6.0, y - 0.5, left, y + 0.5, FRAME);
            canvas.text(&t, left - 10.0, y, ytick);
        }
        let title_style = TextStyle::new(TITLE_SIZE, Align::Centre, Direction::Horizontal).fit(
            &canvas.font,
            title,
            WIDTH as f32 - 40.0,
        );
        canvas.text(title, WIDTH as f32 / 2.0, 32.0, title_style);
        let axis = TextStyle::new(AXIS_TITLE_SIZE, Align::Centre, Direction::Horizontal).fit(
            &canvas.font,
            x_label,
            right - left,
        );
        canvas.text(x_label, (left + right) / 2.0, bottom + 52.0, axis);
        let up = TextStyle::new(AXIS_TITLE_SIZE, Align::Centre, Direction::Up);
        canvas.text(y_label, 30.0, (top + bottom) / 2.0, up);
    }
}
