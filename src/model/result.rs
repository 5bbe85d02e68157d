//! What one design evaluation yields, in the units of `points.csv`.

use crate::model::mission::MAX_CRUISE_POINTS;

/// Outputs of one design (columns of `points.csv` after the inputs): axial flight, and
/// forward flight with its extra outputs in `forward`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HoverResult {
    /// Collective pitch theta_75 [deg] (trimmed or given).
    pub collective_deg: f64,
    /// Thrust coefficient CT.
    pub ct: f64,
    /// Power coefficient CP (= torque coefficient CQ).
    pub cp: f64,
    /// Induced plus climb power coefficient `integral lambda dCT`.
    pub cp_induced: f64,
    /// Profile power coefficient `CP - CP_induced`.
    pub cp_profile: f64,
    /// CT / sigma_e.
    pub ct_over_sigma: f64,
    /// Figure of merit (hover, CT > 0, CP > 0 only).
    pub figure_of_merit: Option<f64>,
    /// Induced power factor (CT > 0 only).
    pub kappa: Option<f64>,
    /// Thrust [N].
    pub thrust_n: f64,
    /// Shaft power [kW].
    pub power_kw: f64,
    /// Shaft torque [N m].
    pub torque_nm: f64,
    /// Area-weighted mean induced velocity over the blade annuli [m/s].
    pub induced_velocity_mps: f64,
    /// Tip Mach number.
    pub tip_mach: f64,
    /// Largest section angle of attack [deg].
    pub max_alpha_deg: f64,
    /// Fraction of the blade span (r0..1) beyond a stall angle.
    pub stall_fraction: f64,
    /// Status bits (`model::status`).
    pub status: u32,
    /// Forward-flight outputs (`mode = "forward"` only; the GPU path never sets them).
    pub forward: Option<ForwardResult>,
    /// Mission outputs (`mode = "mission"` only, a CPU-path mode): the cruise points. The
    /// fields above then hold the hover condition.
    pub mission: Option<MissionResult>,
}

/// The outputs only forward flight has (docs/physics.md, "Forward flight").
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForwardResult {
    /// Lateral cyclic theta_1c [deg] (coefficient of cos psi).
    pub theta_1c_deg: f64,
    /// Longitudinal cyclic theta_1s [deg] (coefficient of sin psi).
    pub theta_1s_deg: f64,
    /// Coning beta0 [deg].
    pub beta0_deg: f64,
    /// Longitudinal flapping beta1c [deg] relative to the reference plane (0 when trimmed).
    pub beta1c_deg: f64,
    /// Lateral flapping beta1s [deg] relative to the reference plane (0 when trimmed).
    pub beta1s_deg: f64,
    /// Tip-path-plane (reference-plane) angle alpha_tpp [deg], positive forward.
    pub disk_angle_deg: f64,
    /// Parasite (propulsive) power coefficient `mu (CT tan alpha_tpp - CH)`.
    pub cp_parasite: f64,
    /// Climb power coefficient `lambda_c CT` (a part of `cp_induced`).
    pub cp_climb: f64,
    /// H-force coefficient CH (in-plane, aft positive).
    pub ch: f64,
    /// Rotor lift-to-effective-drag `CT mu / (CP - CP_parasite)` (where the denominator is positive).
    pub l_over_de: Option<f64>,
    /// Advancing-tip Mach number `M_tip (1 + mu)`.
    pub advancing_tip_mach: f64,
    /// Fraction of the disk (r0..1) in reverse flow, `UT < 0`.
    pub reverse_flow_fraction: f64,
    /// Thrust-weighted mean inflow ratio lambda through the tip-path plane.
    pub inflow_ratio: f64,
    /// Newton iterations of the trim (or of the free-flapping solve).
    pub trim_iterations: u32,
}

/// The outputs only mission mode has (`model::mission`): the cruise powers and their
/// weighted means.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MissionResult {
    /// Number of cruise points (the first entries of `cruise_point_kw`).
    pub cruise_points: usize,
    /// Shaft power at each cruise point [kW], in the order of `cruise_advance_ratios`.
    pub cruise_point_kw: [f64; MAX_CRUISE_POINTS],
    /// Cruise-weighted mean of the cruise points' powers [kW].
    pub cruise_power_kw: f64,
    /// Time-weighted mean power over hover and the cruise points [kW].
    pub mission_power_kw: f64,
}

impl MissionResult {
    /// The power of cruise point `k` [kW], `None` beyond the mission's cruise points.
    pub fn cruise_point(&self, k: usize) -> Option<f64> {
        (k < self.cruise_points).then(|| self.cruise_point_kw[k])
    }
}
