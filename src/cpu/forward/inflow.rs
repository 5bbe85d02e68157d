//! Forward-flight inflow: Glauert's momentum equation (mean inflow, and per annulus for
//! `inflow = "bemt"`) and Drees' first-harmonic variation (docs/physics.md, "Inflow models"),
//! each with the derivatives the coupled Newton solve of `trim` needs.

use crate::cpu::element::prandtl_slope;

/// Glauert's induced power factor `kappa_f` of `inflow = "glauert"` and `"uniform"`.
pub const KAPPA_F: f64 = 1.15;
/// Iteration bound of the Glauert Newton solve.
pub const MAX_GLAUERT_ITER: u32 = 100;

/// Glauert's induced inflow `lambda_i` solving
/// `lambda_i sqrt(mu^2 + (lambda_0 + lambda_i)^2) = kappa ct / 2`, with
/// `lambda_0 = mu tan(alpha_tpp) + lambda_c` the inflow without induction.
///
/// Newton, safeguarded by bisection in a bracket that always holds the root of the
/// sign of `ct`: `[0, |lambda_0| + sqrt(kappa |ct| / 2)]`. A negative `ct` gives upwash
/// (the same flow seen from below). The trim's starting inflow.
pub fn glauert_inflow(ct: f64, mu: f64, lambda_0: f64, kappa: f64) -> f64 {
    if ct == 0.0 {
        return 0.0;
    }
    let s = ct.signum();
    let target = 0.5 * kappa * ct.abs();
    let l0 = s * lambda_0;
    // g(x) = x sqrt(mu^2 + (l0 + x)^2) - target: g(0) < 0, g(hi) >= 0.
    let g = |x: f64| {
        let h = (mu * mu + (l0 + x) * (l0 + x)).sqrt();
        (x * h - target, h + if h > 0.0 { x * (l0 + x) / h } else { 0.0 })
    };
    let (mut lo, mut hi) = (0.0, l0.abs() + target.sqrt());
    // Start from the larger of the hover and the high-speed estimates.
    let mut x = target.sqrt().max(target / (mu * mu + l0 * l0).sqrt().max(1e-300)).min(hi);
    for _ in 0..MAX_GLAUERT_ITER {
        let (f, df) = g(x);
        if f == 0.0 {
            break;
        }
        if f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let mut next = if df > 0.0 { x - f / df } else { 0.5 * (lo + hi) };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - x).abs() <= 1e-16 * x.abs().max(1e-300) || hi - lo <= 1e-17 {
            x = next;
            break;
        }
        x = next;
    }
    s * x
}

/// Drees' first-harmonic inflow gradients `(kx, ky)`:
/// `lambda_i(r, psi) = lambda_i (1 + kx r cos psi + ky r sin psi)`, with
/// `kx = (4/3)(tan(chi/2) - 1.8 mu^2 / sin chi)`, `ky = -2 mu` and the wake skew
/// `chi = atan2(mu, lambda_bar)`. Written with `h = sqrt(mu^2 + lambda_bar^2)`:
/// `tan(chi/2) = mu / (h + lambda_bar)`, `mu^2 / sin chi = mu h`, so both terms go to 0
/// with `mu` and nothing divides by zero. The skew is limited to 90 deg (`lambda_bar`
/// taken as at least 0): with `lambda_bar < 0` the wake goes up through the disk, where
/// Drees' fit does not apply and `tan(chi/2)` grows without bound.
pub fn drees(mu: f64, lambda_bar: f64) -> (f64, f64) {
    (drees_kx(mu, lambda_bar).0, if mu <= 0.0 { 0.0 } else { -2.0 * mu })
}

/// Drees' `kx` (see [`drees`]) and its derivative `d kx / d lambda_bar` (0 where the skew
/// limit holds `lambda_bar` at 0, and at `mu = 0`).
pub fn drees_kx(mu: f64, lambda_bar: f64) -> (f64, f64) {
    if mu <= 0.0 {
        return (0.0, 0.0);
    }
    let limited = lambda_bar < 0.0;
    let lambda_bar = lambda_bar.max(0.0);
    let h = (mu * mu + lambda_bar * lambda_bar).sqrt();
    let tan_half = mu / (h + lambda_bar);
    let kx = (4.0 / 3.0) * (tan_half - 1.8 * mu * h);
    if limited {
        return (kx, 0.0);
    }
    // d h / d lambda_bar = lambda_bar / h; d tan_half = -tan_half (dh + 1) / (h + lambda_bar).
    let dh = lambda_bar / h;
    let d_tan_half = -tan_half * (dh + 1.0) / (h + lambda_bar);
    (kx, (4.0 / 3.0) * (d_tan_half - 1.8 * mu * dh))
}

/// Glauert's momentum of one annulus, `4 F lambda_i sqrt(mu^2 + lambda^2) r` per unit span
/// (the azimuth-mean `dCT/dr` it must carry), with `lambda = lambda_0 + lambda_i` and `F`
/// Prandtl's factor of the annulus' mean inflow angle `atan(lambda / r)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnnulusMomentum {
    /// The momentum thrust per unit span.
    pub value: f64,
    /// Its derivative with respect to `lambda_i` (at fixed `lambda_0`).
    pub d_li: f64,
    /// Its derivative with respect to `lambda_0` (at fixed `lambda_i`).
    pub d_lambda_0: f64,
}

/// [`AnnulusMomentum`] at radius `r` with loss exponents `tip_k`, `hub_k`
/// (`cpu::annulus::Station`), advance ratio `mu`; `small_angle`: `|sin phi| = |lambda / r|`.
pub fn annulus_momentum(
    r: f64,
    tip_k: f64,
    hub_k: f64,
    mu: f64,
    lambda_0: f64,
    li: f64,
    small_angle: bool,
) -> AnnulusMomentum {
    let lambda = lambda_0 + li;
    let (abs_sin, d_sin) = if small_angle {
        ((lambda / r).abs(), lambda.signum() / r)
    } else {
        let rad = (r * r + lambda * lambda).sqrt();
        (lambda.abs() / rad, lambda.signum() * r * r / (rad * rad * rad))
    };
    let (ft, dft) = prandtl_slope(tip_k, abs_sin, d_sin);
    let (fh, dfh) = prandtl_slope(hub_k, abs_sin, d_sin);
    let loss = ft * fh;
    let d_loss = dft * fh + ft * dfh;
    let q = (mu * mu + lambda * lambda).sqrt();
    let dq = if q > 0.0 { lambda / q } else { 0.0 };
    let value = 4.0 * loss * li * q * r;
    let d_lambda_0 = 4.0 * r * li * (d_loss * q + loss * dq);
    AnnulusMomentum { value, d_li: 4.0 * r * loss * q + d_lambda_0, d_lambda_0 }
}

/// Prandtl's factor `F` that [`annulus_momentum`] applies to an annulus at radius `r` of
/// mean inflow ratio `lambda` (its value alone).
pub fn annulus_loss(r: f64, tip_k: f64, hub_k: f64, lambda: f64, small_angle: bool) -> f64 {
    let abs_sin =
        if small_angle { (lambda / r).abs() } else { lambda.abs() / (r * r + lambda * lambda).sqrt() };
    prandtl_slope(tip_k, abs_sin, 0.0).0 * prandtl_slope(hub_k, abs_sin, 0.0).0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hover_limit_and_high_speed_limit() {
        let ct = 0.0064;
        assert!((glauert_inflow(ct, 0.0, 0.0, 1.0) - (ct / 2.0).sqrt()).abs() < 1e-16);
        // High speed: lambda_i -> CT / (2 mu).
        let li = glauert_inflow(ct, 0.4, 0.0, 1.0);
        assert!((li - ct / 0.8).abs() / li < 2e-3);
        assert_eq!(glauert_inflow(-ct, 0.2, -0.01, 1.15), -glauert_inflow(ct, 0.2, 0.01, 1.15));
    }

    #[test]
    fn drees_vanishes_in_hover() {
        assert_eq!(drees(0.0, 0.05), (0.0, 0.0));
        let (kx, ky) = drees(0.3, 0.02);
        assert!(kx > 0.5 && kx < 1.5, "{kx}");
        assert_eq!(ky, -0.6);
        // Skew beyond 90 deg is limited: an upward mean inflow is taken as edgewise flow.
        assert_eq!(drees(0.03, -0.05), drees(0.03, 0.0));
        assert!(drees(0.03, 0.0).0.is_finite());
    }

    /// Every derivative against a central difference of its value.
    #[test]
    fn derivatives_are_the_slopes_of_the_values() {
        let h = 1e-7;
        for &(mu, lb) in &[(0.05, 0.03), (0.3, 0.01), (0.4, 0.08), (0.1, 1e-4)] {
            let (_, d) = drees_kx(mu, lb);
            let fd = (drees_kx(mu, lb + h).0 - drees_kx(mu, lb - h).0) / (2.0 * h);
            assert!((d - fd).abs() < 1e-6 * (1.0 + fd.abs()), "drees at {mu}, {lb}: {d} vs {fd}");
        }
        for &(k, s) in &[(0.5, 0.05), (2.0, 0.08), (0.05, 0.3), (40.0, 0.5)] {
            let (_, d) = prandtl_slope(k, s, 1.0);
            let fd = (prandtl_slope(k, s + h, 0.0).0 - prandtl_slope(k, s - h, 0.0).0) / (2.0 * h);
            assert!((d - fd).abs() < 1e-5 * (1.0 + fd.abs()), "prandtl at {k}, {s}: {d} vs {fd}");
        }
        for small in [false, true] {
            for &(mu, l0, li) in
                &[(0.0, 0.0, 0.05), (0.2, 0.01, 0.02), (0.35, -0.03, 0.015), (0.1, 0.02, -0.01)]
            {
                let m = |l0: f64, li: f64| annulus_momentum(0.93, 0.15, 0.0, mu, l0, li, small).value;
                let a = annulus_momentum(0.93, 0.15, 0.0, mu, l0, li, small);
                let fd_li = (m(l0, li + h) - m(l0, li - h)) / (2.0 * h);
                let fd_l0 = (m(l0 + h, li) - m(l0 - h, li)) / (2.0 * h);
                assert!((a.d_li - fd_li).abs() < 1e-6, "d_li at {mu}, {l0}, {li}: {} vs {fd_li}", a.d_li);
                assert!((a.d_lambda_0 - fd_l0).abs() < 1e-6, "d_l0 at {mu}, {l0}, {li}");
            }
        }
    }
}
