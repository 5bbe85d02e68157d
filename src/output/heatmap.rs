//! `heatmap_<value>_<x>_<y>.csv` (the matrix with its axis values), `.png`, and
//! `heatmap_<value>_<x>_<y>_cells.csv` (every cell with the design that achieves it).
//!
//! Matrix layout: the first row is `<y> \ <x>` then the x values; every further row is
//! one y value then the reduced values of its cells (empty where no valid design fell).
//! Cells layout: one row per cell (y slowest, x fastest): the x and y values, the cell's
//! value, the number of valid designs in it, and, for `max` and `min`, the index of the
//! design achieving the value (the lowest on ties) and its values of the other axes.

use crate::eval::Precision;
use crate::model::params::Param;
use crate::model::schema;
use crate::output::png::{write_heatmap_png, HeatmapPicture};
use crate::output::rows::format_number;
use crate::reduce::heatmap::HeatmapAccumulator;
use crate::sweep::{Reduce, Sweep};
use anyhow::Context;
use std::path::Path;

/// File stem of a heatmap: `heatmap_<value>_<x>_<y>`.
pub fn stem(acc: &HeatmapAccumulator) -> String {
    format!("heatmap_{}_{}_{}", acc.spec.value, acc.spec.x.key(), acc.spec.y.key())
}

/// Axis title with unit, from the key's suffix.
fn axis_title(p: Param) -> String {
    let key = p.key();
    let unit = [
        ("_deg", "deg"),
        ("_mps", "m/s"),
        ("_m2", "m^2"),
        ("_m", "m"),
        ("_n", "N"),
        ("_nm2", "N/m^2"),
        ("_kgm3", "kg/m^3"),
    ]
    .iter()
    .find(|(s, _)| key.ends_with(s))
    .map_or("-", |(_, u)| u);
    format!("{key} [{unit}]")
}

/// File name of a heatmap's table of cells with the design achieving each:
/// `<stem>_cells.csv` (a shard's reduced cells are in its `state.json` instead).
pub fn cell_designs_file(acc: &HeatmapAccumulator) -> String {
    format!("{}_cells.csv", stem(acc))
}

/// The axes a heatmap reduces over: (position among the sweep's axes, parameter).
fn other_axes(sweep: &Sweep, acc: &HeatmapAccumulator) -> Vec<(usize, Param)> {
    sweep
        .axes
        .iter()
        .enumerate()
        .filter(|(_, a)| a.param != acc.spec.x && a.param != acc.spec.y)
        .map(|(pos, a)| (pos, a.param))
        .collect()
}

/// Writes the cells table of one heatmap into `dir` (see the module doc).
fn write_cells(
    dir: &Path,
    sweep: &Sweep,
    acc: &HeatmapAccumulator,
    precision: Precision,
) -> anyhow::Result<()> {
    let (_, x_axis) = sweep.axis(acc.spec.x).expect("validated axis");
    let (_, y_axis) = sweep.axis(acc.spec.y).expect("validated axis");
    let extremum = acc.spec.reduce != Reduce::Mean;
    let others = other_axes(sweep, acc);
    let path = dir.join(cell_designs_file(acc));
    let write = || -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(&path)?;
        let mut row = vec![
            acc.spec.x.key().to_string(),
            acc.spec.y.key().to_string(),
            format!("{}_{}", acc.spec.reduce.name(), acc.spec.value),
            "designs".to_string(),
        ];
        if extremum {
            row.push("design_index".into());
            row.extend(others.iter().map(|(_, p)| p.key().to_string()));
        }
        w.write_record(&row)?;
        for (iy, y) in y_axis.values.iter().enumerate() {
            for (ix, x) in x_axis.values.iter().enumerate() {
                let cell = acc.cells()[iy * acc.nx + ix];
                row.clear();
                row.push(format!("{x}"));
                row.push(format!("{y}"));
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

/// Writes the CSVs and PNG of one heatmap into `dir`; `marker` is the optimum design.
pub fn write_heatmap(
    dir: &Path,
    sweep: &Sweep,
    acc: &HeatmapAccumulator,
    marker: Option<u64>,
    precision: Precision,
) -> anyhow::Result<()> {
    let (x_pos, x_axis) = sweep.axis(acc.spec.x).expect("validated axis");
    let (y_pos, y_axis) = sweep.axis(acc.spec.y).expect("validated axis");
    let stem = stem(acc);
    let path = dir.join(format!("{stem}.csv"));
    let mut cells = Vec::with_capacity(acc.nx * acc.ny);
    let mut write = || -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(&path)?;
        let mut row = vec![format!("{} \\ {}", acc.spec.y.key(), acc.spec.x.key())];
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
    write_cells(dir, sweep, acc, precision)?;

    let others: Vec<&str> = other_axes(sweep, acc).iter().map(|(_, p)| p.key()).collect();
    let title = if others.is_empty() {
        format!("{} — {}", acc.spec.value, sweep.name)
    } else {
        format!("{}, {} over {} — {}", acc.spec.value, acc.spec.reduce.name(), others.join(", "), sweep.name)
    };
    let unit = schema::find(&acc.spec.value).map_or("-", |c| c.unit);
    let value_label = format!("{} [{unit}]", acc.spec.value);
    let marker = marker.map(|i| (sweep.axis_digit(i, x_pos), sweep.axis_digit(i, y_pos)));
    write_heatmap_png(
        &dir.join(format!("{stem}.png")),
        &HeatmapPicture {
            title: &title,
            x_label: &axis_title(acc.spec.x),
            y_label: &axis_title(acc.spec.y),
            value_label: &value_label,
            x_values: &x_axis.values,
            y_values: &y_axis.values,
            cells: &cells,
            marker,
        },
    )
}
