// Momentum theory of one annulus in every axial flow state: normal working state,
// vortex ring / turbulent wake (empirical curve), windmill brake.
// Twin of `src/cpu/inflow.rs`; see there for the formulas.

// M(x) and dM/dx (twin of the tuple returned by `vrs_curve`).
struct VrsPoint {
    m: f32,
    dm: f32,
}

// Momentum loading, its slope along lambda_i, and whether the empirical range was used
// (twin of `Momentum`).
struct MomentumLoading {
    loading: f32,
    slope: f32,
    vortex_ring: bool,
}

// The raw empirical polynomial 1 + k1 x + ... + k4 x^4.
fn vrs_poly(x: f32) -> f32 {
    return 1.0 + x * (VRS_K[0] + x * (VRS_K[1] + x * (VRS_K[2] + x * VRS_K[3])));
}

// Derivative of `vrs_poly`.
fn vrs_poly_dx(x: f32) -> f32 {
    return VRS_K[0] + x * (2.0 * VRS_K[1] + x * (3.0 * VRS_K[2] + x * 4.0 * VRS_K[3]));
}

// M(x) and dM/dx on the vortex-ring range -2 <= x <= 0.
fn vrs_curve(x: f32) -> VrsPoint {
    let mismatch = vrs_poly(-2.0) - 1.0;
    var m = vrs_poly(x);
    var dm = vrs_poly_dx(x);
    if x < VRS_FADE_START {
        let width = -2.0 - VRS_FADE_START;
        let t = (x - VRS_FADE_START) / width;
        m -= mismatch * t * t * (3.0 - 2.0 * t);
        dm -= mismatch * 6.0 * t * (1.0 - t) / width;
    }
    return VrsPoint(m, dm);
}

// M(x) = lambda_i / lambda_h in every state.
fn induced_ratio(x: f32) -> f32 {
    if x >= 0.0 {
        // -x/2 + sqrt(x^2/4 + 1), written as its reciprocal 1 / (x/2 + sqrt(x^2/4 + 1)):
        // the same value without the cancellation that zeroes it in f32 at large x.
        let h = 0.5 * x;
        return 1.0 / (h + sqrt(h * h + 1.0));
    } else if x <= -2.0 {
        // -x/2 - sqrt(x^2/4 - 1) = 1 / (-x/2 + sqrt(x^2/4 - 1)), for the same reason.
        let h = -0.5 * x;
        return 1.0 / (h + sqrt(max(h * h - 1.0, 0.0)));
    }
    return vrs_curve(x).m;
}

// Solves x / M(x) = rho for x on the vortex-ring range (-2 < rho < 0). Safeguarded Newton.
fn vrs_invert(rho: f32) -> f32 {
    var lo = -2.0;
    var hi = 0.0;
    var x = rho;
    for (var it = 0u; it < 40u; it++) {
        let c = vrs_curve(x);
        let g = x - rho * c.m;
        if g > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        // The CPU relies on a non-finite Newton step failing the bracket test; WGSL
        // gives no such guarantee, so a vanishing derivative goes to bisection explicitly.
        let den = 1.0 - rho * c.dm;
        var next = 0.5 * (lo + hi);
        if abs(den) > 1e-12 {
            let newton = x - g / den;
            if newton > lo && newton < hi {
                next = newton;
            }
        }
        // f32: 1e-6 instead of the CPU's 1e-15 (x is O(1), its ulp ~2e-7).
        if abs(next - x) <= 1e-6 {
            return next;
        }
        x = next;
    }
    return x;
}

// Momentum loading L = dCT/dr / (4 F r) of an annulus with induced inflow `lambda_i` at
// climb inflow `lambda_c`, and its slope (see `cpu::inflow::momentum_loading`).
fn momentum_loading(lambda_i: f32, lambda_c: f32) -> MomentumLoading {
    if lambda_i == 0.0 {
        return MomentumLoading(0.0, abs(lambda_c), false);
    }
    let s = sign(lambda_i);
    let li = abs(lambda_i);
    let lc = s * lambda_c;
    if lc >= 0.0 {
        return MomentumLoading(s * li * (lc + li), lc + 2.0 * li, false);
    } else if lc <= -2.0 * li {
        return MomentumLoading(-s * li * (lc + li), -(lc + 2.0 * li), false);
    }
    let x = vrs_invert(lc / li);
    let c = vrs_curve(x);
    // M >= 1 on the vortex-ring range, and M - x M' = M^2 d(x/M)/dx > 0: the guards never
    // bind.
    let lh = li / max(c.m, 1e-6);
    return MomentumLoading(s * lh * lh, 2.0 * lh / max(c.m - x * c.dm, 1e-6), true);
}

// Ideal (uniform, no tip loss) induced inflow at thrust `ct > 0` and climb inflow
// `lambda_c`. lambda_h is floored at 1e-15 so that x = lambda_c / lambda_h stays finite
// (and x^2 in range) in f32; the CPU calls this only with ct > 0 as well.
fn ideal_induced_inflow(ct: f32, lambda_c: f32) -> f32 {
    let lh = max(sqrt(0.5 * max(ct, 0.0)), 1e-15);
    return lh * induced_ratio(lambda_c / lh);
}
