//! The Newton hover solver against the solver it replaced (`common/hover_oracle.rs`, the
//! bracketed Brent solves of 2b445c1, kept as an oracle), design by design, on the
//! shipped hover sweeps and on the seeded random designs of `tests/robustness.rs`.
//!
//! Rule: the same status, CT and CP within 1e-9 relative (of max(|x|, floor): CT floor
//! 1e-5, CP floor 1e-6, for fixed-collective designs near zero thrust) and the trimmed
//! collective within 1e-7 deg, on every design without a failure flag. Exceptions, each
//! checked, counted and bounded:
//! - `thrust_unreachable` on both: the rotor at its maximum thrust. CT must agree to
//!   1e-9; the collective of a maximum is fixed only to about `sqrt(eps CT / CT'')`,
//!   1e-7..1e-5 deg (golden-section comparisons of CT values equal to rounding), so it is
//!   held to 1e-4 deg. Where CT differs, CT(theta) has several local maxima and the two
//!   trims, entering the golden section from different iterates, found different ones:
//!   the new collective must be a maximum of the new loads (CT no higher 1e-4 rad to
//!   either side).
//! - Another trim root: CT(theta) is not monotone (or jumps where an annulus changes
//!   branch), and the two trims found different collectives both meeting the target;
//!   the oracle's own loads at the new collective must meet the target to 1e-9 as well.
//!   The same holds where the status differs because the new trim met a target that the
//!   oracle declared unreachable or did not converge on (it found a root past a local
//!   maximum). Where the oracle failed (unreachable or not converged) and the new trim
//!   reports the target unreachable, the new collective must be a maximum of CT (the
//!   warning flags may differ: another maximum).
//! - A station with several roots whose new start (the roots of the stations inboard,
//!   extrapolated) led to another root of a bracket that the monotonicity test took for
//!   single-rooted: both must be roots, and the station must have several.
//!
//! Everything else is a mismatch and fails the test.

mod common;
#[path = "common/hover_oracle.rs"]
mod hover_oracle;
#[path = "common/random.rs"]
mod random;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rotorsweep::cpu::annulus::{element, Station, PHI_EDGE};
use rotorsweep::cpu::hover::{evaluate_hover, Scratch};
use rotorsweep::cpu::rotor::{rotor_loads, stations, MAX_STATIONS};
use rotorsweep::model::design::Design;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::model::status::{FAILED, NOT_CONVERGED, THRUST_UNREACHABLE};
use rotorsweep::sweep::{parse::load, Sweep};
use std::path::Path;

fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

fn station_list(d: &Design) -> Vec<Station> {
    let zero = Station::default();
    let mut st = vec![zero; MAX_STATIONS];
    let n = stations(d, &mut st);
    st.truncate(n);
    st
}

/// Sign changes of the residual between zero induction and the far end of the search.
fn sign_changes(d: &Design, s: &Station, theta: f64) -> usize {
    let (phi_c, phi_z) = if d.small_angle {
        (d.lambda_c / s.r, theta - d.polar.alpha0)
    } else {
        (d.lambda_c.atan2(s.r), (theta - d.polar.alpha0).clamp(-PHI_EDGE, PHI_EDGE))
    };
    let f_c = element(d, s, theta, phi_c).0;
    let far = if f_c.signum() * (phi_z - phi_c) > 0.0 { phi_z } else { f_c.signum() * PHI_EDGE };
    let mut prev = f_c;
    let mut n = 0;
    for k in 1..=2048 {
        let f = element(d, s, theta, phi_c + (far - phi_c) * k as f64 / 2048.0).0;
        if (f > 0.0) != (prev > 0.0) {
            n += 1;
        }
        prev = f;
    }
    n
}

/// Whether every station whose root differs between the two solvers at collective
/// `theta_75` has several roots in its search interval, both roots being roots.
fn multi_root_differences(d: &Design, theta_75: f64) -> bool {
    let st = station_list(d);
    let mut scratch_warm = vec![rotorsweep::cpu::rotor::WarmStart::default(); st.len()];
    rotorsweep::cpu::rotor::rotor_loads_warm(d, &st, theta_75, &mut scratch_warm);
    let mut any = false;
    for (s, w) in st.iter().zip(&scratch_warm) {
        let theta = d.theta_at(theta_75, s.r);
        let old = hover_oracle::solve_annulus(d, s, theta).element;
        if (old.phi - w.root.phi).abs() > 1e-9 {
            any = true;
            let (f_new, el) = element(d, s, theta, w.root.phi);
            let scale = el.u2 * s.sigma / s.r;
            if sign_changes(d, s, theta) < 2 || f_new.abs() > 1e-8 * scale {
                return false;
            }
        }
    }
    any
}

/// The oracle's loads at the new collective meet the target.
fn oracle_trim_root(d: &Design, new: &DesignResult) -> bool {
    let Some(target) = d.ct_target else { return false };
    let ct = hover_oracle::rotor_loads(d, &station_list(d), new.collective_deg.to_radians()).ct;
    rel(ct, target, 0.0) <= 1e-9
}

/// The new collective is a maximum of the new loads.
fn local_maximum(d: &Design, new: &DesignResult) -> bool {
    let st = station_list(d);
    let theta = new.collective_deg.to_radians();
    let ct = |t: f64| rotor_loads(d, &st, t).ct;
    let at = ct(theta);
    ct(theta - 1e-4) <= at * (1.0 + 1e-12) && ct(theta + 1e-4) <= at * (1.0 + 1e-12)
}

#[derive(Default, Debug)]
struct Report {
    designs: usize,
    ct: f64,
    cp: f64,
    collective: f64,
    unreachable_collective: f64,
    other_maximum: usize,
    other_trim_root: usize,
    multi_root: usize,
    mismatches: Vec<String>,
}

impl Report {
    fn compare(&mut self, label: &str, d: &Design, new: &DesignResult, old: &DesignResult) {
        self.designs += 1;
        let show = || format!("{label}: new {new:?}\n    old {old:?}\n    {d:?}");
        let (ct, cp) = (rel(new.ct, old.ct, 1e-5), rel(new.cp, old.cp, 1e-6));
        let coll = (new.collective_deg - old.collective_deg).abs();
        if new.status != old.status {
            let old_failed = old.status & (THRUST_UNREACHABLE | NOT_CONVERGED) != 0;
            if old_failed && new.status & FAILED == 0 && oracle_trim_root(d, new) {
                // The new trim met a target that the oracle did not reach.
                self.other_trim_root += 1;
            } else if old_failed && new.status & THRUST_UNREACHABLE != 0 && local_maximum(d, new) {
                // Both at a maximum of CT (different ones: the warning flags differ), or
                // the oracle's trim did not converge where the new one found the maximum.
                self.other_maximum += 1;
            } else {
                self.mismatches.push(format!("status {} vs {}: {}", new.status, old.status, show()));
            }
            return;
        }
        if new.status & THRUST_UNREACHABLE != 0 {
            if ct <= 1e-9 {
                self.unreachable_collective = self.unreachable_collective.max(coll);
                if coll > 1e-4 {
                    self.mismatches.push(format!("collective of the maximum {coll:e} deg: {}", show()));
                }
            } else if local_maximum(d, new) {
                self.other_maximum += 1;
            } else {
                self.mismatches.push(format!("maximum thrust CT {ct:e}: {}", show()));
            }
            return;
        }
        if new.status & NOT_CONVERGED != 0 {
            return;
        }
        if ct <= 1e-9 && cp <= 1e-9 && coll <= 1e-7 {
            self.ct = self.ct.max(ct);
            self.cp = self.cp.max(cp);
            self.collective = self.collective.max(coll);
        } else if d.ct_target.is_some() && oracle_trim_root(d, new) {
            self.other_trim_root += 1;
        } else if multi_root_differences(d, new.collective_deg.to_radians()) {
            self.multi_root += 1;
        } else {
            self.mismatches.push(format!("CT {ct:e} CP {cp:e} collective {coll:e} deg: {}", show()));
        }
    }

    fn check(&self, what: &str, exceptions: usize) {
        eprintln!(
            "{what}: {} designs, worst CT {:.1e} CP {:.1e} collective {:.1e} deg; maximum-thrust collective {:.1e} deg; other maxima {}, other trim roots {}, multi-root stations {}",
            self.designs, self.ct, self.cp, self.collective, self.unreachable_collective, self.other_maximum, self.other_trim_root, self.multi_root
        );
        for m in self.mismatches.iter().take(10) {
            eprintln!("{m}");
        }
        assert!(self.mismatches.is_empty(), "{what}: {} mismatches", self.mismatches.len());
        let explained = self.other_maximum + self.other_trim_root + self.multi_root;
        assert!(explained <= exceptions, "{what}: {explained} explained differences, more than {exceptions}");
    }
}

fn compare_sweep(path: &str, step: u64, report: &mut Report) {
    let s: Sweep = load(Path::new(path)).unwrap_or_else(|e| panic!("{e}"));
    let mut scratch = Scratch::default();
    for i in (0..s.len()).step_by(step as usize) {
        let d = s.design(i);
        let new = evaluate_hover(&d, &mut scratch);
        let old = hover_oracle::evaluate_hover(&d);
        report.compare(&format!("{path} #{i}"), &d, &new, &old);
    }
}

#[test]
fn shipped_hover_sweeps_match_the_oracle() {
    let mut report = Report::default();
    for (path, step) in [
        ("sweeps/hover_fm_map.toml", 1),
        ("sweeps/hover_collective.toml", 1),
        ("sweeps/climb_descent.toml", 1),
        ("sweeps/naca0012_table.toml", 1),
        ("sweeps/ccblade_hover_regression.toml", 1),
        ("sweeps/bench_10m_trimmed.toml", 9973),
        ("sweeps/big_hover_map.toml", 120_011),
    ] {
        compare_sweep(path, step, &mut report);
    }
    report.check("shipped hover sweeps", report.designs / 200);
}

#[test]
fn random_designs_match_the_oracle() {
    let mut rng = ChaCha8Rng::seed_from_u64(20261212);
    let mut scratch = Scratch::default();
    let mut report = Report::default();
    for i in 0..4000 {
        let (d, _) = random::random_design(&mut rng);
        let new = evaluate_hover(&d, &mut scratch);
        let old = hover_oracle::evaluate_hover(&d);
        report.compare(&format!("random #{i}"), &d, &new, &old);
    }
    report.check("random designs", report.designs / 50);
}

/// The shipped FM map with no exception at all: every design within 1e-9.
#[test]
fn hover_fm_map_matches_the_oracle_exactly() {
    let mut report = Report::default();
    compare_sweep("sweeps/hover_fm_map.toml", 1, &mut report);
    report.check("sweeps/hover_fm_map.toml", 0);
}
