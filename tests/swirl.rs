//! Swirl (`swirl = true`) from the lift's circulation (docs/physics.md, "Swirl"): the
//! tangential induction vanishes with the lift, so CP is continuous through zero thrust
//! (with the torque's drag in it, `a'` went to 1 there and CP fell by 97 % within
//! 0.001 deg of collective).

mod common;
use common::{evaluate, sweep};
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
