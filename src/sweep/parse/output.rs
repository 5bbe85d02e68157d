//! Stage 3 of the parser: the `[output]` table, whose columns the mode decides (the
//! objective, the constraints, the heatmaps).

use super::{Item, Parser};
use crate::error::InputError;
use crate::model::mode::ModeKind;
use crate::model::params::Param;
use crate::model::schema::{self, Group};
use crate::model::spelling::Spelled;
use crate::sweep::axis::Axis;
use crate::sweep::{Chart, Constraint, HeatmapSpec, OutputSpec, Reduce};
use toml::de::DeValue;
use toml::Spanned;

/// What decides the output columns while the sweep is parsed: the mode, and in mission
/// mode the number of cruise points.
#[derive(Clone, Copy)]
pub(super) struct Scope {
    pub(super) kind: ModeKind,
    pub(super) cruise_points: usize,
}

impl Parser<'_> {
    /// The `[output]` table `item` (defaults when not given) of a sweep with `axes`, whose
    /// columns `scope` decides.
    pub(super) fn output(
        &self,
        item: Option<&Item>,
        axes: &[Axis],
        scope: Scope,
    ) -> Result<OutputSpec, InputError> {
        // Forward flight has no figure of merit: its default ranks by least power; a
        // mission by least mission-weighted power.
        let (objective, maximize) = scope.kind.default_objective();
        let mut spec = OutputSpec {
            points: true,
            max_points: 1_000_000,
            top: 20,
            objective: objective.into(),
            maximize,
            constraints: Vec::new(),
            heatmaps: Vec::new(),
        };
        let Some(item) = item else { return Ok(spec) };
        let table = self.table(item, "output")?;
        for (key, value) in table.iter() {
            let k = key.get_ref().as_ref();
            let full = format!("output.{k}");
            match k {
                "points" => spec.points = self.boolean(value, &full)?,
                "max_points" => spec.max_points = self.integer(value, &full, 0, i64::MAX)? as u64,
                "top" => spec.top = self.integer(value, &full, 0, 1_000_000)? as usize,
                "objective" => {
                    let text = self.string(value, &full)?;
                    let (dir, column) = text.split_once(':').ok_or_else(|| {
                        self.err(
                            value.span().start,
                            &full,
                            format!("objective \"{text}\" must read \"max:COLUMN\" or \"min:COLUMN\""),
                        )
                    })?;
                    spec.maximize = match dir {
                        "max" => true,
                        "min" => false,
                        _ => {
                            return Err(self.err(
                                value.span().start,
                                &full,
                                format!("objective direction \"{dir}\" must be \"max\" or \"min\""),
                            ))
                        }
                    };
                    self.check_column(column, value, &full, scope)?;
                    spec.objective = column.to_string();
                }
                "constraints" => {
                    let t = self.table(value, &full)?;
                    for (ck, cv) in t.iter() {
                        let name = ck.get_ref().as_ref();
                        let ckey = format!("{full}.{name}");
                        let (column, is_max) = if let Some(c) = name.strip_suffix("_max") {
                            (c, true)
                        } else if let Some(c) = name.strip_suffix("_min") {
                            (c, false)
                        } else {
                            return Err(self.err(
                                ck.span().start,
                                &ckey,
                                "a constraint key must be COLUMN_max or COLUMN_min",
                            ));
                        };
                        self.check_column(column, ck, &ckey, scope)?;
                        let bound = self.number(cv, &ckey)?;
                        spec.constraints.push(Constraint { column: column.into(), is_max, bound });
                    }
                }
                "heatmap" | "plot" => {
                    let chart = if k == "plot" { Chart::Line } else { Chart::Heatmap };
                    let DeValue::Array(list) = value.get_ref() else {
                        return Err(self.err(
                            value.span().start,
                            &full,
                            format!("must be an array of tables ([[output.{k}]])"),
                        ));
                    };
                    for h in list.iter() {
                        self.check_map_count(spec.heatmaps.len(), h.span().start, &full)?;
                        let map = self.map(h, axes, scope, chart)?;
                        self.check_duplicate(&spec.heatmaps, &map, h.span().start, &full)?;
                        spec.heatmaps.push(map);
                    }
                }
                _ => {
                    return Err(self.unknown(
                        key,
                        &full,
                        "points, max_points, top, objective, constraints, heatmap, plot",
                    ))
                }
            }
        }
        Ok(spec)
    }

    /// One `[[output.heatmap]]` (`chart` Heatmap: keys x, y, value, reduce) or
    /// `[[output.plot]]` (Line: keys x, series, value, reduce; without series, one curve).
    fn map(&self, item: &Item, axes: &[Axis], scope: Scope, chart: Chart) -> Result<HeatmapSpec, InputError> {
        let (section, second, keys) = match chart {
            Chart::Heatmap => ("output.heatmap", "y", "x, y, value, reduce"),
            Chart::Line => ("output.plot", "series", "x, series, value, reduce"),
        };
        let t = self.table(item, section)?;
        let (mut x, mut y, mut value, mut reduce) = (None, None, None, Reduce::Max);
        for (key, v) in t.iter() {
            let k = key.get_ref().as_ref();
            let full = format!("{section}.{k}");
            match k {
                "x" => x = Some((self.map_axis(v, &full, axes, chart)?, v.span().start)),
                _ if k == second => y = Some((self.map_axis(v, &full, axes, chart)?, v.span().start)),
                "value" => {
                    let name = self.string(v, &full)?;
                    self.check_column(name, v, &full, scope)?;
                    value = Some(name.to_string());
                }
                "reduce" => reduce = self.spelled(v, &full, "reduce")?,
                _ => return Err(self.unknown(key, &full, keys)),
            }
        }
        let start = item.span().start;
        let missing = |k: &str| self.err(start, &format!("{section}.{k}"), format!("missing key `{k}`"));
        let (x, _) = x.ok_or_else(|| missing("x"))?;
        let y = match (y, chart) {
            (None, Chart::Heatmap) => return Err(missing("y")),
            (None, Chart::Line) => None,
            (Some((y, y_at)), _) if y == x => {
                return Err(self.err(
                    y_at,
                    &format!("{section}.{second}"),
                    format!("x and {second} must be different axes"),
                ))
            }
            (Some((y, y_at)), _) => {
                self.check_map_cells(axes, x, y, y_at, &format!("{section}.{second}"))?;
                Some(y)
            }
        };
        let value = value.ok_or_else(|| missing("value"))?;
        Ok(HeatmapSpec { x, y, value, reduce, chart })
    }

    /// The axis a map's `x`, `y` or `series` (the string `v`, key `full`) names. A
    /// heatmap in a sweep of one axis is refused with the line chart to draw instead.
    fn map_axis(&self, v: &Item, full: &str, axes: &[Axis], chart: Chart) -> Result<Param, InputError> {
        let name = self.string(v, full)?;
        if let (Chart::Heatmap, [only]) = (chart, axes) {
            return Err(self.err(
                v.span().start,
                full,
                format!(
                    "a heatmap needs two axes and this sweep has one ({0}): draw a line chart instead, [[output.plot]] x = \"{0}\"",
                    only.param.key()
                ),
            ));
        }
        let axis = axes.iter().find(|a| a.param.key() == name).ok_or_else(|| {
            let names: Vec<_> = axes.iter().map(|a| a.param.key()).collect();
            self.err(
                v.span().start,
                full,
                format!(
                    "\"{name}\" is not an axis of this sweep (axes: {})",
                    if names.is_empty() { "none".to_string() } else { names.join(", ") }
                ),
            )
        })?;
        Ok(axis.param)
    }

    /// Refuses `map` (at `at`, key `full`) when an earlier map writes the same files: two
    /// identical heatmaps, or two line charts of the same value, x and series.
    fn check_duplicate(
        &self,
        earlier: &[HeatmapSpec],
        map: &HeatmapSpec,
        at: usize,
        full: &str,
    ) -> Result<(), InputError> {
        let stem = map.file_stem();
        if !earlier.iter().any(|m| m.file_stem() == stem) {
            return Ok(());
        }
        let why = match map.chart {
            Chart::Heatmap => "the same heatmap is given twice",
            Chart::Line => "a line chart of the same value, x and series is given already (their files are named by value, x and series: one reduce per chart)",
        };
        Err(self.err(at, full, format!("{why}: both would write {stem}.*")))
    }

    /// Checks that `name` is an output column of the sweep's mode (or an input key). The
    /// figure of merit, empty in forward flight, the forward-only columns, empty in hover
    /// and mission mode, and the mission columns, empty outside mission mode (and beyond
    /// its cruise points), are refused where they could only ever be empty.
    fn check_column<T>(
        &self,
        name: &str,
        at: &Spanned<T>,
        key: &str,
        scope: Scope,
    ) -> Result<(), InputError> {
        let mode = scope.kind.key();
        let refuse = |msg: String| Err(self.err(at.span().start, key, msg));
        if let Some(c) = schema::find(name) {
            if !c.modes.contains(scope.kind) {
                return refuse(match c.group {
                    Group::Shared => format!(
                        "{name} is a {} output (empty in mode \"{mode}\"); try power_kw, l_over_de or cp",
                        c.modes.names()
                    ),
                    Group::Forward => {
                        format!("\"{name}\" is a forward-flight output (empty in mode \"{mode}\")")
                    }
                    Group::Mission => format!("\"{name}\" is a mission output (empty in mode \"{mode}\")"),
                });
            }
            if let Some(k) = c.cruise_point.filter(|&k| k >= scope.cruise_points) {
                let n = scope.cruise_points;
                return refuse(format!(
                    "\"{name}\" is empty: this mission has {n} cruise point(s) in mission.cruise_advance_ratios (it is point {})",
                    k + 1
                ));
            }
            return Ok(());
        }
        if Param::ALL.iter().any(|p| p.key() == name) {
            return Ok(());
        }
        let names: Vec<_> = schema::mode_columns(scope.kind, scope.cruise_points).map(|c| c.name).collect();
        refuse(format!("unknown column \"{name}\"; output columns: {}", names.join(", ")))
    }
}
