//! `heatmap_<value>_<reduce>_<x>_<y>.csv` (the matrix with its axis values), `.png` and
//! `.svg` (the same picture), and `heatmap_<value>_<reduce>_<x>_<y>_cells.csv` (every
//! cell with the design that achieves it); the cells table is also the CSV of a line
//! chart (`output::plot`).
//!
//! Matrix layout: the first row is `<y> \ <x>` then the x values; every further row is
//! one y value then the reduced values of its cells (empty where no valid design fell).
//! Cells layout: one row per cell (y slowest, x fastest): the x and y values (no y for a
//! line chart of one curve), the cell's value, the number of valid designs in it, and,
//! for `max` and `min`, the index of the design achieving the value (the lowest on ties)
//! and its values of the other axes.

use crate::eval::Precision;
use crate::model::params::Param;
use crate::model::spelling::Spelled;
use crate::output::labels::human_label;
use crate::output::png::heatmap::{render_heatmap, HeatmapPicture, Marker};
use crate::output::png::ticks::format_value;
use crate::output::rows::format_number;
use crate::reduce::heatmap::HeatmapAccumulator;
use crate::sweep::{Reduce, Sweep};
use anyhow::Context;
use std::path::Path;

/// The values of a map's y axis (its series); one value for a map of x alone.
pub(crate) fn y_values<'s>(sweep: &'s Sweep, acc: &HeatmapAccumulator) -> &'s [f64] {
    match acc.spec.y {
        Some(y) => &sweep.axis(y).expect("validated axis").1.values,
        None => &[f64::NAN],
    }
}

/// The axes a map reduces over: (position among the sweep's axes, parameter).
fn other_axes(sweep: &Sweep, acc: &HeatmapAccumulator) -> Vec<(usize, Param)> {
    sweep
        .axes
        .iter()
        .enumerate()
        .filter(|(_, a)| a.param != acc.spec.x && Some(a.param) != acc.spec.y)
        .map(|(pos, a)| (pos, a.param))
        .collect()
}

/// A map's title: the value's name, and how it was reduced over which axes.
pub(crate) fn title(sweep: &Sweep, acc: &HeatmapAccumulator) -> String {
    let others: Vec<String> =
        other_axes(sweep, acc).iter().map(|(_, p)| human_label(p.key()).in_sentence()).collect();
    let value = human_label(&acc.spec.value);
    if others.is_empty() {
        value.name
    } else {
        format!("{}, {} over {}", value.name, acc.spec.reduce.key(), others.join(", "))
    }
}

/// Writes the cells table of one map to `path` (see the module doc).
pub(crate) fn write_cells(
    path: &Path,
    sweep: &Sweep,
    acc: &HeatmapAccumulator,
    precision: Precision,
) -> anyhow::Result<()> {
    let (_, x_axis) = sweep.axis(acc.spec.x).expect("validated axis");
    let y_values = y_values(sweep, acc);
    let extremum = acc.spec.reduce != Reduce::Mean;
    let others = other_axes(sweep, acc);
    let write = || -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(path)?;
        let mut row = vec![acc.spec.x.key().to_string()];
        row.extend(acc.spec.y.map(|y| y.key().to_string()));
        row.push(format!("{}_{}", acc.spec.reduce.key(), acc.spec.value));
        row.push("designs".to_string());
        if extremum {
            row.push("design_index".into());
            row.extend(others.iter().map(|(_, p)| p.key().to_string()));
        }
        w.write_record(&row)?;
        for (iy, y) in y_values.iter().enumerate() {
            for (ix, x) in x_axis.values.iter().enumerate() {
                let cell = acc.cells()[iy * acc.nx + ix];
                row.clear();
                row.push(format!("{x}"));
                if acc.spec.y.is_some() {
                    row.push(format!("{y}"));
                }
                row.push(acc.value(ix, iy).map_or_else(String::new, |v| format_number(v, precision)));
                row.push(cell.count.to_string());
                if extremum {
                    if cell.count == 0 {
                        row.extend(std::iter::repeat_n(String::new(), 1 + others.len()));
                    } else {
                        row.push(cell.index.to_string());
                        for (pos, _) in &others {
                            row.push(format!(
                                "{}",
                                sweep.axes[*pos].values[sweep.axis_digit(cell.index, *pos)]
                            ));
                        }
                    }
                }
                w.write_record(&row)?;
            }
        }
        w.flush()?;
        Ok(())
    };
    write().with_context(|| format!("writing {}", path.display()))
}

/// Writes the CSVs, PNG and SVG of one heatmap into `dir`; `marker` is the optimum
/// design. Returns the names of the files written.
pub fn write_heatmap(
    dir: &Path,
    sweep: &Sweep,
    acc: &HeatmapAccumulator,
    marker: Option<u64>,
    precision: Precision,
) -> anyhow::Result<Vec<String>> {
    let y = acc.spec.y.expect("a heatmap has a y axis");
    let (x_pos, x_axis) = sweep.axis(acc.spec.x).expect("validated axis");
    let (y_pos, y_axis) = sweep.axis(y).expect("validated axis");
    let stem = acc.spec.file_stem();
    let path = dir.join(format!("{stem}.csv"));
    let mut cells = Vec::with_capacity(acc.nx * acc.ny);
    let mut write = || -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(&path)?;
        let mut row = vec![format!("{} \\ {}", y.key(), acc.spec.x.key())];
        row.extend(x_axis.values.iter().map(|v| format!("{v}")));
        w.write_record(&row)?;
        for (iy, y) in y_axis.values.iter().enumerate() {
            row.clear();
            row.push(format!("{y}"));
            for ix in 0..acc.nx {
                let v = acc.value(ix, iy);
                cells.push(v);
                row.push(v.map_or_else(String::new, |v| format_number(v, precision)));
            }
            w.write_record(&row)?;
        }
        w.flush()?;
        Ok(())
    };
    write().with_context(|| format!("writing {}", path.display()))?;
    let cells_file = format!("{stem}_cells.csv");
    write_cells(&dir.join(&cells_file), sweep, acc, precision)?;

    let marker = marker.map(|i| (sweep.axis_digit(i, x_pos), sweep.axis_digit(i, y_pos)));
    let at = |p: Param, v: f64| {
        let label = human_label(p.key());
        let unit = if label.unit == "-" { String::new() } else { format!(" {}", label.unit) };
        format!("{} {}{unit}", label.in_sentence(), format_value(v))
    };
    let legend = marker.map(|(ix, iy)| {
        format!(
            "{}: {}, {}",
            optimum_name(sweep),
            at(acc.spec.x, x_axis.values[ix]),
            at(y, y_axis.values[iy])
        )
    });
    let title = title(sweep, acc);
    let value = human_label(&acc.spec.value);
    let pic = HeatmapPicture {
        title: &title,
        subtitle: &sweep.name,
        x_label: &human_label(acc.spec.x.key()).to_string(),
        y_label: &human_label(y.key()).to_string(),
        value_label: &value.to_string(),
        x_values: &x_axis.values,
        y_values: &y_axis.values,
        cells: &cells,
        marker: marker.zip(legend.as_deref()).map(|((ix, iy), legend)| Marker { ix, iy, legend }),
        mask: None,
        colour_map: None,
    };
    render_heatmap(&pic)?.save(&dir.join(&stem))?;
    Ok(vec![format!("{stem}.csv"), cells_file, format!("{stem}.png"), format!("{stem}.svg")])
}

/// What the optimum star stands for, e.g. "Optimum (max figure of merit, constraints
/// met)".
fn optimum_name(sweep: &Sweep) -> String {
    let sense = if sweep.output.maximize { "max" } else { "min" };
    let objective = human_label(&sweep.output.objective).in_sentence();
    let met = if sweep.output.constraints.is_empty() { "" } else { ", constraints met" };
    format!("Optimum ({sense} {objective}{met})")
}
