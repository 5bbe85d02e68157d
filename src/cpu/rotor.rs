//! The rotor integral in axial flight: every annulus solved and summed by the midpoint
//! rule over equal annuli, with `dCT/dtheta_75` from the same pass. Twin of
//! `rotor_loads` in `shaders/hover.wgsl`.

use crate::cpu::annulus::{solve_annulus_from, Accuracy, Angle, AnnulusSolution, Station};
use crate::cpu::element::swirl_loss;
use crate::cpu::polar::wrap_angle;
use crate::model::design::Design;

/// Largest number of radial stations a sweep may ask for.
pub const MAX_STATIONS: usize = 1024;

/// Integrated loads of the rotor at one collective.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorLoads {
    /// Thrust coefficient.
    pub ct: f64,
    /// Torque (= power) coefficient.
    pub cq: f64,
    /// `integral lambda dCT`.
    pub cp_induced: f64,
    /// Largest angle of attack [rad].
    pub max_alpha: f64,
    /// Span fraction beyond a stall angle.
    pub stall_fraction: f64,
    /// Area-weighted mean induced inflow over the blade annuli.
    pub lambda_i_mean: f64,
    /// Every annulus converged.
    pub converged: bool,
    /// Some annulus used the empirical vortex-ring curve.
    pub vortex_ring: bool,
    /// `dCT/dtheta_75`: every annulus' `dCT/dr = 4 r B` differentiated along its root
    /// (`AnnulusSolution::dblade_dtheta`) times `dtheta/dtheta_75`; exact to the solves'
    /// tolerance only from [`rotor_loads_warm`] (the trim's passes).
    pub dct_dtheta: f64,
    /// Residual evaluations of all annulus solves.
    pub evaluations: u32,
    /// Of those, the ones with slopes.
    pub sloped_evaluations: u32,
}

/// What a rotor pass keeps of each annulus for the next pass: its root, the root's
/// slope along the pitch, and the pitch it was solved at.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WarmStart {
    /// Local pitch theta(r) of the solve [rad].
    pub theta: f64,
    /// The root phi [rad], with its sine and cosine: the next pass's start is a small
    /// step from it ([`Angle::toward`]).
    pub root: Angle,
    /// `dphi/dtheta` there.
    pub dphi_dtheta: f64,
    /// A converged solve left it (else there is no warm start).
    pub valid: bool,
}

impl WarmStart {
    /// The root extrapolated to pitch `theta` to first order, if there is one.
    pub fn predict(&self, theta: f64) -> Option<f64> {
        self.valid.then_some(self.root.phi + self.dphi_dtheta * (theta - self.theta))
    }
}

/// Everything of a design with the linear blade that [`stations`] reads: designs with
/// equal keys have the same stations (a sweep's operating axes, collective or climb,
/// leave them alone).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StationsKey {
    radial_stations: u32,
    root_cutout: f64,
    blades: f64,
    tip_loss: bool,
    hub_loss: bool,
    solidity: f64,
    taper: f64,
}

impl StationsKey {
    /// The key of design `d`; none with a blade table (its stations are not cached).
    pub fn of(d: &Design) -> Option<StationsKey> {
        d.blade.is_none().then_some(StationsKey {
            radial_stations: d.radial_stations,
            root_cutout: d.root_cutout,
            blades: d.blades,
            tip_loss: d.tip_loss,
            hub_loss: d.hub_loss,
            solidity: d.solidity,
            taper: d.taper,
        })
    }
}

/// Midpoint stations of `radial_stations` equal annuli from the cut-out to the tip.
pub fn stations(d: &Design, out: &mut [Station]) -> usize {
    let n = d.radial_stations as usize;
    let r0 = d.root_cutout;
    let dr = (1.0 - r0) / n as f64;
    let half_n = 0.5 * d.blades;
    for (i, st) in out.iter_mut().take(n).enumerate() {
        let r = r0 + (i as f64 + 0.5) * dr;
        st.r = r;
        st.dr = dr;
        st.sigma = d.sigma_at(r);
        st.foil = d.foil_at(r);
        st.tip_k = if d.tip_loss { half_n * (1.0 - r) / r } else { 0.0 };
        st.hub_k = if d.hub_loss && r0 > 0.0 { half_n * (r - r0) / r0 } else { 0.0 };
    }
    n
}

/// Solves every annulus at collective `theta_75` [rad] and integrates. Each annulus
/// starts from the roots of the stations inboard of it, extrapolated ([`Trail`]), or
/// from its closed-form estimate. Without the roots' own slopes ([`Accuracy::Values`]):
/// `dct_dtheta` is approximate.
pub fn rotor_loads(d: &Design, stations: &[Station], theta_75: f64) -> RotorLoads {
    let mut trail = Trail::default();
    integrate(d, stations, theta_75, |_, st, theta| trail.solve(d, st, theta, None, Accuracy::Values))
}

/// [`rotor_loads`], handing every annulus' station, local pitch and solution to `each`
/// as it is integrated (the same solves: the same loads): the spanwise loads.
pub fn rotor_loads_each(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    mut each: impl FnMut(&Station, f64, &AnnulusSolution),
) -> RotorLoads {
    let mut trail = Trail::default();
    integrate(d, stations, theta_75, |_, st, theta| {
        let sol = trail.solve(d, st, theta, None, Accuracy::Values);
        each(st, theta, &sol);
        sol
    })
}

/// [`rotor_loads`] with every annulus warm-started from `warm` (its root at the previous
/// collective, extrapolated along `dphi/dtheta`), which it then updates. A start is
/// only taken where its bracket holds one root (`cpu::annulus`), so the loads remain a
/// function of the collective alone (to the solves' tolerance).
pub fn rotor_loads_warm(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    warm: &mut [WarmStart],
) -> RotorLoads {
    rotor_loads_warm_to(d, stations, theta_75, warm, Accuracy::Slopes)
}

/// [`rotor_loads_warm`] with the annulus solves' `accuracy` ([`Accuracy::Loose`]: the
/// trim's first pass).
pub fn rotor_loads_warm_to(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    warm: &mut [WarmStart],
    accuracy: Accuracy,
) -> RotorLoads {
    let mut trail = Trail::default();
    integrate(d, stations, theta_75, |i, st, theta| {
        let sol = trail.solve(d, st, theta, warm[i].predict(theta).map(|p| (p, warm[i].root)), accuracy);
        warm[i] = WarmStart { theta, root: sol.angle, dphi_dtheta: sol.dphi_dtheta, valid: sol.converged };
        sol
    })
}

/// Roots the trail keeps: its long extrapolation passes a polynomial through up to this
/// many. The radial distribution of the roots is smooth enough mid-span that every
/// further root sharpens the prediction; the rounding of the roots (`PHI_TOL`), which an
/// extrapolation through `n` roots amplifies by at most `2^n - 1`, stays below 1e-9 rad.
pub const TRAIL: usize = 12;
/// Roots of the trail's short extrapolation (the GPU's whole trail: its f32 roots, to
/// about 1e-7, would be amplified by the long one beyond its use).
pub const TRAIL_SHORT: usize = 5;

/// `TRAIL_WEIGHTS[n - 2][k] = (-1)^k C(n, k + 1)`: the next value of a sequence from its
/// last `n` (newest first) where its `n`-th difference vanishes.
const TRAIL_WEIGHTS: [[f64; TRAIL]; TRAIL - 1] = trail_weights();

const fn trail_weights() -> [[f64; TRAIL]; TRAIL - 1] {
    let mut w = [[0.0; TRAIL]; TRAIL - 1];
    let mut n = 2;
    while n <= TRAIL {
        // C(n, k + 1) from C(n, k), exactly in integers.
        let mut c = 1u64;
        let mut k = 0;
        while k < n {
            c = c * (n - k) as u64 / (k + 1) as u64;
            w[n - 2][k] = if k % 2 == 0 { c as f64 } else { -(c as f64) };
            k += 1;
        }
        n += 1;
    }
    w
}

/// The roots of the last stations solved, outboard in turn, as `phi r^2`, or, where the
/// annuli start warm (the trim's passes), their departures from the warm starts. Both are
/// smooth along the span, so with equal annuli a polynomial through the last values
/// predicts the next. Roots as `phi r^2` rather than `phi`: the inflow angle of a
/// uniform inflow falls as `1/r`, which a polynomial follows badly inboard, and this
/// scaling takes 1.7 % fewer evaluations on the built-in fixed-collective grid (2.798
/// per annulus against 2.848; docs/performance.md, stop 23). Roots: through up to
/// [`TRAIL`] (the long extrapolation: on the built-in fixed-collective grid, with a full
/// trail, half the roots within 1.4e-9 rad of it and three quarters within 6e-8, as
/// measured of `phi` itself) or [`TRAIL_SHORT`] (better where the distribution bends
/// sharply: near the tip, at a blade table's rows), whichever predicted the last root
/// better. Departures (of second order in the collective's step): through
/// [`TRAIL_SHORT`]. A prediction is taken as a start, like a warm start, only where the
/// bracket holds one root; its sine and cosine come by [`Angle::toward`] (no `sin_cos`)
/// from the nearest angle known: the last root's in a cold pass, the warm start's own
/// root (the same station's, one collective before) in a warm one. A solve that did not
/// converge breaks the trail.
#[derive(Default)]
struct Trail {
    last: Angle,
    /// The values (`phi r^2`, or departures), newest first from `head`: each is stored
    /// twice, at `i` and `i + TRAIL`, so that the last `TRAIL` lie in one slice however
    /// the ring turns.
    ring: [f64; 2 * TRAIL],
    head: usize,
    len: usize,
    /// The trail holds the roots' departures from their warm starts (else the roots).
    warm: bool,
    /// The short and the long prediction of the station being solved, if made.
    predicted: Option<(f64, f64)>,
    /// The short extrapolation predicted the last root better.
    prefer_short: bool,
}

impl Trail {
    /// The next value extrapolated from the last `n` (`2 <= n <= len`, `n <= N`).
    fn extrapolate<const N: usize>(&self, n: usize) -> f64 {
        let newest_first = &self.ring[self.head..self.head + N];
        TRAIL_WEIGHTS[n - 2][..N].iter().zip(newest_first).map(|(w, p)| w * p).sum()
    }

    /// The next value (from at least two): of departures, the short extrapolation (the
    /// long one does no better on them); of roots, the one that did better at the last
    /// station.
    fn predict(&mut self) -> Option<f64> {
        if self.len < 2 {
            return None;
        }
        let short = self.extrapolate::<TRAIL_SHORT>(self.len.min(TRAIL_SHORT));
        if self.warm || self.len <= TRAIL_SHORT {
            return Some(short);
        }
        let long = self.extrapolate::<TRAIL>(self.len);
        self.predicted = Some((short, long));
        Some(if self.prefer_short { short } else { long })
    }

    /// Solves the annulus from the trail's prediction (added to the warm start, if there
    /// is one), else from the warm start, and extends the trail (`accuracy`: see
    /// [`solve_annulus_from`]). `warm`: the warm start (the last pass's root extrapolated
    /// to this pitch) with that root, from which its angle is a small step. A change
    /// between warm and cold starts begins the trail anew.
    fn solve(
        &mut self,
        d: &Design,
        st: &Station,
        theta: f64,
        warm: Option<(f64, Angle)>,
        accuracy: Accuracy,
    ) -> AnnulusSolution {
        self.predicted = None;
        if warm.is_some() != self.warm {
            (self.len, self.warm) = (0, warm.is_some());
        }
        let start = match (self.predict(), warm) {
            (Some(departure), Some((base, root))) => Some(root.toward(d, base + departure)),
            (None, Some((base, root))) => Some(root.toward(d, base)),
            // A cold prediction (of `phi r^2`) comes from at least two roots: `last` is
            // the newest.
            (Some(u), None) => Some(self.last.toward(d, u / (st.r * st.r))),
            (None, None) => None,
        };
        let base = warm.map_or(0.0, |(base, _)| base);
        let sol = solve_annulus_from(d, st, theta, start, accuracy);
        if sol.converged {
            let value = if warm.is_some() { sol.angle.phi - base } else { sol.angle.phi * st.r * st.r };
            if let Some((short, long)) = self.predicted {
                self.prefer_short = (value - short).abs() < (value - long).abs();
            }
            self.last = sol.angle;
            self.head = if self.head == 0 { TRAIL - 1 } else { self.head - 1 };
            (self.ring[self.head], self.ring[self.head + TRAIL]) = (value, value);
            self.len = (self.len + 1).min(TRAIL);
        } else {
            self.len = 0;
        }
        sol
    }
}

/// The midpoint rule over the annuli that `solve(index, station, theta)` solves.
fn integrate(
    d: &Design,
    stations: &[Station],
    theta_75: f64,
    mut solve: impl FnMut(usize, &Station, f64) -> AnnulusSolution,
) -> RotorLoads {
    let mut out = RotorLoads { max_alpha: f64::NEG_INFINITY, converged: true, ..Default::default() };
    let r0 = d.root_cutout;
    for (i, st) in stations.iter().enumerate() {
        let theta = d.theta_at(theta_75, st.r);
        let sol = solve(i, st, theta);
        let el = sol.element;
        let dct = 0.5 * st.sigma * el.u2 * el.cn * st.dr;
        out.ct += dct;
        out.cq += 0.5 * st.sigma * el.u2 * el.cq * st.r * st.dr;
        out.cp_induced += el.lambda * dct;
        // The wake's rotation (none without swirl): an induced loss on top of the
        // element's torque.
        if d.swirl {
            let swirl = swirl_loss(d, st, &el) * st.dr;
            out.cq += swirl;
            out.cp_induced += swirl;
        }
        out.max_alpha = out.max_alpha.max(wrap_angle(el.alpha));
        out.lambda_i_mean += (el.lambda - d.lambda_c) * 2.0 * st.r * st.dr;
        if el.stalled {
            out.stall_fraction += st.dr;
        }
        out.converged &= sol.converged;
        out.vortex_ring |= el.vortex_ring;
        out.dct_dtheta += 4.0 * st.r * st.dr * sol.dblade_dtheta * d.theta_slope(st.r);
        out.evaluations += u32::from(sol.evaluations);
        out.sloped_evaluations += u32::from(sol.sloped_evaluations);
    }
    // The widths sum to 1 - r0 only to rounding: a fully stalled blade is 1, not above.
    out.stall_fraction = (out.stall_fraction / (1.0 - r0)).min(1.0);
    out.lambda_i_mean /= 1.0 - r0 * r0;
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::design::testing::{default_params, hover_options};
    use crate::model::options::{Options, TwistKind};
    use crate::model::params::{Param, ParamValues};

    /// Every parameter that moves the stations moves their key: a design whose stations
    /// differ from the base design's never reuses the base's (`cpu::hover`'s cache).
    #[test]
    fn the_stations_key_holds_every_parameter_they_read() {
        let mut base = default_params();
        base[Param::Solidity.index()] = 0.08;
        base[Param::Taper.index()] = 0.7;
        base[Param::RootCutout.index()] = 0.15;
        base[Param::Blades.index()] = 4.0;
        let mut o = Options { hub_loss: true, ..hover_options() };
        let of = |p: &ParamValues, o: &Options| {
            let d = Design::new(p, o);
            let mut st = [Station::default(); 64];
            let n = stations(&d, &mut st);
            (StationsKey::of(&d), st[..n].to_vec())
        };
        let (key, st) = of(&base, &o);
        let mut moved = 0;
        for q in Param::ALL {
            let mut p = base;
            p[q.index()] = 1.1 * p[q.index()] + 0.01;
            let (k, s) = of(&p, &o);
            if s != st {
                moved += 1;
                assert_ne!(k, key, "{q:?} moves the stations but not their key");
            }
        }
        assert!(moved >= 4, "only {moved} parameters moved the stations");
        for change in [
            |o: &mut Options| o.tip_loss = false,
            |o: &mut Options| o.hub_loss = false,
            |o: &mut Options| o.radial_stations = 21,
        ] {
            let mut other = o;
            change(&mut other);
            let (k, s) = of(&base, &other);
            assert!(s != st && k != key, "{other:?}: stations moved {}, key moved {}", s != st, k != key);
        }
        o.twist_kind = TwistKind::Ideal;
        assert_eq!(of(&base, &o), (key, st));
    }

    /// A trail holding `values` (oldest first).
    fn trail_of(values: &[f64], warm: bool) -> Trail {
        let mut t = Trail { warm, ..Trail::default() };
        for &v in values {
            t.head = if t.head == 0 { TRAIL - 1 } else { t.head - 1 };
            (t.ring[t.head], t.ring[t.head + TRAIL]) = (v, v);
            t.len = (t.len + 1).min(TRAIL);
        }
        t
    }

    /// Through `n` values the extrapolation continues every polynomial of degree below
    /// `n` (to rounding), at every turn of the ring, and no polynomial of degree `n`.
    #[test]
    fn extrapolation_continues_polynomials() {
        let poly = |deg: usize, x: f64| {
            (0..=deg).map(|k| (0.3 + 0.1 * k as f64) * (0.05 * x).powi(k as i32)).sum::<f64>()
        };
        for shift in 0..TRAIL {
            for n in 2..=TRAIL {
                let xs: Vec<f64> = (0..shift + n).map(|i| i as f64).collect();
                let next = poly(n - 1, (shift + n) as f64);
                // Rounding, amplified by at most the weights' sum 2^n - 1.
                let tol = 4.0 * f64::EPSILON * (1u64 << n) as f64 * next.abs();
                let t = trail_of(&xs.iter().map(|&x| poly(n - 1, x)).collect::<Vec<_>>(), false);
                let got = t.extrapolate::<TRAIL>(n);
                assert!((got - next).abs() < tol, "n {n} shift {shift}: {got} vs {next}");
                let higher = trail_of(&xs.iter().map(|&x| poly(n, x)).collect::<Vec<_>>(), false);
                assert!((higher.extrapolate::<TRAIL>(n) - poly(n, (shift + n) as f64)).abs() > 10.0 * tol);
            }
        }
    }

    /// Roots: the long extrapolation until the short one does better; departures from
    /// warm starts: the short one.
    #[test]
    fn predictions_take_the_better_extrapolation() {
        let sixth_power: Vec<f64> = (0..TRAIL).map(|i| 0.1 + 1e-7 * (i as f64).powi(6)).collect();
        let mut roots = trail_of(&sixth_power, false);
        let long = roots.extrapolate::<TRAIL>(TRAIL);
        let short = roots.extrapolate::<TRAIL_SHORT>(TRAIL_SHORT);
        assert_eq!(roots.predict(), Some(long));
        roots.prefer_short = true;
        assert_eq!(roots.predict(), Some(short));
        assert_eq!(roots.predicted, Some((short, long)));
        let mut departures = trail_of(&sixth_power, true);
        assert_eq!(departures.predict(), Some(short));
        assert_eq!(trail_of(&[0.1], false).predict(), None);
    }
}
