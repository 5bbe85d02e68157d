//! The curvature bound that a Newton correction is held to where zero induction was not
//! evaluated (`cpu::annulus::blind_curvature`): at every attached root of seeded random
//! hovering designs over the whole parameter space, `|R'' / (2 R')|` (central differences
//! of the exact slope) stays below half of it.

#[path = "common/random.rs"]
mod random;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rotorsweep::cpu::annulus::{blind_curvature, Angle, Station};
use rotorsweep::cpu::element::{evaluate, Evaluation};
use rotorsweep::cpu::rotor::{rotor_loads_each, stations, MAX_STATIONS};

#[test]
fn attached_hover_roots_curve_within_the_blind_bound() {
    let mut rng = ChaCha8Rng::seed_from_u64(20261215);
    let mut st = vec![Station::default(); MAX_STATIONS];
    let (mut worst, mut roots) = (0.0f64, 0);
    for _ in 0..6000 {
        let (mut d, _) = random::random_design(&mut rng);
        d.lambda_c = 0.0;
        let theta_75 = d.collective.unwrap_or(0.14);
        let n = stations(&d, &mut st);
        rotor_loads_each(&d, &st[..n], theta_75, |s, theta, sol| {
            let at = |phi: f64| {
                let mut ev = Evaluation::default();
                evaluate::<true>(&d, s, theta, Angle::new(&d, phi), &mut ev);
                ev
            };
            let (h, phi) = (1e-6, sol.angle.phi);
            let (lo, mid, hi) = (at(phi - h), at(phi), at(phi + h));
            if sol.converged
                && !(lo.el.stalled || mid.el.stalled || hi.el.stalled)
                && mid.slopes.kinks.smooth() > 4.0 * h
            {
                let k = ((hi.slopes.residual_phi - lo.slopes.residual_phi)
                    / (2.0 * h)
                    / (2.0 * mid.slopes.residual_phi))
                    .abs();
                worst = worst.max(k / blind_curvature(&d, s));
                roots += 1;
            }
        });
    }
    println!("{roots} attached roots: |R''/(2 R')| at most {worst:.3} of its bound");
    assert!(roots > 10_000, "only {roots} attached roots");
    assert!(worst < 0.5, "|R''/(2 R')| reaches {worst} of its bound");
}
