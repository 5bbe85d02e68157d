// Blade-element/momentum balance of one annulus in axial flight, solved for the inflow
// angle. Twin of `src/cpu/annulus.rs` (see there for the residual and the physical-root
// rule: the natural bracket [phi_c, phi_z] between the zero-induction and zero-lift
// angles, else a walk outward from phi_c), with the Brent loop of `src/cpu/brent.rs`
// shared as `common/brent.wgsl` (driven by `brent_start`, `brent_advance`), since WGSL
// cannot pass the residual as a function. `solve_annulus` visits the CPU's points in the
// CPU's order, as one loop.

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
// Most passes of the loop of one annulus solve: phi_c, the estimate, its step, phi_z, the
// pass that reuses phi_z, the walk's start and steps, the Brent iterations (one spare).
const MAX_ANNULUS_EVALS: u32 = 7u + MAX_BRACKET_STEPS + MAX_BRENT_ITER;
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

// Station `i` of `radial_stations` equal annuli from the cut-out to the tip: the body of
// the CPU's `stations` loop (`src/cpu/rotor.rs`).
fn station_at(d: Design, i: u32) -> Station {
    let n = f32(d.radial_stations);
    let r0 = d.root_cutout;
    let dr = (1.0 - r0) / n;
    let half_n = 0.5 * d.blades;
    let r = r0 + (f32(i) + 0.5) * dr;
    var tip_k = 0.0;
    if d.tip_loss {
        tip_k = half_n * (1.0 - r) / r;
    }
    var hub_k = 0.0;
    if d.hub_loss && r0 > 0.0 {
        hub_k = half_n * (r - r0) / r0;
    }
    return Station(r, dr, sigma_at(d, r), tip_k, hub_k);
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
    let sec = section_polar(d, alpha, mach);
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

// Phases of `solve_annulus`: what the point just evaluated is.
const PH_ZERO_INDUCTION: u32 = 0u;
const PH_GUESS: u32 = 1u;
const PH_STEP_TOWARD_C: u32 = 2u;
const PH_STEP_TOWARD_Z: u32 = 3u;
const PH_ZERO_LIFT: u32 = 4u;
const PH_WALK: u32 = 5u;
const PH_BRENT: u32 = 6u;

// The Brent solve of an annulus (`cpu::brent::brent` with tol = PHI_TOL, the shared
// `common/brent.wgsl`) with the elements of its points: `el_a`, `el_b`, `el_cc` belong to
// a, b, c.
struct BrentState {
    core: Brent,
    el_a: Element,
    el_b: Element,
    el_cc: Element,
    it: u32,
}

// The start of `brent` on [a, b] with the elements of both ends.
fn brent_start(a: f32, fa: f32, el_a: Element, b: f32, fb: f32, el_b: Element) -> BrentState {
    let core = brent_begin(a, fa, b, fb);
    if brent_swaps(fa, fb) {
        return BrentState(core, el_b, el_a, el_b, 0u);
    }
    return BrentState(core, el_a, el_b, el_a, 0u);
}

// One Brent iteration up to its evaluation, the elements following their points: true
// when b has converged; else b moved on to the next point to evaluate.
fn brent_advance(st: ptr<function, BrentState>) -> bool {
    // Through a local: naga's SPIR-V writer cannot pass `&(*st).core` on.
    var core = (*st).core;
    let moves = brent_step(&core, PHI_TOL, false);
    (*st).core = core;
    if (moves & BRENT_C_FROM_A) != 0u {
        (*st).el_cc = (*st).el_a;
    }
    if (moves & BRENT_ROTATE) != 0u {
        (*st).el_a = (*st).el_b;
        (*st).el_b = (*st).el_cc;
        (*st).el_cc = (*st).el_a;
    }
    if (moves & BRENT_CONVERGED) != 0u {
        return true;
    }
    (*st).el_a = (*st).el_b;
    return false;
}

// Solves the annulus at pitch `theta`: the natural bracket [phi_c, phi_z] where it
// exists, tightened by a GUESS_STEP step from the closed-form estimate; else the
// outward walk; then Brent. The same points in the same order as the CPU's
// `solve_annulus` (with its `brent`), written as one loop around a single `element`
// call: every pipeline inlines all functions, and the CPU's shape (a dozen call sites
// of `element`, inlined at each of the trim's evaluations) made the kernel's code, and
// its compile time, many times larger. `phase` says what the point `x` just evaluated
// is; the walk's first point phi_z reuses the element already evaluated there.
fn solve_annulus(d: Design, st: Station, theta: f32) -> AnnulusSolution {
    let phi_c = zero_induction_phi(d, st.r);
    let phi_z = limit(d, theta - d.polar.alpha0);
    var phase = PH_ZERO_INDUCTION;
    var x = phi_c;
    var s = 0.0;
    var f_c = 0.0;
    var el_c: Element;
    var guess = 0.0;
    var f_g = 0.0;
    var el_g: Element;
    var lo = 0.0;
    var f_lo = 0.0;
    var el_lo: Element;
    // The walk: last two points (a, b), step and count.
    var wa = 0.0;
    var f_wa = 0.0;
    var el_wa: Element;
    var step = 0.0;
    var steps = 0u;
    var br: BrentState;
    // A point to evaluate next, or `br` set up with its first point evaluated.
    var brent_now = false;
    // The last evaluation, and whether the next pass takes it again instead of a new one.
    var ev: ElementEval;
    var reuse = false;
    for (var n = 0u; n < MAX_ANNULUS_EVALS; n++) {
        if brent_now {
            brent_now = false;
            if brent_advance(&br) {
                return AnnulusSolution(br.el_b, true);
            }
            x = br.core.b;
            phase = PH_BRENT;
        }
        if !reuse {
            ev = element(d, st, theta, x);
        }
        reuse = false;
        let f = ev.residual;
        switch phase {
            case PH_ZERO_INDUCTION: {
                f_c = f;
                el_c = ev.el;
                if f == 0.0 {
                    return AnnulusSolution(ev.el, true);
                }
                s = sign(f);
                if s * (phi_z - phi_c) <= 0.0 {
                    // No natural bracket: walk outward from phi_c.
                    let g = limit(d, closed_form_phi(d, st, theta));
                    var start = limit(d, phi_c + s * 1e-3);
                    if s * (g - phi_c) > 0.0 {
                        start = g;
                    }
                    wa = phi_c;
                    f_wa = f;
                    el_wa = ev.el;
                    step = max(abs(start - phi_c), 1e-3);
                    x = start;
                    phase = PH_WALK;
                } else {
                    guess = closed_form_phi(d, st, theta);
                    lo = phi_c;
                    f_lo = f;
                    el_lo = ev.el;
                    if inside(guess, phi_z, phi_c, s) {
                        x = guess;
                        phase = PH_GUESS;
                    } else {
                        x = phi_z;
                        phase = PH_ZERO_LIFT;
                    }
                }
            }
            case PH_GUESS: {
                f_g = f;
                el_g = ev.el;
                if f == 0.0 {
                    return AnnulusSolution(ev.el, true);
                }
                let gstep = GUESS_STEP * abs(guess - phi_c);
                if opposite(f, s) {
                    // The root lies between phi_c and the estimate.
                    x = guess - s * gstep;
                    phase = PH_STEP_TOWARD_C;
                } else {
                    // The root lies between the estimate and phi_z.
                    lo = guess;
                    f_lo = f;
                    el_lo = ev.el;
                    let next = guess + s * gstep;
                    if inside(next, phi_z, phi_c, s) {
                        x = next;
                        phase = PH_STEP_TOWARD_Z;
                    } else {
                        x = phi_z;
                        phase = PH_ZERO_LIFT;
                    }
                }
            }
            case PH_STEP_TOWARD_C: {
                if opposite(f, s) {
                    br = brent_start(phi_c, f_c, el_c, x, f, ev.el);
                } else {
                    br = brent_start(x, f, ev.el, guess, f_g, el_g);
                }
                brent_now = true;
            }
            case PH_STEP_TOWARD_Z: {
                if opposite(f, s) {
                    br = brent_start(guess, f_g, el_g, x, f, ev.el);
                    brent_now = true;
                } else {
                    lo = x;
                    f_lo = f;
                    el_lo = ev.el;
                    x = phi_z;
                    phase = PH_ZERO_LIFT;
                }
            }
            case PH_ZERO_LIFT: {
                if opposite(f, s) {
                    br = brent_start(lo, f_lo, el_lo, phi_z, f, ev.el);
                    brent_now = true;
                } else {
                    // No sign change up to phi_z: walk on from there (the walk's first
                    // point is phi_z, evaluated just now: reused on the next pass).
                    wa = phi_c;
                    f_wa = f_c;
                    el_wa = el_c;
                    step = max(abs(phi_z - phi_c), 1e-3);
                    steps = 0u;
                    phase = PH_WALK;
                    reuse = true;
                }
            }
            case PH_WALK: {
                let w = walk_step(d, s, &wa, &f_wa, &el_wa, x, f, ev.el, &step, &steps);
                if w.done {
                    return AnnulusSolution(ev.el, false);
                }
                if w.bracketed {
                    br = brent_start(wa, f_wa, el_wa, x, f, ev.el);
                    brent_now = true;
                } else {
                    x = w.next;
                }
            }
            default: {
                // PH_BRENT: the point b of the Brent loop.
                br.core.fb = f;
                br.el_b = ev.el;
                br.it += 1u;
                if br.it >= MAX_BRENT_ITER {
                    return AnnulusSolution(ev.el, false);
                }
                brent_now = true;
            }
        }
    }
    // Not reached: every phase ends within MAX_ANNULUS_EVALS evaluations.
    return AnnulusSolution(el_c, false);
}

// What one step of the outward walk decided.
struct WalkStep {
    // The walk gave up (too many steps, or at the edge): not converged.
    done: bool,
    // The point just evaluated closes the bracket [a, b].
    bracketed: bool,
    // Else the next point.
    next: f32,
}

// The body of the CPU's walk loop for the point `b` just evaluated (residual `f_b`,
// element `el_b`): bracketed when `f_b` is zero or of the sign opposite to `s`; else the
// secant extrapolation from the last two points with 50 % overshoot, at least a doubling
// step, so that the bracket closes in one or two steps. `a` moves on to `b` then.
fn walk_step(d: Design, s: f32, a: ptr<function, f32>, f_a: ptr<function, f32>, el_a: ptr<function, Element>,
    b: f32, f_b: f32, el_b: Element, step: ptr<function, f32>, steps: ptr<function, u32>) -> WalkStep {
    // `sign(f_b) == s` with f_b != 0 is the CPU's `f_b.signum() == s && f_b != 0.0`.
    if !(sign(f_b) == s && f_b != 0.0) {
        return WalkStep(false, true, b);
    }
    if *steps == MAX_BRACKET_STEPS || (!d.small_angle && abs(b) >= PHI_EDGE) {
        return WalkStep(true, false, b);
    }
    var secant = 0.0;
    if *f_a != f_b {
        secant = (b - *a) * f_b / (*f_a - f_b);
    }
    let jump = max(1.5 * abs(secant), *step);
    *step = *step * 2.0;
    *a = b;
    *f_a = f_b;
    *el_a = el_b;
    *steps = *steps + 1u;
    return WalkStep(false, false, limit(d, b + s * jump));
}
