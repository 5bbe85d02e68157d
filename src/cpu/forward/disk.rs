//! The rotor disk in forward flight: blade elements over `azimuth_stations` x
//! `radial_stations` in the tip-path-plane (reference-plane) frame, and one pass over
//! them that integrates the loads together with every derivative the coupled Newton
//! solve of [`super::trim`] needs (docs/physics.md, "Forward flight"). Twin, with
//! `unknowns` and `moments`, of `shaders/forward/disk.wgsl`.
//!
//! Per element, non-dimensional with `Omega R`:
//! `UT = r + mu sin psi`, `UP = lambda(r, psi) + r dbeta/dpsi + mu beta cos psi` (radial
//! flow `UR` is not used: no yawed-flow correction), `phi = atan2(UP, UT)`, the section
//! polar over the full circle of angle of attack (reverse flow included), and per unit
//! span `dFz = 1/2 sigma u^2 cn`, `dFq = 1/2 sigma u^2 cq`. Azimuth integrals are the
//! trapezoid rule over equally spaced `psi_k = 2 pi k / N_psi` (exact for the harmonics
//! used), radial integrals the midpoint rule of the hover path (`cpu::rotor::stations`).
//!
//! **Derivatives.** Each element also returns `dFz`, `dFq` with respect to `UP` (at fixed
//! pitch) and to the pitch `theta` (at fixed `UP`), from the polar's slopes `dcl`, `dcd`
//! (`cpu::polar::SectionLoads`). They neglect the local Mach number's dependence on `UP`
//! (`M = M_tip u`: it moves `cl` by about `M^2/(1 - M^2) (UP/UT)` of the angle-of-attack
//! term, a few per mille) — the Newton steps are then not exactly quadratic, never wrong:
//! the converged state is set by the residuals alone. Every unknown of the solve moves an
//! element through `theta`, `UP`, the flapping `beta` (in the H-force) and the inflow
//! ratio `lambda` (in the mean inflow `lambda_bar`), so the pass chains those partials
//! ([`Unknown::partials`]) into the derivatives of the disk sums ([`Sum`]).

// Index loops keep this module comparable, line by line, to its WGSL twin.
#![allow(clippy::needless_range_loop)]

use crate::cpu::annulus::Station;
use crate::cpu::forward::inflow::{annulus_momentum, drees, glauert_inflow};
use crate::cpu::forward::moments::{weighted, AnnulusMoments, AnnulusValues, AnnulusWeights, Basis};
use crate::cpu::forward::unknowns::{
    KindCoefficients, Layout, Sum, Unknown, KIND_ANNULUS_INFLOW, MAX_DENSE, N_SUMS,
};
use crate::cpu::polar::section;
use crate::model::design::Design;
use crate::model::options::ForwardInflow;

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
    /// Every inflow balance and trim residual converged.
    pub converged: bool,
}

/// What one pass yields: the sums and their derivatives, the sparse part of the Newton
/// system eliminated per annulus, and the loads.
#[derive(Clone, Copy, Debug)]
pub struct PassSums {
    /// The [`Sum`]s.
    pub sums: [f64; N_SUMS],
    /// `d sums / d dense unknowns`, through the elements (and, for `bemt`, at fixed
    /// per-annulus inflows).
    pub d_sums: [[f64; MAX_DENSE]; N_SUMS],
    /// `sum_j (d sums / d li_j) (d h_j / d dense) / (d h_j / d li_j)` over the annuli
    /// (`bemt`): the Schur complement's correction, `B D^-1 C` before the residuals' chain.
    pub schur: [[f64; MAX_DENSE]; N_SUMS],
    /// `sum_j (d sums / d li_j) h_j / (d h_j / d li_j)` (`bemt`): `B D^-1 h`, likewise.
    pub schur_h: [f64; N_SUMS],
    /// `sum_j (h_j / s_j)^2` with `s_j = 4 r_j sqrt(mu^2 + lambda_j^2)` (`bemt`): the annulus
    /// balances in inflow units, for the line search's merit.
    pub annulus_merit: f64,
    /// The disk's area `sum r w` over every element (the area-weighted mean's weight).
    pub area: f64,
    /// The loads (outputs) at this state.
    pub loads: DiskLoads,
}

/// One annulus' balance of `inflow = "bemt"`: `h = momentum - azimuth-mean dFz`, its
/// derivative `d h / d li` and `d h / d dense unknowns`. The trim steps each annulus'
/// inflow by `-(h + dense . d_dense) / d_li` after the dense solve.
#[derive(Clone, Copy, Debug, Default)]
pub struct AnnulusBalance {
    /// Residual.
    pub h: f64,
    /// `d h / d li` (floored positive, see [`MIN_BALANCE_SLOPE`]).
    pub d_li: f64,
    /// `d h / d y_m`.
    pub d_dense: [f64; MAX_DENSE],
}

/// Floor of an annulus' balance slope `d h / d li` as a fraction of its momentum slope
/// `4 r sqrt(mu^2 + lambda^2)`. The balance rises through its physical root (momentum
/// grows with inflow, blade thrust falls); where stall makes the blade thrust fall faster
/// than momentum rises the Newton step would walk away from the root, and the floor turns
/// it into a damped step toward it. Only the steps change, never the root.
pub const MIN_BALANCE_SLOPE: f64 = 0.1;

/// The unknowns of one iterate: the state, Drees' gradients and the inflow of every annulus
/// (all equal for the mean-inflow models).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inflow {
    /// Induced inflow of each annulus.
    pub li: Vec<f64>,
    /// Drees' longitudinal gradient.
    pub kx: f64,
    /// Drees' lateral gradient `-2 mu` (0 for `uniform`): not an unknown.
    pub ky: f64,
}

/// One radial station with its per-design constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ring {
    /// The station.
    pub st: Station,
    /// Pitch at theta_75 = 0 (the twist part of `Design::theta_at`).
    pub theta_base: f64,
    /// `d theta / d theta_75`.
    pub theta_slope: f64,
    /// Azimuth weight `dr / N_psi`.
    pub w: f64,
}

/// The disk of one design: geometry, stations, azimuth table (reused between designs).
pub struct Disk<'a> {
    /// The design.
    pub d: &'a Design<'a>,
    /// Radial stations with their constants.
    pub rings: &'a [Ring],
    /// The flight condition.
    pub case: FlightCase,
    /// `(sin psi_k, cos psi_k)` of every azimuth station.
    pub trig: &'a [(f64, f64)],
}

/// One blade element's forces and their partial derivatives.
#[derive(Clone, Copy, Debug, Default)]
pub struct Element {
    /// `dFz = 1/2 sigma u^2 cn`.
    pub fz: f64,
    /// `dFq = 1/2 sigma u^2 cq`.
    pub fq: f64,
    /// `d dFz / d UP` at fixed pitch.
    pub fz_up: f64,
    /// `d dFq / d UP` at fixed pitch.
    pub fq_up: f64,
    /// `d dFz / d theta` at fixed `UP`.
    pub fz_theta: f64,
    /// `d dFq / d theta` at fixed `UP`.
    pub fq_theta: f64,
    /// `UT`.
    pub ut: f64,
    /// Angle of attack [rad].
    pub alpha: f64,
    /// `u^2`.
    pub u2: f64,
    /// Beyond a stall angle.
    pub stalled: bool,
    /// `UT >= |UP|`: the flow is mostly chordwise (outside the edge of the reverse-flow
    /// circle, where it is mostly normal to the blade and the dynamic pressure small).
    pub chordwise: bool,
}

/// Fills `rings` with the stations of `d` and their constants for `n_psi` azimuths.
pub fn fill_rings(d: &Design, stations: &[Station], n_psi: usize, rings: &mut Vec<Ring>) {
    rings.clear();
    rings.extend(stations.iter().map(|&st| {
        let theta_base = d.theta_at(0.0, st.r);
        Ring { st, theta_base, theta_slope: d.theta_at(1.0, st.r) - theta_base, w: st.dr / n_psi as f64 }
    }));
}

/// Fills `trig` with `(sin psi_k, cos psi_k)` of `n` equally spaced azimuths from 0.
pub fn fill_trig(n: usize, trig: &mut Vec<(f64, f64)>) {
    if trig.len() != n {
        trig.clear();
        trig.extend((0..n).map(|k| (2.0 * std::f64::consts::PI * k as f64 / n as f64).sin_cos()));
    }
}

impl Disk<'_> {
    /// `lambda_0 = mu tan(alpha_tpp) + lambda_c`, the inflow without induction.
    pub fn lambda_0(&self, s: &State) -> f64 {
        self.case.mu * s.alpha.tan() + self.d.lambda_c
    }

    /// The pitch and the velocities `(theta, UT, UP)` of ring `ring` at azimuth
    /// `(sin, cos)`, state `s`, inflow ratio `lambda`: what [`Disk::element`] starts from.
    #[inline(always)]
    pub fn kinematics(&self, ring: &Ring, (sp, cp): (f64, f64), s: &State, lambda: f64) -> (f64, f64, f64) {
        let mu = self.case.mu;
        let r = ring.st.r;
        let theta = ring.theta_base + ring.theta_slope * s.theta_75 + s.theta_1c * cp + s.theta_1s * sp;
        let beta = s.beta0 + s.beta1c * cp + s.beta1s * sp;
        let dbeta = -s.beta1c * sp + s.beta1s * cp;
        let ut = r + mu * sp;
        let up = lambda + r * dbeta + mu * beta * cp;
        (theta, ut, up)
    }

    /// The element of ring `ring` at azimuth `(sin, cos)`, state `s`, inflow ratio `lambda`.
    pub fn element(&self, ring: &Ring, (sp, cp): (f64, f64), s: &State, lambda: f64) -> Element {
        let d = self.d;
        let sigma = ring.st.sigma;
        let (theta, ut, up) = self.kinematics(ring, (sp, cp), s, lambda);
        if d.small_angle {
            // Textbook forms: u^2 = UT^2, cos phi = 1, sin phi = phi = UP/UT.
            let ut_safe = if ut.abs() < 1e-12 { 1e-12f64.copysign(ut) } else { ut };
            let phi = up / ut_safe;
            let u2 = ut * ut;
            let alpha = theta - phi;
            let sec = section(
                d,
                ring.st.foil,
                alpha,
                d.tip_mach() * u2.sqrt(),
                d.re_per_sigma() * sigma * u2.sqrt(),
            );
            let q = 0.5 * sigma * u2;
            let (cn, cq) = (sec.cl, sec.cl * phi + sec.cd);
            // d alpha / d UP = -1 / UT, d phi / d UP = 1 / UT.
            let (dcl_up, dcd_up) = (-sec.dcl / ut_safe, -sec.dcd / ut_safe);
            return Element {
                fz: q * cn,
                fq: q * cq,
                fz_up: q * dcl_up,
                fq_up: q * (dcl_up * phi + sec.cl / ut_safe + dcd_up),
                fz_theta: q * sec.dcl,
                fq_theta: q * (sec.dcl * phi + sec.dcd),
                ut,
                alpha,
                u2,
                stalled: sec.stalled,
                chordwise: ut >= up.abs(),
            };
        }
        let u2 = ut * ut + up * up;
        let u = u2.sqrt();
        let (phi, sin_phi, cos_phi) = if u > 0.0 { (up.atan2(ut), up / u, ut / u) } else { (0.0, 0.0, 1.0) };
        let alpha = theta - phi;
        let sec = section(d, ring.st.foil, alpha, d.tip_mach() * u, d.re_per_sigma() * sigma * u);
        let cn = sec.cl * cos_phi - sec.cd * sin_phi;
        let cq = sec.cl * sin_phi + sec.cd * cos_phi;
        let half_sigma = 0.5 * sigma;
        // dFz = 1/2 sigma u (cl UT - cd UP), dFq = 1/2 sigma u (cl UP + cd UT), with
        // d alpha / d UP = -UT / u^2 and d u / d UP = UP / u; `slope_z`, `slope_q` are the
        // brackets' derivatives along alpha.
        let slope_z = sec.dcl * ut - sec.dcd * up;
        let slope_q = sec.dcl * up + sec.dcd * ut;
        let (fz_up, fq_up) = if u > 0.0 {
            let k = -ut / u2;
            let dp = k * slope_z - sec.cd;
            let dq = k * slope_q + sec.cl;
            (half_sigma * (sin_phi * u * cn + u * dp), half_sigma * (sin_phi * u * cq + u * dq))
        } else {
            (0.0, 0.0)
        };
        Element {
            fz: half_sigma * u2 * cn,
            fq: half_sigma * u2 * cq,
            fz_up,
            fq_up,
            fz_theta: half_sigma * u * slope_z,
            fq_theta: half_sigma * u * slope_q,
            ut,
            alpha,
            u2,
            stalled: sec.stalled,
            chordwise: ut >= up.abs(),
        }
    }

    /// One pass over every element at state `s` with inflow `field`: the loads, the sums and
    /// their derivatives for the dense unknowns of `layout`, and (`bemt`) every annulus'
    /// balance in `balances` with its part of the Newton system eliminated.
    ///
    /// Each element's forces move with each unknown as `dFz = dFz/dUP dUP + dFz/dtheta
    /// dtheta` (likewise `dFq`); the element sensitivities are summed per annulus against
    /// azimuth functions ([`AnnulusMoments`]), from which each unknown's derivatives follow
    /// once per annulus, and weighted by the annulus' constant weights.
    pub fn pass(
        &self,
        layout: &Layout,
        s: &State,
        field: &Inflow,
        balances: &mut [AnnulusBalance],
    ) -> PassSums {
        let d = self.d;
        let mu = self.case.mu;
        let n = layout.len;
        let unknowns = &layout.unknowns[..n];
        let lambda_0 = self.lambda_0(s);
        let dl0_dalpha = mu / s.alpha.cos().powi(2);
        let n_psi = self.trig.len() as f64;
        let a_ref = d.polar.lift_slope * d.solidity;
        let mut out = PassSums {
            sums: [0.0; N_SUMS],
            d_sums: [[0.0; MAX_DENSE]; N_SUMS],
            schur: [[0.0; MAX_DENSE]; N_SUMS],
            schur_h: [0.0; N_SUMS],
            annulus_merit: 0.0,
            area: 0.0,
            loads: DiskLoads { max_alpha: f64::NEG_INFINITY, converged: true, ..Default::default() },
        };
        let (mut area, mut q_area) = (0.0f64, 0.0f64);
        let basis = Basis::of(layout);
        for (j, ring) in self.rings.iter().enumerate() {
            let r = ring.st.r;
            let li = field.li[j];
            let mut a = AnnulusMoments::default();
            let mut v = AnnulusValues { max_alpha: f64::NEG_INFINITY, ..Default::default() };
            for &(sp, cp) in self.trig {
                let shape = 1.0 + field.kx * r * cp + field.ky * r * sp;
                let lambda = lambda_0 + li * shape;
                let el = self.element(ring, (sp, cp), s, lambda);
                let beta = s.beta0 + s.beta1c * cp + s.beta1s * sp;
                v.add(&el, (sp, cp), beta, lambda, lambda - lambda_0);
                a.add(&el, (sp, cp), beta, lambda, basis);
            }
            let weights = AnnulusWeights { w: ring.w, r, a_ref };
            v.accumulate(&weights, &mut out.sums, &mut out.loads);
            area += r * ring.w * n_psi;
            q_area += r * ring.w * v.q;
            let kind = |k: usize| {
                a.rows(&KindCoefficients::of(
                    k,
                    r,
                    ring.theta_slope,
                    li,
                    (field.kx, field.ky),
                    mu,
                    dl0_dalpha,
                ))
            };
            // d (sum over psi of dFz) by each dense unknown.
            let mut thrust_dense = [0.0; MAX_DENSE];
            for (m, u) in unknowns.iter().enumerate() {
                let rows = kind(*u as usize);
                thrust_dense[m] = rows[0];
                for (q, value) in weighted(&weights, &rows).into_iter().enumerate() {
                    out.d_sums[q][m] += value;
                }
            }
            if layout.per_annulus {
                let m = annulus_momentum(r, ring.st.tip_k, ring.st.hub_k, mu, lambda_0, li, d.small_angle);
                let b = &mut balances[j];
                b.h = m.value - v.fz / n_psi;
                let scale = 4.0 * r * (mu * mu + (lambda_0 + li).powi(2)).sqrt().max(1e-12);
                let own = kind(KIND_ANNULUS_INFLOW);
                b.d_li = (m.d_li - own[0] / n_psi).max(MIN_BALANCE_SLOPE * scale);
                for (k, u) in unknowns.iter().enumerate() {
                    let direct = if *u == Unknown::DiskAngle { m.d_lambda_0 * dl0_dalpha } else { 0.0 };
                    b.d_dense[k] = direct - thrust_dense[k] / n_psi;
                }
                out.annulus_merit += (b.h / scale).powi(2);
                for (q, sum_li) in weighted(&weights, &own).into_iter().enumerate() {
                    let f = sum_li / b.d_li;
                    out.schur_h[q] += f * b.h;
                    for k in 0..n {
                        out.schur[q][k] += f * b.d_dense[k];
                    }
                }
            }
        }
        out.area = area;
        let sums = &out.sums;
        let loads = &mut out.loads;
        loads.ct = sums[Sum::Ct as usize];
        loads.ch = sums[Sum::Ch as usize];
        loads.flap = [sums[Sum::M0 as usize], sums[Sum::M1c as usize], sums[Sum::M1s as usize]];
        loads.lambda_bar = mean_inflow(sums, area).0;
        loads.lambda_i_mean /= area;
        loads.reverse_fraction /= area;
        // A share of the same sum, summed apart: at most 1, not above by rounding.
        loads.stall_fraction = (loads.stall_fraction / q_area.max(1e-300)).min(1.0);
        if loads.max_alpha == f64::NEG_INFINITY {
            loads.max_alpha = 0.0;
        }
        out
    }

    /// Sets `field` to the starting inflow: Glauert's mean inflow (`kappa` 1) of `ct` on
    /// every annulus, with Drees' gradients of that mean inflow (none for `uniform`).
    pub fn initial_inflow(&self, s: &State, ct: f64, field: &mut Inflow) {
        let lambda_0 = self.lambda_0(s);
        let mean = glauert_inflow(ct, self.case.mu, lambda_0, 1.0);
        field.li.clear();
        field.li.resize(self.rings.len(), mean);
        (field.kx, field.ky) = match self.case.inflow {
            ForwardInflow::Uniform => (0.0, 0.0),
            _ => drees(self.case.mu, lambda_0 + mean),
        };
    }
}

/// The mean inflow ratio `lambda_bar` of a pass's sums and `d lambda_bar / d sums`: thrust
/// weighted (`LambdaThrust / Thrust`), or area weighted on an unloaded disk.
pub fn mean_inflow(sums: &[f64; N_SUMS], area: f64) -> (f64, [f64; N_SUMS]) {
    let mut d = [0.0; N_SUMS];
    let thrust = sums[Sum::Thrust as usize];
    if thrust > 1e-12 {
        let lt = sums[Sum::LambdaThrust as usize];
        d[Sum::LambdaThrust as usize] = 1.0 / thrust;
        d[Sum::Thrust as usize] = -lt / (thrust * thrust);
        (lt / thrust, d)
    } else {
        d[Sum::LambdaArea as usize] = 1.0 / area;
        (sums[Sum::LambdaArea as usize] / area, d)
    }
}
