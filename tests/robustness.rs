//! Thousands of seeded random designs across the whole parameter space: every one
//! returns finite numbers and a status, on its physical branch (power of a positively
//! loaded hovering rotor is positive).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsweep::cpu::hover::{evaluate_hover, Scratch};
use rotorsweep::model::design::Design;
use rotorsweep::model::options::{AtmosphereSource, Control, Options, TwistKind};
use rotorsweep::model::params::{Param, N_PARAMS};
use rotorsweep::model::status;

/// A random design: every numeric parameter drawn over its range of interest.
pub fn random_design(rng: &mut ChaCha8Rng) -> (Design<'static>, f64) {
    let mut p = [0.0; N_PARAMS];
    for q in Param::ALL {
        p[q.index()] = q.default_value().unwrap_or(0.0);
    }
    let mut set = |q: Param, v: f64| p[q.index()] = v;
    set(Param::RadiusM, rng.random_range(0.5..10.0));
    set(Param::Blades, rng.random_range(2..=7) as f64);
    set(Param::RootCutout, rng.random_range(0.0..0.5));
    set(Param::TwistDeg, rng.random_range(-40.0..10.0));
    set(Param::Taper, rng.random_range(0.3..1.0));
    set(Param::Solidity, rng.random_range(0.01..0.3));
    let tip_speed = rng.random_range(100.0..260.0);
    set(Param::TipSpeedMps, tip_speed);
    set(Param::LiftSlope, rng.random_range(5.0..6.5));
    set(Param::Cd0, rng.random_range(0.006..0.02));
    set(Param::ClMax, rng.random_range(1.0..1.7));
    set(Param::AltitudeM, rng.random_range(0.0..4000.0));
    let trimmed = rng.random_bool(0.6);
    let ct = rng.random_range(0.001..0.02);
    set(Param::ThrustCoefficient, ct);
    set(Param::CollectiveDeg, rng.random_range(-5.0..25.0));
    let vh = tip_speed * (ct / 2.0f64).sqrt();
    let x = rng.random_range(-3.0..3.0);
    set(Param::ClimbSpeedMps, if rng.random_bool(0.2) { 0.0 } else { x * vh });
    let options = Options {
        twist_kind: if rng.random_bool(0.2) { TwistKind::Ideal } else { TwistKind::Linear },
        control: if trimmed { Control::Trim(Param::ThrustCoefficient) } else { Control::FixedCollective },
        atmosphere: AtmosphereSource::Isa,
        tip_loss: rng.random_bool(0.8),
        hub_loss: rng.random_bool(0.3),
        swirl: rng.random_bool(0.3),
        compressibility: rng.random_bool(0.5),
        small_angle: false,
        radial_stations: rng.random_range(10..=60),
    };
    (Design::new(&p, &options), x)
}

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
