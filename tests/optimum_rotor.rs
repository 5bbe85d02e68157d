//! The optimum hover rotor (Leishman, section 3.3), at fixed CT with no tip loss and a
//! constant profile drag.
//!
//! **Twist** (`ideal_twist_beats_every_linear_twist`): ideal twist (theta = theta_tip / r)
//! on a rectangular blade gives uniform inflow, the least induced power (kappa = 1), and
//! so a higher figure of merit than any linear twist, whose inflow is not uniform; the
//! best linear twists are the ones closest to the ideal distribution, and approach it from
//! below.
//!
//! **Twist and taper** (the other two tests), in the textbook small-angle mode (no cut-out)
//! at CT = 0.006, thrust-weighted solidity sigma_e = 0.07 held fixed, a = 5.73, cd0 = 0.01
//! (cd1 = cd2 = 0), over the families the engine can express: linear twist or ideal twist,
//! times linear taper t = c(1)/c(0), sigma(r) = sigma_e (1 - k r) / (1 - 0.75 k), k = 1 - t,
//! accepted for t in (0, 10]. The theory, written out in [`theory`] independently of the
//! engine's solver:
//!
//! - Each annulus: (sigma a / 8)(theta r - lambda) = lambda^2, so
//!   lambda(r) = (sigma a / 16)(sqrt(1 + 32 theta r / (sigma a)) - 1); CT = int 4 lambda^2 r dr,
//!   CP_i = int 4 lambda^3 r dr, kappa = CP_i / (CT^1.5 / sqrt 2) >= 1 (Hoelder under the
//!   weight 2r dr), with equality only for uniform inflow.
//! - Profile power CP0 = (cd0/2) int sigma r^3 dr = (sigma_e cd0 / 8) 4 (1 + 4t) / (5 (1 + 3t)):
//!   the same for every twist, and rising with taper (its t-derivative goes as
//!   1/(1 + 3t)^2): from 0.8 sigma_e cd0 / 8 at t -> 0 through sigma_e cd0 / 8 at t = 1.
//!   Taper trades induced power for profile power.
//! - Uniform inflow needs sigma(r)(theta r - lambda) = 8 lambda^2 / a on every annulus, i.e.
//!   theta(r) = (lambda + 8 lambda^2 / (a sigma(r))) / r: ideal twist for the rectangular
//!   blade only. The textbook optimum rotor pairs ideal twist with the hyperbolic chord
//!   sigma = (2/3) sigma_e / r (CP0 = sigma_e cd0 / 9, FM 0.8086 here), which is no linear
//!   taper; and no linear twist gives uniform inflow on any linear taper (at r -> 0 the left
//!   side is -lambda sigma(0) < 0). So kappa > 1 everywhere in these families except at
//!   ideal twist on t = 1, and at a fixed taper the best twist is the least-kappa one.
//! - With constant cd0 the optimum rotor's taper is not even defined: it comes from running
//!   every section at the angle of best cl^1.5 / cd, which with linear lift and constant
//!   drag grows without bound; at fixed sigma_e, a twist matched to any planform gives
//!   kappa = 1 while moving chord inboard lowers CP0 without bound (a near-triangular
//!   linear blade already beats the hyperbolic one's CP0: sigma_e cd0 / 10 at t -> 0).
//!
//! So "ideal twist with the optimum taper at the FM maximum, beating every linear twist"
//! cannot hold literally for linear tapers. What the theory does predict for them, and
//! what the tests check of the engine's maps (values point by point against the closed
//! forms at the engine's stations; the location of the maximum against the closed forms'
//! continuous optimum, to what the grid and the quadrature allow):
//!
//! - `ideal_twist_on_linear_tapers`: kappa = 1 at t = 1 only, kappa - 1 = beta^2 (1 - t)^2 / 12
//!   near it (second-order expansion); FM peaks at an interior taper, t = 0.447 (FM 0.79327).
//! - `twist_taper_map_peaks_where_the_closed_forms_put_it` (linear twist -12..0 deg in
//!   0.25 deg, taper 0.01..0.30 in 0.01): the maximum is interior, at t = 0.110, linear
//!   twist -5.64 deg (FM 0.79483, kappa 1.0275), well away from the open end of the taper
//!   range at 0 (the range above t = 0.30 only falls further: CP0 rises and the best kappa
//!   barely drops); along the taper axis the best twist is the least-kappa one, washout
//!   growing with taper, and the best FM rises to the maximum and falls after it. That
//!   linear design beats ideal twist at every linear taper, the rectangular ideal rotor
//!   (0.78973) included: ideal twist is the best twist of the rectangular blade only.
//!
//! Where the maximum lies depends on the share of profile power: a larger cd0 sigma_e / CT^1.5
//! moves it toward the open end t -> 0 (with cd0 = 0.03 it is near t = 0.02).

mod common;
use common::{evaluate, sweep};

/// A rectangular blade: [`tapered_rotor`] with taper 1.
fn rotor(twist: &str, small_angle: bool) -> String {
    tapered_rotor(twist, "taper = 1.0", small_angle)
}

/// A blade of thrust-weighted solidity 0.07 trimmed to CT 0.006, no tip loss, constant
/// cd0 0.01, `twist` being either `twist_kind = "ideal"` or a linear twist (value or
/// axis), `taper` a `taper` line (value or axis). No cut-out in the small-angle mode (the
/// closed form's disk); with full angles a cut-out of 0.15, and a linear lift curve up to
/// cl 3 (the theory's polar: the ideal blade's angle of attack grows as 1/r toward the
/// root, past any real stall angle). 200 stations.
fn tapered_rotor(twist: &str, taper: &str, small_angle: bool) -> String {
    let root_cutout = if small_angle { 0.0 } else { 0.15 };
    format!(
        r#"
[rotor]
radius_m = 6.0
blades = 4
solidity = 0.07
tip_speed_mps = 210.0
{taper}
root_cutout = {root_cutout}
{twist}
[airfoil]
cd0 = 0.01
cd1 = 0.0
cd2 = 0.0
cl_max = 3.0
cl_min = -3.0
compressibility = false
[operating]
thrust_coefficient = 0.006
tip_loss = "none"
[numerics]
small_angle = {small_angle}
radial_stations = 200
"#
    )
}

#[test]
fn ideal_twist_beats_every_linear_twist() {
    for small_angle in [true, false] {
        let ideal = evaluate(&sweep(&rotor("twist_kind = \"ideal\"", small_angle)))[0];
        assert_eq!(ideal.status, 0);
        let fm_ideal = ideal.figure_of_merit.unwrap();
        let kappa_ideal = ideal.kappa.unwrap();
        let linear = evaluate(&sweep(&rotor(
            "twist_kind = \"linear\"\ntwist_deg = { from = -40.0, to = 10.0, steps = 101 }",
            small_angle,
        )));
        let (best, fm_best) = linear
            .iter()
            .enumerate()
            .filter(|(_, r)| r.status == 0)
            .map(|(i, r)| (i, r.figure_of_merit.unwrap()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let twist_best = -40.0 + 0.5 * best as f64;
        eprintln!(
            "small_angle {small_angle}: ideal FM {fm_ideal:.5} (kappa {kappa_ideal:.5}); best linear twist {twist_best} deg, FM {fm_best:.5}"
        );
        // Uniform inflow: kappa = 1 in the small-angle closed form; with full angles and
        // the cut-out, kappa is 1 / sqrt(1 - 0.15^2) = 1.011 from the smaller annulus area.
        let kappa_expected = if small_angle { 1.0 } else { 1.0 / (1.0f64 - 0.15 * 0.15).sqrt() };
        assert!((kappa_ideal - kappa_expected).abs() < 2e-3, "{kappa_ideal} vs {kappa_expected}");
        for (i, r) in linear.iter().enumerate() {
            if r.status == 0 {
                let fm = r.figure_of_merit.unwrap();
                assert!(
                    fm < fm_ideal,
                    "linear twist {} deg: FM {fm} >= ideal {fm_ideal}",
                    -40.0 + 0.5 * i as f64
                );
                assert!(r.kappa.unwrap() > kappa_ideal, "twist {} deg", -40.0 + 0.5 * i as f64);
            }
        }
        // The best linear twist is a strong negative twist, close to the ideal one
        // (ideal: pitch 1/r; a linear fit over the blade is some -15 to -30 deg), and its
        // FM is within 1 % of the ideal rotor's.
        assert!((-32.0..=-12.0).contains(&twist_best), "{twist_best}");
        assert!(fm_best > 0.98 * fm_ideal, "{fm_best} vs {fm_ideal}");
        // Profile power is the same for every twist (constant cd0, rectangular blade).
        for r in linear.iter().filter(|r| r.status == 0) {
            assert!((r.cp_profile - ideal.cp_profile).abs() < 0.02 * ideal.cp_profile);
        }
    }
}

/// The closed forms of the textbook small-angle BEMT (docs/physics.md, "Textbook mode"),
/// written out here, independent of the engine's annulus solver, for the blade of
/// [`tapered_rotor`] in small-angle mode: no tip loss, no cut-out, linear lift with slope
/// `a`, constant `cd0`, thrust-weighted solidity `sigma_e`, trimmed to `CT`.
mod theory {
    /// Lift-curve slope (the engine's default).
    pub const A: f64 = 5.73;
    /// Thrust-weighted solidity of [`super::tapered_rotor`].
    pub const SIGMA_E: f64 = 0.07;
    /// Constant profile drag of [`super::tapered_rotor`].
    pub const CD0: f64 = 0.01;
    /// Thrust target of [`super::tapered_rotor`].
    pub const CT: f64 = 0.006;

    /// Ideal induced power `CT^1.5 / sqrt 2` (kappa = 1).
    pub fn cp_ideal() -> f64 {
        CT.powf(1.5) / 2f64.sqrt()
    }

    /// Local solidity of the linear taper at fixed `sigma_e`.
    pub fn sigma(taper: f64, r: f64) -> f64 {
        let k = 1.0 - taper;
        SIGMA_E * (1.0 - k * r) / (1.0 - 0.75 * k)
    }

    /// Profile power `(cd0/2) integral_0^1 sigma r^3 dr` in closed form:
    /// `(sigma_e cd0 / 8) * 4 (1 + 4 taper) / (5 (1 + 3 taper))`.
    pub fn cp_profile(taper: f64) -> f64 {
        SIGMA_E * CD0 / 8.0 * 4.0 * (1.0 + 4.0 * taper) / (5.0 * (1.0 + 3.0 * taper))
    }

    /// Annulus inflow of the small-angle BEMT at local solidity `sigma` and `theta r`:
    /// `(sigma a / 8)(theta r - lambda) = lambda |lambda|`, i.e.
    /// `lambda = (sigma a / 16)(sqrt(1 + 32 theta r / (sigma a)) - 1)` for positive loading
    /// (and its mirror image for negative loading, where momentum gives upflow).
    pub fn lambda(sigma: f64, theta_r: f64) -> f64 {
        let c = sigma * A / 16.0;
        (c * ((1.0 + 2.0 * theta_r.abs() / c).sqrt() - 1.0)).copysign(theta_r)
    }

    /// Blade pitch law: linear twist [rad per radius] or ideal twist.
    #[derive(Clone, Copy, Debug)]
    pub enum Pitch {
        /// `theta = theta_75 + twist (r - 0.75)`.
        Linear(f64),
        /// `theta = 0.75 theta_75 / r`.
        Ideal,
    }

    /// `theta(r) r` at collective `theta_75`.
    fn theta_r(p: Pitch, theta_75: f64, r: f64) -> f64 {
        match p {
            Pitch::Linear(tw) => (theta_75 + tw * (r - 0.75)) * r,
            Pitch::Ideal => 0.75 * theta_75,
        }
    }

    /// `(CT, CP_induced)` at collective `theta_75`, midpoint rule over `n` equal annuli:
    /// `dCT = 4 lambda |lambda| r dr`, `dCP_i = lambda dCT`.
    pub fn loads(taper: f64, p: Pitch, theta_75: f64, n: usize) -> (f64, f64) {
        let dr = 1.0 / n as f64;
        let (mut ct, mut cpi) = (0.0, 0.0);
        for i in 0..n {
            let r = (i as f64 + 0.5) * dr;
            let l = lambda(sigma(taper, r), theta_r(p, theta_75, r));
            let dct = 4.0 * l * l.abs() * r * dr;
            ct += dct;
            cpi += l * dct;
        }
        (ct, cpi)
    }

    /// Figure of merit and kappa trimmed to `CT` (bisection on `theta_75`; CT rises
    /// monotonically with it since every annulus' lambda does), profile power closed form.
    pub fn fm_kappa(taper: f64, p: Pitch, n: usize) -> (f64, f64) {
        let (mut lo, mut hi) = (-0.5, 1.5);
        for _ in 0..55 {
            let mid = 0.5 * (lo + hi);
            if loads(taper, p, mid, n).0 < CT {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (ct, cpi) = loads(taper, p, 0.5 * (lo + hi), n);
        let ideal = ct.powf(1.5) / 2f64.sqrt();
        (ideal / (cpi + cp_profile(taper)), cpi / ideal)
    }

    /// Maximum of a unimodal `f` on `[lo, hi]` by golden-section search to width `tol`:
    /// `(x, f(x))`.
    pub fn golden_max(mut lo: f64, mut hi: f64, tol: f64, f: impl Fn(f64) -> f64) -> (f64, f64) {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut fc, mut fd) = (f(c), f(d));
        while hi - lo > tol {
            if fc > fd {
                (hi, d, fd) = (d, c, fc);
                c = hi - g * (hi - lo);
                fc = f(c);
            } else {
                (lo, c, fc) = (c, d, fd);
                d = lo + g * (hi - lo);
                fd = f(d);
            }
        }
        let x = 0.5 * (lo + hi);
        (x, f(x))
    }
}

/// Taper axis of the map: 0.01 (next to the accepted range's open end at 0) to 0.30
/// (whose best twist, -10.4 deg, is still inside the twist axis).
const TAPER_MAP: &str = "taper = { from = 0.01, to = 0.30, steps = 30 }";
/// Taper step of [`TAPER_MAP`].
const D_TAPER: f64 = 0.01;
/// Linear twist axis of the map [deg].
const TWIST_MAP: &str = "twist_kind = \"linear\"\ntwist_deg = { from = -12.0, to = 0.0, steps = 49 }";
/// Twist step of [`TWIST_MAP`] [deg].
const D_TWIST: f64 = 0.25;
/// Stations of [`tapered_rotor`], and of the closed forms compared point by point.
const STATIONS: usize = 200;
/// Stations of the closed forms standing for the continuous theory (the midpoint rule's
/// FM at the optimum moves by 2e-8 from 2000 to 8000 stations).
const FINE: usize = 2000;

/// One point of an engine map next to the closed forms at the same stations.
#[derive(Clone, Copy, Debug)]
struct Point {
    taper: f64,
    twist_deg: f64,
    fm: f64,
    kappa: f64,
}

/// Evaluates `s` on the engine, checks every design against the closed forms of
/// [`theory`] at the same stations, and returns the engine's points.
///
/// Tolerances: kappa is `integral lambda dCT / CT^1.5 * sqrt 2` at the engine's own
/// stations, so the two agree to the trim (1e-9 in CT) and root tolerances: 1e-9. The
/// profile power is compared with its exact integral, from which the engine's midpoint
/// rule departs by `(h^2/24) [f'(1) - f'(0)] / integral f` for `f = (1 - k r) r^3`,
/// at most `20 h^2 / 24 = 2.1e-5` relatively (k = 1) with h = 1/200: 2.5e-5. The FM then
/// differs by at most `FM^2 dCP0 / CP_ideal = 0.8^2 * 2.1e-5 * 8.8e-5 / 3.3e-4 = 3.6e-6`:
/// 5e-6.
fn check_against_theory(s: &rotorsweep::sweep::Sweep) -> Vec<Point> {
    let map = evaluate(s);
    map.iter()
        .enumerate()
        .map(|(i, r)| {
            let d = s.design(i as u64);
            let pitch = if d.ideal_twist { theory::Pitch::Ideal } else { theory::Pitch::Linear(d.twist) };
            let (fm, kappa) = theory::fm_kappa(d.taper, pitch, STATIONS);
            let here = format!("taper {} twist {} deg", d.taper, d.twist.to_degrees());
            assert_eq!(r.status, 0, "{here}");
            let (fm_code, kappa_code) = (r.figure_of_merit.unwrap(), r.kappa.unwrap());
            assert!((kappa_code - kappa).abs() < 1e-9, "{here}: kappa {kappa_code} vs {kappa}");
            assert!((fm_code - fm).abs() < 5e-6, "{here}: FM {fm_code} vs {fm}");
            let cp0 = theory::cp_profile(d.taper);
            assert!((r.cp_profile - cp0).abs() < 2.5e-5 * cp0, "{here}: CP0 {} vs {cp0}", r.cp_profile);
            // Momentum theory's bound (Hoelder: mean lambda^3 >= (mean lambda^2)^1.5):
            // kappa >= 1, so FM <= CP_ideal / (CP_ideal + CP0) (the midpoint weights 2 r dr
            // sum to 1, so this holds at the engine's stations too; 3e-5 for its CP0 being
            // up to 2.1e-5 below the exact one).
            assert!(kappa_code > 1.0 - 1e-9, "{here}: kappa {kappa_code}");
            let bound = theory::cp_ideal() / (theory::cp_ideal() + cp0);
            assert!(fm_code < bound * (1.0 + 3e-5), "{here}: FM {fm_code} above {bound}");
            Point { taper: d.taper, twist_deg: d.twist.to_degrees(), fm: fm_code, kappa: kappa_code }
        })
        .collect()
}

#[test]
fn twist_taper_map_peaks_where_the_closed_forms_put_it() {
    use theory::Pitch;
    let s = sweep(&tapered_rotor(TWIST_MAP, TAPER_MAP, true));
    let map = check_against_theory(&s);
    let best = *map.iter().max_by(|a, b| a.fm.total_cmp(&b.fm)).unwrap();

    // The continuous optimum of the closed forms: at each taper the best linear twist
    // (golden section to `tol` deg), then the best taper (to 1e-4).
    let best_twist = |t: f64, tol: f64| {
        theory::golden_max(-12.0, 0.0, tol, |tw| theory::fm_kappa(t, Pitch::Linear(tw.to_radians()), FINE).0)
    };
    let (t_opt, fm_opt) = theory::golden_max(0.01, 0.30, 1e-4, |t| best_twist(t, 1e-3).1);
    let tw_opt = best_twist(t_opt, 1e-3).0;
    eprintln!(
        "linear twist x taper map: closed forms' optimum taper {t_opt:.4}, twist {tw_opt:.3} deg, FM {fm_opt:.6}; \
         engine's map maximum taper {:.2}, twist {:.2} deg, FM {:.6}",
        best.taper, best.twist_deg, best.fm
    );
    // The maximum is interior: away from the open end of the accepted taper range (0),
    // and from both ends of the map.
    assert!(t_opt > 0.05 && t_opt < 0.25 && tw_opt > -11.0 && tw_opt < -1.0, "{t_opt} {tw_opt}");
    // How far the engine's grid maximum may lie from it. Near the optimum FM is the
    // quadratic -q(dt, dw)/2 with q = -(dt^2 f_tt + 2 dt dw f_tw + dw^2 f_ww) (central
    // differences of the closed forms, one grid step wide); the map is a ridge running
    // diagonally (more taper, more washout), flat along it. The grid point nearest the
    // optimum, half a step off each way at worst, is below it by at most the worst cell
    // corner's q/2; the engine's FM differs from the continuous closed forms by at most
    // 5e-6 (check_against_theory) plus the 200-station midpoint rule's difference from
    // FINE at the optimum. So the grid maximum's FM is within `drop` below the optimum
    // (and `err` above it), and the grid maximum itself within the ellipse q/2 <= drop + err,
    // whose extents are printed; the taper one is under a grid step.
    let f = |t: f64, tw: f64| theory::fm_kappa(t, Pitch::Linear(tw.to_radians()), FINE).0;
    let (ht, hw) = (D_TAPER, D_TWIST);
    let f_tt = (f(t_opt + ht, tw_opt) - 2.0 * fm_opt + f(t_opt - ht, tw_opt)) / (ht * ht);
    let f_ww = (f(t_opt, tw_opt + hw) - 2.0 * fm_opt + f(t_opt, tw_opt - hw)) / (hw * hw);
    let f_tw = (f(t_opt + ht, tw_opt + hw) - f(t_opt + ht, tw_opt - hw) - f(t_opt - ht, tw_opt + hw)
        + f(t_opt - ht, tw_opt - hw))
        / (4.0 * ht * hw);
    let q = |dt: f64, dw: f64| -(dt * dt * f_tt + 2.0 * dt * dw * f_tw + dw * dw * f_ww);
    let err = 5e-6 + (theory::fm_kappa(t_opt, Pitch::Linear(tw_opt.to_radians()), STATIONS).0 - fm_opt).abs();
    let drop = 0.5 * q(ht / 2.0, hw / 2.0).max(q(ht / 2.0, -hw / 2.0)) + err;
    let det = f_tt * f_ww - f_tw * f_tw;
    let extent_t = (2.0 * (drop + err) * -f_ww / det).sqrt();
    let extent_w = (2.0 * (drop + err) * -f_tt / det).sqrt();
    eprintln!(
        "  f_tt {f_tt:.3}, f_ww {f_ww:.3e} /deg^2, f_tw {f_tw:.3e} /deg; grid FM within {drop:.2e} below; \
         ellipse extent {extent_t:.4} in taper, {extent_w:.3} deg in twist"
    );
    assert!(f_tt < 0.0 && f_ww < 0.0 && det > 0.0, "not a maximum: {f_tt} {f_ww} {f_tw}");
    assert!(best.fm > fm_opt - drop && best.fm < fm_opt + err, "{} vs {fm_opt}", best.fm);
    let (dt, dw) = (best.taper - t_opt, best.twist_deg - tw_opt);
    assert!(0.5 * q(dt, dw) <= drop + err, "grid maximum ({}, {}) too far", best.taper, best.twist_deg);
    assert!(dt.abs() <= extent_t && extent_t <= D_TAPER, "taper {} vs {t_opt}", best.taper);
    assert!(dw.abs() <= extent_w, "twist {} vs {tw_opt}", best.twist_deg);

    // Along the taper axis: at each taper the engine's best twist is within a twist step
    // of the closed forms' best (the least-kappa twist, as CP0 does not depend on twist),
    // washout grows with taper, and the best FM rises to the optimum and falls after it.
    let mut rows: Vec<(f64, Point)> = Vec::new();
    for p in &map {
        match rows.iter_mut().find(|(t, _)| *t == p.taper) {
            Some((_, b)) if b.fm >= p.fm => {}
            Some((_, b)) => *b = *p,
            None => rows.push((p.taper, *p)),
        }
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(rows.len(), 30);
    for (i, (t, b)) in rows.iter().enumerate() {
        let tw = best_twist(*t, 1e-2).0;
        assert!(tw > -12.0 + D_TWIST && tw < -D_TWIST, "taper {t}: best twist {tw} at the map's edge");
        assert!((b.twist_deg - tw).abs() <= D_TWIST, "taper {t}: best twist {} vs {tw}", b.twist_deg);
        if i > 0 {
            let prev = rows[i - 1].1;
            assert!(b.twist_deg <= prev.twist_deg, "taper {t}");
            if *t <= best.taper {
                assert!(b.fm > prev.fm, "taper {t}: FM {} after {}", b.fm, prev.fm);
            } else {
                assert!(b.fm < prev.fm, "taper {t}: FM {} after {}", b.fm, prev.fm);
            }
        }
    }
}

#[test]
fn ideal_twist_on_linear_tapers() {
    use theory::Pitch;
    let s = sweep(&tapered_rotor(
        "twist_kind = \"ideal\"",
        "taper = { from = 0.01, to = 2.0, steps = 200 }",
        true,
    ));
    let row = check_against_theory(&s);
    let best = *row.iter().max_by(|a, b| a.fm.total_cmp(&b.fm)).unwrap();
    let (t_opt, fm_opt) = theory::golden_max(0.01, 2.0, 1e-4, |t| theory::fm_kappa(t, Pitch::Ideal, FINE).0);
    eprintln!(
        "ideal twist x taper: closed forms' optimum taper {t_opt:.4}, FM {fm_opt:.6}; engine's maximum taper {}, FM {:.6}",
        best.taper, best.fm
    );
    // Uniform inflow, kappa = 1, on the rectangular blade only; elsewhere kappa > 1, and
    // near taper 1 it follows the second-order expansion in k = 1 - taper:
    // lambda = lambda_h (1 + beta ds) with ds = k (0.75 - r) the solidity's relative
    // change and beta = lambda_h / (2 lambda_h + sigma_e a / 8) (differentiating
    // lambda^2 + (sigma a/8) lambda = (sigma a/8) theta_tip), so kappa - 1 = 1.5 Var(ds)
    // under the thrust weight 2r dr, Var(r) = 1/18: kappa - 1 = beta^2 k^2 / 12. The first
    // neglected term is O(k^3), a relative O(k) (1.2 k here): tolerance 2 |k| for |k| <= 0.05.
    let lambda_h = (theory::CT / 2.0).sqrt();
    let beta = lambda_h / (2.0 * lambda_h + theory::SIGMA_E * theory::A / 8.0);
    assert_eq!(row.iter().filter(|p| (p.taper - 1.0).abs() < 1e-9).count(), 1);
    for p in &row {
        let k = 1.0 - p.taper;
        if k.abs() < 1e-9 {
            assert!((p.kappa - 1.0).abs() < 1e-9, "rectangular: kappa {}", p.kappa);
        } else {
            assert!(p.kappa > 1.0 + 1e-7, "taper {}: kappa {}", p.taper, p.kappa);
        }
        if k.abs() > 1e-9 && k.abs() <= 0.05 + 1e-9 {
            let expected = beta * beta * k * k / 12.0;
            let got = p.kappa - 1.0;
            assert!((got / expected - 1.0).abs() < 2.0 * k.abs(), "taper {}: {got} vs {expected}", p.taper);
        }
    }
    // The best taper for ideal twist is interior (CP0 falls with taper, kappa rises away
    // from 1); the engine's maximum is the grid point next to the closed forms': as in
    // twist_taper_map_peaks_where_the_closed_forms_put_it, with the curvature f_tt of the
    // closed forms along the taper axis, the grid maximum is at most
    // `drop = |f_tt| (h/2)^2 / 2 + err` below the optimum and within
    // `sqrt(2 (drop + err) / |f_tt|)` of it.
    assert!(t_opt > 0.2 && t_opt < 0.8, "{t_opt}");
    let (h, f) = (0.01, |t: f64| theory::fm_kappa(t, Pitch::Ideal, FINE).0);
    let f_tt = (f(t_opt + h) - 2.0 * fm_opt + f(t_opt - h)) / (h * h);
    let err = 5e-6 + (theory::fm_kappa(t_opt, Pitch::Ideal, STATIONS).0 - fm_opt).abs();
    let drop = 0.5 * -f_tt * (h / 2.0).powi(2) + err;
    let extent = (2.0 * (drop + err) / -f_tt).sqrt();
    eprintln!("  f_tt {f_tt:.4}; grid FM within {drop:.2e} below; extent {extent:.4} in taper");
    assert!(f_tt < 0.0);
    assert!(best.fm > fm_opt - drop && best.fm < fm_opt + err, "{} vs {fm_opt}", best.fm);
    assert!((best.taper - t_opt).abs() <= extent, "{} vs {t_opt}", best.taper);
    // And it is below the best linear twist on a tapered blade (the maximum of
    // twist_taper_map_peaks_where_the_closed_forms_put_it): ideal twist is the best twist
    // of the rectangular blade only, not of every linear taper.
    let linear =
        evaluate(&sweep(&tapered_rotor("twist_kind = \"linear\"\ntwist_deg = -5.75", "taper = 0.11", true)))
            [0];
    let fm_linear = linear.figure_of_merit.unwrap();
    eprintln!("linear twist -5.75 deg on taper 0.11: FM {fm_linear:.6}, kappa {:.5}", linear.kappa.unwrap());
    for p in &row {
        assert!(p.fm < fm_linear - 1e-3, "ideal twist, taper {}: FM {} vs {fm_linear}", p.taper, p.fm);
    }
}
