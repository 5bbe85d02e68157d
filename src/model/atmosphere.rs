//! ISA troposphere: density, speed of sound and viscosity from pressure altitude, and
//! Sutherland's law for the viscosity at a temperature.

/// Sea-level temperature [K].
pub const T0_K: f64 = 288.15;
/// Sea-level pressure [Pa].
pub const P0_PA: f64 = 101_325.0;
/// Temperature lapse rate [K/m].
pub const LAPSE_KPM: f64 = 0.0065;
/// Specific gas constant of air [J/(kg K)].
pub const R_AIR: f64 = 287.052_87;
/// Standard gravity [m/s^2].
pub const G0: f64 = 9.806_65;
/// Ratio of specific heats of air.
pub const GAMMA_AIR: f64 = 1.4;

/// Sutherland's constant `mu = SUTHERLAND_C1 T^1.5 / (T + SUTHERLAND_S)` [Pa s / K^0.5]
/// (the ISA's; 1.7894e-5 Pa s at 288.15 K).
pub const SUTHERLAND_C1: f64 = 1.458e-6;
/// Sutherland's temperature [K].
pub const SUTHERLAND_S: f64 = 110.4;

/// Dynamic viscosity [Pa s] of air at temperature `t_k` (Sutherland's law).
pub fn sutherland(t_k: f64) -> f64 {
    SUTHERLAND_C1 * t_k * t_k.sqrt() / (t_k + SUTHERLAND_S)
}

/// The temperature [K] of air whose speed of sound is `a_mps`: `a^2 / (gamma R)`.
pub fn temperature_of_sound_speed(a_mps: f64) -> f64 {
    a_mps * a_mps / (GAMMA_AIR * R_AIR)
}

/// ISA temperature [K] at `altitude_m`.
pub fn isa_temperature(altitude_m: f64) -> f64 {
    T0_K - LAPSE_KPM * altitude_m
}

/// Density [kg/m^3] and speed of sound [m/s] of the ISA troposphere at `altitude_m`.
pub fn isa(altitude_m: f64) -> (f64, f64) {
    let t = isa_temperature(altitude_m);
    let p = P0_PA * (t / T0_K).powf(G0 / (LAPSE_KPM * R_AIR));
    (p / (R_AIR * t), (GAMMA_AIR * R_AIR * t).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_and_tabulated_altitude() {
        let (rho, a) = isa(0.0);
        assert!((rho - 1.225).abs() < 1e-3);
        assert!((a - 340.29).abs() < 0.01);
        // ISA table: 3000 m, rho = 0.9093 kg/m^3, a = 328.58 m/s.
        let (rho, a) = isa(3000.0);
        assert!((rho - 0.9093).abs() < 5e-4, "{rho}");
        assert!((a - 328.58).abs() < 0.05, "{a}");
    }

    /// Sutherland's law against the ISA's sea-level viscosity (1.7894e-5 Pa s) and a
    /// hand calculation at 250 K: 1.458e-6 * 250^1.5 / 360.4 = 1.59910e-5.
    #[test]
    fn sutherland_viscosity() {
        assert!((sutherland(T0_K) - 1.7894e-5).abs() < 1e-9, "{}", sutherland(T0_K));
        assert!((sutherland(250.0) - 1.458e-6 * 250f64.powf(1.5) / 360.4).abs() < 1e-20);
        assert!((sutherland(250.0) - 1.59910e-5).abs() < 1e-9);
        assert!((temperature_of_sound_speed(isa(1000.0).1) - isa_temperature(1000.0)).abs() < 1e-9);
    }
}
