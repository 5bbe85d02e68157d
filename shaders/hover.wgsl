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
}

// Solves every annulus at collective `theta_75` [rad] from scratch and integrates. The
// stations are recomputed (`station_at`) rather than stored: cheaper than 20 KiB of
// private memory per invocation.
fn rotor_loads(d: Design, theta_75: f32) -> RotorLoads {
    // -3e38 stands for the CPU's -inf (every wrapped alpha is > -pi).
    var out = RotorLoads(0.0, 0.0, 0.0, -3.0e38, 0.0, 0.0, true, false);
    let r0 = d.root_cutout;
    let n = min(d.radial_stations, MAX_STATIONS);
    for (var i = 0u; i < n; i++) {
        let st = station_at(d, i);
        let theta = theta_at(d, theta_75, st.r);
        let sol = solve_annulus(d, st, theta);
        let el = sol.element;
        let dct = 0.5 * st.sigma * el.u2 * el.cn * st.dr;
        out.ct += dct;
        out.cq += 0.5 * st.sigma * el.u2 * el.cq * st.r * st.dr;
        out.cp_induced += el.lambda * dct;
        out.max_alpha = max(out.max_alpha, wrap_angle(el.alpha));
        out.lambda_i_mean += (el.lambda - d.lambda_c) * 2.0 * st.r * st.dr;
        if el.stalled {
            out.stall_fraction += st.dr;
        }
        out.converged = out.converged && sol.converged;
        out.vortex_ring = out.vortex_ring || el.vortex_ring;
    }
    // r0 < 1 (validated): both denominators are positive.
    out.stall_fraction /= max(1.0 - r0, 1e-12);
    out.lambda_i_mean /= max(1.0 - r0 * r0, 1e-12);
    return out;
}

// ---- cpu/trim.rs ----

// Highest and lowest collective the trim searches [rad] (60 deg, -30 deg).
const THETA_MAX: f32 = 1.04719755;
const THETA_MIN: f32 = -0.523598776;
// Collective tolerance of the Brent refinement [rad]; the CPU's 1e-12 is below f32
// resolution of theta.
const THETA_TOL: f32 = 1e-6;
// Relative tolerance on CT at the trimmed collective: the CPU's 1e-10 is below the f32
// noise of the rotor integral (~1e-6 relative); 1e-4 is well inside the 1e-3 the
// GPU path is held to.
const CT_REL_TOL: f32 = 1e-4;
// Bound on secant steps while bracketing (the CPU's `trim::MAX_BRACKET_STEPS`; renamed,
// WGSL has one namespace and annulus.wgsl has its own `MAX_BRACKET_STEPS`).
const TRIM_MAX_BRACKET_STEPS: u32 = 40u;
// Golden-section iterations of the maximum-thrust search: 40 instead of the CPU's 60,
// 0.618^40 ~ 4e-9 of the interval is already below f32 resolution of theta.
const GOLDEN_ITER: u32 = 40u;
// One degree [rad].
const ONE_DEG: f32 = 0.0174532925;

// The trimmed state.
struct TrimOutcome {
    theta_75: f32,
    loads: RotorLoads,
    converged: bool,
    unreachable: bool,
}

// One evaluation of the trim: the CPU's tuple `(theta, f, loads)`.
struct TrimPoint {
    theta: f32,
    f: f32,
    loads: RotorLoads,
}

// Closed-form starting collective and dCT/dtheta_75 (the CPU's tuple).
struct Estimate {
    theta: f32,
    slope: f32,
}

// The CPU's `eval` closure: loads at `theta` and the distance to the target.
fn trim_eval(d: Design, theta: f32, ct_target: f32) -> TrimPoint {
    let loads = rotor_loads(d, theta);
    return TrimPoint(theta, loads.ct - ct_target, loads);
}

// Closed-form starting collective and dCT/dtheta_75 (uniform inflow, linear lift).
fn initial_estimate(d: Design, ct: f32) -> Estimate {
    let a = lift_slope_at(d.polar, 0.75 * tip_mach(d));
    let sa = d.solidity * a;
    let li = max(ideal_induced_inflow(ct, d.lambda_c), 1e-4);
    let theta = 6.0 * ct / sa + 1.5 * (d.lambda_c + li) + d.polar.alpha0;
    let slope = (sa / 6.0) / (1.0 + sa / (16.0 * li));
    return Estimate(clamp(theta, THETA_MIN, THETA_MAX), slope);
}

// Solves CT(theta_75) = ct_target. Converged means the collective bracket closed and
// CT meets the target to CT_REL_TOL.
fn trim(d: Design, ct_target: f32) -> TrimOutcome {
    let est = initial_estimate(d, ct_target);
    let theta0 = est.theta;
    let p0 = trim_eval(d, theta0, ct_target);
    // (theta, f, loads) of the two latest points, `lo` below `hi` in theta.
    // slope > 0: solidity and lift slope are validated positive.
    let theta1 = clamp(theta0 - p0.f / est.slope, THETA_MIN, THETA_MAX);
    var p1 = p0;
    if theta1 != theta0 {
        p1 = trim_eval(d, theta1, ct_target);
    }
    var lo = p0;
    var hi = p1;
    if lo.theta > hi.theta {
        let t = lo; lo = hi; hi = t;
    }
    var steps = 0u;
    // Bounded: every pass either returns or takes a step, and steps > 40 returns.
    while (lo.f > 0.0) == (hi.f > 0.0) && lo.f != 0.0 && hi.f != 0.0 {
        steps += 1u;
        let rising = hi.f > lo.f;
        if lo.f < 0.0 {
            // Below target: go up, unless CT stopped rising (a maximum lies near).
            if !rising && hi.theta > lo.theta {
                return max_thrust(d, lo, hi, ct_target);
            }
            if hi.theta >= THETA_MAX || steps > TRIM_MAX_BRACKET_STEPS {
                return TrimOutcome(hi.theta, hi.loads, true, true);
            }
            // rising: hi.f > lo.f, the denominator is positive.
            var secant = 0.0;
            if rising {
                secant = -hi.f * (hi.theta - lo.theta) / (hi.f - lo.f);
            }
            let step = max(max(1.5 * secant, ONE_DEG), hi.theta - lo.theta);
            let theta = min(hi.theta + step, THETA_MAX);
            let p = trim_eval(d, theta, ct_target);
            lo = hi;
            hi = p;
        } else {
            // Above target: go down.
            if lo.theta <= THETA_MIN || steps > TRIM_MAX_BRACKET_STEPS {
                return TrimOutcome(lo.theta, lo.loads, true, true);
            }
            var secant = 0.0;
            if rising {
                secant = lo.f * (hi.theta - lo.theta) / (hi.f - lo.f);
            }
            let step = max(max(1.5 * secant, ONE_DEG), hi.theta - lo.theta);
            let theta = max(lo.theta - step, THETA_MIN);
            let p = trim_eval(d, theta, ct_target);
            hi = lo;
            lo = p;
        }
    }
    let root = brent_theta(d, ct_target, lo, hi);
    return TrimOutcome(root.x, root.aux, met(root, ct_target), false);
}

// The CPU's `met` closure: Brent converged, every annulus converged, CT on target.
fn met(root: ThetaRoot, ct_target: f32) -> bool {
    return root.converged && root.aux.converged && abs(root.fx) <= CT_REL_TOL * ct_target;
}

// Golden-section search for the maximum of CT between the points before and after a
// fall of CT; then either refines the trim below the maximum or flags the target
// unreachable at the maximum.
fn max_thrust(d: Design, lo: TrimPoint, hi: TrimPoint, ct_target: f32) -> TrimOutcome {
    // The maximum lies left of `hi`; widen left by one interval so it is inside.
    let width = hi.theta - lo.theta;
    let a0 = max(lo.theta - width, THETA_MIN);
    var a = a0;
    var b = hi.theta;
    let g = 0.618033989;
    var x1 = b - g * (b - a);
    var x2 = a + g * (b - a);
    var p1 = trim_eval(d, x1, ct_target);
    var p2 = trim_eval(d, x2, ct_target);
    for (var it = 0u; it < GOLDEN_ITER; it++) {
        if p1.f > p2.f {
            b = x2;
            x2 = x1;
            p2 = p1;
            x1 = b - g * (b - a);
            p1 = trim_eval(d, x1, ct_target);
        } else {
            a = x1;
            x1 = x2;
            p1 = p2;
            x2 = a + g * (b - a);
            p2 = trim_eval(d, x2, ct_target);
        }
    }
    var best = p2;
    if p1.f > p2.f {
        best = p1;
    }
    let theta_max = best.theta;
    if best.f < 0.0 {
        return TrimOutcome(theta_max, best.loads, true, true);
    }
    // Reachable: CT crosses the target left of the maximum, from a point below target.
    var left = lo;
    if !(lo.theta < theta_max) {
        left = trim_eval(d, a0, ct_target);
    }
    if left.f > 0.0 {
        return TrimOutcome(theta_max, best.loads, false, false);
    }
    let root = brent_theta(d, ct_target, left, best);
    return TrimOutcome(root.x, root.aux, met(root, ct_target), false);
}

// A root of the trim (twin of `cpu::brent::Root<RotorLoads>`).
struct ThetaRoot {
    x: f32,
    fx: f32,
    aux: RotorLoads,
    converged: bool,
}

// `cpu::brent::brent` on the trim residual with tol = THETA_TOL and at most 100
// iterations (the shared `common/brent.wgsl`); `aux` (the loads) follows the point b,
// `aux_a` and `aux_c` the points a and c.
fn brent_theta(d: Design, ct_target: f32, lo: TrimPoint, hi: TrimPoint) -> ThetaRoot {
    var br = brent_begin(lo.theta, lo.f, hi.theta, hi.f);
    var aux_a = lo.loads;
    var aux = hi.loads;
    if brent_swaps(lo.f, hi.f) {
        aux_a = hi.loads;
        aux = lo.loads;
    }
    var aux_c = aux_a;
    for (var it = 0u; it < 100u; it++) {
        let moves = brent_step(&br, THETA_TOL, false);
        if (moves & BRENT_C_FROM_A) != 0u {
            aux_c = aux_a;
        }
        if (moves & BRENT_ROTATE) != 0u {
            aux_a = aux;
            aux = aux_c;
            aux_c = aux_a;
        }
        if (moves & BRENT_CONVERGED) != 0u {
            return ThetaRoot(br.b, br.fb, aux, true);
        }
        aux_a = aux;
        let p = trim_eval(d, br.b, ct_target);
        br.fb = p.f;
        aux = p.loads;
    }
    return ThetaRoot(br.b, br.fb, aux, false);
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
        loads = rotor_loads(d, theta_75);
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
    let scale = thrust_scale_n(d);
    var rec: SharedRecord;
    rec.status = bits;
    set_shared(&rec, COL_COLLECTIVE_DEG, theta_75 / DEG_TO_RAD);
    set_shared(&rec, COL_CT, ct);
    set_shared(&rec, COL_CP, cp);
    set_shared(&rec, COL_CT_OVER_SIGMA, ct / d.solidity);
    if d.lambda_c == 0.0 && ct > 0.0 && cp > 0.0 {
        // ct^1.5 as ct sqrt(ct) (ct > 0).
        set_shared(&rec, COL_FIGURE_OF_MERIT, ct * sqrt(ct) / sqrt(2.0) / cp);
    }
    if ct > 0.0 {
        // ideal_induced_inflow > 0 for ct > 0; the floor only guards f32 underflow.
        let kappa = (loads.cp_induced - d.lambda_c * ct) / max(ct * ideal_induced_inflow(ct, d.lambda_c), 1e-30);
        set_shared(&rec, COL_KAPPA, kappa);
    }
    set_shared(&rec, COL_CP_INDUCED, loads.cp_induced);
    set_shared(&rec, COL_CP_PROFILE, cp - loads.cp_induced);
    set_shared(&rec, COL_THRUST_N, ct * scale);
    set_shared(&rec, COL_POWER_KW, cp * scale * d.tip_speed_mps / 1000.0);
    set_shared(&rec, COL_TORQUE_NM, cp * scale * d.radius_m);
    set_shared(&rec, COL_INDUCED_VELOCITY_MPS, loads.lambda_i_mean * d.tip_speed_mps);
    set_shared(&rec, COL_TIP_MACH, tip_mach(d));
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
