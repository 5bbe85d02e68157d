//! `columns.csv`: every column of `points.csv` and `optimum.csv`, in their order, with
//! its unit, its meaning and the modes where it holds a value: the axes (from the
//! parameters' docs), the outputs of the sweep's mode (from the schema, `model::schema`),
//! `status` and `design_index`.

use crate::model::mode::Modes;
use crate::output::rows::output_columns;
use crate::sweep::Sweep;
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

/// The rows of `columns.csv` for `sweep`: name, unit, description, modes.
pub fn column_rows(sweep: &Sweep) -> Vec<[String; 4]> {
    let all = Modes::ALL.names();
    let mut rows: Vec<[String; 4]> = sweep
        .axes
        .iter()
        .map(|a| {
            let p = a.param;
            let doc = format!("Input (an axis of the sweep): {}", p.doc());
            [p.key().into(), p.unit().into(), doc, all.clone()]
        })
        .collect();
    rows.extend(output_columns(sweep).map(|c| [c.name.into(), c.unit.into(), c.doc.into(), c.modes.names()]));
    rows.push(["status".into(), "-".into(), STATUS_DOC.into(), all.clone()]);
    rows.push(["design_index".into(), "-".into(), DESIGN_INDEX_DOC.into(), all]);
    rows
}

/// Writes `columns.csv` into `dir`.
pub fn write_columns(dir: &Path, sweep: &Sweep) -> anyhow::Result<()> {
    let path = dir.join(COLUMNS_FILE);
    let write = || -> anyhow::Result<()> {
        let mut w = csv::Writer::from_path(&path)?;
        w.write_record(["name", "unit", "description", "modes"])?;
        for row in column_rows(sweep) {
            w.write_record(&row)?;
        }
        Ok(w.flush()?)
    };
    write().with_context(|| format!("writing {}", path.display()))
}
