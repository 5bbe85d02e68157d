//! The blade element and momentum balance of one annulus in axial flight at one inflow
//! angle, with the exact derivatives of its residual. Twin of
//! `shaders/common/element.wgsl`.
//!
//! Residual (Ning 2014, unknown the inflow angle `phi`):
//! `R = B - F L(lambda - lambda_c)`, blade-element loading `B = sigma u^2 cn / (8 r)`
//! minus the Prandtl factor times the momentum loading (`cpu::inflow::momentum_loading`),
//! both as `dCT/dr / (4 r)`.
//!
//! The derivatives are hand-written forward mode. Every quantity `X` carries two
//! partials: `X_p` along `phi` at constant angle of attack (through `sin phi`, `cos phi`,
//! the Prandtl factor and the local Mach number) and `X_a` along the angle of attack at
//! constant `phi` (through the polar). Since
//! `alpha = theta - phi`, `dR/dphi = R_p - R_a` (the Newton slope) and `dR/dtheta = R_a`
//! (what the trim's implicit differentiation needs), and the same for `B`.

use crate::cpu::inflow::momentum_loading;
use crate::cpu::polar::section;
use crate::model::blade::FoilBlend;
use crate::model::design::Design;
use std::f64::consts::PI;

/// Lower bound of `k'` in the swirl relation `a' = k'/(1 + k')` of [`swirl_ratio`]: keeps
/// `a' >= -1` in strongly windmilling annuli (deep descent), where the relation has a pole.
pub const SWIRL_K_MIN: f64 = -0.5;
/// Prandtl exponent `f` beyond which the loss factor is exactly 1.0 in f64: there
/// `(2/pi) e^-f < 2^-54`, so `1 - (2/pi) e^-f` rounds to 1 and `exp` need not be called.
pub const PRANDTL_F_ONE: f64 = 37.0;

/// One radial station: the fixed geometry of its annulus.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Station {
    /// Radius r = y/R of the midpoint.
    pub r: f64,
    /// Width dr of the annulus.
    pub dr: f64,
    /// Local solidity sigma(r).
    pub sigma: f64,
    /// Tip-loss exponent factor `(N/2)(1 - r)/r` (0: no tip loss).
    pub tip_k: f64,
    /// Hub-loss exponent factor `(N/2)(r - r0)/r0` (0: no hub loss).
    pub hub_k: f64,
    /// The airfoils of its section (a blade table's blend; the one polar otherwise).
    pub foil: FoilBlend,
}

/// The flow at one station for one inflow angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Element {
    /// Inflow angle [rad].
    pub phi: f64,
    /// Inflow ratio lambda = lambda_c + lambda_i.
    pub lambda: f64,
    /// Resultant velocity squared u^2 (non-dimensional).
    pub u2: f64,
    /// Angle of attack [rad].
    pub alpha: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Prandtl loss factor F.
    pub loss: f64,
    /// Normal force coefficient `cl cos phi - cd sin phi`.
    pub cn: f64,
    /// In-plane force coefficient `cl sin phi + cd cos phi`.
    pub cq: f64,
    /// Beyond a stall angle.
    pub stalled: bool,
    /// The empirical vortex-ring curve set the momentum loading.
    pub vortex_ring: bool,
}

/// An inflow angle with the sine and cosine the element uses (small-angle mode: `phi`
/// and 1). The default is 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angle {
    /// The angle [rad].
    pub phi: f64,
    /// `sin phi` (small-angle: `phi`).
    pub sin: f64,
    /// `cos phi` (small-angle: 1).
    pub cos: f64,
}

impl Default for Angle {
    fn default() -> Self {
        Angle { phi: 0.0, sin: 0.0, cos: 1.0 }
    }
}

/// Largest step that [`Angle::step`] takes by the addition formulas: there the
/// polynomials below are exact to rounding (the first terms left out, `dx^11/11!` and
/// `dx^10/10!`, are under `1e-20 |dx|`).
pub const SMALL_STEP: f64 = 1.0 / 16.0;
/// Steps up to this (most Newton corrections) need only the polynomials to `dx^5` and
/// `dx^6` (the terms left out are under `1e-21 |dx|`).
pub const NEWTON_STEP: f64 = 1.0 / 512.0;

impl Angle {
    /// `phi` with its sine and cosine (`sin_cos` skipped at 0, where it is `(0, 1)`).
    pub fn new(d: &Design, phi: f64) -> Angle {
        if d.small_angle || phi == 0.0 {
            Angle { phi, sin: phi, cos: 1.0 }
        } else {
            let (sin, cos) = phi.sin_cos();
            Angle { phi, sin, cos }
        }
    }

    /// `atan2(lambda, r)` with its sine and cosine from the same triangle (small-angle:
    /// `lambda / r`): one square root instead of `sin_cos`.
    pub fn of_inflow(d: &Design, lambda: f64, r: f64) -> Angle {
        if d.small_angle {
            return Angle::new(d, lambda / r);
        }
        let h = (r * r + lambda * lambda).sqrt();
        Angle { phi: lambda.atan2(r), sin: lambda / h, cos: r / h }
    }

    /// The angle `phi + dx`. Newton corrections, and the roots of neighbouring annuli or
    /// pitches, are close: for `|dx| <= SMALL_STEP` the sine and cosine follow from the
    /// addition formulas with the Taylor polynomials of `sin dx` and `cos dx` (a dozen
    /// products instead of a libm `sin_cos`, the same values to a few ulps); larger
    /// steps call `sin_cos`.
    #[inline]
    pub fn step(self, d: &Design, dx: f64) -> Angle {
        if d.small_angle || dx.abs() > SMALL_STEP {
            return Angle::new(d, self.phi + dx);
        }
        let x2 = dx * dx;
        if dx.abs() <= NEWTON_STEP {
            // dx - dx^3/3! + dx^5/5! and 1 - dx^2/2! + dx^4/4! - dx^6/6!.
            let sin_dx = dx * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0)));
            let cos_dx = 1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0)));
            return Angle {
                phi: self.phi + dx,
                sin: self.sin * cos_dx + self.cos * sin_dx,
                cos: self.cos * cos_dx - self.sin * sin_dx,
            };
        }
        // Horner forms of dx - dx^3/3! + ... + dx^9/9! and 1 - dx^2/2! + ... + dx^8/8!
        // (reciprocals as constants: products, not divisions).
        let sin_dx = dx
            * (1.0
                - x2 * (1.0 / 6.0)
                    * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0)))));
        let cos_dx = 1.0
            - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0) * (1.0 - x2 * (1.0 / 56.0))));
        Angle {
            phi: self.phi + dx,
            sin: self.sin * cos_dx + self.cos * sin_dx,
            cos: self.cos * cos_dx - self.sin * sin_dx,
        }
    }

    /// The angle `phi`, from this nearby one by [`Angle::step`].
    pub fn toward(self, d: &Design, phi: f64) -> Angle {
        let a = self.step(d, phi - self.phi);
        Angle { phi, ..a }
    }
}

/// The exact derivatives of the residual, of the blade-element loading and of the
/// element at one point, and how far from it they hold.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slopes {
    /// `dR/dphi` at constant pitch: the Newton slope.
    pub residual_phi: f64,
    /// `dR/dtheta` at constant `phi`.
    pub residual_theta: f64,
    /// `dB/dphi` at constant pitch (`dCT/dr = 4 r B`).
    pub blade_phi: f64,
    /// `dB/dtheta` at constant `phi`.
    pub blade_theta: f64,
    /// `d/dphi` at constant pitch of the element's values.
    pub el: ElementSlopes,
    /// Where the nearest slope jumps lie ([`Kinks::smooth`]).
    pub kinks: Kinks,
}

/// What locates the kinks of the residual along `phi` near a point: the slopes of the
/// polar, of the momentum branches and of the swirl guard jump there (or a flag
/// changes). Kept raw: [`Kinks::smooth`] divides only where a solve asks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kinks {
    /// The polar's distance to its nearest kink in angle of attack
    /// (`SectionLoads::smooth_alpha`).
    pub alpha: f64,
    /// Its distance to its nearest kink in Mach number, over `|dM/dphi|`.
    pub mach: f64,
    /// `d M / d phi`.
    pub mach_phi: f64,
    /// Its distance to its nearest kink in Reynolds number (`SectionLoads::smooth_re`).
    pub re: f64,
    /// `d Re / d phi`.
    pub re_phi: f64,
    /// Distance in `lambda_i` to the nearest momentum branch change (`lambda_i =
    /// -lambda_c / 2`, vortex ring / windmill brake; `lambda_i = 0`, where the
    /// vortex-ring flag may change); infinite in hover, where neither can be crossed.
    pub lambda: f64,
    /// `d lambda / d phi`.
    pub lambda_phi: f64,
}

impl Kinks {
    /// Distance along `phi` within which the residual and the element are smooth, to
    /// first order and with a margin: the polar's stall angles also move with the Mach
    /// number, so half its distance in angle.
    pub fn smooth(&self) -> f64 {
        (0.5 * self.alpha)
            .min(self.mach / self.mach_phi.abs())
            .min(self.re / self.re_phi.abs())
            .min(self.lambda / self.lambda_phi.abs())
    }
}

/// `d/dphi` at constant pitch of the values of an [`Element`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementSlopes {
    /// Of `lambda`.
    pub lambda: f64,
    /// Of `u^2`.
    pub u2: f64,
    /// Of `cl`.
    pub cl: f64,
    /// Of `cd`.
    pub cd: f64,
    /// Of `F`.
    pub loss: f64,
    /// Of `cn`.
    pub cn: f64,
    /// Of `cq`.
    pub cq: f64,
}

impl Element {
    /// The element at `phi + dx`, to first order in `dx` (`alpha` exactly, and the
    /// flags as here: `dx` lies within [`Slopes::smooth`]).
    pub fn advanced(&self, s: &ElementSlopes, dx: f64) -> Element {
        Element {
            phi: self.phi + dx,
            lambda: self.lambda + s.lambda * dx,
            u2: self.u2 + s.u2 * dx,
            alpha: self.alpha - dx,
            cl: self.cl + s.cl * dx,
            cd: self.cd + s.cd * dx,
            loss: self.loss + s.loss * dx,
            cn: self.cn + s.cn * dx,
            cq: self.cq + s.cq * dx,
            ..*self
        }
    }
}

/// The residual at one inflow angle, its exact derivatives (where asked for), and the
/// element.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Evaluation {
    /// Residual `R = B - F L`.
    pub residual: f64,
    /// Its derivatives (of the last evaluation that asked for them).
    pub slopes: Slopes,
    /// The inflow angle evaluated.
    pub angle: Angle,
    /// The flow there.
    pub el: Element,
}

/// Prandtl's loss factor `(2/pi) acos(exp(-k / |sin phi|))`, 1 where `k = 0`.
pub fn prandtl(k: f64, abs_sin_phi: f64) -> f64 {
    prandtl_slope(k, abs_sin_phi, 0.0).0
}

/// Prandtl's factor and its derivative along `phi`, given `d|sin phi|/dphi`: with
/// `f = k / |sin phi|`, `e = exp(-f)`: `de/dphi = e f (d|sin phi|/dphi) / |sin phi|` and
/// `dF/dphi = -(2/pi) (de/dphi) / sqrt(1 - e^2)`.
pub fn prandtl_slope(k: f64, abs_sin_phi: f64, dabs_sin_phi: f64) -> (f64, f64) {
    if k <= 0.0 || abs_sin_phi <= 1e-300 {
        return (1.0, 0.0);
    }
    let inv_sin = 1.0 / abs_sin_phi;
    let f = k * inv_sin;
    if f > PRANDTL_F_ONE {
        return (1.0, 0.0);
    }
    let e = (-f).exp();
    let de = e * f * dabs_sin_phi * inv_sin;
    if e < 1e-8 {
        // acos(e) = pi/2 - e - e^3/6 - ...: the cubic term is below f64 resolution here.
        return (1.0 - (2.0 / PI) * e, -(2.0 / PI) * de);
    }
    ((2.0 / PI) * e.acos(), -(2.0 / PI) * de / (1.0 - e * e).sqrt())
}

/// Blade element and momentum at inflow angle `phi`; returns the residual with the element.
pub fn element(d: &Design, st: &Station, theta: f64, phi: f64) -> (f64, Element) {
    let mut ev = Evaluation::default();
    evaluate::<false>(d, st, theta, Angle::new(d, phi), &mut ev);
    (ev.residual, ev.el)
}

/// Blade element and momentum at the inflow angle `at`, into `out`; with `SLOPES`, also
/// the residual's exact derivatives along `phi` and along the pitch (see the module doc
/// for the partials `_p` and `_a`), else `out.slopes` is left as it was (the values are
/// the same either way: the derivatives only read them). In place, so that a solve
/// keeps the slopes of its last point evaluated with them without copying them.
#[inline(always)]
pub fn evaluate<const SLOPES: bool>(d: &Design, st: &Station, theta: f64, at: Angle, out: &mut Evaluation) {
    let r = st.r;
    let (phi, sin_phi, cos_phi) = (at.phi, at.sin, at.cos);
    if !SLOPES && phi == 0.0 && d.lambda_c == 0.0 {
        return hover_zero_induction(d, st, theta, at, out);
    }
    // d sin / d phi and d cos / d phi (small-angle: sin phi = phi, cos phi = 1).
    let (ds, dc) = if d.small_angle { (1.0, 0.0) } else { (cos_phi, -sin_phi) };
    let alpha = theta - phi;
    let abs_sin = sin_phi.abs();
    let dabs_sin = if sin_phi < 0.0 { -ds } else { ds };
    let (f_tip, df_tip) = prandtl_slope(st.tip_k, abs_sin, dabs_sin);
    let (f_hub, df_hub) = prandtl_slope(st.hub_k, abs_sin, dabs_sin);
    let loss = f_tip * f_hub;
    let loss_p = df_tip * f_hub + f_tip * df_hub;
    // Local Mach from the resultant without swirl (swirl changes it by well under 1 %):
    // `M_tip r / |cos phi|`, so `dM/dphi = -M dcos / cos` where the floor does not bind.
    let cos_abs = cos_phi.abs();
    let mach = d.tip_mach() * r / cos_abs.max(1e-12);
    let mach_p = if cos_abs > 1e-12 { -mach * dc / cos_phi } else { 0.0 };
    // The Reynolds number from the same resultant: `Re = re_per_sigma sigma r / |cos phi|`,
    // proportional to the Mach number, so `dRe/dphi = Re dM/dphi / M`. Only a table reads
    // it (the parametric polar has no Reynolds number: its two divisions are skipped).
    let (re, re_p) = if d.table.is_some() {
        let re = d.re_per_sigma() * st.sigma * r / cos_abs.max(1e-12);
        (re, if cos_abs > 1e-12 { -re * dc / cos_phi } else { 0.0 })
    } else {
        (0.0, 0.0)
    };
    let sec = section(d, st.foil, alpha, mach, re);
    let (cl, cd) = (sec.cl, sec.cd);
    let (cl_p, cd_p) =
        (sec.dcl_dmach * mach_p + sec.dcl_dre * re_p, sec.dcd_dmach * mach_p + sec.dcd_dre * re_p);
    let (cl_a, cd_a) = (sec.dcl, sec.dcd);
    let (cn, cn_p, cn_a, cq, cq_p, cq_a) = if d.small_angle {
        (cl, cl_p, cl_a, cl * phi + cd, cl_p * phi + cl + cd_p, cl_a * phi + cd_a)
    } else {
        (
            cl * cos_phi - cd * sin_phi,
            cl_p * cos_phi + cl * dc - cd_p * sin_phi - cd * ds,
            cl_a * cos_phi - cd_a * sin_phi,
            cl * sin_phi + cd * cos_phi,
            cl_p * sin_phi + cl * ds + cd_p * cos_phi + cd * dc,
            cl_a * sin_phi + cd_a * cos_phi,
        )
    };
    // lambda = r tan phi, u^2 = r^2 / cos^2 phi (small-angle: r phi and r^2); swirl does
    // not enter the element (docs/physics.md, "Swirl": its loss is added to the power).
    let (lambda, lambda_p, u2, u2_p) = if d.small_angle {
        (r * phi, r, r * r, 0.0)
    } else {
        // The values as the element has always computed them (the solve's bracket search
        // reproduces its earlier roots bit for bit); the slopes with the reciprocal.
        let lambda = r * sin_phi / cos_phi;
        let u2 = r * r / (cos_phi * cos_phi);
        let inv_cos = 1.0 / cos_phi;
        (lambda, (r * ds - lambda * dc) * inv_cos, u2, -2.0 * u2 * dc * inv_cos)
    };
    let k_blade = st.sigma / (8.0 * r);
    let blade = st.sigma * u2 * cn / (8.0 * r);
    let blade_p = k_blade * (u2_p * cn + u2 * cn_p);
    let blade_a = k_blade * (u2 * cn_a);
    let mom = momentum_loading(lambda - d.lambda_c, d.lambda_c);
    let residual = blade - loss * mom.loading;
    let residual_p = blade_p - loss_p * mom.loading - loss * mom.slope * lambda_p;
    // At constant phi, lambda does not move: the momentum term has no alpha partial.
    let residual_a = blade_a;
    let el = Element {
        phi,
        lambda,
        u2,
        alpha,
        cl,
        cd,
        loss,
        cn,
        cq,
        stalled: sec.stalled,
        vortex_ring: mom.vortex_ring,
    };
    (out.residual, out.angle, out.el) = (residual, at, el);
    if !SLOPES {
        // The partials above are then dead code: the compiler drops them.
        return;
    }
    let lambda_phi = lambda_p;
    let lambda_i = lambda - d.lambda_c;
    let kinks = Kinks {
        alpha: sec.smooth_alpha,
        mach: sec.smooth_mach,
        mach_phi: mach_p,
        re: sec.smooth_re,
        re_phi: re_p,
        lambda: if d.lambda_c != 0.0 {
            (lambda_i + 0.5 * d.lambda_c).abs().min(lambda_i.abs())
        } else {
            f64::INFINITY
        },
        lambda_phi,
    };
    out.slopes = Slopes {
        residual_phi: residual_p - residual_a,
        residual_theta: residual_a,
        blade_phi: blade_p - blade_a,
        blade_theta: blade_a,
        el: ElementSlopes {
            lambda: lambda_phi,
            u2: u2_p,
            cl: cl_p - cl_a,
            cd: cd_p - cd_a,
            loss: loss_p,
            cn: cn_p - cn_a,
            cq: cq_p - cq_a,
        },
        kinks,
    };
}

/// The swirl ratio `a'` at element `el` of station `st` (docs/physics.md, "Swirl"): the
/// tangential induction of the blades' bound circulation, `a' = k'/(1 + k')` with
/// `k' = sigma cl / (8 r F cos phi)` (held at `SWIRL_K_MIN`); 0 without swirl and in the
/// textbook mode. WGSL twin: `swirl_ratio`.
pub fn swirl_ratio(d: &Design, st: &Station, el: &Element) -> f64 {
    if !d.swirl || d.small_angle {
        return 0.0;
    }
    let denom = 8.0 * st.r * el.loss * el.phi.cos();
    if denom > 1e-300 {
        let k = (st.sigma * el.cl / denom).max(SWIRL_K_MIN);
        k / (1.0 + k)
    } else {
        0.0
    }
}

/// `dCP/dr` of the wake's rotation at element `el` of station `st`: the kinetic energy of
/// the far wake's swirl `2 a' Omega r` carried by the annulus' mass flow,
/// `4 F |lambda| a'^2 r^3` (0 without swirl). WGSL twin: `swirl_loss`.
pub fn swirl_loss(d: &Design, st: &Station, el: &Element) -> f64 {
    let a = swirl_ratio(d, st, el);
    4.0 * el.loss * el.lambda.abs() * a * a * st.r * st.r * st.r
}

/// [`evaluate`] without slopes at `phi = 0` in hover: `sin phi = 0`, `cos phi = 1`, `F = 1`, `lambda = 0`, `u^2 = r^2`
/// and no momentum loading, so the residual
/// is the blade-element loading `sigma r^2 cl / (8 r)` alone: the values of the general
/// path, without its arithmetic (every annulus solve in hover starts here).
fn hover_zero_induction(d: &Design, st: &Station, theta: f64, at: Angle, out: &mut Evaluation) {
    let r = st.r;
    let alpha = theta - at.phi;
    let re = if d.table.is_some() { d.re_per_sigma() * st.sigma * r } else { 0.0 };
    let sec = section(d, st.foil, alpha, d.tip_mach() * r, re);
    let u2 = r * r;
    let el = Element {
        phi: at.phi,
        lambda: r * at.sin,
        u2,
        alpha,
        cl: sec.cl,
        cd: sec.cd,
        loss: 1.0,
        cn: sec.cl,
        cq: sec.cd,
        stalled: sec.stalled,
        vortex_ring: false,
    };
    (out.residual, out.angle, out.el) = (st.sigma * u2 * sec.cl / (8.0 * r), at, el);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::design::testing::{default_params, hover_options};
    use crate::model::options::Options;
    use crate::model::params::Param;

    fn design(swirl: bool, small_angle: bool, climb: f64) -> Design<'static> {
        let mut p = default_params();
        p[Param::RadiusM.index()] = 8.0;
        p[Param::Blades.index()] = 4.0;
        p[Param::Solidity.index()] = 0.08;
        p[Param::TipSpeedMps.index()] = 220.0;
        p[Param::CollectiveDeg.index()] = 8.0;
        p[Param::ClimbSpeedMps.index()] = climb;
        let o = Options { swirl, compressibility: !small_angle, small_angle, ..hover_options() };
        Design::new(&p, &o)
    }

    /// The residual's slopes along phi and the pitch, and the element's along phi, against
    /// central differences: attached and stalled, climb and descent (the vortex-ring
    /// range), with swirl and in small-angle mode.
    #[test]
    fn slopes_are_the_derivatives_of_the_values() {
        let st = Station { r: 0.8, dr: 0.05, sigma: 0.08, tip_k: 2.0 * 0.2 / 0.8, ..Station::default() };
        let h = 1e-7;
        for (swirl, small, climb) in [
            (false, false, 0.0),
            (true, false, 0.0),
            (false, true, 0.0),
            (false, false, -8.0),
            (false, false, 10.0),
        ] {
            let d = design(swirl, small, climb);
            for &(theta, phi) in &[(0.14, 0.06), (0.4, 0.05), (0.1, -0.02), (0.3, 0.2)] {
                let at = |x: f64| {
                    let mut ev = Evaluation::default();
                    evaluate::<true>(&d, &st, theta, Angle::new(&d, x), &mut ev);
                    ev
                };
                let at_theta = |t: f64| {
                    let mut ev = Evaluation::default();
                    evaluate::<true>(&d, &st, t, Angle::new(&d, phi), &mut ev);
                    ev
                };
                let ev = at(phi);
                let (up, down) = (at(phi + h), at(phi - h));
                let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
                let close = |x: f64, y: f64| (x - y).abs() <= 1e-5 * (1e-3 + y.abs());
                let what = format!("swirl {swirl} small {small} climb {climb} at theta {theta}, phi {phi}");
                assert!(close(ev.slopes.residual_phi, fd(up.residual, down.residual)), "R_phi {what}");
                let (tu, td) = (at_theta(theta + h), at_theta(theta - h));
                assert!(close(ev.slopes.residual_theta, fd(tu.residual, td.residual)), "R_theta {what}");
                let blade = |e: &Evaluation| st.sigma * e.el.u2 * e.el.cn / (8.0 * st.r);
                assert!(close(ev.slopes.blade_phi, fd(blade(&up), blade(&down))), "B_phi {what}");
                assert!(close(ev.slopes.blade_theta, fd(blade(&tu), blade(&td))), "B_theta {what}");
                let s = ev.slopes.el;
                assert!(close(s.lambda, fd(up.el.lambda, down.el.lambda)), "lambda {what}");
                assert!(close(s.u2, fd(up.el.u2, down.el.u2)), "u2 {what}");
                assert!(close(s.cn, fd(up.el.cn, down.el.cn)), "cn {what}");
                assert!(close(s.cq, fd(up.el.cq, down.el.cq)), "cq {what}");
                assert!(close(s.loss, fd(up.el.loss, down.el.loss)), "loss {what}");
                // Value-only evaluations give the same values.
                let mut v = Evaluation::default();
                evaluate::<false>(&d, &st, theta, Angle::new(&d, phi), &mut v);
                assert_eq!(v.residual, ev.residual);
            }
        }
    }

    /// The angle stepped by the addition formulas against `sin_cos`.
    #[test]
    fn angle_steps_match_sin_cos() {
        let d = design(false, false, 0.0);
        for &dx in &[1e-9, 1e-4, -1.9e-3, 0.01, -0.06] {
            let a = Angle::new(&d, 0.3).step(&d, dx);
            let (sin, cos) = (0.3 + dx).sin_cos();
            assert!((a.sin - sin).abs() < 4e-16 && (a.cos - cos).abs() < 4e-16, "dx {dx}");
        }
    }
}
