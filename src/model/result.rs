//! What one hover/axial design evaluation yields, in the units of `points.csv`.

/// Outputs of one axial-flight design (columns of `points.csv` after the inputs).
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
}
