//! The Reynolds number of a blade section from the design's air: its density and its
//! viscosity (`Design::viscosity_pa_s`: Sutherland's law at the ISA or given temperature,
//! or the sweep's `viscosity_pa_s`). Shared by every output that reports a section's
//! Reynolds number (`stations.csv`'s `re`).

use crate::model::design::Design;

/// Reynolds number `rho W c / mu` of a section of chord `chord_m` [m] in a flow of
/// resultant speed `speed_mps` [m/s], density `density_kgm3` and viscosity
/// `viscosity_pa_s`.
pub fn reynolds_number(density_kgm3: f64, speed_mps: f64, chord_m: f64, viscosity_pa_s: f64) -> f64 {
    density_kgm3 * speed_mps * chord_m / viscosity_pa_s
}

/// The Reynolds number of a section of design `d` of chord `chord_m` [m] at the
/// non-dimensional resultant speed `u = W / (Omega R)`.
pub fn section_reynolds(d: &Design, u: f64, chord_m: f64) -> f64 {
    reynolds_number(d.density_kgm3, u * d.tip_speed_mps, chord_m, d.viscosity_pa_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::atmosphere::{isa, sutherland, T0_K};

    /// A station's Re by hand.
    #[test]
    fn reynolds_by_hand() {
        // A 0.5 m chord at 150 m/s at sea level: 1.225 * 150 * 0.5 / 1.7894e-5 = 5.134e6.
        let (rho, _) = isa(0.0);
        let re = reynolds_number(rho, 150.0, 0.5, sutherland(T0_K));
        assert!((re / 5.1343e6 - 1.0).abs() < 2e-4, "{re}");
    }
}
