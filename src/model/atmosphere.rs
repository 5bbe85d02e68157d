//! ISA troposphere: density and speed of sound from pressure altitude.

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

/// Density [kg/m^3] and speed of sound [m/s] of the ISA troposphere at `altitude_m`.
pub fn isa(altitude_m: f64) -> (f64, f64) {
    let t = T0_K - LAPSE_KPM * altitude_m;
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
}
