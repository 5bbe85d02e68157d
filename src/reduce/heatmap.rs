//! Heatmap envelopes: a value reduced (max, min or mean) over every axis but two (or but
//! one, for a line chart of one curve), with the design that achieves each max/min cell.

use crate::model::schema::DesignResult;
use crate::model::status::FAILED;
use crate::reduce::value::ValueSource;
use crate::reduce::{Reducer, Scope};
use crate::sweep::{HeatmapSpec, Reduce, Sweep};

/// Scale of the fixed-point sum behind `mean` cells: 2^56, resolution 1.4e-17, room for
/// 2^30 designs of magnitude up to 2^41 in an i128. A fixed-point sum is exact and so
/// independent of the order of summation: a sharded run merges to the same means.
pub const MEAN_SCALE: f64 = (1u64 << MEAN_SCALE_BITS) as f64;

/// Binary digits of [`MEAN_SCALE`] (the WGSL twin is `MEAN_SCALE_BITS`).
pub const MEAN_SCALE_BITS: u32 = 56;

/// One cell of the envelope; stored as `[value, sum, index, count]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(into = "(f64, i128, u64, u64)", from = "(f64, i128, u64, u64)")]
pub struct Cell {
    /// Max or min so far (unused for `mean`).
    pub value: f64,
    /// Fixed-point sum (`MEAN_SCALE`) of the values, for `mean`.
    pub sum: i128,
    /// Design achieving `value` (max/min), or the first design counted (mean).
    pub index: u64,
    /// Valid designs counted.
    pub count: u64,
}

impl From<Cell> for (f64, i128, u64, u64) {
    fn from(c: Cell) -> Self {
        (c.value, c.sum, c.index, c.count)
    }
}

impl From<(f64, i128, u64, u64)> for Cell {
    fn from((value, sum, index, count): (f64, i128, u64, u64)) -> Cell {
        Cell { value, sum, index, count }
    }
}

impl Cell {
    /// Folds `other` (the same cell of a disjoint set of designs) into this one, exactly
    /// as if its designs had been added here: ties go to the lower design index.
    pub fn merge(&mut self, other: &Cell, reduce: Reduce) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        match reduce {
            Reduce::Max | Reduce::Min => {
                let better =
                    if reduce == Reduce::Max { other.value > self.value } else { other.value < self.value };
                if better || (other.value == self.value && other.index < self.index) {
                    self.value = other.value;
                    self.index = other.index;
                }
            }
            Reduce::Mean => {
                self.sum += other.sum;
                self.index = self.index.min(other.index);
            }
        }
        self.count += other.count;
    }
}

/// The state of one heatmap: the cells that hold a design, by position (`iy * nx + ix`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeatmapState {
    /// (position, cell), by increasing position.
    pub cells: Vec<(usize, Cell)>,
}

/// Accumulates one heatmap.
pub struct HeatmapAccumulator {
    /// What is mapped.
    pub spec: HeatmapSpec,
    x_pos: usize,
    /// The y axis' position; `None` for a map of x alone (one row).
    y_pos: Option<usize>,
    /// Number of x values.
    pub nx: usize,
    /// Number of y values.
    pub ny: usize,
    source: ValueSource,
    cells: Vec<Cell>,
}

impl HeatmapAccumulator {
    /// An empty envelope over the sweep's x and y axes (one row without y).
    pub fn new(sweep: &Sweep, spec: &HeatmapSpec) -> HeatmapAccumulator {
        let (x_pos, x) = sweep.axis(spec.x).expect("heatmap x validated as an axis");
        let (y_pos, ny) = match spec.y {
            Some(y) => {
                let (pos, y) = sweep.axis(y).expect("heatmap y validated as an axis");
                (Some(pos), y.values.len())
            }
            None => (None, 1),
        };
        let nx = x.values.len();
        HeatmapAccumulator {
            spec: spec.clone(),
            x_pos,
            y_pos,
            nx,
            ny,
            source: ValueSource::resolve(&spec.value),
            cells: vec![Cell::default(); nx * ny],
        }
    }

    /// The reduced value of cell (ix, iy), `None` where no valid design fell.
    pub fn value(&self, ix: usize, iy: usize) -> Option<f64> {
        let c = &self.cells[iy * self.nx + ix];
        match (c.count, self.spec.reduce) {
            (0, _) => None,
            (n, Reduce::Mean) => Some(c.sum as f64 / MEAN_SCALE / n as f64),
            _ => Some(c.value),
        }
    }

    /// Every cell, row-major (`iy * nx + ix`).
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The position of design `index`'s cell.
    fn position(&self, sweep: &Sweep, index: u64) -> usize {
        let iy = self.y_pos.map_or(0, |pos| sweep.axis_digit(index, pos));
        iy * self.nx + sweep.axis_digit(index, self.x_pos)
    }
}

impl Reducer for HeatmapAccumulator {
    type State = HeatmapState;

    /// Offers one design (failed designs and empty values are skipped).
    fn add(&mut self, sweep: &Sweep, index: u64, r: &DesignResult) {
        if r.status & FAILED != 0 {
            return;
        }
        let Some(v) = self.source.value(sweep, index, r) else { return };
        let reduce = self.spec.reduce;
        let at = self.position(sweep, index);
        let cell = &mut self.cells[at];
        let better = match reduce {
            Reduce::Max => cell.count == 0 || v > cell.value,
            Reduce::Min => cell.count == 0 || v < cell.value,
            Reduce::Mean => false,
        };
        if reduce == Reduce::Mean {
            if cell.count == 0 {
                cell.index = index;
            }
            cell.sum += (v * MEAN_SCALE).round() as i128;
        } else if better {
            cell.value = v;
            cell.index = index;
        }
        cell.count += 1;
    }

    /// Merges cell by cell ([`Cell::merge`]).
    fn merge(&mut self, other: &HeatmapState) {
        for (k, c) in &other.cells {
            self.cells[*k].merge(c, self.spec.reduce);
        }
    }

    fn state(&self) -> HeatmapState {
        HeatmapState { cells: self.cells.iter().copied().enumerate().filter(|(_, c)| c.count > 0).collect() }
    }

    /// Cells of the map, each once, by position, each of at least one and at most
    /// `scope.designs` designs, its design (the extremum's, or the first counted) one of
    /// the scope's and in that cell.
    fn check(&self, sweep: &Sweep, other: &HeatmapState, scope: &Scope) -> Result<(), String> {
        let n = self.cells.len();
        for (at, (k, c)) in other.cells.iter().enumerate() {
            let (ix, iy) = (k % self.nx.max(1), k / self.nx.max(1));
            if *k >= n || (at > 0 && *k <= other.cells[at - 1].0) {
                return Err(format!(
                    "cell {k} ({ix}, {iy}): outside the {} x {} map, or out of order",
                    self.nx, self.ny
                ));
            }
            if c.count == 0 || c.count > scope.designs {
                return Err(format!("cell ({ix}, {iy}): {} designs, value {}", c.count, c.value));
            }
            scope.design(c.index)?;
            if self.position(sweep, c.index) != *k {
                return Err(format!("cell ({ix}, {iy}): design {} lies in another cell", c.index));
            }
        }
        Ok(())
    }
}
