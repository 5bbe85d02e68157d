//! One design, decoded from its parameter values: the plain data both evaluators read.
//!
//! Twin of `design_from_params` in `shaders/common/design.wgsl`.

use crate::model::atmosphere;
use crate::model::blade::{BladeTable, FoilBlend};
use crate::model::options::{AtmosphereSource, Control, Options, TwistKind};
use crate::model::params::{Param, ParamValues};
use crate::model::schema::DesignResult;
use crate::model::table::PolarTable;

/// Parametric airfoil polar coefficients (docs/physics.md, "Parametric polar"), angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolarCoeffs {
    /// Lift-curve slope a [1/rad].
    pub lift_slope: f64,
    /// Zero-lift angle [rad].
    pub alpha0: f64,
    /// Drag polar `cd0 + cd1 alpha + cd2 alpha^2`.
    pub cd0: f64,
    /// Linear drag term [1/rad].
    pub cd1: f64,
    /// Quadratic drag term [1/rad^2].
    pub cd2: f64,
    /// Positive stall lift coefficient.
    pub cl_max: f64,
    /// Negative stall lift coefficient.
    pub cl_min: f64,
    /// Drag-divergence Mach number.
    pub mach_crit: f64,
    /// Prandtl-Glauert and drag rise on.
    pub compressibility: bool,
    /// Textbook mode: linear lift without stall.
    pub small_angle: bool,
}

/// A design in non-dimensional form plus what turns it back into SI units.
///
/// `table` is the sweep's tabulated polar (the same for every design; one table per
/// airfoil of a blade table), borrowed from the [`crate::sweep::Sweep`]; with a table,
/// `polar` holds the table's nominal values (for the closed-form starting guesses) and
/// compressibility off. `blade` is the sweep's blade table, which the parametric
/// geometry (`twist`, `taper`, `solidity`) transforms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design<'a> {
    /// Radius R [m].
    pub radius_m: f64,
    /// Blade count N.
    pub blades: f64,
    /// Root cut-out r0.
    pub root_cutout: f64,
    /// Linear twist theta_tw [rad per radius].
    pub twist: f64,
    /// Ideal twist (`theta = theta_tip / r`) instead of linear.
    pub ideal_twist: bool,
    /// Taper ratio c(1)/c(0).
    pub taper: f64,
    /// Thrust-weighted solidity sigma_e.
    pub solidity: f64,
    /// Tip speed Omega R [m/s].
    pub tip_speed_mps: f64,
    /// Density [kg/m^3].
    pub density_kgm3: f64,
    /// Speed of sound [m/s].
    pub sound_speed_mps: f64,
    /// Dynamic viscosity [Pa s].
    pub viscosity_pa_s: f64,
    /// Climb inflow ratio lambda_c = Vc / (Omega R).
    pub lambda_c: f64,
    /// Thrust coefficient target when trimmed.
    pub ct_target: Option<f64>,
    /// Collective theta_75 [rad] when not trimmed.
    pub collective: Option<f64>,
    /// Section polar.
    pub polar: PolarCoeffs,
    /// Prandtl tip loss on.
    pub tip_loss: bool,
    /// Prandtl hub loss on.
    pub hub_loss: bool,
    /// Swirl (tangential induction) on.
    pub swirl: bool,
    /// Small-angle textbook BEMT.
    pub small_angle: bool,
    /// Number of radial stations.
    pub radial_stations: u32,
    /// Tabulated polar instead of the parametric one.
    pub table: Option<&'a PolarTable>,
    /// Blade table instead of the linear blade.
    pub blade: Option<&'a BladeTable>,
}

impl Design<'static> {
    /// The design with the sweep's tabulated polar (`None`: the parametric one) and blade
    /// table (`None`: the linear blade). With a blade table, a solidity of 0 (the sweep
    /// gives none) becomes the table's own, `N c(0.75) / pi`.
    pub fn with_tables<'a>(self, table: Option<&'a PolarTable>, blade: Option<&'a BladeTable>) -> Design<'a> {
        let mut d: Design<'a> = self;
        d.table = table;
        d.blade = blade;
        if let Some(b) = blade {
            if d.solidity == 0.0 {
                d.solidity = d.blades * b.chord_at(0.75) / std::f64::consts::PI;
            }
        }
        d
    }
}

impl Design<'_> {
    /// Builds the design from its parameter values and the sweep's options, with the
    /// parametric polar (see [`Design::with_tables`]).
    pub fn new(p: &ParamValues, o: &Options) -> Design<'static> {
        let get = |k: Param| p[k.index()];
        let (density_kgm3, sound_speed_mps, viscosity_pa_s) = match o.atmosphere {
            AtmosphereSource::Isa => {
                let (rho, a) = atmosphere::isa(get(Param::AltitudeM));
                (rho, a, atmosphere::sutherland(atmosphere::isa_temperature(get(Param::AltitudeM))))
            }
            AtmosphereSource::Explicit => {
                let a = get(Param::SoundSpeedMps);
                // Not given (0 in the base values): Sutherland at the temperature of `a`.
                let mu = match get(Param::ViscosityPaS) {
                    v if v > 0.0 => v,
                    _ => atmosphere::sutherland(atmosphere::temperature_of_sound_speed(a)),
                };
                (get(Param::DensityKgm3), a, mu)
            }
        };
        let radius_m = get(Param::RadiusM);
        let tip_speed_mps = get(Param::TipSpeedMps);
        let disk_area = std::f64::consts::PI * radius_m * radius_m;
        let dynamic = density_kgm3 * disk_area * tip_speed_mps * tip_speed_mps;
        let (ct_target, collective) = match o.control {
            Control::Trim(Param::ThrustCoefficient) => (Some(get(Param::ThrustCoefficient)), None),
            Control::Trim(Param::WeightN) => (Some(get(Param::WeightN) / dynamic), None),
            Control::Trim(_) => (Some(get(Param::DiskLoadingNm2) * disk_area / dynamic), None),
            Control::FixedCollective => (None, Some(get(Param::CollectiveDeg).to_radians())),
        };
        Design {
            radius_m,
            blades: get(Param::Blades),
            root_cutout: get(Param::RootCutout),
            twist: get(Param::TwistDeg).to_radians(),
            ideal_twist: o.twist_kind == TwistKind::Ideal,
            taper: get(Param::Taper),
            solidity: get(Param::Solidity),
            tip_speed_mps,
            density_kgm3,
            sound_speed_mps,
            viscosity_pa_s,
            lambda_c: get(Param::ClimbSpeedMps) / tip_speed_mps,
            ct_target,
            collective,
            polar: PolarCoeffs {
                lift_slope: get(Param::LiftSlope),
                alpha0: get(Param::Alpha0Deg).to_radians(),
                cd0: get(Param::Cd0),
                cd1: get(Param::Cd1),
                cd2: get(Param::Cd2),
                cl_max: get(Param::ClMax),
                cl_min: get(Param::ClMin),
                mach_crit: get(Param::MachCrit),
                compressibility: o.compressibility,
                small_angle: o.small_angle,
            },
            tip_loss: o.tip_loss,
            hub_loss: o.hub_loss,
            swirl: o.swirl,
            small_angle: o.small_angle,
            radial_stations: o.radial_stations,
            table: None,
            blade: None,
        }
    }

    /// Tip Mach number Omega R / a.
    pub fn tip_mach(&self) -> f64 {
        self.tip_speed_mps / self.sound_speed_mps
    }

    /// Rotor speed [rpm]: 60 Omega / (2 pi), Omega = tip speed / R.
    pub fn rpm(&self) -> f64 {
        60.0 * self.tip_speed_mps / (2.0 * std::f64::consts::PI * self.radius_m)
    }

    /// Blade chord at 0.75 R [m]: pi R sigma / N (sigma(0.75) is the rotor's solidity).
    pub fn chord_75_m(&self) -> f64 {
        std::f64::consts::PI * self.radius_m * self.solidity / self.blades
    }

    /// `rho Omega R pi R / (N mu)`: a station's Reynolds number is this times its local
    /// solidity and its non-dimensional resultant velocity, `Re = rho W c / mu` with
    /// `c = sigma(r) pi R / N` and `W = u Omega R`.
    pub fn re_per_sigma(&self) -> f64 {
        self.density_kgm3 * self.tip_speed_mps * std::f64::consts::PI * self.radius_m
            / (self.blades * self.viscosity_pa_s)
    }

    /// Reynolds number at 0.75 R from the rotational speed there, `rho (0.75 Omega R)
    /// c(0.75) / mu` (the `re_75` column; the stations' own use their resultant speed).
    pub fn re_75(&self) -> f64 {
        self.re_per_sigma() * self.sigma_at(0.75) * 0.75
    }

    /// Local solidity sigma(r) = N c(r) / (pi R): of the linearly tapered blade, or of
    /// the blade table's chord scaled to `solidity` at 0.75 R and tapered linearly by
    /// `taper` about 0.75 R (1: the table's own chord distribution).
    pub fn sigma_at(&self, r: f64) -> f64 {
        let k = 1.0 - self.taper;
        let linear = self.solidity * (1.0 - k * r) / (1.0 - 0.75 * k);
        match self.blade {
            None => linear,
            Some(b) => linear * b.chord_at(r) / b.chord_at(0.75),
        }
    }

    /// Blade pitch theta(r) [rad] at collective `theta_75`: linear or ideal twist, plus
    /// a blade table's twist relative to its 0.75 R value.
    pub fn theta_at(&self, theta_75: f64, r: f64) -> f64 {
        if self.ideal_twist {
            0.75 * theta_75 / r
        } else {
            let table = self.blade.map_or(0.0, |b| b.twist_from_75(r));
            theta_75 + self.twist * (r - 0.75) + table
        }
    }

    /// The linear twist of the closed-form starting guesses [rad per radius]: the slope
    /// of the pitch from 0.5 R to the tip (`twist` itself for the linear blade, bit for
    /// bit; 0 for ideal twist).
    pub fn guess_twist(&self) -> f64 {
        if self.ideal_twist {
            0.0
        } else {
            (self.theta_at(0.0, 1.0) - self.theta_at(0.0, 0.5)) / 0.5
        }
    }

    /// The airfoils of the section at `r` (the one polar without a blade table).
    pub fn foil_at(&self, r: f64) -> FoilBlend {
        self.blade.map_or(FoilBlend::default(), |b| b.foil_at(r))
    }

    /// `d theta(r) / d theta_75`: 1 for linear twist, `0.75 / r` for ideal twist.
    pub fn theta_slope(&self, r: f64) -> f64 {
        if self.ideal_twist {
            0.75 / r
        } else {
            1.0
        }
    }

    /// A result holding the columns that follow from the design and its CT and CP alone
    /// (CT, CP, CT/sigma, thrust, power, torque, tip Mach, Re at 0.75 R, rpm, chord), the
    /// rest default: the base every evaluator completes. WGSL twin: `set_design_columns`.
    pub fn design_columns(&self, ct: f64, cp: f64) -> DesignResult {
        let scale = self.thrust_scale_n();
        DesignResult {
            ct,
            cp,
            ct_over_sigma: ct / self.solidity,
            thrust_n: ct * scale,
            power_kw: cp * scale * self.tip_speed_mps / 1000.0,
            torque_nm: cp * scale * self.radius_m,
            tip_mach: self.tip_mach(),
            re_75: self.re_75(),
            rpm: self.rpm(),
            chord_m: self.chord_75_m(),
            ..DesignResult::default()
        }
    }

    /// rho A (Omega R)^2 [N]: thrust per unit CT.
    pub fn thrust_scale_n(&self) -> f64 {
        self.density_kgm3 * std::f64::consts::PI * self.radius_m.powi(2) * self.tip_speed_mps.powi(2)
    }
}

/// Designs for the unit tests.
#[cfg(test)]
pub(crate) mod testing {
    use super::*;
    use crate::model::params::N_PARAMS;

    /// Every parameter at its default, 0 where it has none.
    pub fn default_params() -> ParamValues {
        let mut p = [0.0; N_PARAMS];
        for q in Param::ALL {
            p[q.index()] = q.default_value().unwrap_or(0.0);
        }
        p
    }

    /// A hovering rotor's options: linear twist, fixed collective, ISA, tip loss only,
    /// compressibility on, full-angle BEMT, 20 stations.
    pub fn hover_options() -> Options {
        Options {
            twist_kind: TwistKind::Linear,
            control: Control::FixedCollective,
            atmosphere: AtmosphereSource::Isa,
            tip_loss: true,
            hub_loss: false,
            swirl: false,
            compressibility: true,
            small_angle: false,
            radial_stations: 20,
        }
    }
}
