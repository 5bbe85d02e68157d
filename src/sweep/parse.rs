//! Reading a sweep file: TOML with spans, so every error names file, line, column, key.

use crate::cpu::rotor::MAX_STATIONS;
use crate::error::InputError;
use crate::model::mode::{Mode, ModeKind};
use crate::model::options::{AtmosphereSource, Control, ForwardInflow, ForwardSettings, Options, TwistKind};
use crate::model::params::{Param, ParamValues, Section, N_PARAMS};
use crate::model::schema::{self, Group};
use crate::sweep::axis::Axis;
use crate::sweep::files::{read_limited, sha256_hex, text, MAX_SWEEP_BYTES};
use crate::sweep::{Constraint, HeatmapSpec, OutputSpec, Reduce, Sweep};
use std::cell::Cell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::de::{DeTable, DeValue};
use toml::Spanned;

mod limits;
mod mission;
mod range;
mod tables;

/// Largest number of designs a sweep may hold.
pub const MAX_DESIGNS: u64 = 1 << 53;
/// Largest number of values one axis may hold.
pub const MAX_AXIS_VALUES: usize = 1 << 24;

type Table<'i> = DeTable<'i>;
type Item<'i> = Spanned<DeValue<'i>>;

/// Reads, parses and validates the sweep file at `path`.
pub fn load(path: &Path) -> Result<Sweep, InputError> {
    let bytes = read_limited(path, MAX_SWEEP_BYTES, true)
        .map_err(|why| InputError::file(path, format!("cannot read the sweep file: {why}")))?;
    let sha256 = sha256_hex(&bytes);
    let text = text(bytes).ok_or_else(|| InputError::file(path, "the sweep file is not UTF-8 text"))?;
    let mut sweep = parse_str(path, &text)?;
    sweep.sha256 = sha256;
    if let Some(notice) = sweep.table.as_ref().and_then(|t| t.extension_notice()) {
        eprintln!("{notice}");
    }
    Ok(sweep)
}

/// Parses sweep-file text (`path` names it in errors; tables are read beside it).
pub fn parse_str(path: &Path, text: &str) -> Result<Sweep, InputError> {
    parse_with(path, text, None)
}

/// Parses sweep-file text whose `table` files are at `tables` (by the name the sweep
/// file gives), e.g. the copies in a shard folder, instead of beside `path`.
pub fn parse_with(
    path: &Path,
    text: &str,
    tables: Option<&BTreeMap<String, PathBuf>>,
) -> Result<Sweep, InputError> {
    let root = DeTable::parse(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        InputError::at(path, text, offset, None, format!("TOML syntax error: {}", e.message().trim()))
    })?;
    Parser { path, text, tables, designs: Cell::new(1) }.sweep(root.get_ref())
}

struct Parser<'a> {
    path: &'a Path,
    text: &'a str,
    /// Where each `table` file is (a shard folder's copies), instead of beside `path`.
    tables: Option<&'a BTreeMap<String, PathBuf>>,
    /// The size of the grid so far (axes counted as they are read).
    designs: Cell<u64>,
}

/// What decides the output columns while the sweep is parsed: the mode, and in mission
/// mode the number of cruise points.
#[derive(Clone, Copy)]
struct Scope {
    kind: ModeKind,
    cruise_points: usize,
}

/// The numeric and option values gathered from one numeric section.
#[derive(Default)]
struct Gathered {
    values: BTreeMap<Param, (Vec<f64>, usize)>,
}

impl<'a> Parser<'a> {
    fn err(&self, offset: usize, key: &str, msg: impl Into<String>) -> InputError {
        InputError::at(self.path, self.text, offset, Some(key), msg)
    }

    fn sweep(&self, root: &Table) -> Result<Sweep, InputError> {
        let mut name = None;
        let mut mode = Mode::Hover;
        let mut gathered = Gathered::default();
        let mut twist_kind = TwistKind::Linear;
        let mut compressibility = true;
        let mut tip_loss = true;
        let mut hub_loss = false;
        let mut swirl = false;
        let mut radial_stations = 40u32;
        let mut small_angle = false;
        let mut output_item = None;
        // `[airfoil] table` (text, offset), `cd_offset` (value, offset), `compressibility` offset.
        let mut table_key: Option<(String, usize)> = None;
        let mut cd_offset: Option<(f64, usize)> = None;
        // `[airfoil] format` and `angle_unit` (key, value): the table reader's keys.
        let mut table_keys = Vec::new();
        let mut compressibility_at = None;
        let mut small_angle_at = None;
        // `mode = "forward"` offset; `inflow` (model, offset); `azimuth_stations`; `swirl` offset.
        let mut forward_at: Option<usize> = None;
        let mut inflow: Option<(ForwardInflow, usize)> = None;
        let mut azimuth_stations = 36u32;
        let mut swirl_at = None;
        // `mode = "mission"` offset; the `[mission]` table (key offset, item).
        let mut mission_at: Option<usize> = None;
        let mut mission_item: Option<(usize, &Item)> = None;
        for (key, item) in root.iter() {
            let k = key.get_ref().as_ref();
            match k {
                "name" => name = Some(self.string(item, "name")?.to_string()),
                "mode" => {
                    let v = self.string(item, "mode")?;
                    mode = match v {
                        "hover" => Mode::Hover,
                        "forward" => {
                            forward_at = Some(item.span().start);
                            Mode::Hover
                        }
                        "mission" => {
                            mission_at = Some(item.span().start);
                            Mode::Hover
                        }
                        _ => {
                            return Err(self.err(
                                item.span().start,
                                "mode",
                                format!(
                                    "unknown mode \"{v}\"; expected \"hover\", \"forward\" or \"mission\""
                                ),
                            ))
                        }
                    };
                }
                "rotor" | "airfoil" | "operating" => {
                    let section = match k {
                        "rotor" => Section::Rotor,
                        "airfoil" => Section::Airfoil,
                        _ => Section::Operating,
                    };
                    let table = self.table(item, k)?;
                    for (sub, value) in table.iter() {
                        let sk = sub.get_ref().as_ref();
                        let full = format!("{k}.{sk}");
                        if let Some(param) = Param::from_key(section, sk) {
                            let values = self.values(value, &full, param)?;
                            gathered.values.insert(param, (values, value.span().start));
                            continue;
                        }
                        match (section, sk) {
                            (Section::Rotor, "twist_kind") => {
                                twist_kind = match self.string(value, &full)? {
                                    "linear" => TwistKind::Linear,
                                    "ideal" => TwistKind::Ideal,
                                    other => {
                                        return Err(self.err(
                                            value.span().start,
                                            &full,
                                            format!(
                                        "unknown twist_kind \"{other}\"; expected \"linear\" or \"ideal\""
                                    ),
                                        ))
                                    }
                                }
                            }
                            (Section::Airfoil, "compressibility") => {
                                compressibility = self.boolean(value, &full)?;
                                compressibility_at = Some(value.span().start);
                            }
                            (Section::Airfoil, "table") => {
                                let t = self.string(value, &full)?;
                                if t.trim().is_empty() {
                                    return Err(self.err(value.span().start, &full, "empty path: give the polar table file, relative to the sweep file's folder"));
                                }
                                table_key = Some((t.to_string(), value.span().start));
                            }
                            (Section::Airfoil, "format" | "angle_unit") => table_keys.push((sk, value)),
                            (Section::Airfoil, "cd_offset") => {
                                let v = self.number(value, &full)?;
                                cd_offset = Some((v, value.span().start));
                            }
                            (Section::Operating, "tip_loss") => {
                                tip_loss = match self.string(value, &full)? {
                                    "prandtl" => true,
                                    "none" => false,
                                    other => {
                                        return Err(self.err(
                                            value.span().start,
                                            &full,
                                            format!(
                                            "unknown tip_loss \"{other}\"; expected \"prandtl\" or \"none\""
                                        ),
                                        ))
                                    }
                                }
                            }
                            (Section::Operating, "hub_loss") => hub_loss = self.boolean(value, &full)?,
                            (Section::Operating, "swirl") => {
                                swirl = self.boolean(value, &full)?;
                                swirl_at = Some(value.span().start);
                            }
                            (Section::Operating, "inflow") => {
                                let model = match self.string(value, &full)? {
                                    "bemt" => ForwardInflow::Bemt,
                                    "glauert" => ForwardInflow::Glauert,
                                    "uniform" => ForwardInflow::Uniform,
                                    other => return Err(self.err(value.span().start, &full, format!("unknown inflow \"{other}\"; expected \"bemt\", \"glauert\" or \"uniform\""))),
                                };
                                inflow = Some((model, value.span().start));
                            }
                            _ => return Err(self.unknown(sub, &full, &known_keys(section))),
                        }
                    }
                }
                "numerics" => {
                    let table = self.table(item, k)?;
                    for (sub, value) in table.iter() {
                        let sk = sub.get_ref().as_ref();
                        let full = format!("numerics.{sk}");
                        match sk {
                            "radial_stations" => {
                                radial_stations = self.integer(value, &full, 2, MAX_STATIONS as i64)? as u32
                            }
                            "azimuth_stations" => {
                                azimuth_stations = self.integer(value, &full, 4, 1024)? as u32;
                            }
                            "small_angle" => {
                                small_angle = self.boolean(value, &full)?;
                                small_angle_at = Some(value.span().start);
                            }
                            _ => {
                                return Err(self.unknown(
                                    sub,
                                    &full,
                                    "radial_stations, azimuth_stations, small_angle",
                                ))
                            }
                        }
                    }
                }
                "output" => output_item = Some(item),
                "mission" => mission_item = Some((key.span().start, item)),
                _ => {
                    return Err(self.unknown(
                        key,
                        k,
                        "name, mode, [rotor], [airfoil], [operating], [numerics], [mission], [output]",
                    ))
                }
            }
        }

        // Base values: defaults, then scalars; axes hold more than one value.
        let mut base: ParamValues = [0.0; N_PARAMS];
        for p in Param::ALL {
            base[p.index()] = p.default_value().unwrap_or(0.0);
        }
        let mut axes = Vec::new();
        for (&param, (values, _)) in &gathered.values {
            base[param.index()] = values[0];
            if values.len() > 1 {
                axes.push(Axis { param, values: values.clone() });
            }
        }
        let has = |p: Param| gathered.values.contains_key(&p);
        let at = |p: Param| gathered.values.get(&p).map_or(0, |v| v.1);
        let full_key = |p: Param| format!("{}.{}", p.section().name(), p.key());

        for p in [Param::RadiusM, Param::Blades, Param::Solidity, Param::TipSpeedMps] {
            if !has(p) {
                return Err(InputError {
                    file: self.path.to_path_buf(),
                    position: None,
                    key: Some(full_key(p)),
                    message: format!(
                        "missing required key `{}` in [{}] ({})",
                        p.key(),
                        p.section().name(),
                        p.doc()
                    ),
                });
            }
        }
        let targets: Vec<Param> =
            [Param::ThrustCoefficient, Param::WeightN, Param::DiskLoadingNm2, Param::CollectiveDeg]
                .into_iter()
                .filter(|&p| has(p))
                .collect();
        let control = match targets.as_slice() {
            [] => {
                return Err(InputError {
                    file: self.path.to_path_buf(),
                    position: None,
                    key: Some("operating.thrust_coefficient".into()),
                    message: "missing thrust target: give one of thrust_coefficient, weight_n, disk_loading_nm2 (trim) or collective_deg (no trim) in [operating]".into(),
                })
            }
            [Param::CollectiveDeg] => Control::FixedCollective,
            [p] => Control::Trim(*p),
            [first, second, ..] => {
                return Err(self.err(at(*second), &full_key(*second), format!(
                    "give only one of thrust_coefficient, weight_n, disk_loading_nm2, collective_deg: `{}` is also given",
                    first.key()
                )))
            }
        };
        let atmosphere = match (has(Param::DensityKgm3), has(Param::SoundSpeedMps)) {
            (false, false) => AtmosphereSource::Isa,
            (true, true) => {
                if has(Param::AltitudeM) {
                    return Err(self.err(
                        at(Param::AltitudeM),
                        "operating.altitude_m",
                        "give either altitude_m (ISA) or density_kgm3 with sound_speed_mps, not both",
                    ));
                }
                AtmosphereSource::Explicit
            }
            (true, false) => {
                return Err(self.err(
                    at(Param::DensityKgm3),
                    "operating.density_kgm3",
                    "density_kgm3 needs sound_speed_mps too",
                ))
            }
            (false, true) => {
                return Err(self.err(
                    at(Param::SoundSpeedMps),
                    "operating.sound_speed_mps",
                    "sound_speed_mps needs density_kgm3 too",
                ))
            }
        };
        if let Some(mode_at) = forward_at {
            mode = Mode::Forward(self.forward_settings(
                &gathered,
                mode_at,
                inflow.map(|i| i.0),
                azimuth_stations,
                swirl.then_some(swirl_at).flatten(),
            )?);
        } else if let (None, Some((_, off))) = (mission_at, inflow) {
            return Err(self.err(
                off,
                "operating.inflow",
                "applies to forward flight only; mode \"hover\" is axial flight",
            ));
        }
        let mission = match (mission_at, mission_item) {
            (Some(mode_at), item) => Some(self.mission(
                &gathered,
                mode_at,
                item.map(|i| i.1),
                control,
                inflow.map(|i| i.0),
                azimuth_stations,
                swirl.then_some(swirl_at).flatten(),
            )?),
            (None, Some((at, _))) => {
                return Err(self.err(at, "mission", "the [mission] table applies to mode \"mission\" only"))
            }
            (None, None) => None,
        };
        for p in [Param::AdvanceRatio, Param::FlatPlateAreaM2, Param::DiskAngleDeg] {
            if forward_at.is_some() || mission.is_some() {
                break;
            }
            if let Some((values, offset)) = gathered.values.get(&p) {
                if p != Param::AdvanceRatio || values.iter().any(|&v| v != 0.0) {
                    return Err(self.err(
                        *offset,
                        &full_key(p),
                        "applies to forward flight only; mode \"hover\" is axial flight",
                    ));
                }
            }
        }

        // A tabulated polar replaces the parametric one: its keys are refused beside it,
        // and the nominal lift slope, zero-lift angle and stall lift of the table stand in
        // for them (the closed-form starting guesses of the solvers use them).
        self.check_limits(&gathered, &base, table_key.is_some())?;
        let mut inputs = Vec::new();
        let table = match &table_key {
            None => {
                self.table_keys_without_table(&table_keys)?;
                if let Some((_, at)) = cd_offset {
                    return Err(self.err(
                        at,
                        "airfoil.cd_offset",
                        "applies to a tabulated polar only: give `table` too",
                    ));
                }
                None
            }
            Some((file, at)) => {
                if let Some((&p, (_, off))) =
                    gathered.values.iter().find(|(p, _)| p.section() == Section::Airfoil)
                {
                    return Err(self.err(*off, &full_key(p), format!("`{}` belongs to the parametric polar; with `table` the tabulated polar gives lift and drag (remove one of them)", p.key())));
                }
                if let Some(off) = compressibility_at {
                    return Err(self.err(
                        off,
                        "airfoil.compressibility",
                        "with `table` the table's Mach numbers give the compressibility (remove one of them)",
                    ));
                }
                if small_angle {
                    return Err(self.err(
                        small_angle_at.unwrap_or(*at),
                        "numerics.small_angle",
                        "the textbook small-angle mode needs the parametric polar, not `table`",
                    ));
                }
                let (t, input) = self.polar_table(file, *at, cd_offset, &table_keys)?;
                inputs.push(input);
                base[Param::LiftSlope.index()] = t.nominal.lift_slope;
                base[Param::Alpha0Deg.index()] = t.nominal.alpha0.to_degrees();
                base[Param::ClMax.index()] = t.nominal.cl_max;
                base[Param::ClMin.index()] = t.nominal.cl_min;
                compressibility = false;
                Some(std::sync::Arc::new(t))
            }
        };
        let mode = match mission {
            Some(m) => Mode::Mission(m),
            None => mode,
        };
        let options = Options {
            twist_kind,
            control,
            atmosphere,
            tip_loss,
            hub_loss,
            swirl,
            compressibility,
            small_angle,
            radial_stations,
        };
        let scope = Scope { kind: mode.kind(), cruise_points: mode.cruise_points() };
        let output = self.output(output_item, &axes, scope)?;
        let name = name.unwrap_or_else(|| {
            self.path.file_stem().map_or_else(|| "sweep".into(), |s| s.to_string_lossy().into_owned())
        });
        Ok(Sweep {
            path: self.path.to_path_buf(),
            sha256: String::new(),
            name,
            mode,
            options,
            base,
            axes,
            output,
            table,
            inputs,
        })
    }

    /// The settings of `mode = "forward"`, with its checks: one of `disk_angle_deg` and
    /// `flat_plate_area_m2`; no swirl and no descent (hover-only models).
    fn forward_settings(
        &self,
        gathered: &Gathered,
        mode_at: usize,
        inflow: Option<ForwardInflow>,
        azimuth_stations: u32,
        swirl_at: Option<usize>,
    ) -> Result<ForwardSettings, InputError> {
        let angle = gathered.values.get(&Param::DiskAngleDeg);
        let area = gathered.values.get(&Param::FlatPlateAreaM2);
        let propulsive = match (angle, area) {
            (Some(_), None) => false,
            (None, Some(_)) => true,
            (Some(_), Some((_, off))) => {
                return Err(self.err(*off, "operating.flat_plate_area_m2", "give only one of disk_angle_deg (disk angle given) and flat_plate_area_m2 (propulsive trim)"))
            }
            (None, None) => {
                return Err(self.err(mode_at, "operating.flat_plate_area_m2", "mode \"forward\" needs the disk angle: give flat_plate_area_m2 (propulsive trim) or disk_angle_deg in [operating]"))
            }
        };
        if propulsive {
            if let Some((_, off)) = gathered.values.get(&Param::CollectiveDeg) {
                return Err(self.err(*off, "operating.collective_deg", "propulsive trim (flat_plate_area_m2) balances the airframe's weight: give a thrust target (thrust_coefficient, weight_n or disk_loading_nm2), or disk_angle_deg with collective_deg"));
            }
        }
        if let Some(off) = swirl_at {
            return Err(self.err(
                off,
                "operating.swirl",
                "swirl (wake rotation) is a hover-mode option; forward flight has no swirl model",
            ));
        }
        if let Some((values, off)) = gathered.values.get(&Param::ClimbSpeedMps) {
            if values.iter().any(|&v| v < 0.0) {
                return Err(self.err(*off, "operating.climb_speed_mps", "descent is modelled in mode \"hover\" only (vortex ring state); forward flight takes climb_speed_mps >= 0"));
            }
        }
        Ok(ForwardSettings { inflow: inflow.unwrap_or(ForwardInflow::Bemt), azimuth_stations, propulsive })
    }

    fn output(&self, item: Option<&Item>, axes: &[Axis], scope: Scope) -> Result<OutputSpec, InputError> {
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
                "heatmap" => {
                    let DeValue::Array(list) = value.get_ref() else {
                        return Err(self.err(
                            value.span().start,
                            &full,
                            "must be an array of tables ([[output.heatmap]])",
                        ));
                    };
                    for h in list.iter() {
                        self.check_map_count(spec.heatmaps.len(), h.span().start)?;
                        spec.heatmaps.push(self.heatmap(h, axes, scope)?);
                    }
                }
                _ => {
                    return Err(self.unknown(
                        key,
                        &full,
                        "points, max_points, top, objective, constraints, heatmap",
                    ))
                }
            }
        }
        Ok(spec)
    }

    fn heatmap(&self, item: &Item, axes: &[Axis], scope: Scope) -> Result<HeatmapSpec, InputError> {
        let t = self.table(item, "output.heatmap")?;
        let (mut x, mut y, mut value, mut reduce) = (None, None, None, Reduce::Max);
        for (key, v) in t.iter() {
            let k = key.get_ref().as_ref();
            let full = format!("output.heatmap.{k}");
            match k {
                "x" | "y" => {
                    let name = self.string(v, &full)?;
                    let axis = axes.iter().find(|a| a.param.key() == name).ok_or_else(|| {
                        let names: Vec<_> = axes.iter().map(|a| a.param.key()).collect();
                        self.err(
                            v.span().start,
                            &full,
                            format!(
                                "\"{name}\" is not an axis of this sweep (axes: {})",
                                if names.is_empty() { "none".to_string() } else { names.join(", ") }
                            ),
                        )
                    })?;
                    if k == "x" {
                        x = Some((axis.param, v.span().start))
                    } else {
                        y = Some((axis.param, v.span().start))
                    }
                }
                "value" => {
                    let name = self.string(v, &full)?;
                    self.check_column(name, v, &full, scope)?;
                    value = Some(name.to_string());
                }
                "reduce" => {
                    reduce = match self.string(v, &full)? {
                        "max" => Reduce::Max,
                        "min" => Reduce::Min,
                        "mean" => Reduce::Mean,
                        other => {
                            return Err(self.err(
                                v.span().start,
                                &full,
                                format!("unknown reduce \"{other}\"; expected max, min or mean"),
                            ))
                        }
                    }
                }
                _ => return Err(self.unknown(key, &full, "x, y, value, reduce")),
            }
        }
        let start = item.span().start;
        let (x, _) = x.ok_or_else(|| self.err(start, "output.heatmap.x", "missing key `x`"))?;
        let (y, y_at) = y.ok_or_else(|| self.err(start, "output.heatmap.y", "missing key `y`"))?;
        if x == y {
            return Err(self.err(y_at, "output.heatmap.y", "x and y must be different axes"));
        }
        self.check_map_cells(axes, x, y, y_at)?;
        let value = value.ok_or_else(|| self.err(start, "output.heatmap.value", "missing key `value`"))?;
        Ok(HeatmapSpec { x, y, value, reduce })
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
        let mode = scope.kind.name();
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

    fn unknown<T>(&self, key: &Spanned<T>, full: &str, expected: &str) -> InputError {
        self.err(key.span().start, full, format!("unknown key; expected one of: {expected}"))
    }

    fn table<'t, 'i>(&self, item: &'t Item<'i>, key: &str) -> Result<&'t Table<'i>, InputError> {
        match item.get_ref() {
            DeValue::Table(t) => Ok(t),
            other => {
                Err(self.err(item.span().start, key, format!("must be a table, found {}", type_name(other))))
            }
        }
    }

    fn string<'t>(&self, item: &'t Item, key: &str) -> Result<&'t str, InputError> {
        match item.get_ref() {
            DeValue::String(s) => Ok(s.as_ref()),
            other => {
                Err(self.err(item.span().start, key, format!("must be a string, found {}", type_name(other))))
            }
        }
    }

    fn boolean(&self, item: &Item, key: &str) -> Result<bool, InputError> {
        match item.get_ref() {
            DeValue::Boolean(b) => Ok(*b),
            other => Err(self.err(
                item.span().start,
                key,
                format!("must be true or false, found {}", type_name(other)),
            )),
        }
    }

    fn number(&self, item: &Item, key: &str) -> Result<f64, InputError> {
        let v = match item.get_ref() {
            // Past i64 a decimal integer is still a number (refused by its bounds).
            DeValue::Integer(i) => {
                let digits = i.as_str().replace('_', "");
                let wide = || (i.radix() == 10).then(|| digits.parse::<f64>().ok()).flatten();
                i64::from_str_radix(&digits, i.radix()).map(|v| v as f64).ok().or_else(wide)
            }
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            other => {
                return Err(self.err(
                    item.span().start,
                    key,
                    format!("must be a number, found {}", type_name(other)),
                ))
            }
        };
        match v {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(item.span().start, key, "must be a finite number")),
        }
    }

    fn integer(&self, item: &Item, key: &str, min: i64, max: i64) -> Result<i64, InputError> {
        let DeValue::Integer(i) = item.get_ref() else {
            return Err(self.err(
                item.span().start,
                key,
                format!("must be a whole number, found {}", type_name(item.get_ref())),
            ));
        };
        let v = i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
            .map_err(|_| self.err(item.span().start, key, "integer out of range"))?;
        if v < min || v > max {
            return Err(self.err(
                item.span().start,
                key,
                format!("must be between {min} and {max}, found {v}"),
            ));
        }
        Ok(v)
    }

    /// A numeric parameter: number, list, or `{ from, to, steps[, spacing] }`.
    fn values(&self, item: &Item, key: &str, param: Param) -> Result<Vec<f64>, InputError> {
        let checked = |v: f64, at: usize| -> Result<f64, InputError> {
            param.range().check(v).map(|_| v).map_err(|must| {
                self.err(
                    at,
                    key,
                    format!("value {} out of range: {} must be {must}", limits::shown(v), param.key()),
                )
            })
        };
        match item.get_ref() {
            DeValue::Integer(_) | DeValue::Float(_) => {
                Ok(vec![checked(self.number(item, key)?, item.span().start)?])
            }
            DeValue::Array(list) => {
                if list.is_empty() {
                    return Err(self.err(item.span().start, key, "empty list: give at least one value"));
                }
                if list.len() > MAX_AXIS_VALUES {
                    return Err(self.err(
                        item.span().start,
                        key,
                        format!("more than {MAX_AXIS_VALUES} values"),
                    ));
                }
                self.count_axis(list.len(), item.span().start, key)?;
                list.iter().map(|v| checked(self.number(v, key)?, v.span().start)).collect()
            }
            DeValue::Table(t) => self.range_table(item, t, key, &checked),
            other => Err(self.err(
                item.span().start,
                key,
                format!(
                    "must be a number, a list of numbers or {{ from, to, steps }}, found {}",
                    type_name(other)
                ),
            )),
        }
    }
}

fn type_name(v: &DeValue) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

fn known_keys(section: Section) -> String {
    let mut keys: Vec<&str> = Param::ALL.iter().filter(|p| p.section() == section).map(|p| p.key()).collect();
    keys.extend(match section {
        Section::Rotor => &["twist_kind"][..],
        Section::Airfoil => &["compressibility", "table", "cd_offset", "format", "angle_unit"][..],
        Section::Operating => &["tip_loss", "hub_loss", "swirl", "inflow"][..],
    });
    keys.join(", ")
}
