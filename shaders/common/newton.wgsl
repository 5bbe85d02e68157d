// Newton inside a bracket that holds one root: the state and one iteration of the
// annulus solve's Newton phase (twin of `newton` in `src/cpu/annulus.rs`), driven by
// `solve_annulus` in `common/annulus.wgsl`.

// A Newton solve inside a bracket that holds at most one root (twin of `Bracket` and the
// state of `newton`): `a` of the sign s, `b` of the opposite sign once seen (`has_b`),
// the far end `far` (of the opposite sign where `has_b` from the start), the point `y`
// (residual `f_y`) before the current one, the last two corrections, and whether the
// current point is the start or a Newton step.
struct NewtonState {
    a: f32,
    b: f32,
    has_b: bool,
    far: f32,
    y: f32,
    f_y: f32,
    dx_last: f32,
    dx_before: f32,
    newton_point: bool,
    evals: u32,
    origin: u32,
    // The bound of |R'' / (2 R')| of the first correction where `lo` was not evaluated
    // (`blind_curvature`; 0: evaluated, the curvature from it).
    blind: f32,
}

// A Newton solve from `lo` (angle, residual) to `far`.
fn newton_begin(lo: f32, f_lo: f32, far: f32, far_opposite: bool, origin: u32) -> NewtonState {
    return NewtonState(lo, far, far_opposite, far, lo, f_lo, 3.0e38, 3.0e38, true, 0u, origin, 0.0);
}

// Twin of `cpu::annulus::blind_curvature`: K_BLIND plus twice the bound of the momentum
// term's part in hover, 8 r / (sigma a).
fn blind_curvature(d: Design, st: Station) -> f32 {
    return K_BLIND + 16.0 * st.r / (st.sigma * d.polar.lift_slope);
}

// What one Newton iteration on the point `x` just evaluated decided (twin of the body of
// `newton`'s loop).
struct NewtonStep {
    // The solve ended: `root` (the point, or its first-order step) converged or not.
    done: bool,
    converged: bool,
    root: ElementEval,
    // The far end showed no sign change: hand over (`origin`).
    hand_over: bool,
    // Else the next point.
    next: f32,
}

// One Newton iteration at `x` (evaluation `ev`) inside `nt` on side `s`; `loose`: the
// CPU's `Accuracy::Loose` (a correction within F32_DX_LOOSE whose error estimate is below
// F32_LOOSE_TOL is taken unseen).
fn newton_step(nt: ptr<function, NewtonState>, x: f32, ev: ElementEval, s: f32, loose: bool) -> NewtonStep {
    let f = ev.residual;
    (*nt).evals += 1u;
    if f == 0.0 {
        return NewtonStep(true, true, ev, false, x);
    }
    if sign(f) == s {
        if x == (*nt).far && !(*nt).has_b {
            return NewtonStep(false, false, ev, true, x);
        }
        (*nt).a = x;
    } else {
        (*nt).b = x;
        (*nt).has_b = true;
    }
    let slopes = ev.slopes;
    // slope 0: an infinite correction, which the bracket test below refuses.
    var dx = 3.0e38;
    if abs(slopes.residual_phi) > 1e-30 {
        dx = -f / slopes.residual_phi;
    }
    if abs(dx) <= tol1(x) {
        // Converged: the last correction applied to the element (to first order).
        return NewtonStep(true, true, ElementEval(f, advanced(ev.el, slopes.el, dx), slopes), false, x + dx);
    }
    var dx_unseen = F32_DX_LINEAR;
    var tol_unseen = 0.25 * tol1(x);
    if loose {
        dx_unseen = F32_DX_LOOSE;
        tol_unseen = F32_LOOSE_TOL;
    }
    if (*nt).newton_point && abs(dx) <= dx_unseen && 2.0 * abs(dx) <= slopes.smooth_phi {
        let h = (*nt).y - x;
        let curvature = 2.0 * ((*nt).f_y - f - slopes.residual_phi * h) / max(h * h, 1e-30);
        var k = abs(curvature / (2.0 * slopes.residual_phi));
        if (*nt).blind > 0.0 {
            k = (*nt).blind;
        }
        if k * dx * dx <= tol_unseen {
            let root = ElementEval(f, advanced(ev.el, slopes.el, dx), slopes);
            return NewtonStep(true, true, root, false, x + dx);
        }
    }
    (*nt).y = x;
    (*nt).f_y = f;
    (*nt).blind = 0.0;
    if (*nt).has_b && abs((*nt).b - (*nt).a) <= 2.0 * tol1(x) {
        return NewtonStep(true, true, ev, false, x);
    }
    if (*nt).evals >= MAX_NEWTON_EVALS {
        return NewtonStep(true, false, ev, false, x);
    }
    let next = x + dx;
    var hi = (*nt).far;
    if (*nt).has_b {
        hi = (*nt).b;
    }
    // Newton while it stays inside and at least halves every second step.
    if inside(next, (*nt).a, hi, s) && abs(dx) <= 0.5 * abs((*nt).dx_before) {
        (*nt).dx_before = (*nt).dx_last;
        (*nt).dx_last = dx;
        (*nt).newton_point = true;
        return NewtonStep(false, false, ev, false, next);
    }
    var to = (*nt).far;
    if (*nt).has_b {
        to = 0.5 * ((*nt).a + (*nt).b);
    }
    (*nt).dx_before = (*nt).dx_last;
    (*nt).dx_last = to - x;
    (*nt).newton_point = false;
    return NewtonStep(false, false, ev, false, to);
}

// The Newton start inside (lo, hi): the warm start `start` (valid where `has_start`) if
// it lies there, else `fallback` if it does, else `other`.
fn newton_start(start: f32, has_start: bool, lo: f32, hi: f32, s: f32, fallback: f32, other: f32) -> f32 {
    if has_start && inside(start, lo, hi, s) {
        return start;
    }
    if inside(fallback, lo, hi, s) {
        return fallback;
    }
    return other;
}

