//! The non-numeric choices of a sweep: the same for every design of the grid.

/// Flight regime evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Axial flight: hover, climb and descent.
    Hover,
}

/// Spanwise pitch distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TwistKind {
    /// `theta(r) = theta_75 + theta_tw (r - 0.75)`.
    Linear,
    /// `theta(r) = theta_tip / r`, `theta_tip = 0.75 theta_75`.
    Ideal,
}

/// How the collective is set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Trim `theta_75` to the thrust target given by this parameter
    /// (`thrust_coefficient`, `weight_n` or `disk_loading_nm2`).
    Trim(crate::model::params::Param),
    /// `collective_deg` is given: no trim.
    FixedCollective,
}

/// Where density and speed of sound come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtmosphereSource {
    /// ISA troposphere at `altitude_m`.
    Isa,
    /// `density_kgm3` and `sound_speed_mps` as given.
    Explicit,
}

/// Every non-numeric setting the evaluators need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Flight regime.
    pub mode: Mode,
    /// Pitch distribution.
    pub twist_kind: TwistKind,
    /// Trim or fixed collective.
    pub control: Control,
    /// Atmosphere source.
    pub atmosphere: AtmosphereSource,
    /// Prandtl tip loss on.
    pub tip_loss: bool,
    /// Prandtl hub loss on.
    pub hub_loss: bool,
    /// Tangential induction (wake swirl) on.
    pub swirl: bool,
    /// Prandtl-Glauert lift slope and drag rise on.
    pub compressibility: bool,
    /// Textbook small-angle BEMT.
    pub small_angle: bool,
    /// Number of radial stations (midpoints of equal annuli).
    pub radial_stations: u32,
}
