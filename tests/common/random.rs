//! Seeded random axial-flight designs over the whole parameter space, shared by the
//! robustness and oracle tests.
#![allow(dead_code)]

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rotorsweep::model::design::Design;
use rotorsweep::model::options::{AtmosphereSource, Control, Options, TwistKind};
use rotorsweep::model::params::{Param, N_PARAMS};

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
