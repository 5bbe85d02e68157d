//! The output columns of an axial-flight design: name (with unit), meaning, and how to
//! read it from a result. One table drives `points.csv`, `optimum.csv`, objectives,
//! constraints, heatmaps and the README's column reference.

use crate::model::result::HoverResult;

/// One output column of `points.csv`.
pub struct Column {
    /// Header name (units in the name's suffix or in `unit`).
    pub name: &'static str,
    /// Unit, `-` for non-dimensional.
    pub unit: &'static str,
    /// What it holds.
    pub doc: &'static str,
    /// Reads the value; `None` is an empty cell.
    pub get: fn(&HoverResult) -> Option<f64>,
}

/// Output columns of hover/axial mode, in `points.csv` order (after the inputs).
pub const HOVER_COLUMNS: &[Column] = &[
    Column { name: "collective_deg", unit: "deg", doc: "Collective pitch theta_75 (trimmed, or as given)", get: |r| Some(r.collective_deg) },
    Column { name: "ct", unit: "-", doc: "Thrust coefficient T / (rho A (Omega R)^2)", get: |r| Some(r.ct) },
    Column { name: "cp", unit: "-", doc: "Power coefficient P / (rho A (Omega R)^3), equal to CQ", get: |r| Some(r.cp) },
    Column { name: "ct_over_sigma", unit: "-", doc: "Blade loading CT / sigma_e", get: |r| Some(r.ct_over_sigma) },
    Column { name: "figure_of_merit", unit: "-", doc: "CT^1.5 / sqrt(2) / CP; hover (climb speed 0) with CT, CP > 0 only, else empty", get: |r| r.figure_of_merit },
    Column { name: "kappa", unit: "-", doc: "Induced power factor: integral lambda_i dCT / (CT lambda_i,ideal), the ideal from momentum theory (hover: CT^1.5/sqrt 2); CT > 0 only", get: |r| r.kappa },
    Column { name: "cp_induced", unit: "-", doc: "Induced plus climb power coefficient, integral lambda dCT", get: |r| Some(r.cp_induced) },
    Column { name: "cp_profile", unit: "-", doc: "Profile power coefficient CP - cp_induced (includes the swirl loss when swirl is on)", get: |r| Some(r.cp_profile) },
    Column { name: "thrust_n", unit: "N", doc: "Rotor thrust", get: |r| Some(r.thrust_n) },
    Column { name: "power_kw", unit: "kW", doc: "Shaft power", get: |r| Some(r.power_kw) },
    Column { name: "torque_nm", unit: "N m", doc: "Shaft torque", get: |r| Some(r.torque_nm) },
    Column { name: "induced_velocity_mps", unit: "m/s", doc: "Mean induced velocity over the blade annuli (area-weighted), positive down", get: |r| Some(r.induced_velocity_mps) },
    Column { name: "tip_mach", unit: "-", doc: "Tip Mach number Omega R / a", get: |r| Some(r.tip_mach) },
    Column { name: "max_alpha_deg", unit: "deg", doc: "Largest section angle of attack", get: |r| Some(r.max_alpha_deg) },
    Column { name: "stall_fraction", unit: "-", doc: "Fraction of the blade span (r0..1) beyond a stall angle", get: |r| Some(r.stall_fraction) },
];

/// Looks an output column up by name.
pub fn find(name: &str) -> Option<&'static Column> {
    HOVER_COLUMNS.iter().find(|c| c.name == name)
}
