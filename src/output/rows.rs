//! Rows of `points.csv` and `optimum.csv`: the axis values, then the output columns,
//! then `status` and `design_index`.

use crate::eval::Precision;
use crate::model::schema::Column;
use crate::model::schema::DesignResult;
use crate::model::status::status_text;
use crate::sweep::Sweep;
use std::io::Write;

/// Writes CSV rows of designs, numbers formatted to round-trip their precision.
pub struct RowWriter<W: Write> {
    out: csv::Writer<W>,
    precision: Precision,
    record: Vec<String>,
}

/// Shortest text that reads back to the same number at `precision`.
pub fn format_number(v: f64, precision: Precision) -> String {
    match precision {
        Precision::F64 => format!("{v}"),
        Precision::F32 => format!("{}", v as f32),
    }
}

/// Output columns written after the axes: all but one named like an axis
/// (`collective_deg` when the collective is swept rather than trimmed).
pub fn output_columns(sweep: &Sweep) -> impl Iterator<Item = &'static Column> + '_ {
    sweep.mode.columns().filter(|c| !sweep.axes.iter().any(|a| a.param.key() == c.name))
}

/// The header: axis keys, output columns, `status`, `design_index`.
pub fn header(sweep: &Sweep) -> Vec<&'static str> {
    let mut h: Vec<&'static str> = sweep.axes.iter().map(|a| a.param.key()).collect();
    h.extend(output_columns(sweep).map(|c| c.name));
    h.push("status");
    h.push("design_index");
    h
}

/// The fields of design `index`'s row, into `record`.
pub fn fill_row(record: &mut Vec<String>, sweep: &Sweep, index: u64, r: &DesignResult, precision: Precision) {
    record.clear();
    for (pos, axis) in sweep.axes.iter().enumerate() {
        record.push(format!("{}", axis.values[sweep.axis_digit(index, pos)]));
    }
    for c in output_columns(sweep) {
        record.push((c.get)(r).map_or_else(String::new, |v| format_number(v, precision)));
    }
    record.push(status_text(r.status));
    record.push(index.to_string());
}

impl<W: Write> RowWriter<W> {
    /// Starts a table on `out` and writes its header.
    pub fn new(out: W, sweep: &Sweep, precision: Precision) -> anyhow::Result<Self> {
        let mut out = csv::WriterBuilder::new().from_writer(out);
        out.write_record(header(sweep))?;
        Ok(RowWriter { out, precision, record: Vec::new() })
    }

    /// Writes the row of design `index`.
    pub fn write(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) -> anyhow::Result<()> {
        fill_row(&mut self.record, sweep, index, r, self.precision);
        self.out.write_record(&self.record)?;
        Ok(())
    }

    /// Flushes (the underlying writer too, so that no error is left for its drop to
    /// swallow) and returns the underlying writer.
    pub fn finish(self) -> anyhow::Result<W> {
        let mut w = self.out.into_inner().map_err(|e| anyhow::anyhow!("writing CSV: {}", e.error()))?;
        w.flush()?;
        Ok(w)
    }
}
