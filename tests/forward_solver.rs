//! The coupled forward-flight solver (`cpu::forward::trim`) against the solver it replaced,
//! kept as a test oracle (`tests/oracle/forward.rs`): the same trimmed states on the
//! shipped forward sweeps and on seeded random designs across the parameter space (mu
//! 0..0.5, every inflow model, propulsive trim and given disk angle, fixed collective,
//! climb, small-angle mode, a tabulated polar).
//!
//! Rule: the same status bits; where both converged, CP within `CP_REL` relative and every
//! control, flapping angle and the disk angle within `ANGLE_DEG`. Both solvers meet the same
//! tolerances (trim residuals 1e-8, inflow balances converged), so their states differ by
//! those tolerances only. One exception, counted and printed: a design the old solver left
//! `not_converged` and the new one trims, with otherwise the same flags, where the new
//! state is a trim of the old solver's own equations (its inflow solve at that state
//! converges and every old residual is below 1e-8) — at most `MAX_RESCUED` of the designs.

mod common;
#[path = "oracle/forward.rs"]
mod oracle;

use rayon::prelude::*;
use rotorsweep::cpu::forward::disk::{self, FlightCase};
use rotorsweep::cpu::forward::trim;
use rotorsweep::cpu::forward::{evaluate_forward, ForwardScratch};
use rotorsweep::model::design::Design;
use rotorsweep::model::mode::Mode;
use rotorsweep::model::status::{self, status_text, FAILED};
use rotorsweep::sweep::Sweep;
use std::path::Path;

const CP_REL: f64 = 1e-6;
const ANGLE_DEG: f64 = 1e-4;
/// Largest share of designs the new solver may trim where the old one did not converge.
const MAX_RESCUED: f64 = 0.01;

/// One design compared: its label, the worst differences, and the elements each solver
/// evaluated.
struct Compared {
    label: String,
    mismatch: Option<String>,
    rescued: Option<String>,
    compared: bool,
    cp_rel: f64,
    angle_deg: f64,
    elements_old: u64,
    elements_new: u64,
}

fn compare(label: String, sweep: &Sweep, i: u64) -> Compared {
    let Mode::Forward(settings) = sweep.mode else { panic!("a forward sweep") };
    let p = sweep.design_params(i);
    let d = sweep.design_of(&p);
    let case = FlightCase::new(&p, settings);
    let new = evaluate_forward(&d, case, settings, &mut ForwardScratch::default());
    let old = oracle::evaluate(&d, &case, settings.azimuth_stations);
    let f = new.forward.expect("forward outputs");
    let s = &old.state;
    let angles = [
        (new.collective_deg, s.theta_75),
        (f.theta_1c_deg, s.theta_1c),
        (f.theta_1s_deg, s.theta_1s),
        (f.beta0_deg, s.beta0),
        (f.beta1c_deg, s.beta1c),
        (f.beta1s_deg, s.beta1s),
        (f.disk_angle_deg, s.alpha),
    ];
    let angle_deg = angles.iter().fold(0.0f64, |m, (a, b)| m.max((a - b.to_degrees()).abs()));
    let cp_rel = (new.cp - old.loads.cq).abs() / old.loads.cq.abs();
    let elements_new = new_elements(&d, case, settings.azimuth_stations);
    let text = format!(
        "{label}: status {} (old {}), CP {:.9e} (old {:.9e}), worst angle difference {angle_deg:.2e} deg",
        status_text(new.status),
        status_text(old.status),
        new.cp,
        old.loads.cq
    );
    let mut out = Compared {
        label,
        mismatch: None,
        rescued: None,
        compared: false,
        cp_rel: 0.0,
        angle_deg: 0.0,
        elements_old: old.elements,
        elements_new,
    };
    let rescued = old.status == new.status | status::NOT_CONVERGED && new.status & FAILED == 0;
    if rescued {
        let (residual, inflow_converged) =
            oracle::residual_at(&d, &case, settings.azimuth_stations, &trimmed_state(&new));
        let text = format!(
            "{text}; old residual at the new state {residual:.2e}, its inflow converged: {inflow_converged}"
        );
        if residual <= 1e-8 && inflow_converged {
            out.rescued = Some(text);
        } else {
            out.mismatch = Some(text);
        }
    } else if new.status != old.status {
        out.mismatch = Some(text);
    } else if new.status & FAILED == 0 {
        out.compared = true;
        out.cp_rel = cp_rel;
        out.angle_deg = angle_deg;
        if !(cp_rel <= CP_REL && angle_deg <= ANGLE_DEG) {
            out.mismatch = Some(text);
        }
    }
    out
}

/// The state a result reports (angles back to radians).
fn trimmed_state(r: &rotorsweep::model::schema::DesignResult) -> disk::State {
    let f = r.forward.expect("forward outputs");
    disk::State {
        theta_75: r.collective_deg.to_radians(),
        theta_1c: f.theta_1c_deg.to_radians(),
        theta_1s: f.theta_1s_deg.to_radians(),
        beta0: f.beta0_deg.to_radians(),
        beta1c: f.beta1c_deg.to_radians(),
        beta1s: f.beta1s_deg.to_radians(),
        alpha: f.disk_angle_deg.to_radians(),
    }
}

/// Elements the coupled solver evaluates for design `d`: its passes over the disk.
fn new_elements(d: &Design, case: FlightCase, azimuth: u32) -> u64 {
    let zero = rotorsweep::cpu::annulus::Station::default();
    let mut st = vec![zero; d.radial_stations as usize];
    let n = rotorsweep::cpu::rotor::stations(d, &mut st);
    let (mut rings, mut trig) = (Vec::new(), Vec::new());
    disk::fill_rings(d, &st[..n], azimuth as usize, &mut rings);
    disk::fill_trig(azimuth as usize, &mut trig);
    let disk = disk::Disk { d, rings: &rings, case, trig: &trig };
    let t = trim::trim(&disk, d.ct_target, &mut trim::Workspace::default());
    u64::from(t.passes) * (n * trig.len()) as u64
}

/// Compares every design and prints the tallies; fails on any mismatch.
fn check(what: &str, results: Vec<Compared>) {
    let compared = results.iter().filter(|c| c.compared).count();
    let worst_cp = results.iter().max_by(|a, b| a.cp_rel.total_cmp(&b.cp_rel)).expect("designs");
    let worst_angle = results.iter().max_by(|a, b| a.angle_deg.total_cmp(&b.angle_deg)).expect("designs");
    let n = results.len() as f64;
    let old: u64 = results.iter().map(|c| c.elements_old).sum();
    let new: u64 = results.iter().map(|c| c.elements_new).sum();
    eprintln!(
        "{what}: {} designs, {compared} compared (both converged, same status); worst CP {:.2e} rel ({}), worst angle {:.2e} deg ({}); elements per design: old {:.0}, new {:.0} ({:.0}x fewer)",
        results.len(),
        worst_cp.cp_rel,
        worst_cp.label,
        worst_angle.angle_deg,
        worst_angle.label,
        old as f64 / n,
        new as f64 / n,
        old as f64 / new.max(1) as f64
    );
    let rescued: Vec<&String> = results.iter().filter_map(|c| c.rescued.as_ref()).collect();
    for r in &rescued {
        eprintln!("  trimmed where the old solver did not converge: {r}");
    }
    assert!(rescued.len() as f64 <= MAX_RESCUED * n, "{what}: {} designs rescued", rescued.len());
    let mismatches: Vec<&String> = results.iter().filter_map(|c| c.mismatch.as_ref()).collect();
    for m in &mismatches {
        eprintln!("  MISMATCH {m}");
    }
    assert!(mismatches.is_empty(), "{what}: {} designs differ from the old solver", mismatches.len());
    assert!(compared as f64 >= 0.8 * n, "{what}: only {compared} designs converged on both");
}

#[test]
fn shipped_forward_sweeps_trim_to_the_old_solvers_states() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    for name in ["forward_power_curve.toml", "forward_design_map.toml"] {
        let sweep = rotorsweep::sweep::parse::load(&dir.join(name)).expect("shipped sweep parses");
        let results: Vec<Compared> = (0..sweep.len())
            .into_par_iter()
            .map(|i| compare(format!("{name} design {i}"), &sweep, i))
            .collect();
        check(name, results);
    }
}

#[test]
fn random_forward_designs_trim_to_the_old_solvers_states() {
    let table = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/polars/naca0012v2.txt");
    let results: Vec<Compared> = (0..400u64)
        .into_par_iter()
        .map(|seed| {
            let sweep = common::random_forward_sweep(
                seed,
                (seed % 4 == 3).then_some(table.as_path()),
                6..=24,
                8..=24,
            );
            compare(format!("seed {seed}"), &sweep, 0)
        })
        .collect();
    check("random forward designs", results);
}
