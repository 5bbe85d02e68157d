//! `summary.json`: what ran, on what, how fast, what came out.

use crate::eval::BackendInfo;
use crate::model::schema::COLUMNS;
use crate::model::spelling::Spelled;
use crate::model::status::{status_text, FLAGS};
use crate::reduce::counts::Counts;
use crate::sweep::Sweep;
use serde_json::{json, Map, Value};

/// Everything `summary.json` reports about one run.
pub struct RunReport<'a> {
    /// The sweep.
    pub sweep: &'a Sweep,
    /// The path that ran it.
    pub backend: &'a BackendInfo,
    /// Status counts and ranges.
    pub counts: &'a Counts,
    /// The best design (its `design_json`), if any was feasible.
    pub best: Option<&'a Value>,
    /// Wall time of the evaluation and writing [s].
    pub wall_time_s: f64,
    /// Files written, by name.
    pub files: &'a [String],
    /// Forward sweeps along `advance_ratio`: best endurance and best range
    /// (`output::power_curve`).
    pub power_curve: Option<&'a Value>,
    /// Mission sweeps: the Pareto front (`output::pareto`).
    pub pareto: Option<&'a Value>,
    /// The copies of the sweep file and its tables (`output::inputs`).
    pub inputs: &'a Value,
}

/// The fixed inputs (`Sweep::fixed`) by key, and the settings every design shares.
fn fixed_inputs(s: &Sweep) -> (Value, Value) {
    let fixed: Map<String, Value> =
        s.fixed.iter().map(|p| (p.key().into(), json!(s.base[p.index()]))).collect();
    let o = &s.options;
    let settings = json!({
        "twist_kind": o.twist_kind.key(),
        "tip_loss": if o.tip_loss { "prandtl" } else { "none" },
        "hub_loss": o.hub_loss,
        "swirl": o.swirl,
        "compressibility": o.compressibility,
        "small_angle": o.small_angle,
        "radial_stations": o.radial_stations,
    });
    (Value::Object(fixed), settings)
}

/// A design as a JSON object: inputs (every axis), outputs, status.
pub fn design_json(sweep: &Sweep, index: u64, r: &crate::model::schema::DesignResult) -> Value {
    let mut m = Map::new();
    m.insert("design_index".into(), json!(index));
    for (pos, axis) in sweep.axes.iter().enumerate() {
        m.insert(axis.param.key().into(), json!(axis.values[sweep.axis_digit(index, pos)]));
    }
    for c in sweep.mode.columns() {
        m.insert(c.name.into(), (c.get)(r).map_or(Value::Null, |v| json!(v)));
    }
    m.insert("status".into(), json!(status_text(r.status)));
    Value::Object(m)
}

/// Peak resident memory of this process so far [MiB] (Linux `VmHWM`; `None` elsewhere).
pub fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// The JSON text of `summary.json`.
pub fn summary_json(rep: &RunReport) -> String {
    let s = rep.sweep;
    let mut counts = Map::new();
    counts.insert("ok".into(), json!(rep.counts.ok));
    for ((_, name), n) in FLAGS.iter().zip(&rep.counts.per_flag) {
        counts.insert((*name).into(), json!(n));
    }
    counts.insert("failed".into(), json!(rep.counts.failed));
    let mut ranges = Map::new();
    for (c, r) in COLUMNS.iter().zip(&rep.counts.ranges) {
        if let Some((lo, hi)) = r {
            ranges.insert(c.name.into(), json!({ "min": lo, "max": hi }));
        }
    }
    let axes: Vec<Value> = s
        .axes
        .iter()
        .map(|a| json!({ "key": a.param.key(), "values": a.values.len(), "from": a.values[0], "to": a.values[a.values.len() - 1] }))
        .collect();
    let (fixed, settings) = fixed_inputs(s);
    let rate = if rep.wall_time_s > 0.0 { rep.counts.total as f64 / rep.wall_time_s } else { 0.0 };
    let v = json!({
        "rotorsweep_version": env!("CARGO_PKG_VERSION"),
        "sweep": { "name": s.name, "file": s.path.display().to_string(), "sha256": s.sha256 },
        "mode": s.mode.name(),
        "backend": rep.backend.backend,
        "adapter": rep.backend.adapter,
        "precision": format!("{:?}", rep.backend.precision).to_lowercase(),
        "designs": rep.counts.total,
        "inputs": rep.inputs,
        "fixed_inputs": fixed,
        "settings": settings,
        "axes": axes,
        "status_counts": counts,
        "wall_time_s": rep.wall_time_s,
        "designs_per_s": rate,
        "peak_memory_mib": peak_memory_mib(),
        "objective": format!("{}:{}", if s.output.maximize { "max" } else { "min" }, s.output.objective),
        "constraints": s.output.constraints.iter().map(|c| json!({ "column": c.column, "bound": if c.is_max { "max" } else { "min" }, "value": c.bound })).collect::<Vec<_>>(),
        "best": rep.best.cloned().unwrap_or(Value::Null),
        "ranges": ranges,
        "files": rep.files,
    });
    let mut v = v;
    if let (Some(pc), Some(m)) = (rep.power_curve, v.as_object_mut()) {
        m.insert("power_curve".into(), pc.clone());
    }
    if let (Some(mission), Some(m)) = (s.mode.mission(), v.as_object_mut()) {
        m.insert(
            "mission".into(),
            json!({
                "hover_weight": mission.hover_weight,
                "cruise_advance_ratios": mission.cruise.iter().map(|c| c.advance_ratio).collect::<Vec<_>>(),
                "cruise_weights": mission.cruise.iter().map(|c| c.weight).collect::<Vec<_>>(),
                "inflow": mission.forward.inflow.key(),
                "azimuth_stations": mission.forward.azimuth_stations,
            }),
        );
    }
    if let (Some(front), Some(m)) = (rep.pareto, v.as_object_mut()) {
        m.insert("pareto".into(), front.clone());
    }
    serde_json::to_string_pretty(&v).expect("JSON of plain values") + "\n"
}
