//! Mission sweeps: `pareto.csv` (the front's designs, the columns of `optimum.csv`, by
//! increasing cruise power), `pareto.png` and `.svg` (when the front has a point) and
//! the `pareto` object of `summary.json`.

use crate::eval::Precision;
use crate::model::schema::DesignResult;
use crate::output::labels::human_label;
use crate::output::png::pareto::{render_pareto, ParetoPicture};
use crate::output::rows::RowWriter;
use crate::reduce::pareto::ParetoFront;
use crate::sweep::Sweep;
use anyhow::Context;
use serde_json::{json, Value};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// Writes `pareto.csv` and, when the front has a point, `pareto.png` and `.svg` (the
/// optimum design `best` starred where it lies on the front). Returns the files written and the
/// `summary.json` object.
pub fn write_pareto(
    dir: &Path,
    sweep: &Sweep,
    front: &ParetoFront<DesignResult>,
    best: Option<u64>,
    precision: Precision,
) -> anyhow::Result<(Vec<String>, Value)> {
    let mut files = vec!["pareto.csv".to_string()];
    let path = dir.join("pareto.csv");
    let write = || -> anyhow::Result<()> {
        let mut w = RowWriter::new(BufWriter::new(File::create(&path)?), sweep, precision)?;
        for p in front.points() {
            w.write(sweep, p.index, &p.item)?;
        }
        w.finish()?;
        Ok(())
    };
    write().with_context(|| format!("writing {}", path.display()))?;
    let points: Vec<(f64, f64, u64)> =
        front.points().iter().map(|p| (p.cruise_power_kw, p.figure_of_merit, p.index)).collect();
    if !points.is_empty() {
        let mu: Vec<String> = sweep
            .mode
            .mission()
            .iter()
            .flat_map(|m| m.cruise.iter().map(|c| c.advance_ratio.to_string()))
            .collect();
        let x_label = match mu.len() {
            1 => format!("Cruise power at μ = {}, kW", mu[0]),
            _ => format!("Cruise power, weighted mean at μ = {}, kW", mu.join(", ")),
        };
        let n = points.len();
        let title = format!("Pareto front of {n} design{}", if n == 1 { "" } else { "s" });
        let sense = if sweep.output.maximize { "max" } else { "min" };
        let objective = human_label(&sweep.output.objective).in_sentence();
        let optimum_legend = format!("optimum by {sense} {objective} (optimum.csv row 1)");
        let pic = ParetoPicture {
            title: &title,
            subtitle: &sweep.name,
            x_label: &x_label,
            y_label: "Hover figure of merit",
            points: &points,
            optimum: best.and_then(|b| points.iter().position(|p| p.2 == b)),
            optimum_legend: &optimum_legend,
        };
        render_pareto(&pic)?.save(&dir.join("pareto"))?;
        files.extend(["pareto.png".to_string(), "pareto.svg".to_string()]);
    }
    let summary = json!({
        "points": points.len(),
        "front": points
            .iter()
            .map(|p| json!({ "design_index": p.2, "cruise_power_kw": p.0, "figure_of_merit": p.1 }))
            .collect::<Vec<_>>(),
    });
    Ok((files, summary))
}
