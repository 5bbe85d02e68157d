//! Forward-flight inflow: Glauert's momentum equation (mean inflow, and per annulus for
//! `inflow = "bemt"`) and Drees' first-harmonic variation (physics.md, "Forward flight").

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
/// (the same flow seen from below).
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
    if mu <= 0.0 {
        return (0.0, 0.0);
    }
    let lambda_bar = lambda_bar.max(0.0);
    let h = (mu * mu + lambda_bar * lambda_bar).sqrt();
    let tan_half = mu / (h + lambda_bar);
    ((4.0 / 3.0) * (tan_half - 1.8 * mu * h), -2.0 * mu)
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
}
