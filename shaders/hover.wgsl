// Axial flight (hover, climb, descent), one invocation per design.
// Twins: `src/cpu/rotor.rs` (`stations`, `rotor_loads`), `src/cpu/trim.rs` (`trim`,
// `max_thrust`, `initial_estimate`), `src/cpu/hover.rs` (`evaluate_hover`); the entry
// point `hover_main` decodes its design from the chunk's base digits (twin of
// `Sweep::design_params`).

@group(0) @binding(BIND_RESULTS) var<storage, read_write> results: array<SharedRecord>;

// ---- cpu/rotor.rs ----

// Integrated loads of the rotor at one collective.
struct RotorLoads {
    ct: f32,
    cq: f32,
    cp_induced: f32,
    max_alpha: f32,
    stall_fraction: f32,
    lambda_i_mean: f32,
    converged: bool,
    vortex_ring: bool,
    dct_dtheta: f32,
}

// The trim's memory of each annulus between its rotor passes (twin of `WarmStart`): the
// root and its slope along the local pitch at the previous pass, whose collective the
// trim keeps; |phi| > 10 marks none (phi is within +-pi/2). One invocation's own.
var<private> warm: array<vec2<f32>, MAX_STATIONS>;

// The next value from the trail's last `len` values `p` (newest first; twin of the
// short extrapolation of `Trail::predict`).
fn trail_predict(p: array<f32, 5>, len: u32) -> f32 {
    if len == 2u {
        return 2.0 * p[0] - p[1];
    } else if len == 3u {
        return 3.0 * (p[0] - p[1]) + p[2];
    } else if len == 4u {
        return 4.0 * (p[0] + p[2]) - 6.0 * p[1] - p[3];
    }
    return 5.0 * (p[0] - p[3]) + 10.0 * (p[2] - p[1]) + p[4];
}

// Solves every annulus at collective `theta_75` [rad] and integrates (twin of
// `rotor_loads`, and with `warm_from` set, of `rotor_loads_warm`: the annuli start from
// their roots at the collective `warm_from`, extrapolated, and leave theirs; `loose`: the
// trim's first pass, `rotor_loads_warm_to` with `Accuracy::Loose`). Each
// annulus otherwise starts from the roots of the stations inboard, extrapolated (the
// CPU's `Trail`). The stations are recomputed (`station_at`) rather than stored.
fn rotor_loads(d: Design, theta_75: f32, warm_from: f32, use_warm: bool, loose: bool) -> RotorLoads {
    // -3e38 stands for the CPU's -inf (every wrapped alpha is > -pi).
    var out = RotorLoads(0.0, 0.0, 0.0, -3.0e38, 0.0, 0.0, true, false, 0.0);
    let r0 = d.root_cutout;
    let n = min(d.radial_stations, MAX_STATIONS);
    // The trail holds the roots as `phi r^2`, or where the annuli start warm their
    // departures from the warm starts (the CPU's `Trail`). In f32 the departures carry the roots' rounding,
    // which the extrapolation amplifies: the warm start alone is taken instead where it
    // predicted the last root better (the CPU, whose f64 departures carry a billionth of
    // that rounding, has no such test).
    var trail = array<f32, 5>(0.0, 0.0, 0.0, 0.0, 0.0);
    var trail_len = 0u;
    var trail_warm = false;
    var prefer_warm = false;
    for (var i = 0u; i < n; i++) {
        let st = station_at(d, i);
        let theta = theta_at(d, theta_75, st.r);
        let has_warm = use_warm && abs(warm[i].x) < 10.0;
        var base = 0.0;
        if has_warm {
            base = warm[i].x + warm[i].y * (theta - theta_at(d, warm_from, st.r));
        }
        if has_warm != trail_warm {
            trail_len = 0u;
            trail_warm = has_warm;
        }
        var start = base;
        var has_start = has_warm;
        var predicted = 0.0;
        if trail_len >= 2u {
            predicted = trail_predict(trail, trail_len);
            if !has_warm {
                start = predicted / (st.r * st.r);
            } else if !prefer_warm {
                start = base + predicted;
            }
            has_start = true;
        }
        let sol = solve_annulus(d, st, theta, start, has_start, loose);
        let el = sol.element;
        if sol.converged {
            warm[i] = vec2<f32>(el.phi, sol.dphi_dtheta);
            var value = el.phi - base;
            if !has_warm {
                value = el.phi * st.r * st.r;
            }
            if has_warm && trail_len >= 2u {
                prefer_warm = abs(value) < abs(value - predicted);
            }
            trail = array<f32, 5>(value, trail[0], trail[1], trail[2], trail[3]);
            trail_len = min(trail_len + 1u, TRAIL_SHORT);
        } else {
            warm[i] = vec2<f32>(100.0, 0.0);
            trail_len = 0u;
        }
        let dct = 0.5 * st.sigma * el.u2 * el.cn * st.dr;
        out.ct += dct;
        out.cq += 0.5 * st.sigma * el.u2 * el.cq * st.r * st.dr;
        out.cp_induced += el.lambda * dct;
        // The wake's rotation (0 without swirl): an induced loss on top of the element's torque.
        let swirl = swirl_loss(d, st, el) * st.dr;
        out.cq += swirl;
        out.cp_induced += swirl;
        out.max_alpha = max(out.max_alpha, wrap_angle(el.alpha));
        out.lambda_i_mean += (el.lambda - d.lambda_c) * 2.0 * st.r * st.dr;
        if el.stalled {
            out.stall_fraction += st.dr;
        }
        out.converged = out.converged && sol.converged;
        out.vortex_ring = out.vortex_ring || el.vortex_ring;
        out.dct_dtheta += 4.0 * st.r * st.dr * sol.dblade_dtheta * theta_slope(d, st.r);
    }
    // r0 < 1 (validated): both denominators are positive.
    out.stall_fraction = min(out.stall_fraction / max(1.0 - r0, 1e-12), 1.0);
    out.lambda_i_mean /= max(1.0 - r0 * r0, 1e-12);
    return out;
}

// ---- cpu/trim.rs ----

// Most rotor passes of one trim: the search, the golden section with its extra points,
// the refinement.
const MAX_TRIM_PASSES: u32 = TRIM_MAX_BRACKET_STEPS + F32_GOLDEN_ITER + MAX_REFINE_PASSES + 9u;

// The trimmed state.
struct TrimOutcome {
    theta_75: f32,
    loads: RotorLoads,
    converged: bool,
    unreachable: bool,
}

// One iterate of the trim: the CPU's `Point`.
struct TrimPoint {
    theta: f32,
    f: f32,
    loads: RotorLoads,
}

// Closed-form starting collective (uniform inflow, linear lift).
fn initial_estimate(d: Design, ct: f32) -> f32 {
    let a = lift_slope_at(d.polar, 0.75 * tip_mach(d));
    let sa = d.solidity * a;
    // A mean lift coefficient 6 CT / sigma beyond 0.9 cl_max is past the stall peak.
    let ct_c = min(ct, 0.15 * d.solidity * d.polar.cl_max);
    let li = max(ideal_induced_inflow(ct_c, d.lambda_c), 1e-4);
    let theta = 6.0 * ct_c / sa + 1.5 * (d.lambda_c + li) + d.polar.alpha0;
    return clamp(theta, THETA_MIN, THETA_MAX);
}

// Phases of `trim`: what the point just evaluated is.
const TR_SEARCH: u32 = 0u;
const TR_REFINE: u32 = 1u;
// The maximum-thrust search: its lower point, its two first points, its iterations, the
// point one step beyond, the left end of the refinement.
const TR_MAX_LO: u32 = 2u;
const TR_GOLDEN_1: u32 = 3u;
const TR_GOLDEN_2: u32 = 4u;
const TR_GOLDEN: u32 = 5u;
const TR_BEYOND: u32 = 6u;
const TR_LEFT: u32 = 7u;
// `search_step`'s answer at a bound of the range (never a phase).
const TR_UNREACHABLE: u32 = 8u;
// The golden ratio's fractional part (sqrt 5 - 1) / 2.
const GOLDEN: f32 = 0.618033989;

// The refinement's state (twin of `refine`): the bracket and the last two steps.
struct Refine {
    lo: TrimPoint,
    hi: TrimPoint,
    step_last: f32,
    step_before: f32,
    passes: u32,
}

// The start of the refinement of the bracket `other`, `start` (opposite signs).
fn refine_begin(other: TrimPoint, start: TrimPoint) -> Refine {
    if start.f < 0.0 {
        return Refine(start, other, 3.0e38, 3.0e38, 0u);
    }
    return Refine(other, start, 3.0e38, 3.0e38, 0u);
}

// One pass of the refinement at `p`: the next collective, or -1e30 where `p` ends it.
fn refine_next(rf: ptr<function, Refine>, p: TrimPoint, ct_target: f32) -> f32 {
    if p.f == 0.0 || met(p, ct_target) {
        return -1.0e30;
    }
    if p.f < 0.0 {
        (*rf).lo = p;
    } else {
        (*rf).hi = p;
    }
    (*rf).passes += 1u;
    if abs((*rf).hi.theta - (*rf).lo.theta) <= F32_THETA_TOL || (*rf).passes > MAX_REFINE_PASSES {
        return -1.0e30;
    }
    var step = 3.0e38;
    if abs(p.loads.dct_dtheta) > 1e-30 {
        step = -p.f / p.loads.dct_dtheta;
    }
    let next = p.theta + step;
    let inside = (next - (*rf).lo.theta) * (next - (*rf).hi.theta) < 0.0;
    var theta = 0.5 * ((*rf).lo.theta + (*rf).hi.theta);
    if inside && abs(step) <= 0.5 * abs((*rf).step_before) {
        theta = next;
    }
    (*rf).step_before = (*rf).step_last;
    (*rf).step_last = theta - p.theta;
    return theta;
}

// Every annulus converged, CT meets the target to F32_CT_REL_TOL, and the Newton step is
// within F32_THETA_STEP_TOL.
fn met(p: TrimPoint, ct_target: f32) -> bool {
    return p.loads.converged && abs(p.f) <= F32_CT_REL_TOL * max(ct_target, CT_TOL_FLOOR)
        && abs(p.f) <= F32_THETA_STEP_TOL * abs(p.loads.dct_dtheta);
}

// The golden section's state (twin of `max_thrust`): the interval, its two points and
// which of them the point being evaluated replaces, the search's points below (`lo`)
// and at (`hi_theta`) the fall of CT, and the interval's extended start `a0`.
struct Golden {
    a: f32,
    b: f32,
    p1: TrimPoint,
    p2: TrimPoint,
    new_is_p1: bool,
    lo: TrimPoint,
    hi_theta: f32,
    a0: f32,
    it: u32,
}

// The golden section between the points before (`lo`) and after (`hi`) a fall of CT:
// the maximum lies left of `hi`; the interval widens left by one width so it is inside.
fn golden_begin(lo: TrimPoint, hi: TrimPoint) -> Golden {
    let a0 = max(lo.theta - (hi.theta - lo.theta), THETA_MIN);
    return Golden(a0, hi.theta, lo, lo, true, lo, hi.theta, a0, 0u);
}

// One search step from `p` below or above the target, with the iterate `prev` before it
// (where `has_prev`): the next collective (written to `theta`) and the phase of that
// point: on with the search; the golden section (set up in `gs`) where CT stopped
// rising (its slope, or a fall from the iterate below that is not a jump), first the
// point below where there is none; TR_UNREACHABLE at a bound of the range.
fn search_step(p: TrimPoint, prev: TrimPoint, has_prev: bool, gs: ptr<function, Golden>, theta: ptr<function, f32>) -> u32 {
    let dct = p.loads.dct_dtheta;
    if p.f < 0.0 {
        // Below target: go up, unless CT stopped rising.
        var falls = false;
        if has_prev && prev.theta < p.theta {
            let fall = (prev.f - p.f) / (p.theta - prev.theta);
            falls = fall >= 0.0 && fall <= JUMP_RATIO * max(prev.loads.dct_dtheta, dct);
        }
        if dct <= 0.0 || falls {
            if has_prev && prev.theta < p.theta {
                *gs = golden_begin(prev, p);
                *theta = (*gs).b - GOLDEN * ((*gs).b - (*gs).a);
                return TR_GOLDEN_1;
            }
            *theta = max(p.theta - MAX_UP_STEP, THETA_MIN);
            return TR_MAX_LO;
        }
        if p.theta >= THETA_MAX {
            return TR_UNREACHABLE;
        }
        *theta = min(p.theta + min(-p.f / dct, MAX_UP_STEP), THETA_MAX);
        return TR_SEARCH;
    }
    // Above target: go down.
    if p.theta <= THETA_MIN {
        return TR_UNREACHABLE;
    }
    var step = -DOWN_STEP;
    if dct > 0.0 {
        step = -p.f / dct;
    }
    *theta = max(p.theta + step, THETA_MIN);
    return TR_SEARCH;
}

// Solves CT(theta_75) = ct_target (twin of `trim`, with `refine` and `max_thrust`), as
// one loop around a single rotor pass, each warm-started from the one before.
fn trim(d: Design, ct_target: f32) -> TrimOutcome {
    let g = GOLDEN;
    var phase = TR_SEARCH;
    var theta = initial_estimate(d, ct_target);
    var warm_from = theta;
    var use_warm = false;
    // The first pass only steers (the CPU's `trim`): loose, unless at a bound of the range,
    // and taken again exactly where its CT lies within F32_LOOSE_CT_REL of the target.
    var loose = theta > THETA_MIN && theta < THETA_MAX;
    var p: TrimPoint;
    var prev: TrimPoint;
    var has_prev = false;
    var steps = 0u;
    var rf: Refine;
    var gs: Golden;
    for (var k = 0u; k < MAX_TRIM_PASSES; k++) {
        let loads = rotor_loads(d, theta, warm_from, use_warm, loose);
        warm_from = theta;
        use_warm = true;
        let q = TrimPoint(theta, loads.ct - ct_target, loads);
        if loose {
            loose = false;
            if abs(q.f) <= F32_LOOSE_CT_REL * max(ct_target, CT_TOL_FLOOR) {
                continue;
            }
        }
        switch phase {
            case TR_SEARCH: {
                p = q;
                if p.f == 0.0 || met(p, ct_target) {
                    return TrimOutcome(p.theta, p.loads, met(p, ct_target), false);
                }
                if has_prev && (prev.f > 0.0) != (p.f > 0.0) {
                    // The target lies between the last two iterates.
                    rf = refine_begin(prev, p);
                    theta = refine_next(&rf, p, ct_target);
                    if theta < -1.0e29 {
                        return TrimOutcome(p.theta, p.loads, met(p, ct_target), false);
                    }
                    phase = TR_REFINE;
                } else if steps > TRIM_MAX_BRACKET_STEPS {
                    return TrimOutcome(p.theta, p.loads, true, true);
                } else {
                    steps += 1u;
                    phase = search_step(p, prev, has_prev, &gs, &theta);
                    if phase == TR_UNREACHABLE {
                        return TrimOutcome(p.theta, p.loads, true, true);
                    }
                    prev = p;
                    has_prev = true;
                }
            }
            case TR_REFINE: {
                p = q;
                theta = refine_next(&rf, p, ct_target);
                if theta < -1.0e29 {
                    return TrimOutcome(p.theta, p.loads, met(p, ct_target), false);
                }
            }
            case TR_MAX_LO: {
                gs = golden_begin(q, p);
                theta = gs.b - g * (gs.b - gs.a);
                phase = TR_GOLDEN_1;
            }
            case TR_GOLDEN_1: {
                gs.p1 = q;
                theta = gs.a + g * (gs.b - gs.a);
                phase = TR_GOLDEN_2;
            }
            case TR_GOLDEN_2, TR_GOLDEN: {
                if phase == TR_GOLDEN_2 || !gs.new_is_p1 {
                    gs.p2 = q;
                } else {
                    gs.p1 = q;
                }
                phase = TR_GOLDEN;
                if gs.it < F32_GOLDEN_ITER {
                    gs.it += 1u;
                    // Narrow toward the larger CT and evaluate the new inner point.
                    if gs.p1.f > gs.p2.f {
                        gs.b = gs.p2.theta;
                        gs.p2 = gs.p1;
                        theta = gs.b - g * (gs.b - gs.a);
                        gs.new_is_p1 = true;
                    } else {
                        gs.a = gs.p1.theta;
                        gs.p1 = gs.p2;
                        theta = gs.a + g * (gs.b - gs.a);
                        gs.new_is_p1 = false;
                    }
                } else {
                    p = gs.p2;
                    if gs.p1.f > gs.p2.f {
                        p = gs.p1;
                    }
                    if p.f < 0.0 {
                        // A maximum below the target, unless CT rises above it one upward
                        // step further.
                        theta = min(gs.hi_theta + MAX_UP_STEP, THETA_MAX);
                        if theta <= gs.hi_theta {
                            return TrimOutcome(p.theta, p.loads, true, true);
                        }
                        phase = TR_BEYOND;
                    } else if gs.lo.theta < p.theta {
                        // Reachable: CT crosses the target left of the maximum.
                        if gs.lo.f > 0.0 {
                            return TrimOutcome(p.theta, p.loads, false, false);
                        }
                        rf = refine_begin(p, gs.lo);
                        theta = refine_next(&rf, gs.lo, ct_target);
                        if theta < -1.0e29 {
                            return TrimOutcome(gs.lo.theta, gs.lo.loads, met(gs.lo, ct_target), false);
                        }
                        phase = TR_REFINE;
                    } else {
                        theta = gs.a0;
                        phase = TR_LEFT;
                    }
                }
            }
            case TR_BEYOND: {
                if q.f <= p.f {
                    return TrimOutcome(p.theta, p.loads, true, true);
                }
                // CT rises past a dip: the search goes on from there (the point is taken
                // again as a search point, from its own warm start).
                prev = p;
                has_prev = true;
                theta = q.theta;
                phase = TR_SEARCH;
            }
            default: {
                // TR_LEFT: the interval's extended start, left of the maximum.
                if q.f > 0.0 {
                    return TrimOutcome(p.theta, p.loads, false, false);
                }
                rf = refine_begin(p, q);
                theta = refine_next(&rf, q, ct_target);
                if theta < -1.0e29 {
                    return TrimOutcome(q.theta, q.loads, met(q, ct_target), false);
                }
                phase = TR_REFINE;
            }
        }
    }
    return TrimOutcome(p.theta, p.loads, false, false);
}

// ---- cpu/hover.rs ----

// Evaluates one axial-flight design. FM and kappa are derived here, exactly as on the
// CPU; their presence travels in `present`.
fn evaluate_hover(d: Design) -> SharedRecord {
    var bits = 0u;
    var theta_75: f32;
    var loads: RotorLoads;
    if d.trimmed {
        let t = trim(d, d.ct_target);
        if t.unreachable {
            bits |= STATUS_THRUST_UNREACHABLE;
        }
        if !t.converged {
            bits |= STATUS_NOT_CONVERGED;
        }
        theta_75 = t.theta_75;
        loads = t.loads;
    } else {
        theta_75 = d.collective;
        loads = rotor_loads(d, theta_75, theta_75, false, false);
    }
    if !loads.converged {
        bits |= STATUS_NOT_CONVERGED;
    }
    if loads.stall_fraction > 0.0 {
        bits |= STATUS_STALLED;
    }
    if loads.vortex_ring {
        bits |= STATUS_VORTEX_RING;
    }
    let ct = loads.ct;
    let cp = loads.cq;
    var rec: SharedRecord;
    rec.status = bits;
    set_shared(&rec, COL_COLLECTIVE_DEG, theta_75 / DEG_TO_RAD);
    set_design_columns(&rec, d, ct, cp);
    if d.lambda_c == 0.0 && ct > 0.0 && cp > 0.0 {
        // ct^1.5 as ct sqrt(ct) (ct > 0).
        set_shared(&rec, COL_FIGURE_OF_MERIT, ct * sqrt(ct) / sqrt(2.0) / cp);
    }
    if ct > KAPPA_CT_MIN {
        // ideal_induced_inflow > 0 for ct > 0; the floor only guards f32 underflow.
        let kappa = (loads.cp_induced - d.lambda_c * ct) / max(ct * ideal_induced_inflow(ct, d.lambda_c), 1e-30);
        set_shared(&rec, COL_KAPPA, kappa);
    }
    set_shared(&rec, COL_CP_INDUCED, loads.cp_induced);
    set_shared(&rec, COL_CP_PROFILE, cp - loads.cp_induced);
    set_shared(&rec, COL_INDUCED_VELOCITY_MPS, loads.lambda_i_mean * d.tip_speed_mps);
    set_shared(&rec, COL_MAX_ALPHA_DEG, loads.max_alpha / DEG_TO_RAD);
    set_shared(&rec, COL_STALL_FRACTION, loads.stall_fraction);
    return rec;
}

// One design per invocation: index = chunk base + local index (`design_params`).
@compute @workgroup_size(WORKGROUP_SIZE)
fn hover_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let local = gid.x + gid.y * header.row_len;
    if local >= header.count {
        return;
    }
    results[local] = evaluate_hover(design_from_params(design_params(local), chunk_options()));
}
