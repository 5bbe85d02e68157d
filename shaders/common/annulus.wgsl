// The annulus solve in axial flight. Twin of `src/cpu/annulus.rs` (Newton where the
// bracket holds one root) and `src/cpu/brackets.rs` (the bracket search elsewhere; see
// there for the rules), with the Brent loop of `src/cpu/brent.rs` shared as
// `common/brent.wgsl` (driven by `brent_start`, `brent_advance`), since WGSL cannot pass
// the residual as a function. `solve_annulus` is one loop around a single `element`
// call, a state machine (`phase`) over the CPU's points in the CPU's order: drivers
// inline every function, and a dozen call sites of `element`, inlined at each of the
// trim's evaluations, made the kernel's code, and its compile time, many times larger.

// Most passes of the loop of one annulus solve: phi_c, the estimate, its step, phi_z, the
// pass that reuses phi_z, the walk's steps, the Brent and Newton iterations (one spare),
// and a Newton search from a start with zero induction unseen, before it is retried from
// zero induction.
const MAX_ANNULUS_EVALS: u32 = 8u + MAX_BRACKET_STEPS + MAX_BRENT_ITER + 2u * MAX_NEWTON_EVALS;

// A solved annulus (twin of `AnnulusSolution`).
struct AnnulusSolution {
    element: Element,
    converged: bool,
    dphi_dtheta: f32,
    dblade_dtheta: f32,
}

// The solution at `ev`, with its slopes (twin of `AnnulusSolution::at`).
fn solution_at(ev: ElementEval, converged: bool) -> AnnulusSolution {
    let s = ev.slopes;
    var dphi = 0.0;
    if abs(s.residual_phi) > 1e-30 {
        dphi = -s.residual_theta / s.residual_phi;
    }
    return AnnulusSolution(ev.el, converged, dphi, s.blade_phi * dphi + s.blade_theta);
}

// Zero-induction inflow angle atan2(lambda_c, r) (small-angle: lambda_c / r).
fn zero_induction_phi(d: Design, r: f32) -> f32 {
    if d.small_angle {
        return d.lambda_c / r;
    }
    return atan2(d.lambda_c, r);
}

// The closed form's inflow ratio at loss factor `loss` (>= 0.05: the divisions are safe),
// lift slope `a` and pitch from zero lift `pitch`.
fn closed_form_inflow(d: Design, st: Station, a: f32, pitch: f32, loss: f32) -> f32 {
    let b = st.sigma * a / (16.0 * loss) - 0.5 * d.lambda_c;
    let rad = b * b + st.sigma * a * pitch * st.r / (8.0 * loss);
    if rad > 0.0 {
        return sqrt(rad) - b;
    }
    return d.lambda_c;
}

// Starting inflow angle from the small-angle closed form (Leishman eq. 3.131) with the
// loss factor of that estimate.
fn closed_form_phi(d: Design, st: Station, theta: f32) -> f32 {
    let r = st.r;
    let a = lift_slope_at(d.polar, tip_mach(d) * r);
    let pitch = theta - d.polar.alpha0;
    var lambda = closed_form_inflow(d, st, a, pitch, 1.0);
    var sin_phi = lambda / r;
    if !d.small_angle {
        // atan(phi) is in (-pi/2, pi/2): no reduction needed before sin.
        sin_phi = sin(atan(lambda / r));
    }
    let loss = max(prandtl(st.tip_k, abs(sin_phi)) * prandtl(st.hub_k, abs(sin_phi)), 0.05);
    // Where the estimate's loss factor is 1 (inboard), the second iteration would repeat
    // the first exactly.
    if loss != 1.0 {
        lambda = closed_form_inflow(d, st, a, pitch, loss);
    }
    if d.small_angle {
        return lambda / r;
    }
    return atan2(lambda, r);
}

// `phi` clamped to +-F32_PHI_EDGE in full-angle mode (the CPU's `limit`).
fn limit(d: Design, phi: f32) -> f32 {
    if d.small_angle {
        return phi;
    }
    return clamp(phi, -F32_PHI_EDGE, F32_PHI_EDGE);
}

// Brent's tolerance form 2 eps |x| + F32_PHI_TOL / 2 (the CPU's `tol1`).
fn tol1(x: f32) -> f32 {
    return 2.0 * F32_EPSILON * abs(x) + 0.5 * F32_PHI_TOL;
}

// Whether `phi` lies strictly between `lo` and `hi` on side `s`.
fn inside(phi: f32, lo: f32, hi: f32, s: f32) -> bool {
    return s * (phi - lo) > 0.0 && s * (hi - phi) > 0.0;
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
const PH_NEWTON: u32 = 7u;

// Where a Newton solve that finds no sign change up to zero lift hands over: the
// bracket search from the estimate (the attached case), or on from the estimate, whose
// residual had the sign of zero induction's (its fast path).
const FROM_ATTACHED: u32 = 0u;
const FROM_ESTIMATE: u32 = 1u;

// The Brent solve of an annulus (`cpu::brent::brent` with tol = F32_PHI_TOL, the shared
// `common/brent.wgsl`) with the evaluations of its points: `ev_a`, `ev_b`, `ev_cc` belong
// to a, b, c.
struct BrentState {
    core: Brent,
    ev_a: ElementEval,
    ev_b: ElementEval,
    ev_cc: ElementEval,
    it: u32,
}

// The start of `brent` on [a, b] with the evaluations of both ends.
fn brent_start(a: f32, ev_a: ElementEval, b: f32, ev_b: ElementEval) -> BrentState {
    let core = brent_begin(a, ev_a.residual, b, ev_b.residual);
    if brent_swaps(ev_a.residual, ev_b.residual) {
        return BrentState(core, ev_b, ev_a, ev_b, 0u);
    }
    return BrentState(core, ev_a, ev_b, ev_a, 0u);
}

// One Brent iteration up to its evaluation, the evaluations following their points: true
// when b has converged; else b moved on to the next point to evaluate.
fn brent_advance(st: ptr<function, BrentState>) -> bool {
    // Through a local: naga's SPIR-V writer cannot pass `&(*st).core` on.
    var core = (*st).core;
    let moves = brent_step(&core, F32_PHI_TOL, false);
    (*st).core = core;
    if (moves & BRENT_C_FROM_A) != 0u {
        (*st).ev_cc = (*st).ev_a;
    }
    if (moves & BRENT_ROTATE) != 0u {
        (*st).ev_a = (*st).ev_b;
        (*st).ev_b = (*st).ev_cc;
        (*st).ev_cc = (*st).ev_a;
    }
    if (moves & BRENT_CONVERGED) != 0u {
        return true;
    }
    (*st).ev_a = (*st).ev_b;
    return false;
}

// The Brent loop's point b evaluated (`ev`): false where the iteration bound is spent.
fn brent_took(st: ptr<function, BrentState>, ev: ElementEval) -> bool {
    (*st).core.fb = ev.residual;
    (*st).ev_b = ev;
    (*st).it += 1u;
    return (*st).it < MAX_BRENT_ITER;
}

// Where a hovering annulus is attached at zero induction (`attached_at_rest`, the sign
// of its residual there written to `s`) and `start` lies inside its natural bracket up
// to zero lift `phi_z`: the Newton search from the start (`nt`), zero induction unseen,
// its first correction held to `blind_curvature` (twin of `solve_from_unseen_rest`).
fn unseen_rest_start(d: Design, st: Station, theta: f32, start: f32, phi_c: f32, phi_z: f32, s: ptr<function, f32>,
    nt: ptr<function, NewtonState>) -> bool {
    let rest = attached_at_rest(d, st, theta);
    if rest == 0.0 || !inside(start, phi_c, phi_z, rest) {
        return false;
    }
    *s = rest;
    *nt = newton_begin(phi_c, 0.0, phi_z, false, FROM_ATTACHED);
    (*nt).blind = blind_curvature(d, st);
    return true;
}

// Solves the annulus at pitch `theta`, from the warm start `start` where `has_start`
// (twin of `solve_annulus_from`; the GPU's evaluations always have slopes; `loose`: the
// CPU's `Accuracy::Loose`, else `Accuracy::Slopes`). Phases:
// zero induction decides between Newton on the natural bracket (attached there, and not
// across phi = 0 with a loss factor: one root) and the bracket search; that starts at the
// estimate (the fast path: Newton beyond it, where it is attached with the sign of zero
// induction's residual), its step of GUESS_STEP (a tight bracket in attached flow: Newton;
// else Brent), phi_z and the walk.
fn solve_annulus(d: Design, st: Station, theta: f32, start: f32, has_start: bool, loose: bool) -> AnnulusSolution {
    let phi_c = zero_induction_phi(d, st.r);
    let phi_z = limit(d, theta - d.polar.alpha0);
    var phase = PH_ZERO_INDUCTION;
    var x = phi_c;
    var s = 0.0;
    var ev_c: ElementEval;
    var guess = 0.0;
    var ev_g: ElementEval;
    // phi_z is the zero-lift angle itself, not clamped to the edge.
    let zero_lift = phi_z == theta - d.polar.alpha0;
    // The bracket search's lower point toward phi_z, and the walk.
    var lo = 0.0;
    var ev_lo: ElementEval;
    var wk: Walk;
    var br: BrentState;
    var nt: NewtonState;
    // brent_now: br holds its first point; ev, reuse: the last evaluation, taken again.
    var brent_now = false;
    var ev: ElementEval;
    var reuse = false;
    // Newton from the start, zero induction unseen (retried from it, without the start).
    var use_start = has_start;
    var rest_unseen = has_start && zero_lift && unseen_rest_start(d, st, theta, start, phi_c, phi_z, &s, &nt);
    x = select(x, start, rest_unseen);
    phase = select(phase, PH_NEWTON, rest_unseen);
    for (var n = 0u; n < MAX_ANNULUS_EVALS; n++) {
        if brent_now {
            brent_now = false;
            if brent_advance(&br) {
                return solution_at(br.ev_b, true);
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
                ev_c = ev;
                if f == 0.0 {
                    return solution_at(ev, true);
                }
                s = sign(f);
                guess = closed_form_phi(d, st, theta);
                lo = phi_c;
                ev_lo = ev;
                phase = zero_induction_decide(d, st, s, phi_c, phi_z, guess, ev, zero_lift, &x);
                if phase == PH_NEWTON {
                    // Attached flow from zero induction to zero lift: one root, if any.
                    nt = newton_begin(phi_c, f, phi_z, false, FROM_ATTACHED);
                    x = newton_start(start, use_start, phi_c, phi_z, s, guess, phi_z);
                } else if phase == PH_WALK {
                    wk = Walk(phi_c, ev, max(abs(x - phi_c), 1e-3), 0u);
                }
            }
            case PH_GUESS: {
                ev_g = ev;
                if f == 0.0 {
                    return solution_at(ev, true);
                }
                if zero_lift && sign(f) == s && !ev.el.stalled {
                    // The fast path: beyond the estimate, attached to zero lift.
                    nt = newton_begin(guess, f, phi_z, false, FROM_ESTIMATE);
                    x = fast_path_start(guess, ev, phi_z, s, start, use_start);
                    phase = PH_NEWTON;
                } else {
                    phase = guess_decide(d, s, phi_c, phi_z, guess, f, &x);
                    if phase == PH_STEP_TOWARD_Z || phase == PH_ZERO_LIFT {
                        lo = guess;
                        ev_lo = ev;
                    }
                }
            }
            case PH_STEP_TOWARD_C: {
                if opposite(f, s) {
                    br = brent_start(phi_c, ev_c, x, ev);
                    brent_now = true;
                } else if tight_bracket(x, ev, guess, ev_g, &nt, &br, &x) {
                    phase = PH_NEWTON;
                } else {
                    brent_now = true;
                }
            }
            case PH_STEP_TOWARD_Z: {
                if opposite(f, s) {
                    if tight_bracket(guess, ev_g, x, ev, &nt, &br, &x) {
                        phase = PH_NEWTON;
                    } else {
                        brent_now = true;
                    }
                } else {
                    lo = x;
                    ev_lo = ev;
                    x = phi_z;
                    phase = PH_ZERO_LIFT;
                }
            }
            case PH_ZERO_LIFT: {
                if opposite(f, s) {
                    br = brent_start(lo, ev_lo, phi_z, ev);
                    brent_now = true;
                } else {
                    // No sign change up to phi_z: walk on from there (the walk's first
                    // point is phi_z, evaluated just now: reused on the next pass).
                    wk = Walk(phi_c, ev_c, max(abs(phi_z - phi_c), 1e-3), 0u);
                    phase = PH_WALK;
                    reuse = true;
                }
            }
            case PH_WALK: {
                let w = walk_step(d, s, &wk, x, ev);
                if w.done {
                    return solution_at(ev, false);
                }
                if w.bracketed {
                    br = brent_start(wk.a, wk.ev_a, x, ev);
                    brent_now = true;
                } else {
                    x = w.next;
                }
            }
            case PH_NEWTON: {
                let t = newton_step(&nt, x, ev, s, loose);
                if t.done {
                    return solution_at(t.root, t.converged);
                }
                if t.hand_over && rest_unseen {
                    // From zero induction after all, without the start.
                    rest_unseen = false;
                    use_start = false;
                    phase = PH_ZERO_INDUCTION;
                    x = phi_c;
                } else if t.hand_over {
                    // No sign change up to zero lift (phi_z just evaluated, of sign s).
                    phase = hand_over(nt.origin, s, phi_c, phi_z, guess, &x);
                    // phi_z is evaluated (this pass): the zero-lift phase takes it.
                    reuse = phase == PH_ZERO_LIFT;
                    if nt.origin == FROM_ESTIMATE {
                        lo = guess;
                        ev_lo = ev_g;
                    }
                } else {
                    x = t.next;
                }
            }
            default: {
                // PH_BRENT: the point b of the Brent loop.
                if !brent_took(&br, ev) {
                    return solution_at(ev, false);
                }
                brent_now = true;
            }
        }
    }
    // Not reached: every phase ends within MAX_ANNULUS_EVALS evaluations.
    return solution_at(ev_c, false);
}

// The Newton start of the estimate's fast path, inside (guess, phi_z): the warm start,
// else the Newton step from the estimate (evaluation `ev`), else the midpoint.
fn fast_path_start(guess: f32, ev: ElementEval, phi_z: f32, s: f32, start: f32, has_start: bool) -> f32 {
    var newton = 0.5 * (guess + phi_z);
    if abs(ev.slopes.residual_phi) > 1e-30 {
        let next = guess - ev.residual / ev.slopes.residual_phi;
        if inside(next, guess, phi_z, s) {
            newton = next;
        }
    }
    return newton_start(start, has_start, guess, phi_z, s, newton, newton);
}

// A tight bracket from `lo` (residual of the sign of zero induction's) to `far` (the
// opposite sign): in attached flow it holds one root, for Newton (`nt`, its start, the
// secant point of the ends, written to `x`: never a warm start, the CPU's reason);
// else Brent (`br`). True for Newton.
fn tight_bracket(lo: f32, ev_lo: ElementEval, far: f32, ev_far: ElementEval, nt: ptr<function, NewtonState>,
    br: ptr<function, BrentState>, x: ptr<function, f32>) -> bool {
    if ev_lo.el.stalled || ev_far.el.stalled {
        *br = brent_start(lo, ev_lo, far, ev_far);
        return false;
    }
    *nt = newton_begin(lo, ev_lo.residual, far, true, FROM_ESTIMATE);
    *x = lo - ev_lo.residual * (far - lo) / (ev_far.residual - ev_lo.residual);
    return true;
}

// The decision at zero induction (evaluation `ev`, residual of sign `s`): Newton on the
// natural bracket where it is attached, not across phi = 0 with a loss factor, and ends
// at zero lift itself; the walk without a natural bracket (its start written to `x`);
// else the estimate, or phi_z where the estimate lies outside (written to `x`).
fn zero_induction_decide(d: Design, st: Station, s: f32, phi_c: f32, phi_z: f32, guess: f32, ev: ElementEval,
    zero_lift: bool, x: ptr<function, f32>) -> u32 {
    let natural = s * (phi_z - phi_c) > 0.0;
    let lossy = st.tip_k > 0.0 || st.hub_k > 0.0;
    let across_zero = lossy && phi_c != 0.0 && (phi_c > 0.0) != (phi_z > 0.0);
    if natural && !ev.el.stalled && !across_zero && zero_lift {
        return PH_NEWTON;
    }
    if !natural {
        // No natural bracket: walk outward from phi_c, through the estimate where it lies
        // on the search side.
        let g = limit(d, guess);
        *x = limit(d, phi_c + s * 1e-3);
        if s * (g - phi_c) > 0.0 {
            *x = g;
        }
        return PH_WALK;
    }
    if inside(guess, phi_c, phi_z, s) {
        *x = guess;
        return PH_GUESS;
    }
    *x = phi_z;
    return PH_ZERO_LIFT;
}

// Where a Newton solve that found no sign change up to zero lift hands over (the CPU's
// fallback to the bracket search): from the attached case, the estimate where it lies
// inside; from the estimate's fast path, the estimate's step toward phi_z where that
// lies inside (written to `x`); else the zero-lift phase, which takes phi_z (just
// evaluated) and walks on.
fn hand_over(origin: u32, s: f32, phi_c: f32, phi_z: f32, guess: f32, x: ptr<function, f32>) -> u32 {
    if origin == FROM_ATTACHED && inside(guess, phi_c, phi_z, s) {
        *x = guess;
        return PH_GUESS;
    }
    if origin == FROM_ESTIMATE {
        let next = guess + s * GUESS_STEP * abs(guess - phi_c);
        if inside(next, phi_c, phi_z, s) {
            *x = next;
            return PH_STEP_TOWARD_Z;
        }
    }
    return PH_ZERO_LIFT;
}

// The bracket search's decision at the estimate (residual `f_g` nonzero, not on the fast
// path): the phase of the next point, written to `x` (the CPU's `search`).
fn guess_decide(d: Design, s: f32, phi_c: f32, phi_z: f32, guess: f32, f_g: f32, x: ptr<function, f32>) -> u32 {
    let gstep = GUESS_STEP * abs(guess - phi_c);
    if opposite(f_g, s) {
        // The root lies between phi_c and the estimate.
        *x = guess - s * gstep;
        return PH_STEP_TOWARD_C;
    }
    // The root lies between the estimate and phi_z.
    let next = guess + s * gstep;
    if inside(next, phi_c, phi_z, s) {
        *x = next;
        return PH_STEP_TOWARD_Z;
    }
    *x = phi_z;
    return PH_ZERO_LIFT;
}

// The outward walk: its last point of the sign of zero induction's, with its
// evaluation, the least step and the steps taken.
struct Walk {
    a: f32,
    ev_a: ElementEval,
    step: f32,
    steps: u32,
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

// The body of the CPU's walk loop for the point `b` just evaluated (evaluation `ev_b`):
// bracketed when its residual is zero or of the sign opposite to `s`; else the secant
// extrapolation from the last two points with 50 % overshoot, at least a doubling step,
// so that the bracket closes in one or two steps. `a` moves on to `b` then.
fn walk_step(d: Design, s: f32, w: ptr<function, Walk>, b: f32, ev_b: ElementEval) -> WalkStep {
    let f_b = ev_b.residual;
    let f_a = (*w).ev_a.residual;
    // `sign(f_b) == s` with f_b != 0 is the CPU's `f_b.signum() == s && f_b != 0.0`.
    if !(sign(f_b) == s && f_b != 0.0) {
        return WalkStep(false, true, b);
    }
    if (*w).steps == MAX_BRACKET_STEPS || (!d.small_angle && abs(b) >= F32_PHI_EDGE) {
        return WalkStep(true, false, b);
    }
    var secant = 0.0;
    if f_a != f_b {
        secant = (b - (*w).a) * f_b / (f_a - f_b);
    }
    let jump = max(1.5 * abs(secant), (*w).step);
    (*w).step = (*w).step * 2.0;
    (*w).a = b;
    (*w).ev_a = ev_b;
    (*w).steps = (*w).steps + 1u;
    return WalkStep(false, false, limit(d, b + s * jump));
}
