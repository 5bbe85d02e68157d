//! Reading a sweep file: TOML with spans, so every error names file, line, column, key.
//! In stages: the document to a raw sweep (`raw`: every key with its type and offset);
//! the checks across keys (`rules`, the mode's in `modes` and `mission`, the bounds in
//! `limits`); the outputs (`output`); the table files, read last (`tables`).

use crate::error::InputError;
use crate::model::mode::{Mode, ModeKind};
use crate::model::options::{Options, TwistKind};
use crate::model::params::{Param, ParamValues, Section, N_PARAMS};
use crate::sweep::axis::Axis;
use crate::sweep::files::{read_limited, sha256_hex, text, MAX_SWEEP_BYTES};
use crate::sweep::Sweep;
use output::Scope;
use raw::RawSweep;
use std::cell::Cell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

mod limits;
mod mission;
mod modes;
mod output;
mod range;
mod raw;
mod rules;
mod tables;
mod value;

/// Largest number of designs a sweep may hold.
pub const MAX_DESIGNS: u64 = 1 << 53;
/// Largest number of values one axis may hold.
pub const MAX_AXIS_VALUES: usize = 1 << 24;
/// Radial stations when `[numerics] radial_stations` is not given.
pub const DEFAULT_RADIAL_STATIONS: u32 = 40;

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
    Ok(sweep)
}

/// What a user should know about how the sweep's tables were read (a polar table
/// extended to the full circle, stations outside a blade table's rows, a blade table's
/// pitch at 0.75 R when the collective is given), one line each:
/// the command line prints them.
pub fn notices(sweep: &Sweep) -> Vec<String> {
    let mut out: Vec<String> = sweep.table.iter().filter_map(|t| t.extension_notice()).collect();
    if let Some(b) = &sweep.blade {
        let root = match sweep.axis(Param::RootCutout) {
            Some((_, a)) => a.values.iter().copied().fold(f64::INFINITY, f64::min),
            None => sweep.base[Param::RootCutout.index()],
        };
        out.extend(b.range_notice(root, sweep.options.radial_stations));
        if sweep.options.control == crate::model::options::Control::FixedCollective {
            out.push(format!(
                "notice: blade table {}: collective_deg is the pitch at 0.75 R, where the table's twist is {:.4} deg; the blade as built is collective_deg = {:.4}",
                b.file.display(),
                b.twist_at(0.75).to_degrees(),
                b.twist_at(0.75).to_degrees()
            ));
        }
    }
    out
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

impl Parser<'_> {
    fn err(&self, offset: usize, key: &str, msg: impl Into<String>) -> InputError {
        InputError::at(self.path, self.text, offset, Some(key), msg)
    }

    /// The stages: every key read (`raw`); the rules every mode shares (`rules`), the
    /// mode's (`modes`) and the cross-key bounds (`limits`); the outputs (`output`); then
    /// the table files (`tables`), read once the sweep is known to be valid.
    fn sweep(&self, root: &Table) -> Result<Sweep, InputError> {
        let raw = self.read(root)?;
        let (mut base, axes) = grid(&raw);
        self.check_required(&raw)?;
        let control = self.control(&raw)?;
        let atmosphere = self.atmosphere(&raw)?;
        let mode = self.mode(&raw, control)?;
        self.check_polar_keys(&raw)?;
        self.check_blade_keys(&raw)?;
        self.check_limits(&raw, &base, raw.tabulated())?;
        let options = Options {
            twist_kind: raw.twist_kind.unwrap_or(TwistKind::Linear),
            control,
            atmosphere,
            tip_loss: raw.tip_loss.unwrap_or(true),
            hub_loss: raw.hub_loss.unwrap_or(false),
            swirl: raw.swirl.is_some_and(|s| s.value),
            // A table's Mach numbers give its compressibility.
            compressibility: !raw.tabulated() && raw.compressibility.is_none_or(|c| c.value),
            small_angle: raw.small_angle.is_some_and(|s| s.value),
            radial_stations: raw.radial_stations.unwrap_or(DEFAULT_RADIAL_STATIONS),
        };
        let scope = Scope { kind: mode.kind(), cruise_points: mode.cruise_points() };
        let output = self.output(raw.output, &axes, scope)?;
        let (table, blade, inputs) = self.load_tables(&raw, &mut base)?;
        let name = raw.name.clone().unwrap_or_else(|| {
            self.path.file_stem().map_or_else(|| "sweep".into(), |s| s.to_string_lossy().into_owned())
        });
        let fixed = fixed_inputs(&raw, &mode);
        Ok(Sweep {
            path: self.path.to_path_buf(),
            sha256: String::new(),
            text: Arc::from(self.text),
            name,
            mode,
            options,
            base,
            fixed,
            axes,
            output,
            table,
            blade,
            inputs,
        })
    }
}

/// The fixed inputs of a sweep (`Sweep::fixed`): the parameters given one value or left
/// at a default, but for the defaults its polar table or its mode leaves unused (the
/// parametric polar beside a table; forward flight's in hover, the advance ratio that
/// the cruise points give in a mission).
fn fixed_inputs(raw: &RawSweep, mode: &Mode) -> Vec<Param> {
    let unused = |p: Param| {
        (raw.tabulated() && p.section() == Section::Airfoil)
            || (raw.blade.is_some() && p == Param::Solidity)
            || (mode.kind() == ModeKind::Mission && p == Param::AdvanceRatio)
            || (mode.kind() == ModeKind::Hover && matches!(p, Param::AdvanceRatio | Param::LockNumber))
    };
    Param::ALL
        .iter()
        .copied()
        .filter(|&p| match raw.values.get(&p) {
            Some((values, _)) => values.len() == 1,
            None => p.default_value().is_some() && !unused(p),
        })
        .collect()
}

/// The base values (defaults, then the first value of each parameter given) and the axes
/// (the parameters given more than one value).
fn grid(raw: &RawSweep) -> (ParamValues, Vec<Axis>) {
    let mut base: ParamValues = [0.0; N_PARAMS];
    for p in Param::ALL {
        base[p.index()] = p.default_value().unwrap_or(0.0);
    }
    let mut axes = Vec::new();
    for (&param, (values, _)) in &raw.values {
        base[param.index()] = values[0];
        if values.len() > 1 {
            axes.push(Axis { param, values: values.clone() });
        }
    }
    (base, axes)
}
