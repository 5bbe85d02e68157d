//! The spanwise loads of one forward-flight design on the CPU reference path: the design
//! trimmed as [`super::evaluate_forward`] trims it, then every blade element of the disk
//! at the trimmed state in the converged inflow field (the elements of the trim's last
//! pass, [`Disk::element`]). Each station's row holds the means over its azimuths (the
//! trapezoid rule of the disk integrals: `sum dct_dr dr` is the pass's CT), and the
//! elements themselves go into the [`DiskMap`]. No WGSL twin: the post-reduction stage
//! runs on the CPU.

use super::disk::{fill_rings, fill_trig, Disk, DiskLoads, FlightCase, Ring, State};
use super::inflow::annulus_loss;
use super::trim::{trim, Workspace};
use crate::cpu::annulus::Station;
use crate::cpu::polar::{section, wrap_angle};
use crate::cpu::rotor::stations;
use crate::cpu::stations::chord_m;
use crate::model::design::Design;
use crate::model::options::{ForwardInflow, ForwardSettings};
use crate::model::reynolds::section_reynolds;
use crate::model::stations::{DiskMap, StationRow};

/// Appends the stations of forward-flight design `d` (grid index `design_index`, flight
/// condition `case`) to `out`, root to tip, as azimuth means; returns the trimmed loads
/// and the disk's elements.
pub fn forward_stations(
    d: &Design,
    case: FlightCase,
    settings: ForwardSettings,
    design_index: u64,
    out: &mut Vec<StationRow>,
) -> (DiskLoads, DiskMap) {
    let zero = Station::default();
    let mut all = vec![zero; d.radial_stations as usize];
    let n = stations(d, &mut all);
    let n_psi = settings.azimuth_stations as usize;
    let (mut rings, mut trig) = (Vec::new(), Vec::new());
    fill_rings(d, &all[..n], n_psi, &mut rings);
    fill_trig(n_psi, &mut trig);
    let disk = Disk { d, rings: &rings, case, trig: &trig };
    let mut ws = Workspace::default();
    let t = trim(&disk, d.ct_target, &mut ws);
    let field = ws.inflow();
    let lambda_0 = disk.lambda_0(&t.state);
    let mut map = DiskMap {
        design_index,
        mu: case.mu,
        root_cutout: d.root_cutout,
        r: rings.iter().map(|g| g.st.r).collect(),
        azimuths: n_psi,
        alpha_deg: vec![0.0; n_psi * n],
        cl: vec![0.0; n_psi * n],
        ut: vec![0.0; n_psi * n],
        chordwise: vec![false; n_psi * n],
    };
    for (j, ring) in rings.iter().enumerate() {
        let r = ring.st.r;
        let li = field.li[j];
        let mut sum = [0.0; 10];
        for (k, &(sp, cp)) in trig.iter().enumerate() {
            // The inflow of `Disk::pass`, element by element.
            let shape = 1.0 + field.kx * r * cp + field.ky * r * sp;
            let lambda = lambda_0 + li * shape;
            let e = element_flow(&disk, ring, (sp, cp), &t.state, lambda);
            let at = k * n + j;
            map.alpha_deg[at] = wrap_angle(e.alpha).to_degrees();
            (map.cl[at], map.ut[at], map.chordwise[at]) = (e.cl, e.ut, e.chordwise);
            let values = [e.theta, e.phi, e.alpha, e.cl, e.cd, lambda, e.mach, e.re, e.fz, e.fq];
            for (s, v) in sum.iter_mut().zip(values) {
                *s += v;
            }
        }
        let [theta, phi, alpha, cl, cd, lambda, mach, re, fz, fq] = sum.map(|s| s / n_psi as f64);
        let loss_factor = match settings.inflow {
            ForwardInflow::Bemt => {
                annulus_loss(r, ring.st.tip_k, ring.st.hub_k, lambda_0 + li, d.small_angle)
            }
            _ => 1.0,
        };
        out.push(StationRow {
            design_index,
            r,
            dr: ring.st.dr,
            r_m: r * d.radius_m,
            chord_m: chord_m(d, ring.st.sigma),
            twist_deg: theta.to_degrees(),
            phi_deg: phi.to_degrees(),
            alpha_deg: alpha.to_degrees(),
            cl,
            cd,
            loss_factor,
            inflow_ratio: lambda,
            swirl_ratio: 0.0,
            dct_dr: fz,
            dcp_dr: r * fq,
            mach,
            re,
        });
    }
    (t.loads, map)
}

/// One element's flow and forces, for the rows and the map.
struct ElementFlow {
    theta: f64,
    phi: f64,
    alpha: f64,
    cl: f64,
    cd: f64,
    mach: f64,
    re: f64,
    fz: f64,
    fq: f64,
    ut: f64,
    chordwise: bool,
}

/// The element of `ring` at azimuth `(sin, cos)`, state `s`, inflow ratio `lambda`, with
/// the inflow angle and the section coefficients it used.
fn element_flow(disk: &Disk, ring: &Ring, trig: (f64, f64), s: &State, lambda: f64) -> ElementFlow {
    let d = disk.d;
    let el = disk.element(ring, trig, s, lambda);
    let (theta, ut, up) = disk.kinematics(ring, trig, s, lambda);
    let u = el.u2.sqrt();
    // The element's own phi (small-angle: UP / UT, the floor as there).
    let phi = if d.small_angle {
        up / if ut.abs() < 1e-12 { 1e-12f64.copysign(ut) } else { ut }
    } else if u > 0.0 {
        up.atan2(ut)
    } else {
        0.0
    };
    let sec = section(d, ring.st.foil, el.alpha, d.tip_mach() * u, d.re_per_sigma() * ring.st.sigma * u);
    let chord = chord_m(d, ring.st.sigma);
    ElementFlow {
        theta,
        phi,
        alpha: el.alpha,
        cl: sec.cl,
        cd: sec.cd,
        mach: d.tip_mach() * u,
        re: section_reynolds(d, u, chord),
        fz: el.fz,
        fq: el.fq,
        ut,
        chordwise: el.chordwise,
    }
}
