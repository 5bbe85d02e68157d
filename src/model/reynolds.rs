//! The air's viscosity and the Reynolds number of a blade section, from the design's
//! atmosphere: the temperature follows from the speed of sound (`a^2 = gamma R T`, the
//! ISA temperature where the atmosphere is ISA), the dynamic viscosity from Sutherland's
//! law. Shared by every output that reports a Reynolds number (`stations.csv`'s `re`).

use crate::model::atmosphere::{GAMMA_AIR, R_AIR};
use crate::model::design::Design;

/// Sutherland's reference constant of air `mu = C1 T^1.5 / (T + S)` [kg/(m s K^0.5)].
pub const SUTHERLAND_C1: f64 = 1.458e-6;
/// Sutherland's temperature of air `S` [K].
pub const SUTHERLAND_S_K: f64 = 110.4;

/// Static temperature [K] of air with speed of sound `sound_speed_mps`: `a^2 / (gamma R)`.
pub fn air_temperature_k(sound_speed_mps: f64) -> f64 {
    sound_speed_mps * sound_speed_mps / (GAMMA_AIR * R_AIR)
}

/// Dynamic viscosity [Pa s] of air at `temperature_k` by Sutherland's law
/// `1.458e-6 T^1.5 / (T + 110.4)` (1.7894e-5 at the ISA sea level, 288.15 K).
pub fn sutherland_viscosity_pa_s(temperature_k: f64) -> f64 {
    SUTHERLAND_C1 * temperature_k.powf(1.5) / (temperature_k + SUTHERLAND_S_K)
}

/// The dynamic viscosity [Pa s] of the design's air (Sutherland's law at the temperature
/// of its speed of sound).
pub fn design_viscosity_pa_s(d: &Design) -> f64 {
    sutherland_viscosity_pa_s(air_temperature_k(d.sound_speed_mps))
}

/// Reynolds number `rho W c / mu` of a section of chord `chord_m` [m] in a flow of
/// resultant speed `speed_mps` [m/s], density `density_kgm3` and viscosity
/// `viscosity_pa_s`.
pub fn reynolds_number(density_kgm3: f64, speed_mps: f64, chord_m: f64, viscosity_pa_s: f64) -> f64 {
    density_kgm3 * speed_mps * chord_m / viscosity_pa_s
}

/// The Reynolds number of a section of design `d` of chord `chord_m` [m] at the
/// non-dimensional resultant speed `u = W / (Omega R)`.
pub fn section_reynolds(d: &Design, u: f64, chord_m: f64) -> f64 {
    reynolds_number(d.density_kgm3, u * d.tip_speed_mps, chord_m, design_viscosity_pa_s(d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::atmosphere::isa;

    /// Sutherland's law against its tabulated values, and a station's Re by hand.
    #[test]
    fn viscosity_and_reynolds_by_hand() {
        // ISA sea level: T = 288.15 K from a = 340.294 m/s, mu = 1.7894e-5 Pa s.
        let (rho, a) = isa(0.0);
        let t = air_temperature_k(a);
        assert!((t - 288.15).abs() < 1e-9, "{t}");
        let mu = sutherland_viscosity_pa_s(t);
        assert!((mu - 1.7894e-5).abs() < 1e-9, "{mu}");
        // 1.458e-6 * 250^1.5 / 360.4 = 1.5991e-5 (hand value).
        assert!((sutherland_viscosity_pa_s(250.0) - 1.458e-6 * 3_952.847_075 / 360.4).abs() < 1e-12);
        // A 0.5 m chord at 150 m/s at sea level: 1.225 * 150 * 0.5 / 1.7894e-5 = 5.134e6.
        let re = reynolds_number(rho, 150.0, 0.5, mu);
        assert!((re / 5.1343e6 - 1.0).abs() < 2e-4, "{re}");
    }
}
