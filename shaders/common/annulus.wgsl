// Blade-element/momentum balance of one annulus in axial flight, solved for the inflow
// angle. Twin of `src/cpu/annulus.rs` (see there for the residual and the physical-root
// rule: the natural bracket [phi_c, phi_z] between the zero-induction and zero-lift
// angles, else a walk outward from phi_c), with the Brent loop of `src/cpu/brent.rs`
// written out as `brent_phi`, since WGSL cannot pass the residual as a function.

// Absolute tolerance of the inflow angle [rad]: f32 resolves phi to ~1e-7, the CPU's
// 1e-13 is out of reach.
const PHI_TOL: f32 = 1e-6;
// Iteration bound of the Brent solve.
const MAX_BRENT_ITER: u32 = 100u;
// Twin of GUESS_STEP: the first step from the closed-form estimate, as a fraction of its
// induced angle.
const GUESS_STEP: f32 = 0.05;
// Iteration bound of the outward bracket search.
const MAX_BRACKET_STEPS: u32 = 60u;
// Closest approach of phi to +-pi/2 in full-angle mode. The CPU's pi/2 - 1e-9 rounds to
// f32(pi/2) > pi/2, where cos(phi) < 0; pi/2 - 1e-4 keeps cos(phi) >= ~1e-4 > 0.
const PHI_EDGE: f32 = 1.5707;
// Lower bound of k' in the swirl relation a' = k'/(1 + k').
const SWIRL_K_MIN: f32 = -0.5;

// One radial station: the fixed geometry of its annulus.
struct Station {
    r: f32,
    dr: f32,
    sigma: f32,
    tip_k: f32,
    hub_k: f32,
}

// The flow at one station for one inflow angle.
struct Element {
    phi: f32,
    lambda: f32,
    u2: f32,
    alpha: f32,
    cl: f32,
    cd: f32,
    loss: f32,
    cn: f32,
    cq: f32,
    stalled: bool,
    vortex_ring: bool,
}

// Residual with its element (twin of the tuple returned by `element`).
struct ElementEval {
    residual: f32,
    el: Element,
}

// A solved annulus.
struct AnnulusSolution {
    element: Element,
    converged: bool,
}

// Prandtl's loss factor (2/pi) acos(exp(-k / |sin phi|)), 1 where k = 0.
fn prandtl(k: f32, abs_sin_phi: f32) -> f32 {
    if k <= 0.0 {
        return 1.0;
    }
    // f32 twin of the CPU's 1e-300: below it k / |sin phi| is huge and F = 1 anyway.
    if abs_sin_phi <= 1e-30 {
        return 1.0;
    }
    let f = k / abs_sin_phi;
    // exp(-f) is in [0, 1] for f > 0; the clamp keeps acos in its domain regardless.
    return (2.0 / PI) * acos(clamp(exp(-f), 0.0, 1.0));
}

// Blade element and momentum at inflow angle `phi`; the residual with the element.
fn element(d: Design, st: Station, theta: f32, phi: f32) -> ElementEval {
    let r = st.r;
    // phi is within +-PHI_EDGE in full-angle mode: sin/cos need no further reduction.
    var sin_phi = phi;
    var cos_phi = 1.0;
    if !d.small_angle {
        sin_phi = sin(phi);
        cos_phi = cos(phi);
    }
    let alpha = theta - phi;
    let loss = prandtl(st.tip_k, abs(sin_phi)) * prandtl(st.hub_k, abs(sin_phi));
    // Local Mach from the resultant without swirl (swirl changes it by well under 1 %).
    let mach = tip_mach(d) * r / max(abs(cos_phi), 1e-12);
    let sec = polar(d.polar, alpha, mach);
    var cn: f32;
    var cq: f32;
    if d.small_angle {
        cn = sec.cl;
        cq = sec.cl * phi + sec.cd;
    } else {
        cn = sec.cl * cos_phi - sec.cd * sin_phi;
        cq = sec.cl * sin_phi + sec.cd * cos_phi;
    }
    var a_prime = 0.0;
    if d.swirl && !d.small_angle {
        let denom = 8.0 * r * loss * abs(sin_phi) * cos_phi;
        // f32 twin of the CPU's 1e-300.
        if denom > 1e-30 {
            // k >= -1/2, so 1 + k >= 1/2.
            let k = max(st.sigma * cq / denom, SWIRL_K_MIN);
            a_prime = k / (1.0 + k);
        }
    }
    let ut = r * (1.0 - a_prime);
    var lambda: f32;
    var u2: f32;
    if d.small_angle {
        lambda = r * phi;
        u2 = r * r;
    } else {
        // cos(phi) >= cos(PHI_EDGE) > 0 here; the floor only documents it.
        let c = max(cos_phi, 1e-6);
        lambda = ut * sin_phi / c;
        u2 = ut * ut / (c * c);
    }
    // r > 0 at every midpoint station.
    let blade = st.sigma * u2 * cn / (8.0 * r);
    let mom = momentum_loading(lambda - d.lambda_c, d.lambda_c);
    let residual = blade - loss * mom.loading;
    let el = Element(phi, lambda, u2, alpha, sec.cl, sec.cd, loss, cn, cq, sec.stalled, mom.vortex_ring);
    return ElementEval(residual, el);
}

// Zero-induction inflow angle atan2(lambda_c, r) (small-angle: lambda_c / r).
fn zero_induction_phi(d: Design, r: f32) -> f32 {
    if d.small_angle {
        return d.lambda_c / r;
    }
    return atan2(d.lambda_c, r);
}

// Starting inflow angle from the small-angle closed form (Leishman eq. 3.131) with the
// loss factor of that estimate.
fn closed_form_phi(d: Design, st: Station, theta: f32) -> f32 {
    let r = st.r;
    let a = lift_slope_at(d.polar, tip_mach(d) * r);
    let pitch = theta - d.polar.alpha0;
    var loss = 1.0;
    var lambda = d.lambda_c;
    for (var it = 0u; it < 2u; it++) {
        // loss >= 0.05: the divisions are safe.
        let b = st.sigma * a / (16.0 * loss) - 0.5 * d.lambda_c;
        let rad = b * b + st.sigma * a * pitch * r / (8.0 * loss);
        if rad > 0.0 {
            lambda = sqrt(rad) - b;
        } else {
            lambda = d.lambda_c;
        }
        let phi = lambda / r;
        var sin_phi = phi;
        if !d.small_angle {
            // atan(phi) is in (-pi/2, pi/2): no reduction needed before sin.
            sin_phi = sin(atan(phi));
        }
        loss = max(prandtl(st.tip_k, abs(sin_phi)) * prandtl(st.hub_k, abs(sin_phi)), 0.05);
    }
    if d.small_angle {
        return lambda / r;
    }
    return atan2(lambda, r);
}

// `phi` clamped to +-PHI_EDGE in full-angle mode (the CPU's `limit` closure).
fn limit(d: Design, phi: f32) -> f32 {
    if d.small_angle {
        return phi;
    }
    return clamp(phi, -PHI_EDGE, PHI_EDGE);
}

// Whether `phi` lies strictly between `phi_c` and `far` on side `s` (the CPU's `inside`).
fn inside(phi: f32, far: f32, phi_c: f32, s: f32) -> bool {
    return s * (phi - phi_c) > 0.0 && s * (far - phi) > 0.0;
}

// `f` is zero or of the sign opposite to `s` (the CPU's `opposite`).
fn opposite(f: f32, s: f32) -> bool {
    return sign(f) != s || f == 0.0;
}

// Solves the annulus at pitch `theta`: the natural bracket [phi_c, phi_z] where it
// exists, tightened by a GUESS_STEP step from the closed-form estimate; else the
// outward walk.
fn solve_annulus(d: Design, st: Station, theta: f32) -> AnnulusSolution {
    let phi_c = zero_induction_phi(d, st.r);
    let ev_c = element(d, st, theta, phi_c);
    let f_c = ev_c.residual;
    let el_c = ev_c.el;
    if f_c == 0.0 {
        return AnnulusSolution(el_c, true);
    }
    let s = sign(f_c);
    let phi_z = limit(d, theta - d.polar.alpha0);
    if s * (phi_z - phi_c) <= 0.0 {
        let guess = limit(d, closed_form_phi(d, st, theta));
        var start = limit(d, phi_c + s * 1e-3);
        if s * (guess - phi_c) > 0.0 {
            start = guess;
        }
        return walk(d, st, theta, phi_c, f_c, el_c, start);
    }
    // Inside the natural bracket (phi_c, phi_z): the estimate, then one step from it
    // toward the side the root is on.
    let guess = closed_form_phi(d, st, theta);
    if inside(guess, phi_z, phi_c, s) {
        let ev_g = element(d, st, theta, guess);
        let f_g = ev_g.residual;
        if f_g == 0.0 {
            return AnnulusSolution(ev_g.el, true);
        }
        let step = GUESS_STEP * abs(guess - phi_c);
        if opposite(f_g, s) {
            // The root lies between phi_c and the estimate.
            let next = guess - s * step;
            let ev_n = element(d, st, theta, next);
            if opposite(ev_n.residual, s) {
                return brent_phi(d, st, theta, phi_c, f_c, el_c, next, ev_n.residual, ev_n.el);
            }
            return brent_phi(d, st, theta, next, ev_n.residual, ev_n.el, guess, f_g, ev_g.el);
        }
        // The root lies between the estimate and phi_z.
        var lo = guess;
        var f_lo = f_g;
        var el_lo = ev_g.el;
        let next = guess + s * step;
        if inside(next, phi_z, phi_c, s) {
            let ev_n = element(d, st, theta, next);
            if opposite(ev_n.residual, s) {
                return brent_phi(d, st, theta, guess, f_g, ev_g.el, next, ev_n.residual, ev_n.el);
            }
            lo = next;
            f_lo = ev_n.residual;
            el_lo = ev_n.el;
        }
        let ev_z = element(d, st, theta, phi_z);
        if opposite(ev_z.residual, s) {
            return brent_phi(d, st, theta, lo, f_lo, el_lo, phi_z, ev_z.residual, ev_z.el);
        }
        return walk(d, st, theta, phi_c, f_c, el_c, phi_z);
    }
    let ev_z = element(d, st, theta, phi_z);
    if opposite(ev_z.residual, s) {
        return brent_phi(d, st, theta, phi_c, f_c, el_c, phi_z, ev_z.residual, ev_z.el);
    }
    return walk(d, st, theta, phi_c, f_c, el_c, phi_z);
}

// Outward bracket search from `phi_c` through `start`, then Brent.
fn walk(d: Design, st: Station, theta: f32, phi_c: f32, f_c: f32, el_c: Element, start: f32) -> AnnulusSolution {
    let s = sign(f_c);
    var a = phi_c;
    var f_a = f_c;
    var el_a = el_c;
    var b = start;
    var ev_b = element(d, st, theta, b);
    var f_b = ev_b.residual;
    var el_b = ev_b.el;
    var step = max(abs(b - phi_c), 1e-3);
    var steps = 0u;
    // `sign(f_b) == s` with f_b != 0 is the CPU's `f_b.signum() == s && f_b != 0.0`.
    while sign(f_b) == s && f_b != 0.0 {
        if steps == MAX_BRACKET_STEPS || (!d.small_angle && abs(b) >= PHI_EDGE) {
            return AnnulusSolution(el_b, false);
        }
        // Secant extrapolation from the last two points with 50 % overshoot, at least
        // a doubling step, so that the bracket closes in one or two steps.
        var secant = 0.0;
        if f_a != f_b {
            secant = (b - a) * f_b / (f_a - f_b);
        }
        let jump = max(1.5 * abs(secant), step);
        step *= 2.0;
        a = b;
        f_a = f_b;
        el_a = el_b;
        b = limit(d, b + s * jump);
        ev_b = element(d, st, theta, b);
        f_b = ev_b.residual;
        el_b = ev_b.el;
        steps += 1u;
    }
    return brent_phi(d, st, theta, a, f_a, el_a, b, f_b, el_b);
}

// `cpu::brent::brent` with `element` as the function and tol = PHI_TOL (WGSL cannot
// pass the residual, so the loop is written out for it; `brent_theta` in hover.wgsl is
// the same loop for the trim). `el_b` belongs to b, `el_a` to a, `el_cc` to c; the
// CPU's step `d` is `dd` here (`d` is the design). Returns the root's element.
fn brent_phi(d: Design, st: Station, theta: f32, a_in: f32, fa_in: f32, el_a_in: Element, b_in: f32, fb_in: f32, el_b_in: Element) -> AnnulusSolution {
    var a = a_in;
    var fa = fa_in;
    var el_a = el_a_in;
    var b = b_in;
    var fb = fb_in;
    var el_b = el_b_in;
    if abs(fa) < abs(fb) {
        let ta = a; a = b; b = ta;
        let tf = fa; fa = fb; fb = tf;
        let te = el_a; el_a = el_b; el_b = te;
    }
    var c = a;
    var fc = fa;
    var el_cc = el_a;
    var dd = b - a;
    var e = dd;
    for (var it = 0u; it < MAX_BRENT_ITER; it++) {
        if (fb > 0.0) == (fc > 0.0) && fb != 0.0 {
            c = a;
            fc = fa;
            el_cc = el_a;
            dd = b - a;
            e = dd;
        }
        if abs(fc) < abs(fb) {
            a = b;
            fa = fb;
            el_a = el_b;
            b = c;
            fb = fc;
            el_b = el_cc;
            c = a;
            fc = fa;
            el_cc = el_a;
        }
        let tol1 = 2.0 * F32_EPSILON * abs(b) + 0.5 * PHI_TOL;
        let xm = 0.5 * (c - b);
        if abs(xm) <= tol1 || fb == 0.0 {
            return AnnulusSolution(el_b, true);
        }
        // fa != 0 (|fa| > |fb| >= 0) and fc != 0 (|fc| >= |fb| > 0) in the divisions;
        // q == 0 makes `2 p < min(min1, min2)` false, so `p / q` is never taken then.
        if abs(e) >= tol1 && abs(fa) > abs(fb) {
            let sr = fb / fa;
            var p: f32;
            var q: f32;
            if a == c {
                p = 2.0 * xm * sr;
                q = 1.0 - sr;
            } else {
                let qq = fa / fc;
                let rr = fb / fc;
                p = sr * (2.0 * xm * qq * (qq - rr) - (b - a) * (rr - 1.0));
                q = (qq - 1.0) * (rr - 1.0) * (sr - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = abs(p);
            let min1 = 3.0 * xm * q - abs(tol1 * q);
            let min2 = abs(e * q);
            if 2.0 * p < min(min1, min2) {
                e = dd;
                dd = p / q;
            } else {
                dd = xm;
                e = dd;
            }
        } else {
            dd = xm;
            e = dd;
        }
        a = b;
        fa = fb;
        el_a = el_b;
        if abs(dd) > tol1 {
            b += dd;
        } else {
            b += select(-tol1, tol1, xm > 0.0);
        }
        let ev = element(d, st, theta, b);
        fb = ev.residual;
        el_b = ev.el;
    }
    return AnnulusSolution(el_b, false);
}
