//! The labels figures print for a parameter or an output column: a name in words and
//! the unit from the schema or the parameter.

use crate::model::params::Param;
use crate::model::schema;

/// A human label of a parameter or output column, for figures: its name and its unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HumanLabel {
    /// What it is, e.g. "Twist".
    pub name: String,
    /// Its unit, e.g. "deg"; `-` when it has none.
    pub unit: String,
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
        match self.unit.as_str() {
            "-" | "" => write!(f, "{}", self.name),
            unit => write!(f, "{}, {unit}", self.name),
        }
    }
}

/// The human label of a parameter key or an output column name: the name from a small
/// table (else the key, unit suffix dropped, spaced and capitalised), the unit from the
/// column's schema entry or the parameter's (`model::schema`, `Param::unit`). The one
/// place figures take their labels from.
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
    let unit = schema::find(key)
        .map(|c| c.unit)
        .or_else(|| Param::ALL.iter().find(|p| p.key() == key).map(|p| p.unit()))
        .unwrap_or("-");
    let name = match NAMES.iter().find(|(k, _)| *k == key) {
        Some((_, name)) => name.to_string(),
        None => {
            let bare = without_unit_suffix(key).replace('_', " ");
            let mut chars = bare.chars();
            chars.next().map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
        }
    };
    HumanLabel { name, unit: typeset_unit(unit) }
}

/// A unit as figures print it: powers as superscripts (`m^2` as `m²`).
fn typeset_unit(unit: &str) -> String {
    unit.replace("^2", "²").replace("^3", "³")
}

/// `key` without the unit suffix the sweep file's keys and columns end in (`_deg`,
/// `_mps`, `_kw`, ...): the words of its name.
fn without_unit_suffix(key: &str) -> &str {
    const SUFFIXES: &[&str] =
        &["_deg", "_mps", "_kw", "_m2", "_nm2", "_kgm3", "_nm", "_m", "_n", "_pa_s", "_kt"];
    SUFFIXES.iter().find_map(|s| key.strip_suffix(s)).unwrap_or(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_have_names_and_units() {
        assert_eq!(human_label("twist_deg").to_string(), "Twist, deg per radius");
        assert_eq!(human_label("solidity").to_string(), "Solidity");
        assert_eq!(human_label("tip_speed_mps").to_string(), "Tip speed, m/s");
        assert_eq!(human_label("figure_of_merit").to_string(), "Figure of merit");
        assert_eq!(human_label("power_kw").to_string(), "Shaft power, kW");
        assert_eq!(human_label("torque_nm").to_string(), "Torque, N m");
        // Unknown keys: spaced, capitalised, the unit from the suffix or the column.
        assert_eq!(human_label("disk_angle_deg").to_string(), "Disk angle, deg");
        assert_eq!(human_label("cruise2_power_kw").to_string(), "Cruise2 power, kW");
        assert_eq!(human_label("disk_loading_nm2").unit, "N/m²");
        assert_eq!(human_label("twist_deg").unit, "deg per radius");
        assert_eq!(human_label("tip_speed_mps").in_sentence(), "tip speed");
        assert_eq!(human_label("ct").in_sentence(), "thrust coefficient CT");
        assert_eq!(HumanLabel { name: "CT/σ".into(), unit: "-".into() }.in_sentence(), "CT/σ");
    }
}
