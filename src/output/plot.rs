//! `[[output.plot]]`: `plot_<value>_<x>_by_<series>.csv` (the map's cells table, one
//! row per x value and series value: `output::heatmap`'s cells layout) and `.png` and
//! `.svg` (a line chart of the value against x, one curve per series value). Without a
//! series, `plot_<value>_<x>` holds one curve.

use crate::eval::Precision;
use crate::output::heatmap::{title, write_cells, y_values};
use crate::output::labels::human_label;
use crate::output::png::line_chart::{render_line_chart, LineChart, Series};
use crate::output::png::ticks::format_value;
use crate::reduce::heatmap::HeatmapAccumulator;
use crate::sweep::Sweep;
use std::path::Path;

/// A point of a curve: x, and the reduced value where a valid design fell.
type Point = (f64, Option<f64>);

/// Writes the CSV, PNG and SVG of one line chart into `dir`. Returns the names of the
/// files written.
pub fn write_plot(
    dir: &Path,
    sweep: &Sweep,
    acc: &HeatmapAccumulator,
    precision: Precision,
) -> anyhow::Result<Vec<String>> {
    let stem = acc.spec.file_stem();
    write_cells(&dir.join(format!("{stem}.csv")), sweep, acc, precision)?;
    let (_, x_axis) = sweep.axis(acc.spec.x).expect("validated axis");
    let curves: Vec<(String, Vec<Point>)> = y_values(sweep, acc)
        .iter()
        .enumerate()
        .map(|(iy, &y)| {
            let points = x_axis.values.iter().enumerate().map(|(ix, &x)| (x, acc.value(ix, iy))).collect();
            (series_name(acc, y), points)
        })
        .collect();
    let series: Vec<Series> = curves.iter().map(|(name, points)| Series { name, points }).collect();
    let legend_title = acc.spec.y.map(|y| human_label(y.key()).to_string()).unwrap_or_default();
    let chart = LineChart {
        title: &title(sweep, acc),
        subtitle: &sweep.name,
        x_label: &human_label(acc.spec.x.key()).to_string(),
        y_label: &human_label(&acc.spec.value).to_string(),
        legend_title: &legend_title,
        series: &series,
    };
    render_line_chart(&chart)?.save(&dir.join(&stem))?;
    Ok(vec![format!("{stem}.csv"), format!("{stem}.png"), format!("{stem}.svg")])
}

/// The legend entry of the curve at series value `y` (the value name for one curve).
fn series_name(acc: &HeatmapAccumulator, y: f64) -> String {
    match acc.spec.y {
        Some(_) => format_value(y),
        None => human_label(&acc.spec.value).name,
    }
}
