//! What a sweep evaluates, as data: the mode with its settings, and what differs per mode
//! (its name, its default objective, the columns it writes, its cruise points). The
//! validation of each mode's keys is in `sweep::parse::modes`, the kernel each mode runs
//! on the GPU path in `gpu::shader::Kernel::of`.

use crate::model::mission::Mission;
use crate::model::options::ForwardSettings;
use crate::model::schema::{mode_columns, Column};
use crate::model::spelling::Spelled;

/// Flight regime evaluated, with its settings.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    /// Axial flight: hover, climb and descent.
    Hover,
    /// Forward flight: blade elements over azimuth and radius.
    Forward(ForwardSettings),
    /// Hover at the design's weight and level cruise at each cruise point
    /// (`model::mission`); the shared columns hold the hover condition.
    Mission(Mission),
}

impl Spelled for ModeKind {
    const SPELLINGS: &'static [(&'static str, Self)] =
        &[("hover", ModeKind::Hover), ("forward", ModeKind::Forward), ("mission", ModeKind::Mission)];
}

/// The mode without its settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeKind {
    /// `mode = "hover"`.
    Hover,
    /// `mode = "forward"`.
    Forward,
    /// `mode = "mission"`.
    Mission,
}

impl ModeKind {
    /// Every mode, in the order the sweep file's docs list them.
    pub const ALL: &'static [ModeKind] = &[ModeKind::Hover, ModeKind::Forward, ModeKind::Mission];

    /// The objective of a sweep that gives none: `(column, maximize)`.
    pub fn default_objective(self) -> (&'static str, bool) {
        match self {
            ModeKind::Hover => ("figure_of_merit", true),
            ModeKind::Forward => ("power_kw", false),
            ModeKind::Mission => ("mission_power_kw", false),
        }
    }

    /// Its bit in [`Modes`].
    pub fn bit(self) -> Modes {
        match self {
            ModeKind::Hover => Modes::HOVER,
            ModeKind::Forward => Modes::FORWARD,
            ModeKind::Mission => Modes::MISSION,
        }
    }
}

impl Mode {
    /// The mode without its settings.
    pub fn kind(&self) -> ModeKind {
        match self {
            Mode::Hover => ModeKind::Hover,
            Mode::Forward(_) => ModeKind::Forward,
            Mode::Mission(_) => ModeKind::Mission,
        }
    }

    /// The sweep-file spelling: `hover`, `forward` or `mission`.
    pub fn name(&self) -> &'static str {
        self.kind().key()
    }

    /// Forward flight's settings: of the mode itself, or of a mission's cruise points.
    pub fn forward(&self) -> Option<ForwardSettings> {
        match self {
            Mode::Hover => None,
            Mode::Forward(f) => Some(*f),
            Mode::Mission(m) => Some(m.forward),
        }
    }

    /// The mission, in mission mode.
    pub fn mission(&self) -> Option<&Mission> {
        match self {
            Mode::Mission(m) => Some(m),
            _ => None,
        }
    }

    /// The number of cruise points (0 outside mission mode).
    pub fn cruise_points(&self) -> usize {
        self.mission().map_or(0, |m| m.cruise.len())
    }

    /// The output columns the mode writes, in `points.csv` order.
    pub fn columns(&self) -> impl Iterator<Item = &'static Column> {
        mode_columns(self.kind(), self.cruise_points())
    }
}

/// A set of modes (where a column holds a value).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Modes(u8);

impl Modes {
    /// Hover mode.
    pub const HOVER: Modes = Modes(1);
    /// Forward mode.
    pub const FORWARD: Modes = Modes(2);
    /// Mission mode.
    pub const MISSION: Modes = Modes(4);
    /// Every mode.
    pub const ALL: Modes = Modes(7);

    /// Both sets.
    pub const fn or(self, other: Modes) -> Modes {
        Modes(self.0 | other.0)
    }

    /// Whether `kind` is in the set.
    pub fn contains(self, kind: ModeKind) -> bool {
        self.0 & kind.bit().0 != 0
    }

    /// The names of the modes in the set, joined with `, `.
    pub fn names(self) -> String {
        ModeKind::ALL.iter().filter(|k| self.contains(**k)).map(|k| k.key()).collect::<Vec<_>>().join(", ")
    }
}
