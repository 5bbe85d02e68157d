//! Thousands of seeded random designs across the whole parameter space: every one
//! returns finite numbers and a status, on its physical branch (power of a positively
//! loaded hovering rotor is positive).

#[path = "common/random.rs"]
mod random;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use random::random_design;
use rotorsweep::cpu::hover::{evaluate_hover, Scratch};
use rotorsweep::model::status;

#[test]
fn random_designs_give_finite_numbers_and_a_status() {
    let mut rng = ChaCha8Rng::seed_from_u64(20261212);
    let mut scratch = Scratch::default();
    let mut flagged = [0usize; 4];
    let n = 4000;
    for i in 0..n {
        let (d, _) = random_design(&mut rng);
        let r = evaluate_hover(&d, &mut scratch);
        let values = [
            r.collective_deg,
            r.ct,
            r.cp,
            r.cp_induced,
            r.cp_profile,
            r.ct_over_sigma,
            r.thrust_n,
            r.power_kw,
            r.torque_nm,
            r.induced_velocity_mps,
            r.tip_mach,
            r.max_alpha_deg,
            r.stall_fraction,
        ];
        assert!(values.iter().all(|v| v.is_finite()), "design {i}: {r:?} of {d:?}");
        assert!(r.figure_of_merit.is_none_or(|f| f.is_finite() && f > 0.0));
        assert!(r.kappa.is_none_or(f64::is_finite));
        assert!((0.0..=1.0 + 1e-12).contains(&r.stall_fraction));
        for (k, (bit, _)) in status::FLAGS.iter().enumerate() {
            if r.status & bit != 0 {
                flagged[k] += 1;
            }
        }
        if let Some(target) = d.ct_target {
            if r.status & status::FAILED == 0 {
                assert!(
                    (r.ct - target).abs() <= 1e-9 * target,
                    "design {i}: trimmed CT {} vs {target}",
                    r.ct
                );
            }
        }
        // A hovering rotor that lifts takes power from the shaft.
        if d.lambda_c == 0.0 && r.ct > 0.0 && r.status & status::FAILED == 0 {
            assert!(r.cp > 0.0, "design {i}: hover with CT {} but CP {}", r.ct, r.cp);
        }
    }
    eprintln!("flag counts over {n} random designs (FLAGS order): {flagged:?}");
    // Flagged, never silent: the few unconverged designs are almost all swirl with deep
    // descent or strong climb, where `a' = k'/(1+k')` has its pole (see docs/conventions.md, "Swirl").
    let not_converged = flagged[1];
    assert!(not_converged * 50 < n, "not_converged on {not_converged} of {n} designs");
}
