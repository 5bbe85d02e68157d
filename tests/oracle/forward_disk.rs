//! The rotor disk in forward flight: blade elements over `azimuth_stations` x
//! `radial_stations` in the tip-path-plane (reference-plane) frame, the inflow solve
//! and the integrated loads (docs/physics.md, "Forward flight").
//!
//! Per element, non-dimensional with `Omega R`:
//! `UT = r + mu sin psi`, `UP = lambda(r, psi) + r dbeta/dpsi + mu beta cos psi` (radial
//! flow `UR` is not used: no yawed-flow correction), `phi = atan2(UP, UT)`, the section
//! polar over the full circle of angle of attack (reverse flow included), and per unit
//! span `dFz = 1/2 sigma u^2 cn`, `dFq = 1/2 sigma u^2 cq`. Azimuth integrals are the
//! trapezoid rule over equally spaced `psi_k = 2 pi k / N_psi` (exact for the harmonics
//! used), radial integrals the midpoint rule of the hover path (`cpu::rotor::stations`).

use rotorsweep::cpu::annulus::{prandtl, Station};
use rotorsweep::cpu::brent::brent;
use rotorsweep::cpu::forward::inflow::{drees, glauert_inflow, KAPPA_F};
use rotorsweep::cpu::polar::{section, wrap_angle};
use rotorsweep::model::design::Design;
use rotorsweep::model::options::ForwardInflow;

thread_local! {
    /// Blade elements evaluated on this thread (the oracle's cost, counted).
    pub static ELEMENTS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// Absolute tolerance of the induced inflow solves.
pub const LAMBDA_TOL: f64 = 1e-14;
/// Iteration bound of each Brent inflow solve.
pub const MAX_INFLOW_ITER: u32 = 100;
/// Steps of the outward bracket search of an inflow solve.
pub const MAX_INFLOW_BRACKET: u32 = 60;
/// Iteration bound of the Drees (wake skew) fixed point.
pub const MAX_DREES_ITER: u32 = 50;
/// Tolerance of the Drees fixed point on `kx`.
pub const DREES_TOL: f64 = 1e-13;

/// The flight condition of one forward-flight design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightCase {
    /// Advance ratio mu (along the reference plane).
    pub mu: f64,
    /// Lock number gamma.
    pub lock_number: f64,
    /// Airframe flat-plate area over disk area `f / A` (propulsive trim), if given.
    pub f_over_a: Option<f64>,
    /// Given reference-plane angle alpha_tpp [rad], if given.
    pub disk_angle: Option<f64>,
    /// Inflow model.
    pub inflow: ForwardInflow,
}

/// Controls and flapping: the state the trim solves for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State {
    /// Collective theta_75 [rad].
    pub theta_75: f64,
    /// Lateral cyclic theta_1c [rad].
    pub theta_1c: f64,
    /// Longitudinal cyclic theta_1s [rad].
    pub theta_1s: f64,
    /// Coning beta0 [rad].
    pub beta0: f64,
    /// Flapping beta1c [rad] relative to the reference plane.
    pub beta1c: f64,
    /// Flapping beta1s [rad] relative to the reference plane.
    pub beta1s: f64,
    /// Reference-plane angle alpha_tpp [rad], positive forward.
    pub alpha: f64,
}

/// The induced inflow over the disk: `lambda_i(r_j) (1 + kx r cos psi + ky r sin psi)`.
#[derive(Clone, Debug, PartialEq)]
pub struct InflowField {
    /// Mean induced inflow of each annulus (one value repeated for the mean-inflow models).
    pub li: Vec<f64>,
    /// Drees' longitudinal gradient.
    pub kx: f64,
    /// Drees' lateral gradient.
    pub ky: f64,
}

/// Integrated loads of the disk at one state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DiskLoads {
    /// Thrust coefficient.
    pub ct: f64,
    /// Torque (= power) coefficient.
    pub cq: f64,
    /// H-force coefficient (aft positive): mean of `dFq sin psi - dFz beta cos psi`.
    pub ch: f64,
    /// Harmonics `[M0, M1c, M1s]` of the aerodynamic flap moment `M_beta(psi)`.
    pub flap: [f64; 3],
    /// `integral lambda_i dCT` (induced power, without climb).
    pub cp_induced: f64,
    /// Thrust-weighted mean inflow ratio lambda (weights `|dCT|`, so that it stays a mean
    /// where part of the disk is negatively loaded; area-weighted on an unloaded disk).
    pub lambda_bar: f64,
    /// Area-weighted mean induced inflow over the blade annuli.
    pub lambda_i_mean: f64,
    /// Disk fraction (area-weighted) with `UT < 0`.
    pub reverse_fraction: f64,
    /// Fraction of the disk's dynamic pressure (area weighted by `u^2`) on elements beyond
    /// a stall angle where the flow is mostly chordwise (`UT >= |UP|`): retreating-blade
    /// and advancing-tip stall, not the reverse-flow region and the slow flow at its edge.
    pub stall_fraction: f64,
    /// Largest angle of attack where the flow is mostly chordwise [rad].
    pub max_alpha: f64,
    /// Every inflow solve converged.
    pub converged: bool,
}

/// One blade element: forces per unit span and what the outputs need of it.
#[derive(Clone, Copy, Debug)]
struct Element {
    fz: f64,
    fq: f64,
    ut: f64,
    alpha: f64,
    u2: f64,
    stalled: bool,
    /// `UT >= |UP|`: the flow is mostly chordwise (outside the edge of the reverse-flow
    /// circle, where it is mostly normal to the blade and the dynamic pressure small).
    chordwise: bool,
}

/// The disk of one design: geometry, stations, azimuth table.
pub struct Disk<'a> {
    /// The design.
    pub d: &'a Design<'a>,
    /// Radial stations.
    pub stations: &'a [Station],
    /// The flight condition.
    pub case: FlightCase,
    /// `(sin psi_k, cos psi_k)` of every azimuth station.
    pub trig: Vec<(f64, f64)>,
}

impl<'a> Disk<'a> {
    /// The disk of design `d` at `azimuth_stations` equally spaced azimuths.
    pub fn new(d: &'a Design<'a>, stations: &'a [Station], case: FlightCase, azimuth_stations: u32) -> Self {
        let n = azimuth_stations as usize;
        let trig = (0..n).map(|k| (2.0 * std::f64::consts::PI * k as f64 / n as f64).sin_cos()).collect();
        Disk { d, stations, case, trig }
    }

    /// `lambda_0 = mu tan(alpha_tpp) + lambda_c`, the inflow without induction.
    pub fn lambda_0(&self, s: &State) -> f64 {
        self.case.mu * s.alpha.tan() + self.d.lambda_c
    }

    /// The element at station `st`, azimuth `(sin, cos)`, state `s`, inflow ratio `lambda`.
    fn element(&self, st: &Station, (sp, cp): (f64, f64), s: &State, lambda: f64) -> Element {
        ELEMENTS.with(|c| c.set(c.get() + 1));
        let d = self.d;
        let mu = self.case.mu;
        let r = st.r;
        let theta = d.theta_at(s.theta_75, r) + s.theta_1c * cp + s.theta_1s * sp;
        let beta = s.beta0 + s.beta1c * cp + s.beta1s * sp;
        let dbeta = -s.beta1c * sp + s.beta1s * cp;
        let ut = r + mu * sp;
        let up = lambda + r * dbeta + mu * beta * cp;
        let (phi, u2, sin_phi, cos_phi) = if d.small_angle {
            // Textbook forms: u^2 = UT^2, cos phi = 1, sin phi = phi = UP/UT.
            let ut_safe = if ut.abs() < 1e-12 { 1e-12f64.copysign(ut) } else { ut };
            let phi = up / ut_safe;
            (phi, ut * ut, phi, 1.0)
        } else {
            let u2 = ut * ut + up * up;
            let u = u2.sqrt();
            let (sin_phi, cos_phi) = if u > 0.0 { (up / u, ut / u) } else { (0.0, 1.0) };
            (up.atan2(ut), u2, sin_phi, cos_phi)
        };
        let mach = d.tip_mach() * u2.sqrt();
        let re = d.re_per_sigma() * st.sigma * u2.sqrt();
        let alpha = theta - phi;
        let sec = section(d, st.foil, alpha, mach, re);
        let (cn, cq) = if d.small_angle {
            (sec.cl, sec.cl * phi + sec.cd)
        } else {
            (sec.cl * cos_phi - sec.cd * sin_phi, sec.cl * sin_phi + sec.cd * cos_phi)
        };
        Element {
            fz: 0.5 * st.sigma * u2 * cn,
            fq: 0.5 * st.sigma * u2 * cq,
            ut,
            alpha,
            u2,
            stalled: sec.stalled,
            chordwise: ut >= up.abs(),
        }
    }

    /// Inflow ratio at station `r`, azimuth `(sin, cos)`.
    fn lambda_at(lambda_0: f64, li: f64, f: &InflowField, r: f64, (sp, cp): (f64, f64)) -> f64 {
        lambda_0 + li * (1.0 + f.kx * r * cp + f.ky * r * sp)
    }

    /// Azimuth-mean thrust per unit span `mean_psi(dCT/dr)` of station `st` with annulus
    /// induced inflow `li` and gradients of `f`.
    fn annulus_thrust(&self, st: &Station, s: &State, lambda_0: f64, li: f64, f: &InflowField) -> f64 {
        let sum: f64 = self
            .trig
            .iter()
            .map(|&t| self.element(st, t, s, Self::lambda_at(lambda_0, li, f, st.r, t)).fz)
            .sum();
        sum / self.trig.len() as f64
    }

    /// Annulus momentum `4 F lambda_i sqrt(mu^2 + lambda^2) r` (Glauert per annulus), `F`
    /// from the annulus mean inflow angle `atan(lambda / r)`.
    fn annulus_momentum(&self, st: &Station, lambda_0: f64, li: f64) -> f64 {
        let lambda = lambda_0 + li;
        let mu = self.case.mu;
        let abs_sin = if self.d.small_angle {
            (lambda / st.r).abs()
        } else {
            lambda.abs() / (st.r * st.r + lambda * lambda).sqrt()
        };
        let loss = prandtl(st.tip_k, abs_sin) * prandtl(st.hub_k, abs_sin);
        4.0 * loss * li * (mu * mu + lambda * lambda).sqrt() * st.r
    }

    /// Solves the induced inflow at state `s`, starting from (and updating) `field`;
    /// returns whether every solve converged.
    pub fn solve_inflow(&self, s: &State, field: &mut InflowField) -> bool {
        let lambda_0 = self.lambda_0(s);
        let mu = self.case.mu;
        let mut converged = true;
        match self.case.inflow {
            ForwardInflow::Uniform => {
                field.kx = 0.0;
                field.ky = 0.0;
                converged &= self.solve_mean(s, lambda_0, field);
            }
            ForwardInflow::Glauert | ForwardInflow::Bemt => {
                let mut ok = false;
                for _ in 0..MAX_DREES_ITER {
                    let step_ok = if self.case.inflow == ForwardInflow::Bemt {
                        self.solve_annuli(s, lambda_0, field)
                    } else {
                        self.solve_mean(s, lambda_0, field)
                    };
                    converged &= step_ok;
                    let lambda_bar = self.integrate(s, field).lambda_bar;
                    let (kx, ky) = drees(mu, lambda_bar);
                    let change = (kx - field.kx).abs() + (ky - field.ky).abs();
                    field.kx = kx;
                    field.ky = ky;
                    if change <= DREES_TOL {
                        ok = true;
                        break;
                    }
                }
                converged &= ok;
            }
        }
        converged
    }

    /// `inflow = "glauert"`/`"uniform"`: one induced inflow with
    /// `lambda_i sqrt(mu^2 + lambda^2) = kappa_f CT(lambda_i) / 2`.
    fn solve_mean(&self, s: &State, lambda_0: f64, field: &mut InflowField) -> bool {
        let mu = self.case.mu;
        let eval = |li: f64| {
            let mut f = field.clone();
            f.li.iter_mut().for_each(|v| *v = li);
            let ct = self.integrate(s, &f).ct;
            (li * (mu * mu + (lambda_0 + li).powi(2)).sqrt() - 0.5 * KAPPA_F * ct, ())
        };
        let guess = field.li.first().copied().unwrap_or(0.0);
        let (li, ok) = walk_root(eval, guess);
        field.li.iter_mut().for_each(|v| *v = li);
        ok
    }

    /// `inflow = "bemt"`: each annulus' induced inflow from its own momentum balance.
    fn solve_annuli(&self, s: &State, lambda_0: f64, field: &mut InflowField) -> bool {
        let mut ok = true;
        for (j, st) in self.stations.iter().enumerate() {
            let f = &*field;
            let eval = |li: f64| {
                (self.annulus_momentum(st, lambda_0, li) - self.annulus_thrust(st, s, lambda_0, li, f), ())
            };
            let (li, conv) = walk_root(eval, field.li[j]);
            field.li[j] = li;
            ok &= conv;
        }
        ok
    }

    /// Integrates the loads at state `s` with inflow `field` (no solve).
    pub fn integrate(&self, s: &State, field: &InflowField) -> DiskLoads {
        let d = self.d;
        let lambda_0 = self.lambda_0(s);
        let n_psi = self.trig.len() as f64;
        let a_ref = d.polar.lift_slope * d.solidity;
        let mut out = DiskLoads { max_alpha: f64::NEG_INFINITY, converged: true, ..Default::default() };
        let (mut lambda_thrust, mut thrust_abs) = (0.0, 0.0);
        let mut lambda_area = 0.0;
        let (mut area, mut q_area) = (0.0, 0.0);
        for (st, &li) in self.stations.iter().zip(&field.li) {
            let w = st.dr / n_psi;
            let area_w = st.r * w;
            for &(sp, cp) in &self.trig {
                let lambda = Self::lambda_at(lambda_0, li, field, st.r, (sp, cp));
                let el = self.element(st, (sp, cp), s, lambda);
                let beta = s.beta0 + s.beta1c * cp + s.beta1s * sp;
                out.ct += el.fz * w;
                out.cq += el.fq * st.r * w;
                out.ch += (el.fq * sp - el.fz * beta * cp) * w;
                // M_beta(psi) = integral 1/2 u^2 (c(r)/c_e)(cn/a) r dr = integral dFz r dr / (sigma_e a).
                let m = el.fz * st.r * w / a_ref;
                out.flap[0] += m;
                out.flap[1] += 2.0 * m * cp;
                out.flap[2] += 2.0 * m * sp;
                out.cp_induced += (lambda - lambda_0) * el.fz * w;
                lambda_thrust += lambda * el.fz.abs() * w;
                thrust_abs += el.fz.abs() * w;
                lambda_area += lambda * area_w;
                out.lambda_i_mean += (lambda - lambda_0) * area_w;
                area += area_w;
                q_area += el.u2 * area_w;
                if el.ut < 0.0 {
                    out.reverse_fraction += area_w;
                } else if el.chordwise {
                    if el.stalled {
                        out.stall_fraction += el.u2 * area_w;
                    }
                    out.max_alpha = out.max_alpha.max(wrap_angle(el.alpha));
                }
            }
        }
        out.lambda_bar = if thrust_abs > 1e-12 { lambda_thrust / thrust_abs } else { lambda_area / area };
        out.lambda_i_mean /= area;
        out.reverse_fraction /= area;
        out.stall_fraction /= q_area.max(1e-300);
        if out.max_alpha == f64::NEG_INFINITY {
            out.max_alpha = 0.0;
        }
        out
    }

    /// Solves the inflow at state `s` (from `field`, updated) and integrates. Should a
    /// solve ever leave a non-finite inflow, the field falls back to Glauert's mean inflow
    /// of the disk's thrust without gradients and the loads are flagged not converged:
    /// the outputs stay finite.
    pub fn loads(&self, s: &State, field: &mut InflowField) -> DiskLoads {
        let mut converged = self.solve_inflow(s, field);
        if !(field.kx.is_finite() && field.ky.is_finite() && field.li.iter().all(|v| v.is_finite())) {
            converged = false;
            let zero = InflowField { li: vec![0.0; field.li.len()], kx: 0.0, ky: 0.0 };
            let ct = self.integrate(s, &zero).ct;
            let li = glauert_inflow(
                if ct.is_finite() { ct } else { 0.0 },
                self.case.mu,
                self.lambda_0(s),
                KAPPA_F,
            );
            *field = InflowField { li: vec![li; field.li.len()], kx: 0.0, ky: 0.0 };
        }
        let mut l = self.integrate(s, field);
        l.converged = converged;
        l
    }

    /// The starting inflow field: Glauert's mean inflow of `ct` everywhere, no gradients.
    pub fn initial_field(&self, s: &State, ct: f64) -> InflowField {
        let li = glauert_inflow(ct, self.case.mu, self.lambda_0(s), 1.0);
        InflowField { li: vec![li; self.stations.len()], kx: 0.0, ky: 0.0 }
    }
}

/// A root of `f` (rising through zero, as momentum minus blade-element loading does):
/// walks from the zero-induction point `0` through `guess` with doubling steps until the
/// sign changes, then Brent. Walking outward from zero induction lands on the root
/// continuous with momentum theory, as in the hover path.
fn walk_root(f: impl Fn(f64) -> (f64, ()), guess: f64) -> (f64, bool) {
    let (f0, _) = f(0.0);
    if f0 == 0.0 {
        return (0.0, true);
    }
    // The root lies on the side where f rises to zero: above 0 when f(0) < 0.
    let dir = -f0.signum();
    let mut b = if guess * dir > 0.0 { 1.02 * guess } else { dir * 1e-3 };
    let (mut a, mut fa) = (0.0, f0);
    let (mut fb, _) = f(b);
    let mut step = b.abs();
    let mut steps = 0;
    while fb.signum() == f0.signum() && fb != 0.0 {
        if steps == MAX_INFLOW_BRACKET {
            return (b, false);
        }
        a = b;
        fa = fb;
        step *= 2.0;
        b += dir * step;
        fb = f(b).0;
        steps += 1;
    }
    let root = brent(&f, a, fa, (), b, fb, (), LAMBDA_TOL, MAX_INFLOW_ITER);
    (root.x, root.converged)
}
