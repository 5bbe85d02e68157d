//! The non-numeric choices of a sweep: the same for every design of the grid (the mode
//! with its settings is `model::mode`).

use crate::model::spelling::Spelled;

/// Induced-inflow model of forward flight (`[operating] inflow`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForwardInflow {
    /// Annulus momentum (Glauert per annulus) with Drees' variation: at `mu = 0` the hover BEMT.
    Bemt,
    /// One Glauert mean inflow with Drees' first-harmonic variation.
    Glauert,
    /// One Glauert mean inflow, uniform over the disk.
    Uniform,
}

impl Spelled for ForwardInflow {
    const SPELLINGS: &'static [(&'static str, Self)] = &[
        ("bemt", ForwardInflow::Bemt),
        ("glauert", ForwardInflow::Glauert),
        ("uniform", ForwardInflow::Uniform),
    ];
}

/// The settings of forward-flight mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForwardSettings {
    /// Inflow model.
    pub inflow: ForwardInflow,
    /// Number of azimuth stations (equally spaced from `psi = 0`).
    pub azimuth_stations: u32,
    /// Propulsive trim from `flat_plate_area_m2` (else `disk_angle_deg` is given).
    pub propulsive: bool,
}

/// Spanwise pitch distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TwistKind {
    /// `theta(r) = theta_75 + theta_tw (r - 0.75)`.
    Linear,
    /// `theta(r) = theta_tip / r`, `theta_tip = 0.75 theta_75`.
    Ideal,
}

impl Spelled for TwistKind {
    const SPELLINGS: &'static [(&'static str, Self)] =
        &[("linear", TwistKind::Linear), ("ideal", TwistKind::Ideal)];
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

/// Every non-numeric setting of a design (the mode is the sweep's: `Sweep::mode`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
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
