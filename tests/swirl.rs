//! Swirl (`swirl = true`, docs/physics.md, "Swirl"): the wake's rotation from the lift's
//! circulation, added to the power as the kinetic energy of the wake's swirl. The
//! tangential induction vanishes with the lift, so CP is continuous through zero thrust
//! (with the torque's drag in `a'`, CP fell by 97 % within 0.001 deg of collective), and
//! the loss is never negative, so swirl never lowers the power at a given thrust (with
//! `a'` in the element's tangential velocity it lowered CP on 344 of 1,000 random
//! trimmed designs, by up to 1.3 %).

mod common;
use common::{evaluate, sweep};
use rand::{Rng, SeedableRng};
use rotorsweep::model::status;

#[test]
fn cp_is_continuous_through_zero_collective() {
    // The untwisted CCBlade-like rotor at collectives a few thousandths of a degree
    // apart: profile power dominates there and must not jump.
    let collectives: Vec<String> = (-10..=10).map(|k| format!("{:?}", k as f64 * 2e-4)).collect();
    for swirl in [false, true] {
        let s = sweep(&format!(
            "[rotor]\nradius_m = 0.656\nblades = 3\nsolidity = 0.0873\ntwist_deg = 0.0\ntip_speed_mps = 55.0\n\
             [operating]\ncollective_deg = [{}]\nswirl = {swirl}\n",
            collectives.join(", ")
        ));
        let rs = evaluate(&s);
        let cp0 = rs[10].cp;
        assert!(cp0 > 0.0);
        for (k, r) in rs.iter().enumerate() {
            assert_eq!(r.status & status::FAILED, 0, "{k}: {r:?}");
            assert!(
                (r.cp - cp0).abs() < 1e-4 * cp0,
                "swirl {swirl}, collective {}: CP {} vs {cp0}",
                collectives[k],
                r.cp
            );
        }
    }
}

#[test]
fn swirl_never_lowers_the_power_at_a_given_thrust() {
    // Random rotors (geometry, tip speed, climb and descent, tip and hub loss) trimmed
    // to random thrusts, with and without swirl: the same trimmed collective, and CP
    // with swirl at least CP without, by the swirl's share of the induced power.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let (mut compared, mut raised) = (0, 0);
    for _ in 0..40 {
        let r = &mut rng;
        let ct: Vec<String> = (0..5).map(|_| format!("{:?}", r.random_range(0.0005..0.016))).collect();
        let geometry = format!(
            "radius_m = {:?}\nblades = {}\nroot_cutout = {:?}\ntwist_deg = {:?}\ntaper = {:?}\nsolidity = {:?}\ntip_speed_mps = {:?}",
            r.random_range(0.3..9.0),
            r.random_range(2..=6u32),
            r.random_range(0.05..0.3),
            r.random_range(-30.0..5.0),
            r.random_range(0.4..1.0),
            r.random_range(0.03..0.2),
            r.random_range(60.0..240.0),
        );
        let climb = r.random_range(-6.0..6.0);
        let text = |swirl: bool| {
            format!(
                "[rotor]\n{geometry}\n[operating]\nthrust_coefficient = [{}]\nclimb_speed_mps = [0.0, {climb:?}]\nhub_loss = true\nswirl = {swirl}\n",
                ct.join(", ")
            )
        };
        let (plain, swirl) = (evaluate(&sweep(&text(false))), evaluate(&sweep(&text(true))));
        for (p, s) in plain.iter().zip(&swirl) {
            if (p.status | s.status) & status::FAILED != 0 {
                assert_eq!(p.status & status::FAILED, s.status & status::FAILED, "{p:?}\n{s:?}");
                continue;
            }
            assert_eq!((p.ct, p.collective_deg), (s.ct, s.collective_deg), "the same trim");
            assert!(s.cp >= p.cp, "swirl lowered CP: {} < {} at CT {}", s.cp, p.cp, p.ct);
            // The loss is induced power: the profile power stays (to the rounding of the
            // subtraction that gives it).
            assert!(s.cp_induced >= p.cp_induced);
            assert!((s.cp_profile - p.cp_profile).abs() <= 1e-12 * p.cp.abs(), "{p:?}\n{s:?}");
            compared += 1;
            raised += usize::from(s.cp > p.cp);
        }
    }
    assert!(compared > 300, "{compared} designs compared");
    assert!(raised * 10 > compared * 9, "swirl raised CP on {raised} of {compared}");
}
