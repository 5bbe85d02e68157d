//! Forward sweeps with an `advance_ratio` axis: `power_curves.csv` (best endurance and
//! best range of every curve), `power_curve.png` and `.svg` and the `power_curve`
//! object of `summary.json` for the curve of the best design (its designs as the post-reduction
//! stage re-evaluated them on the run's evaluator, `crate::post`).

use crate::eval::Precision;
use crate::model::status::FAILED;
use crate::output::labels::human_label;
use crate::output::png::power_curve::{render_power_curve, PowerCurvePicture};
use crate::output::rows::format_number;
use crate::post::BestCurve;
use crate::reduce::power_curve::{Best, PowerCurves};
use crate::sweep::Sweep;
use anyhow::Context;
use serde_json::{json, Value};
use std::path::Path;

/// The columns of `power_curves.csv` after the axes of a curve: name, unit, description
/// (`columns.csv` lists them from here).
pub const CURVE_COLUMNS: [[&str; 3]; 6] = [
    ["best_endurance_mu", "-", "Advance ratio of least power along the curve (best endurance)"],
    ["min_power_kw", "kW", "Least shaft power along the curve"],
    ["best_endurance_design_index", "-", "The design of least power along the curve"],
    [
        "best_range_mu",
        "-",
        "Advance ratio of least CP/mu along the curve (best range: the tangent from the origin)",
    ],
    ["best_range_cp_over_mu", "-", "Least CP/mu along the curve"],
    ["best_range_design_index", "-", "The design of least CP/mu along the curve"],
];

/// Writes `power_curves.csv` and, when there is a best design, `power_curve.png` and
/// `.svg` (its curve `best`, re-evaluated). Returns the files written and the `summary.json` object.
pub fn write_power_curves(
    dir: &Path,
    sweep: &Sweep,
    curves: &PowerCurves,
    best: Option<&BestCurve>,
    precision: Precision,
) -> anyhow::Result<(Vec<String>, Value)> {
    let mut files = vec!["power_curves.csv".to_string()];
    let path = dir.join("power_curves.csv");
    write_curves_csv(&path, sweep, curves, precision)
        .with_context(|| format!("writing {}", path.display()))?;
    let Some(best) = best else {
        return Ok((files, json!({ "curves": curves.endurance.len() })));
    };
    let summary = best_design_curve(dir, sweep, curves, best, &mut files)?;
    Ok((files, summary))
}

/// `power_curves.csv`: one row per curve (see the README).
fn write_curves_csv(
    path: &Path,
    sweep: &Sweep,
    curves: &PowerCurves,
    precision: Precision,
) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    let others: Vec<usize> = (0..sweep.axes.len()).filter(|&p| p != curves.axis).collect();
    let mut header: Vec<String> = others.iter().map(|&p| sweep.axes[p].param.key().to_string()).collect();
    header.extend(CURVE_COLUMNS.iter().map(|c| c[0].to_string()));
    w.write_record(&header)?;
    for c in 0..curves.endurance.len() {
        let first = curves.design(c, 0);
        let mut row: Vec<String> =
            others.iter().map(|&p| format!("{}", sweep.axes[p].values[sweep.axis_digit(first, p)])).collect();
        for best in [curves.endurance[c], curves.range[c]] {
            match best {
                Some(b) => {
                    row.push(format!("{}", curves.mu_of(sweep, b.index)));
                    row.push(format_number(b.value, precision));
                    row.push(b.index.to_string());
                }
                None => row.extend([String::new(), String::new(), String::new()]),
            }
        }
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

/// The `summary.json` object of the best design's curve `best`, and `power_curve.png`
/// and `.svg` (added to `files`) when both optima lie on it and it has two points or more.
fn best_design_curve(
    dir: &Path,
    sweep: &Sweep,
    curves: &PowerCurves,
    best: &BestCurve,
    files: &mut Vec<String>,
) -> anyhow::Result<Value> {
    let c = best.curve;
    let (mut mu, mut induced, mut profile, mut parasite, mut points) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut index_of = Vec::new();
    for (k, (index, r)) in best.designs.iter().enumerate() {
        if r.status & FAILED != 0 || r.cp == 0.0 {
            continue;
        }
        let f = r.forward.unwrap_or_default();
        let kw = r.power_kw / r.cp;
        mu.push(curves.mu[k]);
        induced.push(r.cp_induced * kw);
        profile.push(r.cp_profile * kw);
        parasite.push(f.cp_parasite * kw);
        index_of.push(*index);
        points.push(json!({
            "advance_ratio": curves.mu[k], "power_kw": r.power_kw, "induced_kw": r.cp_induced * kw,
            "profile_kw": r.cp_profile * kw, "parasite_kw": f.cp_parasite * kw, "design_index": index,
        }));
    }
    let pick = |b: Option<Best>| b.and_then(|b| index_of.iter().position(|&i| i == b.index));
    let (endurance, range) = (pick(curves.endurance[c]), pick(curves.range[c]));
    let mu_at = |i: Option<usize>| i.map(|i| mu[i]);
    let summary = json!({
        "curves": curves.endurance.len(),
        "best_design_curve": {
            "best_endurance_mu": mu_at(endurance),
            "min_power_kw": curves.endurance[c].map(|b| b.value),
            "best_range_mu": mu_at(range),
            "best_range_cp_over_mu": curves.range[c].map(|b| b.value),
            "points": points,
        },
    });
    if let (Some(endurance), Some(range), true) = (endurance, range, mu.len() >= 2) {
        let title = format!("Power curve of the optimum design (design {})", best.best);
        let pic = PowerCurvePicture {
            title: &title,
            subtitle: &sweep.name,
            x_label: &human_label("advance_ratio").to_string(),
            y_label: &human_label("power_kw").to_string(),
            mu: &mu,
            induced_kw: &induced,
            profile_kw: &profile,
            parasite_kw: &parasite,
            endurance,
            range,
        };
        render_power_curve(&pic)?.save(&dir.join("power_curve"))?;
        files.extend(["power_curve.png".to_string(), "power_curve.svg".to_string()]);
    }
    Ok(summary)
}
