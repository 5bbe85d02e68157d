//! Momentum theory of one annulus in every axial flow state: normal working state,
//! vortex ring / turbulent wake (empirical curve), windmill brake.
//! Twin of `shaders/common/inflow.wgsl`.
//!
//! Everything is written with `x = lambda_c / lambda_h` and `M(x) = lambda_i / lambda_h`,
//! `lambda_h` the hover inflow of the loading (`dCT/dr = 4 F r lambda_h^2`):
//! - `x >= 0`: `M = -x/2 + sqrt(x^2/4 + 1)` (climb momentum);
//! - `x <= -2`: `M = -x/2 - sqrt(x^2/4 - 1)` (windmill brake momentum);
//! - between: Leishman's fit to Castles & Gray, `1 + k1 x + k2 x^2 + k3 x^3 + k4 x^4`, with
//!   its 2.6 % mismatch at `x = -2` faded out over `-2 <= x <= -1.8` so that `M` is
//!   continuous at both ends of the range (the fit is used unchanged on `-1.8 <= x <= 0`).
//!
//! A negatively loaded annulus (upwash) is the same flow seen from below: signs of
//! `lambda_i` and `lambda_c` flip together.

/// Coefficients `k1..k4` of the empirical vortex-ring curve.
pub const VRS_K: [f64; 4] = [-1.125, -1.372, -1.718, -0.655];
/// Start of the fade that joins the empirical curve to the windmill brake state.
pub const VRS_FADE_START: f64 = -1.8;

/// The raw empirical polynomial `1 + k1 x + ... + k4 x^4`.
fn vrs_poly(x: f64) -> f64 {
    1.0 + x * (VRS_K[0] + x * (VRS_K[1] + x * (VRS_K[2] + x * VRS_K[3])))
}

/// Derivative of [`vrs_poly`].
fn vrs_poly_dx(x: f64) -> f64 {
    VRS_K[0] + x * (2.0 * VRS_K[1] + x * (3.0 * VRS_K[2] + x * 4.0 * VRS_K[3]))
}

/// `M(x)` and `dM/dx` on the vortex-ring range `-2 <= x <= 0`.
pub fn vrs_curve(x: f64) -> (f64, f64) {
    let mismatch = vrs_poly(-2.0) - 1.0;
    let mut m = vrs_poly(x);
    let mut dm = vrs_poly_dx(x);
    if x < VRS_FADE_START {
        let width = -2.0 - VRS_FADE_START;
        let t = (x - VRS_FADE_START) / width;
        m -= mismatch * t * t * (3.0 - 2.0 * t);
        dm -= mismatch * 6.0 * t * (1.0 - t) / width;
    }
    (m, dm)
}

/// `M(x) = lambda_i / lambda_h` in every state.
pub fn induced_ratio(x: f64) -> f64 {
    if x >= 0.0 {
        -0.5 * x + (0.25 * x * x + 1.0).sqrt()
    } else if x <= -2.0 {
        -0.5 * x - (0.25 * x * x - 1.0).max(0.0).sqrt()
    } else {
        vrs_curve(x).0
    }
}

/// Solves `x / M(x) = rho` for `x` on the vortex-ring range (`-2 < rho < 0`), where
/// `x / M(x)` rises monotonically from -2 to 0. Safeguarded Newton.
fn vrs_invert(rho: f64) -> f64 {
    let (mut lo, mut hi) = (-2.0, 0.0);
    let mut x = rho;
    for _ in 0..40 {
        let (m, dm) = vrs_curve(x);
        // h(x) = x / M(x) - rho rises monotonically on the range.
        let h = x / m - rho;
        if h.abs() <= 1e-15 {
            return x;
        }
        if h > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let mut next = x - h * m * m / (m - x * dm);
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - x).abs() <= 1e-15 {
            return next;
        }
        x = next;
    }
    x
}

/// Momentum loading of an annulus with its slope along the induced inflow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Momentum {
    /// `L = dCT/dr / (4 F r)`.
    pub loading: f64,
    /// `dL / d lambda_i` at constant `lambda_c`.
    pub slope: f64,
    /// The empirical vortex-ring range was used.
    pub vortex_ring: bool,
}

/// Momentum loading `L = dCT/dr / (4 F r)` of an annulus with induced inflow `lambda_i`
/// at climb inflow `lambda_c`, and its slope. With `li = |lambda_i|`, `lc = lambda_c`
/// signed like `lambda_i`: `L = lambda_i (lc + li)` (normal state, slope `lc + 2 li`),
/// `-lambda_i (lc + li)` (windmill brake, slope `-(lc + 2 li)`); on the vortex-ring range
/// `L = +-lambda_h^2` with `lc = x lambda_h`, `li = M(x) lambda_h`, so at constant `lc`
/// `d lambda_h / d li = 1 / (M - x M')` and the slope is `2 lambda_h / (M - x M')` (the
/// same formula gives `lc + 2 li` in the normal state). At `lambda_i = 0` every branch
/// meets with slope `|lambda_c|`.
#[inline]
pub fn momentum_loading(lambda_i: f64, lambda_c: f64) -> Momentum {
    if lambda_i == 0.0 {
        return Momentum { loading: 0.0, slope: lambda_c.abs(), vortex_ring: false };
    }
    let s = lambda_i.signum();
    let li = lambda_i.abs();
    let lc = s * lambda_c;
    if lc >= 0.0 {
        Momentum { loading: s * li * (lc + li), slope: lc + 2.0 * li, vortex_ring: false }
    } else if lc <= -2.0 * li {
        Momentum { loading: -s * li * (lc + li), slope: -(lc + 2.0 * li), vortex_ring: false }
    } else {
        let x = vrs_invert(lc / li);
        let (m, dm) = vrs_curve(x);
        let lh = li / m;
        Momentum { loading: s * lh * lh, slope: 2.0 * lh / (m - x * dm), vortex_ring: true }
    }
}

/// Ideal (uniform, no tip loss) induced inflow of a rotor at thrust `ct > 0` and climb
/// inflow `lambda_c`: `lambda_h M(lambda_c / lambda_h)`, `lambda_h = sqrt(CT/2)`.
pub fn ideal_induced_inflow(ct: f64, lambda_c: f64) -> f64 {
    let lh = (0.5 * ct).sqrt();
    lh * induced_ratio(lambda_c / lh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_is_continuous_at_both_ends() {
        assert!((induced_ratio(-1e-12) - induced_ratio(0.0)).abs() < 1e-9);
        assert!((induced_ratio(-2.0 + 1e-12) - induced_ratio(-2.0)).abs() < 1e-9);
        assert!((induced_ratio(-2.0) - 1.0).abs() < 1e-12);
        // The unchanged empirical fit on most of the range.
        assert!((induced_ratio(-1.0) - (1.0 + 1.125 - 1.372 + 1.718 - 0.655)).abs() < 1e-12);
    }

    #[test]
    fn loading_inverts_the_curve_in_every_state() {
        for &x in &[2.0, 0.5, 0.0, -0.3, -1.0, -1.7, -1.9, -2.0, -2.5, -4.0] {
            let lh = 0.07;
            let li = lh * induced_ratio(x);
            let l = momentum_loading(li, x * lh).loading;
            assert!((l - lh * lh).abs() < 1e-14, "x = {x}: {l} vs {}", lh * lh);
            // Upwash: the same flow seen from below.
            let l = momentum_loading(-li, -x * lh).loading;
            assert!((l + lh * lh).abs() < 1e-14);
        }
    }

    /// The slope against central differences of the loading in every state, both signs
    /// of the loading (away from the kinks at `x = 0`, `-1.8` and `-2`).
    #[test]
    fn slope_is_the_derivative_of_the_loading() {
        let lh = 0.05;
        for &x in &[3.0, 0.7, -0.4, -1.0, -1.6, -1.9, -2.6, -5.0] {
            for sign in [1.0, -1.0] {
                let li = sign * lh * induced_ratio(x);
                let lc = sign * x * lh;
                let h = 1e-7 * li.abs();
                let m = momentum_loading(li, lc);
                let up = momentum_loading(li + h, lc).loading;
                let down = momentum_loading(li - h, lc).loading;
                let fd = (up - down) / (2.0 * h);
                assert!((m.slope - fd).abs() < 1e-6 * fd.abs(), "x = {x}, sign {sign}: {} vs {fd}", m.slope);
            }
        }
        // Zero induction: every branch meets with slope |lambda_c|.
        assert_eq!(momentum_loading(0.0, -0.03).slope, 0.03);
        let h = 1e-9;
        let fd = (momentum_loading(h, 0.03).loading - momentum_loading(-h, 0.03).loading) / (2.0 * h);
        assert!((fd - 0.03).abs() < 1e-6);
    }

    #[test]
    fn climb_momentum_closed_form() {
        let (ct, lc) = (0.006, 0.03);
        let lambda = lc + ideal_induced_inflow(ct, lc);
        let expect = lc / 2.0 + ((lc / 2.0).powi(2) + ct / 2.0).sqrt();
        assert!((lambda - expect).abs() < 1e-15);
    }
}
