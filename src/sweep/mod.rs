//! A sweep: the parsed sweep file, its axes and the design index.
//!
//! The grid is the Cartesian product of the axes in canonical order — the order of
//! [`Param::ALL`] (rotor keys, then airfoil, then operating, as the interface lists
//! them), the last axis varying fastest. A design index is the mixed-radix number of
//! the axis indices; designs are decoded from it and never stored.

pub mod axis;
pub mod blade;
pub mod files;
pub mod parse;
pub mod table;

use crate::model::blade::BladeTable;
use crate::model::design::Design;
use crate::model::mode::Mode;
use crate::model::options::Options;
use crate::model::params::{Param, ParamValues};
use crate::model::spelling::Spelled;
use crate::model::table::PolarTable;
use std::path::PathBuf;
use std::sync::Arc;

pub use axis::Axis;

/// How a heatmap cell reduces the designs that fall in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduce {
    /// Largest value (and the design holding it).
    Max,
    /// Smallest value (and the design holding it).
    Min,
    /// Mean over the valid designs of the cell.
    Mean,
}

impl Spelled for Reduce {
    const SPELLINGS: &'static [(&'static str, Self)] =
        &[("max", Reduce::Max), ("min", Reduce::Min), ("mean", Reduce::Mean)];
}

/// What a map is drawn as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Chart {
    /// `[[output.heatmap]]`: x by y, a colour per cell.
    Heatmap,
    /// `[[output.plot]]`: a line chart of the value against x, one curve per value of
    /// `series` (the map's y), or one curve without it.
    Line,
}

/// One map: a value reduced over every axis but `x` and `y`. A `[[output.heatmap]]`
/// (`y` its vertical axis) or an `[[output.plot]]` (`y` its `series`): a line chart of x
/// by series is the same reduction as a heatmap of x by series.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatmapSpec {
    /// Horizontal axis.
    pub x: Param,
    /// Vertical axis (a heatmap), or the series of a line chart (`None`: one curve).
    pub y: Option<Param>,
    /// Output column shown.
    pub value: String,
    /// Reduction over every other axis.
    pub reduce: Reduce,
    /// How it is drawn.
    pub chart: Chart,
}

impl HeatmapSpec {
    /// The stem of its files: `heatmap_<value>_<reduce>_<x>_<y>` for a heatmap,
    /// `plot_<value>_<x>_by_<series>` (`plot_<value>_<x>` for one curve) for a line chart.
    pub fn file_stem(&self) -> String {
        let y = self.y.map_or("", |y| y.key());
        match (self.chart, self.y) {
            (Chart::Heatmap, _) => {
                format!("heatmap_{}_{}_{}_{y}", self.value, self.reduce.key(), self.x.key())
            }
            (Chart::Line, Some(_)) => format!("plot_{}_{}_by_{y}", self.value, self.x.key()),
            (Chart::Line, None) => format!("plot_{}_{}", self.value, self.x.key()),
        }
    }
}

/// A bound on a column: `<column>_max` or `<column>_min` in `constraints`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// Column bounded.
    pub column: String,
    /// Upper (`true`) or lower bound.
    pub is_max: bool,
    /// The bound.
    pub bound: f64,
}

/// The `[output]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSpec {
    /// Write `points.csv`.
    pub points: bool,
    /// Largest grid for which `points.csv` is written.
    pub max_points: u64,
    /// Number of designs in `optimum.csv`.
    pub top: usize,
    /// Column ranked.
    pub objective: String,
    /// Rank largest first (`max:`) or smallest first (`min:`).
    pub maximize: bool,
    /// Bounds a design must meet to be ranked.
    pub constraints: Vec<Constraint>,
    /// The maps to reduce and write: every `[[output.heatmap]]` and `[[output.plot]]`, each
    /// array in its order, the arrays in the order the sweep file gives them (the chart of
    /// each tells them apart).
    pub heatmaps: Vec<HeatmapSpec>,
}

/// A file the sweep file names (a polar table), as it was read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputFile {
    /// The key naming it (`airfoil.table`).
    pub key: String,
    /// The path as the sweep file gives it.
    pub given: String,
    /// Where it was read.
    pub path: PathBuf,
    /// SHA-256 of its bytes, hex.
    pub sha256: String,
    /// Where the sweep file's text names it: the byte range of the string, quotes
    /// included, in [`Sweep::text`].
    pub span: std::ops::Range<usize>,
}

/// A parsed, validated sweep file.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The file it came from.
    pub path: PathBuf,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
    /// The text of the sweep file, as parsed (the output folder's copy holds it).
    pub text: Arc<str>,
    /// The `name` key (or the file stem).
    pub name: String,
    /// What each design is evaluated in, with the mode's settings.
    pub mode: Mode,
    /// Non-numeric settings of every design.
    pub options: Options,
    /// Every parameter's value for scalars and defaults; axes overwrite their entry.
    pub base: ParamValues,
    /// The fixed inputs: the parameters that are no axis and that every design uses at
    /// their `base` value, given as one value or by default (not the defaults the mode or
    /// a polar table leaves unused), in canonical order.
    pub fixed: Vec<Param>,
    /// The axes, in canonical order.
    pub axes: Vec<Axis>,
    /// What to write.
    pub output: OutputSpec,
    /// The tabulated polar of `[airfoil] table`, shared by every design (with a blade
    /// table naming airfoils, the tables of its `[airfoil.NAME]`s on one grid).
    pub table: Option<Arc<PolarTable>>,
    /// The blade table of `[blade] table`.
    pub blade: Option<Arc<BladeTable>>,
    /// Every file the sweep read besides itself (its polar tables), in the order read.
    pub inputs: Vec<InputFile>,
}

impl Sweep {
    /// Number of designs in the grid.
    pub fn len(&self) -> u64 {
        self.axes.iter().map(|a| a.values.len() as u64).product()
    }

    /// Whether the grid is empty (never, for a validated sweep).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The axis of `param`, if it is one.
    pub fn axis(&self, param: Param) -> Option<(usize, &Axis)> {
        self.axes.iter().enumerate().find(|(_, a)| a.param == param)
    }

    /// Axis indices of design `index` (mixed radix, last axis fastest).
    pub fn digits(&self, mut index: u64, out: &mut [usize]) {
        for (axis, digit) in self.axes.iter().zip(out.iter_mut()).rev() {
            let n = axis.values.len() as u64;
            *digit = (index % n) as usize;
            index /= n;
        }
    }

    /// Index into axis `pos`'s values of design `index`.
    pub fn axis_digit(&self, index: u64, pos: usize) -> usize {
        let stride: u64 = self.axes[pos + 1..].iter().map(|a| a.values.len() as u64).product();
        ((index / stride) % self.axes[pos].values.len() as u64) as usize
    }

    /// Design `index`, with the sweep's tabulated polar when it has one.
    pub fn design(&self, index: u64) -> Design<'_> {
        self.design_of(&self.design_params(index))
    }

    /// The design of parameter values `p`, with the sweep's polar and blade tables.
    pub fn design_of(&self, p: &ParamValues) -> Design<'_> {
        Design::new(p, &self.options).with_tables(self.table.as_deref(), self.blade.as_deref())
    }

    /// The parts of a mission sweep, each a sweep of the same grid: its hover condition (the
    /// sweep in hover mode), then each cruise point's level flight (forward mode with the
    /// mission's settings, `advance_ratio` set to the cruise point's). `None` outside mission
    /// mode.
    pub fn mission_parts(&self) -> Option<(Sweep, Vec<Sweep>)> {
        let mission = self.mode.mission()?;
        let hover = Sweep { mode: Mode::Hover, ..self.clone() };
        let cruise = mission
            .cruise
            .iter()
            .map(|c| {
                let mut s = Sweep { mode: Mode::Forward(mission.forward), ..hover.clone() };
                s.base[Param::AdvanceRatio.index()] = c.advance_ratio;
                s
            })
            .collect();
        Some((hover, cruise))
    }

    /// Parameter values of design `index`.
    pub fn design_params(&self, mut index: u64) -> ParamValues {
        let mut p = self.base;
        for axis in self.axes.iter().rev() {
            let n = axis.values.len() as u64;
            p[axis.param.index()] = axis.values[(index % n) as usize];
            index /= n;
        }
        p
    }
}
