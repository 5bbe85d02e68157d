//! The closed forms of docs/physics.md ("Closed-form checks"), reproduced by the CPU reference path.

mod common;
use common::{evaluate, rel, sweep};

/// Ideal twist, rectangular blade, no tip loss, constant cd0, textbook small-angle mode.
fn ideal_rotor(extra_rotor: &str, operating: &str, small_angle: bool, stations: u32) -> String {
    ideal_rotor_cd0(extra_rotor, operating, small_angle, stations, 0.01)
}

fn ideal_rotor_cd0(extra_rotor: &str, operating: &str, small_angle: bool, stations: u32, cd0: f64) -> String {
    format!(
        r#"
[rotor]
radius_m = 5.0
blades = 4
solidity = 0.08
tip_speed_mps = 200.0
twist_kind = "ideal"
{extra_rotor}
[airfoil]
cd0 = {cd0}
cd1 = 0.0
cd2 = 0.0
compressibility = false
[operating]
tip_loss = "none"
{operating}
[numerics]
small_angle = {small_angle}
radial_stations = {stations}
"#
    )
}

#[test]
fn ideal_twist_gives_uniform_inflow_and_the_closed_form_ct_cp() {
    let (sigma, a, cd0): (f64, f64, f64) = (0.08, 5.73, 0.01);
    for theta_75_deg in [4.0, 8.0, 12.0] {
        let s = sweep(&ideal_rotor("", &format!("collective_deg = {theta_75_deg}"), true, 1000));
        let r = evaluate(&s)[0];
        let theta_tip = 0.75 * f64::to_radians(theta_75_deg);
        // CT = (sigma a / 4)(theta_tip - lambda), lambda = sqrt(CT/2): solve the quadratic.
        let k = sigma * a / 4.0;
        let lambda = (-k + (k * k + 8.0 * k * theta_tip).sqrt()) / 4.0;
        let ct = 2.0 * lambda * lambda;
        let cp = ct.powf(1.5) / 2f64.sqrt() + sigma * cd0 / 8.0;
        assert!(rel(r.ct, ct) < 1e-5, "CT {} vs {ct}", r.ct);
        assert!(rel(r.cp, cp) < 1e-5, "CP {} vs {cp}", r.cp);
        assert!(rel(r.cp_induced, lambda * ct) < 1e-5);
        assert!(rel(r.induced_velocity_mps, lambda * 200.0) < 1e-5, "uniform inflow");
        assert!(rel(r.kappa.unwrap(), 1.0) < 1e-5);
    }
}

#[test]
fn ideal_twist_with_root_cutout() {
    let (sigma, a, cd0, r0): (f64, f64, f64, f64) = (0.08, 5.73, 0.01, 0.2);
    let s = sweep(&ideal_rotor(&format!("root_cutout = {r0}"), "collective_deg = 9.0", true, 1000));
    let r = evaluate(&s)[0];
    let theta_tip = 0.75 * 9f64.to_radians();
    let e = 1.0 - r0 * r0;
    // CT = (sigma a/4)(theta_tip - lambda) e and lambda = sqrt(CT / (2 e)).
    let k = sigma * a / 4.0;
    let lambda = (-k + (k * k + 8.0 * k * theta_tip).sqrt()) / 4.0;
    let ct = 2.0 * e * lambda * lambda;
    let cp = lambda * ct + sigma * cd0 * (1.0 - r0.powi(4)) / 8.0;
    assert!(rel(r.ct, ct) < 1e-5, "CT {} vs {ct}", r.ct);
    assert!(rel(r.cp, cp) < 1e-5, "CP {} vs {cp}", r.cp);
}

#[test]
fn momentum_theory_in_climb() {
    let (sigma, a): (f64, f64) = (0.08, 5.73);
    for vc in [2.0, 6.0, 12.0] {
        let s =
            sweep(&ideal_rotor("", &format!("collective_deg = 10.0\nclimb_speed_mps = {vc}"), true, 1000));
        let r = evaluate(&s)[0];
        let lc = vc / 200.0;
        let theta_tip = 0.75 * 10f64.to_radians();
        // Uniform lambda: (sigma a/4)(theta_tip - lambda) = 2 lambda (lambda - lambda_c).
        let k = sigma * a / 4.0;
        let (qa, qb, qc) = (2.0, k - 2.0 * lc, -k * theta_tip);
        let lambda = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        let ct = k * (theta_tip - lambda);
        let expect = lc / 2.0 + ((lc / 2.0).powi(2) + ct / 2.0).sqrt();
        assert!(rel(r.ct, ct) < 1e-5);
        // Mean induced plus climb inflow from the induced power: lambda = cp_induced / CT.
        assert!(rel(r.cp_induced / r.ct, expect) < 1e-5, "{} vs {expect}", r.cp_induced / r.ct);
        assert!(r.figure_of_merit.is_none(), "FM is for hover only");
    }
}

#[test]
fn full_angle_solution_approaches_the_small_angle_closed_form() {
    // Without drag (whose share of the thrust, cd phi / cl, does not shrink with angle)
    // the full-angle and small-angle models differ only by u^2, cos phi, sin phi: O(phi^2).
    let mut errors = Vec::new();
    for theta in [8.0, 4.0, 2.0, 1.0, 0.5] {
        let op = format!("collective_deg = {theta}");
        let full = evaluate(&sweep(&ideal_rotor_cd0("root_cutout = 0.2", &op, false, 400, 0.0)))[0];
        let small = evaluate(&sweep(&ideal_rotor_cd0("root_cutout = 0.2", &op, true, 400, 0.0)))[0];
        errors.push((rel(full.ct, small.ct), rel(full.cp, small.cp)));
    }
    for w in errors.windows(2) {
        assert!(w[1].0 < w[0].0 && w[1].1 < w[0].1, "differences must shrink with angle: {errors:?}");
    }
    let last = errors.last().unwrap();
    assert!(last.0 < 2e-4 && last.1 < 2e-4, "{errors:?}");
    // At a typical collective the small-angle error is still only a few per cent.
    assert!(errors[0].0 < 0.05, "{errors:?}");
    // With drag, the difference settles at the drag share of the thrust (~cd0/a).
    let op = "collective_deg = 0.5";
    let full = evaluate(&sweep(&ideal_rotor("root_cutout = 0.2", op, false, 400)))[0];
    let small = evaluate(&sweep(&ideal_rotor("root_cutout = 0.2", op, true, 400)))[0];
    assert!(rel(full.ct, small.ct) < 0.01);
}

#[test]
fn untwisted_rectangular_blade_against_uniform_inflow() {
    // CT = (sigma a/2)(theta/3 - lambda/2), lambda = sqrt(CT/2), by fixed point.
    let (sigma, a): (f64, f64) = (0.08, 5.73);
    let theta = 10f64.to_radians();
    let mut ct: f64 = 0.005;
    for _ in 0..200 {
        ct = sigma * a / 2.0 * (theta / 3.0 - (ct / 2.0).sqrt() / 2.0);
    }
    let rotor = |tip: &str| {
        format!(
            "[rotor]\nradius_m = 5.0\nblades = 4\nsolidity = 0.08\ntip_speed_mps = 200.0\n[airfoil]\ncd0 = 0.01\ncd1 = 0.0\ncd2 = 0.0\ncompressibility = false\n[operating]\ncollective_deg = 10.0\ntip_loss = \"{tip}\"\n[numerics]\nsmall_angle = true\nradial_stations = 400\n"
        )
    };
    let no_loss = evaluate(&sweep(&rotor("none")))[0];
    let with_loss = evaluate(&sweep(&rotor("prandtl")))[0];
    // BEMT's inflow grows outward; at equal thrust its mean is below the uniform one
    // (Jensen), so BEMT without tip loss lies slightly above the uniform-inflow CT.
    let d_none = (no_loss.ct - ct) / ct;
    assert!(d_none > 0.0 && d_none < 0.03, "BEMT vs uniform inflow without tip loss: {d_none}");
    assert!(with_loss.ct < no_loss.ct, "tip loss lowers thrust");
}

#[test]
fn modified_momentum_theory_kappa_of_a_real_rotor() {
    // The UH-60-like rotor of the shipped sweeps: CP ~ kappa CT^1.5/sqrt 2 + sigma cd0/8.
    let s = sweep(
        "[rotor]\nradius_m = 8.18\nblades = 4\nroot_cutout = 0.15\ntwist_deg = -18.0\nsolidity = 0.0826\ntip_speed_mps = 221.0\n[operating]\nthrust_coefficient = 0.0065\n",
    );
    let r = evaluate(&s)[0];
    let kappa = (r.cp - 0.0826 * 0.011 / 8.0) / (r.ct.powf(1.5) / 2f64.sqrt());
    assert!((1.05..1.25).contains(&kappa), "kappa = {kappa}");
    let fm = r.figure_of_merit.unwrap();
    assert!((0.65..0.8).contains(&fm), "FM of a good rotor at design CT/sigma: {fm}");
}

#[test]
fn rpm_and_chord_are_the_rotor_speed_and_the_chord_at_three_quarter_radius() {
    // A UH-60-like rotor: R = 8.18 m, 4 blades, solidity 0.0826, 221 m/s tip speed, whose
    // blade chord is 0.53 m and rotor speed 258 rpm. Tapered: the 0.75 R chord is the
    // solidity's.
    let s = sweep(
        r#"
[rotor]
radius_m = 8.18
blades = 4
solidity = 0.0826
taper = 0.6
tip_speed_mps = 221.0
[operating]
collective_deg = 8.0
"#,
    );
    let r = &evaluate(&s)[0];
    let omega = 221.0 / 8.18;
    assert!(rel(r.rpm, omega * 60.0 / (2.0 * std::f64::consts::PI)) < 1e-12, "{}", r.rpm);
    assert!((r.rpm - 258.0).abs() < 0.1, "{}", r.rpm);
    // sigma(0.75) = N c(0.75) / (pi R).
    assert!(rel(4.0 * r.chord_m / (std::f64::consts::PI * 8.18), 0.0826) < 1e-12, "{}", r.chord_m);
    assert!((r.chord_m - 0.5307).abs() < 1e-3, "{}", r.chord_m);
}
