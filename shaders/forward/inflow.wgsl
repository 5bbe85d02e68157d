// Forward-flight inflow: Glauert's momentum equation and Drees' first-harmonic variation,
// with the derivatives the coupled Newton solve needs. Twin of `src/cpu/forward/inflow.rs`
// (same names); `KAPPA_F` and `MAX_GLAUERT_ITER` come from Rust in the generated prelude.

// Relative step that ends the Glauert Newton solve (CPU 1e-16: below f32's resolution).
const GLAUERT_REL_STEP: f32 = 2e-7;

// Largest magnitude counted as finite: a value beyond it (or a NaN, for which every
// comparison is false) is treated as the CPU treats a non-finite one.
fn finite(v: f32) -> bool {
    return abs(v) <= 3.0e38;
}

// Glauert's induced inflow lambda_i solving
// lambda_i sqrt(mu^2 + (lambda_0 + lambda_i)^2) = kappa ct / 2: Newton safeguarded by
// bisection in [0, |lambda_0| + sqrt(kappa |ct| / 2)] (for the sign of ct).
fn glauert_inflow(ct: f32, mu: f32, lambda_0: f32, kappa: f32) -> f32 {
    if ct == 0.0 {
        return 0.0;
    }
    let s = sign(ct);
    // The CPU's `target` (a WGSL keyword).
    let goal = 0.5 * kappa * abs(ct);
    let l0 = s * lambda_0;
    var lo = 0.0;
    var hi = abs(l0) + sqrt(goal);
    // f32 twin of the CPU's 1e-300 floor.
    var x = min(max(sqrt(goal), goal / max(sqrt(mu * mu + l0 * l0), 1e-30)), hi);
    for (var it = 0u; it < MAX_GLAUERT_ITER; it++) {
        let h = sqrt(mu * mu + (l0 + x) * (l0 + x));
        let f = x * h - goal;
        var df = h;
        if h > 0.0 {
            df = h + x * (l0 + x) / h;
        }
        if f == 0.0 {
            break;
        }
        if f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        var next = 0.5 * (lo + hi);
        if df > 0.0 {
            next = x - f / df;
        }
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if abs(next - x) <= GLAUERT_REL_STEP * max(abs(x), 1e-30) || hi - lo <= 1e-12 {
            x = next;
            break;
        }
        x = next;
    }
    return s * x;
}

// Drees' kx and its derivative d kx / d lambda_bar (0 where the skew limit holds
// lambda_bar at 0, and at mu = 0); h + lambda_bar >= mu > 0, so nothing divides by zero.
fn drees_kx(mu: f32, lambda_bar_in: f32) -> vec2<f32> {
    if mu <= 0.0 {
        return vec2<f32>(0.0, 0.0);
    }
    let limited = lambda_bar_in < 0.0;
    let lambda_bar = max(lambda_bar_in, 0.0);
    let h = sqrt(mu * mu + lambda_bar * lambda_bar);
    let tan_half = mu / max(h + lambda_bar, 1e-30);
    let kx = (4.0 / 3.0) * (tan_half - 1.8 * mu * h);
    if limited {
        return vec2<f32>(kx, 0.0);
    }
    let dh = lambda_bar / max(h, 1e-30);
    let d_tan_half = -tan_half * (dh + 1.0) / max(h + lambda_bar, 1e-30);
    return vec2<f32>(kx, (4.0 / 3.0) * (d_tan_half - 1.8 * mu * dh));
}

// Drees' gradients (kx, ky): ky = -2 mu.
fn drees(mu: f32, lambda_bar: f32) -> vec2<f32> {
    if mu <= 0.0 {
        return vec2<f32>(0.0, 0.0);
    }
    return vec2<f32>(drees_kx(mu, lambda_bar).x, -2.0 * mu);
}

// Glauert's momentum of one annulus per unit span (the CPU's `AnnulusMomentum`).
struct AnnulusMomentum {
    value: f32,
    d_li: f32,
    d_lambda_0: f32,
}

// 4 F lambda_i sqrt(mu^2 + lambda^2) r with lambda = lambda_0 + lambda_i and F from the
// annulus' mean inflow angle atan(lambda / r), with its derivatives.
fn annulus_momentum(r: f32, tip_k: f32, hub_k: f32, mu: f32, lambda_0: f32, li: f32, small_angle: bool) -> AnnulusMomentum {
    let lambda = lambda_0 + li;
    var abs_sin: f32;
    var d_sin: f32;
    if small_angle {
        abs_sin = abs(lambda / r);
        d_sin = sign(lambda) / r;
    } else {
        let rad = sqrt(r * r + lambda * lambda);
        abs_sin = abs(lambda) / rad;
        d_sin = sign(lambda) * r * r / (rad * rad * rad);
    }
    let ft = prandtl_slope(tip_k, abs_sin, d_sin);
    let fh = prandtl_slope(hub_k, abs_sin, d_sin);
    let loss = ft.x * fh.x;
    let d_loss = ft.y * fh.x + ft.x * fh.y;
    let q = sqrt(mu * mu + lambda * lambda);
    var dq = 0.0;
    if q > 0.0 {
        dq = lambda / q;
    }
    let d_lambda_0 = 4.0 * r * li * (d_loss * q + loss * dq);
    return AnnulusMomentum(4.0 * loss * li * q * r, 4.0 * r * loss * q + d_lambda_0, d_lambda_0);
}
