//! Trim reaches the target to 1e-9 relative; unreachable targets are flagged, never clipped.

mod common;
use common::{evaluate, rel, sweep};
use rotorsweep::model::status;

#[test]
fn trim_reaches_ct_to_1e9_relative() {
    let s = sweep(
        "[rotor]\nradius_m = 6.0\nblades = [2, 5]\nroot_cutout = [0.1, 0.3]\ntwist_deg = [-30.0, -10.0, 5.0]\ntaper = [0.4, 1.0]\nsolidity = [0.05, 0.1, 0.2]\ntip_speed_mps = [150.0, 240.0]\n[operating]\nthrust_coefficient = [0.002, 0.006, 0.01]\nclimb_speed_mps = [0.0, 8.0]\nswirl = true\nhub_loss = true\n",
    );
    let results = evaluate(&s);
    let mut trimmed = 0;
    for (i, r) in results.iter().enumerate() {
        let target = s.design_params(i as u64)[rotorsweep::model::params::Param::ThrustCoefficient.index()];
        if r.status & status::THRUST_UNREACHABLE != 0 {
            assert!(r.ct < target, "flagged unreachable yet CT {} >= target {target}", r.ct);
            continue;
        }
        assert_eq!(r.status & status::NOT_CONVERGED, 0, "design {i}");
        assert!(rel(r.ct, target) < 1e-9, "design {i}: CT {} vs {target}", r.ct);
        trimmed += 1;
    }
    assert!(trimmed > results.len() * 3 / 4, "{trimmed} of {}", results.len());
}

#[test]
fn weight_and_disk_loading_targets() {
    let base = "[rotor]\nradius_m = 8.18\nblades = 4\nsolidity = 0.08\ntip_speed_mps = 221.0\ntwist_deg = -12.0\n[operating]\naltitude_m = 1500.0\n";
    let w = evaluate(&sweep(&format!("{base}weight_n = 70000.0\n")))[0];
    assert!(rel(w.thrust_n, 70000.0) < 1e-9);
    let a = std::f64::consts::PI * 8.18f64.powi(2);
    let dl = evaluate(&sweep(&format!("{base}disk_loading_nm2 = 400.0\n")))[0];
    assert!(rel(dl.thrust_n / a, 400.0) < 1e-9);
}

#[test]
fn unreachable_target_is_flagged_not_clipped() {
    let s = sweep(
        "[rotor]\nradius_m = 8.18\nblades = 4\ntwist_deg = -10.0\nsolidity = 0.05\ntip_speed_mps = 221.0\n[operating]\nthrust_coefficient = [0.004, 0.02, 0.05]\n",
    );
    let r = evaluate(&s);
    assert_eq!(r[0].status & status::THRUST_UNREACHABLE, 0);
    for high in &r[1..] {
        assert!(high.status & status::THRUST_UNREACHABLE != 0, "{high:?}");
        assert!(high.ct < 0.02 && high.ct > 0.004, "reported at the maximum thrust: {}", high.ct);
    }
    // Both report the same maximum thrust state.
    assert!(rel(r[1].ct, r[2].ct) < 1e-6);
}
