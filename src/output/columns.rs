//! `columns.csv`: every column of every CSV file of the output folder that has a header
//! row, with its unit, its meaning, the modes where it holds a value and the files that
//! hold it. First the columns of `points.csv` and `optimum.csv` (and `pareto.csv`), in
//! their order: the axes (from the parameters' docs), the outputs of the sweep's mode
//! (from the schema, `model::schema`), `status` and `design_index`; then the columns of
//! the maps' cells tables and line charts (`output::heatmap`, `output::plot`) and of
//! `power_curves.csv` (`output::power_curve::CURVE_COLUMNS`) and of `stations.csv`
//! (`model::stations::STATION_COLUMNS`) that those lack. A
//! heatmap's matrix (`heatmap_..._<y>.csv`, its header the x values) has no named
//! columns and is not listed.

use crate::model::mode::Modes;
use crate::model::params::Param;
use crate::model::schema;
use crate::model::spelling::Spelled;
use crate::model::stations::STATION_COLUMNS;
use crate::output::power_curve::CURVE_COLUMNS;
use crate::output::rows::output_columns;
use crate::output::stations::STATIONS_FILE;
use crate::sweep::{Chart, HeatmapSpec, Reduce, Sweep};
use anyhow::Context;
use std::path::Path;

/// The file name.
pub const COLUMNS_FILE: &str = "columns.csv";

/// What `status` holds.
pub const STATUS_DOC: &str =
    "ok, or the design's flags joined with | (thrust_unreachable, stalled, vortex_ring, not_converged, ...)";

/// What `design_index` holds.
pub const DESIGN_INDEX_DOC: &str =
    "The design's index: the mixed-radix number of its axis indices, the last axis varying fastest";

/// What a map's `designs` holds.
pub const DESIGNS_DOC: &str = "Designs without a failure flag that the point (cell) reduces over";

/// One row of `columns.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnRow {
    /// The column's name, as the CSV headers spell it.
    pub name: String,
    /// Its unit, `-` for a number without one.
    pub unit: String,
    /// What it holds.
    pub description: String,
    /// The modes where it holds a value, e.g. "hover, forward, mission".
    pub modes: String,
    /// The files of the folder that hold it, in the order they are written.
    pub files: Vec<String>,
}

/// The rows being gathered: a column already there (the same name and meaning) gains the
/// file; a new one, or one of the same name that means something else in this file
/// (`min_power_kw` of a line chart and of `power_curves.csv`), is a row of its own.
#[derive(Default)]
struct Rows(Vec<ColumnRow>);

impl Rows {
    /// Adds `file` to the row `name` of unit, description and modes `meta`.
    fn add(&mut self, name: &str, file: &str, meta: [String; 3]) {
        let [unit, description, modes] = meta;
        let same = |r: &&mut ColumnRow| r.name == name && r.description == description;
        if let Some(row) = self.0.iter_mut().find(same) {
            if !row.files.iter().any(|f| f == file) {
                row.files.push(file.to_string());
            }
            return;
        }
        self.0.push(ColumnRow { name: name.into(), unit, description, modes, files: vec![file.into()] });
    }

    /// Adds `file` to the row of the axis `p`.
    fn axis(&mut self, p: Param, file: &str) {
        let doc = format!("Input (an axis of the sweep): {}", p.doc());
        self.add(p.key(), file, [p.unit().into(), doc, Modes::ALL.names()]);
    }
}

/// The unit, description and modes of `design_index`.
fn design_index_meta() -> [String; 3] {
    ["-".into(), DESIGN_INDEX_DOC.into(), Modes::ALL.names()]
}

/// The unit, description and modes of a value a map reduces: an output column or an
/// input parameter.
fn value_meta(name: &str) -> [String; 3] {
    if let Some(c) = schema::find(name) {
        return [c.unit.into(), c.doc.into(), c.modes.names()];
    }
    let p = Param::ALL.iter().find(|p| p.key() == name).expect("a map's value is validated");
    [p.unit().into(), p.doc().into(), Modes::ALL.names()]
}

/// The columns of one map's cells table (`file`) into `rows`.
fn map_columns(rows: &mut Rows, sweep: &Sweep, spec: &HeatmapSpec, file: &str) {
    rows.axis(spec.x, file);
    if let Some(y) = spec.y {
        rows.axis(y, file);
    }
    let reduced = format!("{}_{}", spec.reduce.key(), spec.value);
    let [unit, doc, modes] = value_meta(&spec.value);
    let how = format!(
        "{} reduced by {} over every other axis (designs without a failure flag): {doc}",
        spec.value,
        spec.reduce.key()
    );
    rows.add(&reduced, file, [unit, how, modes]);
    rows.add("designs", file, ["-".into(), DESIGNS_DOC.into(), Modes::ALL.names()]);
    if spec.reduce != Reduce::Mean {
        rows.add("design_index", file, design_index_meta());
        for a in sweep.axes.iter().filter(|a| a.param != spec.x && Some(a.param) != spec.y) {
            rows.axis(a.param, file);
        }
    }
}

/// The rows of `columns.csv` for `sweep`, whose run wrote `files` (see the module doc).
pub fn column_rows(sweep: &Sweep, files: &[String]) -> Vec<ColumnRow> {
    let written = |f: &str| files.iter().any(|g| g == f);
    let mut rows = Rows::default();
    let tables: Vec<&str> =
        ["points.csv", "optimum.csv", "pareto.csv"].into_iter().filter(|f| written(f)).collect();
    for file in &tables {
        for a in &sweep.axes {
            rows.axis(a.param, file);
        }
        for c in output_columns(sweep) {
            rows.add(c.name, file, [c.unit.into(), c.doc.into(), c.modes.names()]);
        }
        rows.add("status", file, ["-".into(), STATUS_DOC.into(), Modes::ALL.names()]);
        rows.add("design_index", file, design_index_meta());
    }
    for spec in &sweep.output.heatmaps {
        let file = match spec.chart {
            Chart::Heatmap => format!("{}_cells.csv", spec.file_stem()),
            Chart::Line => format!("{}.csv", spec.file_stem()),
        };
        if written(&file) {
            map_columns(&mut rows, sweep, spec, &file);
        }
    }
    if written("power_curves.csv") {
        let file = "power_curves.csv";
        for a in sweep.axes.iter().filter(|a| a.param != Param::AdvanceRatio) {
            rows.axis(a.param, file);
        }
        for [name, unit, doc] in CURVE_COLUMNS {
            rows.add(name, file, [unit.into(), doc.into(), "forward".into()]);
        }
    }
    if written(STATIONS_FILE) {
        rows.add("design_index", STATIONS_FILE, design_index_meta());
        for &[name, unit, doc] in STATION_COLUMNS {
            rows.add(name, STATIONS_FILE, [unit.into(), doc.into(), Modes::ALL.names()]);
        }
    }
    rows.0
}

/// Writes `columns.csv` into `dir` for a run that wrote `files`.
pub fn write_columns(dir: &Path, sweep: &Sweep, files: &[String]) -> anyhow::Result<()> {
    let path = dir.join(COLUMNS_FILE);
    let write = || -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(&path)?;
        w.write_record(["name", "unit", "description", "modes", "files"])?;
        for r in column_rows(sweep, files) {
            w.write_record([&r.name, &r.unit, &r.description, &r.modes, &r.files.join(" ")])?;
        }
        Ok(w.flush()?)
    };
    write().with_context(|| format!("writing {}", path.display()))
}
