//! Known trends of rotor physics, and the physical-root property of every annulus.

mod common;
use common::{evaluate, sweep};
use rotorsweep::cpu::annulus::{element, solve_annulus};
use rotorsweep::cpu::rotor::{rotor_loads, stations};
use rotorsweep::model::design::Design;
use rotorsweep::model::status;

const UH60: &str =
    "[rotor]\nradius_m = 8.18\nblades = 4\nroot_cutout = 0.15\ntwist_deg = -18.0\ntip_speed_mps = 221.0\n";

#[test]
fn figure_of_merit_rises_with_thrust_then_falls_at_stall() {
    let s = sweep(&format!(
        "{UH60}solidity = 0.0826\n[operating]\nthrust_coefficient = {{ from = 0.001, to = 0.016, steps = 31 }}\n"
    ));
    let r = evaluate(&s);
    let fm: Vec<f64> = r.iter().map(|r| r.figure_of_merit.unwrap()).collect();
    let peak = fm.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    assert!(peak > 5 && peak < fm.len() - 2, "peak inside the range: {peak} of {fm:?}");
    assert!(fm[..=peak].windows(2).all(|w| w[1] > w[0]), "rises up to the peak: {fm:?}");
    assert!(fm[peak..].windows(2).all(|w| w[1] < w[0]), "falls after it: {fm:?}");
    assert!(r[fm.len() - 1].status & status::STALLED != 0, "the fall is stall");
    assert!(r[peak].ct_over_sigma > 0.11, "peak at high blade loading, CT/sigma {}", r[peak].ct_over_sigma);
    // Past the peak the fall steepens as the sections stall.
    let n = fm.len();
    assert!(fm[n - 2] - fm[n - 1] > fm[peak] - fm[peak + 1]);
}

#[test]
fn at_fixed_thrust_below_stall_lower_solidity_raises_figure_of_merit() {
    let s = sweep(&format!(
        "{UH60}solidity = {{ from = 0.12, to = 0.065, steps = 12 }}\n[operating]\nthrust_coefficient = 0.0065\n"
    ));
    let r = evaluate(&s);
    assert!(r.iter().all(|r| r.ct_over_sigma < 0.11));
    let fm: Vec<f64> = r.iter().map(|r| r.figure_of_merit.unwrap()).collect();
    assert!(fm.windows(2).all(|w| w[1] > w[0]), "{fm:?}");
}

#[test]
fn power_positive_and_every_section_on_its_physical_root_over_collective_0_to_16() {
    let s = sweep(&format!(
        "{UH60}solidity = 0.0826\n[operating]\ncollective_deg = {{ from = 0.0, to = 16.0, steps = 65 }}\n"
    ));
    let results = evaluate(&s);
    for (i, r) in results.iter().enumerate() {
        assert!(r.cp > 0.0, "total power positive at {} deg: {}", r.collective_deg, r.cp);
        assert_eq!(r.status & status::FAILED, 0);
        let d = Design::new(&s.design_params(i as u64), &s.options);
        let mut st = vec![stations_zero(); 40];
        let n = stations(&d, &mut st);
        let theta_75 = r.collective_deg.to_radians();
        for station in &st[..n] {
            let theta = d.theta_at(theta_75, station.r);
            let sol = solve_annulus(&d, station, theta);
            assert!(sol.converged);
            let el = sol.element;
            assert!(el.alpha.abs() < 0.5, "no reversed-flow root: alpha {} at r {}", el.alpha, station.r);
            // The root is the first sign change walking from zero induction: no other
            // root lies between them.
            let phi_c = d.lambda_c.atan2(station.r);
            let (f_c, _) = element(&d, station, theta, phi_c);
            for k in 1..400 {
                let phi = phi_c + (el.phi - phi_c) * k as f64 / 400.0;
                let (f, _) = element(&d, station, theta, phi);
                assert!(
                    f.signum() == f_c.signum(),
                    "a nearer root at r {} (collective {})",
                    station.r,
                    r.collective_deg
                );
            }
            // Downwash where the section lifts, upwash where it pushes down.
            assert!(el.cn.signum() == (el.lambda - d.lambda_c).signum() || el.cn.abs() < 1e-12);
        }
    }
    // At zero collective the washed-out tip pushes down (upwash there) and yet the
    // rotor takes power: the case where reversed-flow roots give negative power.
    let d = Design::new(&s.design_params(0), &s.options);
    let mut st = vec![stations_zero(); 40];
    let n = stations(&d, &mut st);
    let loads = rotor_loads(&d, &st[..n], 0.0);
    let tip = &st[n - 1];
    let el = solve_annulus(&d, tip, d.theta_at(0.0, tip.r)).element;
    assert!(el.lambda < 0.0, "upwash at the tip at zero collective");
    assert!(loads.cq > 0.0);
}

fn stations_zero() -> rotorsweep::cpu::annulus::Station {
    rotorsweep::cpu::annulus::Station::default()
}

#[test]
fn descent_is_continuous_into_and_out_of_the_vortex_ring_state() {
    // Trimmed UH-60-like rotor, Vc from -3 vh to +0.5 vh in fine steps.
    let vh = 221.0 * (0.0065f64 / 2.0).sqrt();
    let s = sweep(&format!(
        "{UH60}solidity = 0.0826\n[operating]\nthrust_coefficient = 0.0065\nclimb_speed_mps = {{ from = {}, to = {}, steps = 141 }}\n",
        -3.0 * vh,
        0.5 * vh
    ));
    let r = evaluate(&s);
    let x: Vec<f64> = (0..141).map(|i| -3.0 + 3.5 * i as f64 / 140.0).collect();
    for (k, w) in r.windows(2).enumerate() {
        let jump = (w[1].cp - w[0].cp).abs();
        assert!(jump < 6e-5, "CP jumps by {jump} between Vc/vh {} and {}", x[k], x[k + 1]);
        assert_eq!(w[0].status & status::FAILED, 0);
    }
    for (xi, ri) in x.iter().zip(&r) {
        let vrs = ri.status & status::VORTEX_RING != 0;
        if *xi > -1.9 && *xi < -0.05 {
            assert!(vrs, "vortex ring flagged at Vc/vh {xi}");
        }
        if *xi > 0.0 {
            assert!(!vrs, "no vortex ring in climb at {xi}");
        }
    }
    // Windmill brake state far below: the rotor gives power back.
    assert!(r[0].cp < 0.0);
}
