//! The output columns of a design: name (with unit), meaning, and how to read it from a
//! result. These tables drive `points.csv`, `optimum.csv`, objectives, constraints,
//! heatmaps and the README's column reference: [`HOVER_COLUMNS`] in every mode, then
//! [`FORWARD_COLUMNS`] in forward mode, or [`MISSION_COLUMNS`] in mission mode (where the
//! hover columns hold the hover condition).

use crate::model::options::Mode;
use crate::model::result::{ForwardResult, HoverResult, MissionResult};
use crate::sweep::Sweep;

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
    Column { name: "figure_of_merit", unit: "-", doc: "CT^1.5 / sqrt(2) / CP; hover (climb speed 0) with CT, CP > 0 only, else empty (always empty in forward mode)", get: |r| r.figure_of_merit },
    Column { name: "kappa", unit: "-", doc: "Induced power factor: integral lambda_i dCT / (CT lambda_i,ideal), the ideal from momentum theory (hover: CT^1.5/sqrt 2; forward: Glauert CT^2 / (2 sqrt(mu^2 + lambda^2)) at the same disk angle); CT > 0 only", get: |r| r.kappa },
    Column { name: "cp_induced", unit: "-", doc: "Induced plus climb power coefficient, integral lambda dCT (forward: integral (lambda_i + lambda_c) dCT)", get: |r| Some(r.cp_induced) },
    Column { name: "cp_profile", unit: "-", doc: "Profile power coefficient CP - cp_induced (includes the swirl loss when swirl is on; forward: CP - cp_induced - cp_parasite, the profile drag power integral 1/2 sigma u^3 cd)", get: |r| Some(r.cp_profile) },
    Column { name: "thrust_n", unit: "N", doc: "Rotor thrust", get: |r| Some(r.thrust_n) },
    Column { name: "power_kw", unit: "kW", doc: "Shaft power", get: |r| Some(r.power_kw) },
    Column { name: "torque_nm", unit: "N m", doc: "Shaft torque", get: |r| Some(r.torque_nm) },
    Column { name: "induced_velocity_mps", unit: "m/s", doc: "Mean induced velocity over the blade annuli (area-weighted), positive down", get: |r| Some(r.induced_velocity_mps) },
    Column { name: "tip_mach", unit: "-", doc: "Tip Mach number Omega R / a", get: |r| Some(r.tip_mach) },
    Column { name: "max_alpha_deg", unit: "deg", doc: "Largest section angle of attack (forward: where the flow is mostly chordwise, UT >= |UP|)", get: |r| Some(r.max_alpha_deg) },
    Column { name: "stall_fraction", unit: "-", doc: "Fraction of the blade span (r0..1) beyond a stall angle (forward: share of the disk dynamic pressure, area weighted by u^2, where UT >= |UP|: retreating-blade and advancing-tip stall, not the reverse-flow region)", get: |r| Some(r.stall_fraction) },
];

/// Reads a forward-flight output (empty outside forward mode).
fn fwd(r: &HoverResult, get: fn(&ForwardResult) -> f64) -> Option<f64> {
    r.forward.as_ref().map(get)
}

/// Output columns forward mode adds, in `points.csv` order (after [`HOVER_COLUMNS`]).
pub const FORWARD_COLUMNS: &[Column] = &[
    Column { name: "cp_parasite", unit: "-", doc: "Forward: parasite (propulsive) power coefficient mu (CT tan alpha_tpp - CH); in propulsive trim the airframe drag power 1/2 (f/A) mu^3 / cos^2 alpha_tpp", get: |r| fwd(r, |f| f.cp_parasite) },
    Column { name: "cp_climb", unit: "-", doc: "Forward: climb power coefficient lambda_c CT (a part of cp_induced)", get: |r| fwd(r, |f| f.cp_climb) },
    Column { name: "l_over_de", unit: "-", doc: "Forward: rotor lift-to-effective-drag CT mu / (CP - cp_parasite); empty where the denominator is not positive", get: |r| r.forward.and_then(|f| f.l_over_de) },
    Column { name: "theta_1c_deg", unit: "deg", doc: "Forward: lateral cyclic theta_1c (pitch term theta_1c cos psi)", get: |r| fwd(r, |f| f.theta_1c_deg) },
    Column { name: "theta_1s_deg", unit: "deg", doc: "Forward: longitudinal cyclic theta_1s (pitch term theta_1s sin psi)", get: |r| fwd(r, |f| f.theta_1s_deg) },
    Column { name: "beta0_deg", unit: "deg", doc: "Forward: coning angle beta0", get: |r| fwd(r, |f| f.beta0_deg) },
    Column { name: "beta1c_deg", unit: "deg", doc: "Forward: longitudinal flapping beta1c relative to the reference plane (0 when trimmed to a thrust target: the reference plane is the tip-path plane)", get: |r| fwd(r, |f| f.beta1c_deg) },
    Column { name: "beta1s_deg", unit: "deg", doc: "Forward: lateral flapping beta1s relative to the reference plane (0 when trimmed)", get: |r| fwd(r, |f| f.beta1s_deg) },
    Column { name: "disk_angle_deg", unit: "deg", doc: "Forward: tip-path-plane angle alpha_tpp, positive tilted forward (given, or from propulsive trim)", get: |r| fwd(r, |f| f.disk_angle_deg) },
    Column { name: "ch", unit: "-", doc: "Forward: rotor H-force coefficient H / (rho A (Omega R)^2), in the tip-path plane, aft positive", get: |r| fwd(r, |f| f.ch) },
    Column { name: "inflow_ratio", unit: "-", doc: "Forward: thrust-weighted mean inflow ratio lambda through the tip-path plane (mu tan alpha_tpp + lambda_c + lambda_i)", get: |r| fwd(r, |f| f.inflow_ratio) },
    Column { name: "advancing_tip_mach", unit: "-", doc: "Forward: advancing-tip Mach number M_tip (1 + mu)", get: |r| fwd(r, |f| f.advancing_tip_mach) },
    Column { name: "reverse_flow_fraction", unit: "-", doc: "Forward: fraction of the disk area (r0..1) in reverse flow, UT < 0", get: |r| fwd(r, |f| f.reverse_flow_fraction) },
    Column { name: "trim_iterations", unit: "-", doc: "Forward: Newton iterations of the trim (or of the free-flapping solve)", get: |r| fwd(r, |f| f64::from(f.trim_iterations)) },
];

/// Reads a mission output (empty outside mission mode).
fn mis(r: &HoverResult, get: fn(&MissionResult) -> Option<f64>) -> Option<f64> {
    r.mission.as_ref().and_then(get)
}

/// The columns of [`MISSION_COLUMNS`] every mission writes; one per cruise point follows.
pub const MISSION_SUMMARY_COLUMNS: usize = 2;

/// Output columns mission mode adds, in `points.csv` order (after [`HOVER_COLUMNS`]):
/// the [`MISSION_SUMMARY_COLUMNS`] weighted powers, then one column per cruise point
/// (a mission with `n` cruise points writes the first `n`).
pub const MISSION_COLUMNS: &[Column] = &[
    Column { name: "cruise_power_kw", unit: "kW", doc: "Mission: cruise-weighted mean shaft power over the cruise points, sum w_k P_k / sum w_k (w_k: cruise_weights; each point level flight in propulsive trim at the design's weight)", get: |r| mis(r, |m| Some(m.cruise_power_kw)) },
    Column { name: "mission_power_kw", unit: "kW", doc: "Mission: time-weighted mean shaft power over the mission, (w_h P_hover + sum w_k P_k) / (w_h + sum w_k) (w_h: hover_weight; P_hover is power_kw)", get: |r| mis(r, |m| Some(m.mission_power_kw)) },
    Column { name: "cruise1_power_kw", unit: "kW", doc: "Mission: shaft power at the first cruise advance ratio", get: |r| mis(r, |m| m.cruise_point(0)) },
    Column { name: "cruise2_power_kw", unit: "kW", doc: "Mission: shaft power at the second cruise advance ratio", get: |r| mis(r, |m| m.cruise_point(1)) },
    Column { name: "cruise3_power_kw", unit: "kW", doc: "Mission: shaft power at the third cruise advance ratio", get: |r| mis(r, |m| m.cruise_point(2)) },
    Column { name: "cruise4_power_kw", unit: "kW", doc: "Mission: shaft power at the fourth cruise advance ratio", get: |r| mis(r, |m| m.cruise_point(3)) },
];

/// Every output column of every mode.
pub fn all_columns() -> impl Iterator<Item = &'static Column> {
    HOVER_COLUMNS.iter().chain(FORWARD_COLUMNS).chain(MISSION_COLUMNS)
}

/// The output columns of `mode`, in `points.csv` order (without the mission columns:
/// see [`scope_columns`]).
pub fn mode_columns(mode: Mode) -> impl Iterator<Item = &'static Column> {
    let extra: &'static [Column] = match mode {
        Mode::Hover => &[],
        Mode::Forward(_) => FORWARD_COLUMNS,
    };
    HOVER_COLUMNS.iter().chain(extra)
}

/// The output columns of `mode` with, in mission mode, the mission columns of its
/// `cruise_points`, in `points.csv` order.
pub fn scope_columns(mode: Mode, cruise_points: Option<usize>) -> impl Iterator<Item = &'static Column> {
    let mission = cruise_points.map_or(&[][..], |n| &MISSION_COLUMNS[..MISSION_SUMMARY_COLUMNS + n]);
    mode_columns(mode).chain(mission)
}

/// The output columns of `sweep`, in `points.csv` order.
pub fn sweep_columns(sweep: &Sweep) -> impl Iterator<Item = &'static Column> {
    scope_columns(sweep.options.mode, sweep.mission.as_ref().map(|m| m.cruise.len()))
}

/// Looks an output column up by name.
pub fn find(name: &str) -> Option<&'static Column> {
    all_columns().find(|c| c.name == name)
}

/// A human label of a parameter or output column, for figures: its name and its unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HumanLabel {
    /// What it is, e.g. "Twist".
    pub name: String,
    /// Its unit, e.g. "deg"; `-` when it has none.
    pub unit: &'static str,
}

impl HumanLabel {
    /// The name inside a sentence: its first letter in lower case, unless it starts an
    /// acronym ("CT/σ").
    pub fn in_sentence(&self) -> String {
        let mut chars = self.name.chars();
        match (chars.next(), chars.next()) {
            (Some(a), Some(b)) if !b.is_uppercase() => {
                a.to_lowercase().chain(std::iter::once(b)).chain(chars).collect()
            }
            _ => self.name.clone(),
        }
    }
}

impl std::fmt::Display for HumanLabel {
    /// "Twist, deg"; "Solidity" for a quantity without a unit.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.unit {
            "-" | "" => write!(f, "{}", self.name),
            unit => write!(f, "{}, {unit}", self.name),
        }
    }
}

/// The human label of a parameter key or an output column name: the name from a small
/// table (else the key, unit suffix dropped, spaced and capitalised), the unit from
/// the column's entry (else from the key's unit suffix). The one place figures take
/// their labels from.
pub fn human_label(key: &str) -> HumanLabel {
    const NAMES: &[(&str, &str)] = &[
        ("advance_ratio", "Advance ratio μ"),
        ("altitude_m", "Altitude"),
        ("blades", "Blades"),
        ("climb_speed_mps", "Climb speed"),
        ("collective_deg", "Collective pitch"),
        ("cp", "Power coefficient CP"),
        ("cruise_power_kw", "Cruise power"),
        ("ct", "Thrust coefficient CT"),
        ("ct_over_sigma", "Blade loading CT/σ"),
        ("disk_loading_nm2", "Disk loading"),
        ("figure_of_merit", "Figure of merit"),
        ("flat_plate_area_m2", "Flat-plate area"),
        ("l_over_de", "Rotor L/De"),
        ("mission_power_kw", "Mission power"),
        ("power_kw", "Shaft power"),
        ("radius_m", "Radius"),
        ("root_cutout", "Root cut-out"),
        ("solidity", "Solidity"),
        ("taper", "Taper ratio"),
        ("thrust_coefficient", "Thrust coefficient CT"),
        ("thrust_n", "Thrust"),
        ("tip_mach", "Tip Mach number"),
        ("tip_speed_mps", "Tip speed"),
        ("torque_nm", "Torque"),
        ("twist_deg", "Twist"),
        ("weight_n", "Weight"),
    ];
    const SUFFIXES: &[(&str, &str)] = &[
        ("_deg", "deg"),
        ("_mps", "m/s"),
        ("_kw", "kW"),
        ("_m2", "m²"),
        ("_nm2", "N/m²"),
        ("_kgm3", "kg/m³"),
        ("_nm", "N m"),
        ("_m", "m"),
        ("_n", "N"),
    ];
    let suffix = SUFFIXES.iter().find(|(s, _)| key.ends_with(s));
    let unit = find(key).map(|c| c.unit).or(suffix.map(|s| s.1)).unwrap_or("-");
    let name = match NAMES.iter().find(|(k, _)| *k == key) {
        Some((_, name)) => name.to_string(),
        None => {
            let bare = suffix.map_or(key, |(s, _)| &key[..key.len() - s.len()]).replace('_', " ");
            let mut chars = bare.chars();
            chars.next().map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
        }
    };
    HumanLabel { name, unit }
}

#[cfg(test)]
mod label_tests {
    use super::*;

    #[test]
    fn labels_have_names_and_units() {
        assert_eq!(human_label("twist_deg").to_string(), "Twist, deg");
        assert_eq!(human_label("solidity").to_string(), "Solidity");
        assert_eq!(human_label("tip_speed_mps").to_string(), "Tip speed, m/s");
        assert_eq!(human_label("figure_of_merit").to_string(), "Figure of merit");
        assert_eq!(human_label("power_kw").to_string(), "Shaft power, kW");
        assert_eq!(human_label("torque_nm").to_string(), "Torque, N m");
        // Unknown keys: spaced, capitalised, the unit from the suffix or the column.
        assert_eq!(human_label("disk_angle_deg").to_string(), "Disk angle, deg");
        assert_eq!(human_label("cruise2_power_kw").to_string(), "Cruise2 power, kW");
        assert_eq!(human_label("max_alpha_deg").unit, "deg");
        assert_eq!(human_label("tip_speed_mps").in_sentence(), "tip speed");
        assert_eq!(human_label("ct").in_sentence(), "thrust coefficient CT");
        assert_eq!(HumanLabel { name: "CT/σ".into(), unit: "-" }.in_sentence(), "CT/σ");
    }
}
