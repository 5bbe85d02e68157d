//! The numeric design parameters: every one may be a scalar or an axis of a sweep.
//!
//! A design is a `[f64; N_PARAMS]` indexed by [`Param`]. The same indices reach the
//! WGSL kernels through a generated prelude (`Param::wgsl_constants`), so the Rust
//! enum is the one source of truth for both paths.

/// Sections of the sweep file that hold numeric parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// `[rotor]`: geometry and tip speed.
    Rotor,
    /// `[airfoil]`: the parametric polar.
    Airfoil,
    /// `[operating]`: atmosphere, thrust target, flight condition.
    Operating,
}

impl Section {
    /// The TOML table name.
    pub fn name(self) -> &'static str {
        match self {
            Section::Rotor => "rotor",
            Section::Airfoil => "airfoil",
            Section::Operating => "operating",
        }
    }
}

/// The allowed range of one parameter's values.
#[derive(Clone, Copy, Debug)]
pub struct Range {
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// Whether `min` itself is excluded.
    pub min_exclusive: bool,
    /// Whether `max` itself is excluded.
    pub max_exclusive: bool,
    /// Whether the value must be a whole number.
    pub integer: bool,
}

impl Range {
    /// `min <= v <= max`.
    const fn closed(min: f64, max: f64) -> Self {
        Range { min, max, min_exclusive: false, max_exclusive: false, integer: false }
    }
    /// `min < v <= max`.
    const fn above(min: f64, max: f64) -> Self {
        Range { min, max, min_exclusive: true, max_exclusive: false, integer: false }
    }
    /// `min <= v < max`.
    const fn below(min: f64, max: f64) -> Self {
        Range { min, max, min_exclusive: false, max_exclusive: true, integer: false }
    }
    /// Whole numbers `min ..= max`.
    const fn whole(min: f64, max: f64) -> Self {
        Range { min, max, min_exclusive: false, max_exclusive: false, integer: true }
    }

    /// The allowed values in words: `>= 0.001 and <= 1000` (what completes "must be ...").
    pub fn phrase(&self) -> String {
        let lo = if self.min_exclusive { ">" } else { ">=" };
        let hi = if self.max_exclusive { "<" } else { "<=" };
        let whole = if self.integer { "a whole number " } else { "" };
        format!("{whole}{lo} {} and {hi} {}", self.min, self.max)
    }

    /// Checks a value; on failure returns the phrase that completes "must be ...".
    pub fn check(&self, v: f64) -> Result<(), String> {
        if !v.is_finite() {
            return Err("a finite number".into());
        }
        let below = if self.min_exclusive { v <= self.min } else { v < self.min };
        let above = if self.max_exclusive { v >= self.max } else { v > self.max };
        if below || above || (self.integer && v.fract() != 0.0) {
            return Err(self.phrase());
        }
        Ok(())
    }
}

macro_rules! params {
    ($( $variant:ident => $key:literal, $section:ident, $default:expr, $range:expr, $doc:literal; )*) => {
        /// One numeric design parameter (a scalar or an axis of the sweep).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[repr(u32)]
        pub enum Param {
            $( #[doc = $doc] $variant, )*
        }

        impl Param {
            /// Every parameter, in index order (the canonical axis order of a sweep).
            pub const ALL: &'static [Param] = &[ $( Param::$variant, )* ];

            /// The sweep-file key (also the `points.csv` column of an axis).
            pub fn key(self) -> &'static str {
                match self { $( Param::$variant => $key, )* }
            }

            /// The section of the sweep file the key lives in.
            pub fn section(self) -> Section {
                match self { $( Param::$variant => Section::$section, )* }
            }

            /// The value used when the sweep file does not give one (`None`: no default).
            pub fn default_value(self) -> Option<f64> {
                match self { $( Param::$variant => $default, )* }
            }

            /// The allowed values.
            pub fn range(self) -> Range {
                match self { $( Param::$variant => $range, )* }
            }

            /// What the parameter is, with its unit.
            pub fn doc(self) -> &'static str {
                match self { $( Param::$variant => $doc, )* }
            }

            /// Its unit: the bracketed part of [`Param::doc`] (`-` when dimensionless).
            pub fn unit(self) -> &'static str {
                let doc = self.doc();
                let open = doc.find('[').expect("every parameter's doc gives its unit");
                let close = open + doc[open..].find(']').expect("a closed unit");
                &doc[open + 1..close]
            }
        }
    };
}

params! {
    RadiusM => "radius_m", Rotor, None, Range::closed(0.001, 1000.0), "Rotor radius R [m].";
    Blades => "blades", Rotor, None, Range::whole(1.0, 64.0), "Number of blades N [-].";
    RootCutout => "root_cutout", Rotor, Some(0.0), Range::closed(0.0, 0.95), "Root cut-out r0 = y/R where the blade starts [-].";
    TwistDeg => "twist_deg", Rotor, Some(0.0), Range::closed(-60.0, 60.0), "Linear twist theta_tw, tip minus axis [deg per radius]; for ideal twist ignored.";
    Taper => "taper", Rotor, Some(1.0), Range::closed(0.01, 10.0), "Taper ratio c(1)/c(0) of the linear chord [-].";
    Solidity => "solidity", Rotor, None, Range::closed(1e-4, 1.0), "Thrust-weighted solidity sigma_e [-].";
    TipSpeedMps => "tip_speed_mps", Rotor, None, Range::closed(0.1, 2000.0), "Tip speed Omega R [m/s].";
    LockNumber => "lock_number", Rotor, Some(8.0), Range::closed(0.1, 50.0), "Lock number gamma [-] (forward flight).";
    LiftSlope => "lift_slope", Airfoil, Some(5.73), Range::closed(0.1, 20.0), "Lift-curve slope a [1/rad].";
    Alpha0Deg => "alpha0_deg", Airfoil, Some(0.0), Range::closed(-20.0, 20.0), "Zero-lift angle of attack [deg].";
    Cd0 => "cd0", Airfoil, Some(0.011), Range::closed(0.0, 1.0), "Profile drag coefficient at zero angle [-].";
    Cd1 => "cd1", Airfoil, Some(-0.025), Range::closed(-1.0, 1.0), "Linear drag coefficient [1/rad].";
    Cd2 => "cd2", Airfoil, Some(0.65), Range::closed(0.0, 10.0), "Quadratic drag coefficient [1/rad^2].";
    ClMax => "cl_max", Airfoil, Some(1.4), Range::above(0.0, 5.0), "Maximum lift coefficient (positive stall) [-].";
    ClMin => "cl_min", Airfoil, Some(-1.2), Range::below(-5.0, 0.0), "Minimum lift coefficient (negative stall) [-].";
    MachCrit => "mach_crit", Airfoil, Some(0.72), Range::above(0.0, 1.0), "Drag-divergence Mach number [-].";
    AltitudeM => "altitude_m", Operating, Some(0.0), Range::closed(-500.0, 11000.0), "Pressure altitude for the ISA troposphere [m].";
    DensityKgm3 => "density_kgm3", Operating, None, Range::closed(1e-4, 1500.0), "Air density, instead of altitude_m [kg/m^3].";
    SoundSpeedMps => "sound_speed_mps", Operating, None, Range::closed(50.0, 5000.0), "Speed of sound, with density_kgm3 [m/s].";
    ViscosityPaS => "viscosity_pa_s", Operating, None, Range::closed(1e-7, 1.0), "Dynamic viscosity, with density_kgm3 (else Sutherland's law at the temperature of the speed of sound) [Pa s].";
    ThrustCoefficient => "thrust_coefficient", Operating, None, Range::closed(0.0, 1.0), "Trim target CT [-].";
    WeightN => "weight_n", Operating, None, Range::closed(1e-3, 1e9), "Trim target thrust [N].";
    DiskLoadingNm2 => "disk_loading_nm2", Operating, None, Range::closed(1e-3, 1e6), "Trim target disk loading T/A [N/m^2].";
    CollectiveDeg => "collective_deg", Operating, None, Range::closed(-90.0, 90.0), "Fixed collective theta_75 [deg] (no trim).";
    ClimbSpeedMps => "climb_speed_mps", Operating, Some(0.0), Range::closed(-20000.0, 20000.0), "Axial climb speed Vc, negative in descent [m/s].";
    AdvanceRatio => "advance_ratio", Operating, Some(0.0), Range::closed(0.0, 1.0), "Advance ratio mu [-] (forward flight).";
    FlatPlateAreaM2 => "flat_plate_area_m2", Operating, None, Range::closed(0.0, 10000.0), "Airframe equivalent flat-plate area f [m^2] (forward flight).";
    DiskAngleDeg => "disk_angle_deg", Operating, None, Range::closed(-30.0, 30.0), "Tip-path-plane angle, positive forward [deg] (forward flight).";
}

/// Number of numeric parameters (length of a design's parameter array).
pub const N_PARAMS: usize = Param::ALL.len();

/// A design's numeric parameters, indexed by [`Param`].
pub type ParamValues = [f64; N_PARAMS];

impl Param {
    /// Position of the parameter in a [`ParamValues`] array.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Looks a parameter up by its section and key.
    pub fn from_key(section: Section, key: &str) -> Option<Param> {
        Param::ALL.iter().copied().find(|p| p.section() == section && p.key() == key)
    }

    /// The WGSL constant naming this parameter's index, e.g. `P_RADIUS_M`.
    pub fn wgsl_name(self) -> String {
        format!("P_{}", self.key().to_uppercase())
    }

    /// WGSL declarations of every parameter index, prepended to each kernel.
    pub fn wgsl_constants() -> String {
        let mut s = format!("const N_PARAMS: u32 = {N_PARAMS}u;\n");
        for p in Param::ALL {
            s.push_str(&format!("const {}: u32 = {}u;\n", p.wgsl_name(), p.index()));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_follow_declaration_order() {
        for (i, p) in Param::ALL.iter().enumerate() {
            assert_eq!(p.index(), i);
        }
    }

    #[test]
    fn every_parameter_has_a_unit() {
        for p in Param::ALL {
            assert!(!p.unit().is_empty(), "{}", p.key());
        }
        assert_eq!(Param::TipSpeedMps.unit(), "m/s");
        assert_eq!(Param::Solidity.unit(), "-");
    }

    #[test]
    fn keys_are_unique() {
        let mut keys: Vec<_> = Param::ALL.iter().map(|p| p.key()).collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), N_PARAMS);
    }

    #[test]
    fn ranges_reject_what_the_interface_forbids() {
        assert!(Param::RadiusM.range().check(-1.0).is_err());
        assert!(Param::RootCutout.range().check(1.0).is_err());
        assert!(Param::Blades.range().check(0.0).is_err());
        assert!(Param::Blades.range().check(2.5).is_err());
        assert!(Param::Blades.range().check(4.0).is_ok());
    }
}
