//! The optimum hover rotor (Leishman, section 3.3): at fixed CT with no tip loss and a
//! constant profile drag, ideal twist (theta = theta_tip / r) on a rectangular blade gives
//! uniform inflow, the least induced power (kappa = 1), and so a higher figure of merit
//! than any linear twist, whose inflow is not uniform; the best linear twists are the
//! ones closest to the ideal distribution, and approach it from below.

mod common;
use common::{evaluate, sweep};

/// A rectangular blade trimmed to CT 0.006, no tip loss, constant cd0, `twist` being
/// either `twist_kind = "ideal"` or a linear twist axis. No cut-out in the small-angle
/// mode (the closed form's disk); with full angles a cut-out of 0.15, and a linear lift
/// curve up to cl 3 (the theory's polar: the ideal blade's angle of attack grows as 1/r
/// toward the root, past any real stall angle).
fn rotor(twist: &str, small_angle: bool) -> String {
    let root_cutout = if small_angle { 0.0 } else { 0.15 };
    format!(
        r#"
[rotor]
radius_m = 6.0
blades = 4
solidity = 0.07
tip_speed_mps = 210.0
taper = 1.0
root_cutout = {root_cutout}
{twist}
[airfoil]
cd0 = 0.01
cd1 = 0.0
cd2 = 0.0
cl_max = 3.0
cl_min = -3.0
compressibility = false
[operating]
thrust_coefficient = 0.006
tip_loss = "none"
[numerics]
small_angle = {small_angle}
radial_stations = 200
"#
    )
}

#[test]
fn ideal_twist_beats_every_linear_twist() {
    for small_angle in [true, false] {
        let ideal = evaluate(&sweep(&rotor("twist_kind = \"ideal\"", small_angle)))[0];
        assert_eq!(ideal.status, 0);
        let fm_ideal = ideal.figure_of_merit.unwrap();
        let kappa_ideal = ideal.kappa.unwrap();
        let linear = evaluate(&sweep(&rotor(
            "twist_kind = \"linear\"\ntwist_deg = { from = -40.0, to = 10.0, steps = 101 }",
            small_angle,
        )));
        let (best, fm_best) = linear
            .iter()
            .enumerate()
            .filter(|(_, r)| r.status == 0)
            .map(|(i, r)| (i, r.figure_of_merit.unwrap()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let twist_best = -40.0 + 0.5 * best as f64;
        eprintln!(
            "small_angle {small_angle}: ideal FM {fm_ideal:.5} (kappa {kappa_ideal:.5}); best linear twist {twist_best} deg, FM {fm_best:.5}"
        );
        // Uniform inflow: kappa = 1 in the small-angle closed form; with full angles and
        // the cut-out, kappa is 1 / sqrt(1 - 0.15^2) = 1.011 from the smaller annulus area.
        let kappa_expected = if small_angle { 1.0 } else { 1.0 / (1.0f64 - 0.15 * 0.15).sqrt() };
        assert!((kappa_ideal - kappa_expected).abs() < 2e-3, "{kappa_ideal} vs {kappa_expected}");
        for (i, r) in linear.iter().enumerate() {
            if r.status == 0 {
                let fm = r.figure_of_merit.unwrap();
                assert!(
                    fm < fm_ideal,
                    "linear twist {} deg: FM {fm} >= ideal {fm_ideal}",
                    -40.0 + 0.5 * i as f64
                );
                assert!(r.kappa.unwrap() > kappa_ideal, "twist {} deg", -40.0 + 0.5 * i as f64);
            }
        }
        // The best linear twist is a strong negative twist, close to the ideal one
        // (ideal: pitch 1/r; a linear fit over the blade is some -15 to -30 deg), and its
        // FM is within 1 % of the ideal rotor's.
        assert!((-32.0..=-12.0).contains(&twist_best), "{twist_best}");
        assert!(fm_best > 0.98 * fm_ideal, "{fm_best} vs {fm_ideal}");
        // Profile power is the same for every twist (constant cd0, rectangular blade).
        for r in linear.iter().filter(|r| r.status == 0) {
            assert!((r.cp_profile - ideal.cp_profile).abs() < 0.02 * ideal.cp_profile);
        }
    }
}
