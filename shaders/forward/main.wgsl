// Forward flight, one workgroup per design: the solve's loop around its one pass over the
// disk, and the design's outputs. Twin of `src/cpu/forward/mod.rs` (`evaluate_forward`)
// and of the loop of `newton` in `src/cpu/forward/trim.rs`; entry point `forward_main`.

@group(0) @binding(BIND_RESULTS) var<storage, read_write> results: array<ForwardRecord>;

// Set by any invocation whose loops the driver cut short (see the canary below).
var<workgroup> wg_loops_cut: atomic<u32>;
// Whether the solve's loads need the finite fallback (read uniformly).
var<workgroup> wg_fallback: u32;

// The flight condition of a design's parameter values (`FlightCase::new`).
fn flight_case(p: array<f32, N_PARAMS>) -> FlightCase {
    let radius = p[P_RADIUS_M];
    let area = PI * radius * radius;
    let propulsive = has_flag(chunk_options(), OPT_PROPULSIVE);
    // Only the given one of the two is read (the other has no value).
    return FlightCase(
        p[P_ADVANCE_RATIO],
        p[P_LOCK_NUMBER],
        propulsive,
        select(0.0, p[P_FLAT_PLATE_AREA_M2] / max(area, 1e-30), propulsive),
        select(p[P_DISK_ANGLE_DEG] * DEG_TO_RAD, 0.0, propulsive),
        header.inflow,
        header.azimuth_stations,
    );
}

// Sets invocation `lid`'s trial inflow: the base's plus the plan's scaled step (`bemt`),
// or the plan's mean inflow everywhere.
fn set_trial_inflow(d: Design, lay: Layout, plan: Plan, lid: u32) {
    for (var a = 0u; a < ANNULI_PER_THREAD; a++) {
        if lay.per_annulus {
            trial_li[a] = base_li[a];
            if lid + a * FORWARD_WORKGROUP_SIZE < d.radial_stations {
                trial_li[a] += annulus_step(base_balance[a], plan.dy, lay.len, plan.t);
            }
        } else {
            trial_li[a] = plan.point.mean_li;
        }
    }
}

// The largest |per-annulus step| of invocation `lid`'s annuli for the full (x) and the
// inflow-only (y) steps.
fn annuli_steps(d: Design, lay: Layout, steps: Steps, lid: u32) -> vec2<f32> {
    var m = vec2<f32>(0.0);
    if !lay.per_annulus {
        return m;
    }
    for (var a = 0u; a < ANNULI_PER_THREAD; a++) {
        if lid + a * FORWARD_WORKGROUP_SIZE < d.radial_stations {
            let b = base_balance[a];
            m.x = max(m.x, abs(annulus_step(b, steps.full, lay.len, 1.0)));
            m.y = max(m.y, abs(annulus_step(b, steps.balance, lay.len, 1.0)));
        }
    }
    return m;
}

// Solves the trim of the workgroup's design (`trim`): every invocation takes part; the
// outcome is invocation 0's.
fn trim(d: Design, c: FlightCase, lid: u32) -> TrimOutcome {
    let lay = trim_layout(d.trimmed, c.propulsive, c.inflow);
    var alpha0 = c.disk_angle;
    var ct_start = 0.005;
    if d.trimmed {
        ct_start = d.ct_target;
    }
    // Propulsive trim starts from tan(alpha) = D / W (no H-force), within the searched range.
    if c.propulsive {
        alpha0 = min(atan(0.5 * c.f_over_a * c.mu * c.mu / max(ct_start, 1e-5)), ALPHA_MAX);
    }
    // The start (`Disk::initial_inflow`): Glauert's mean inflow (kappa 1) with its Drees
    // gradients; every invocation computes it alike.
    var start: Point;
    start.s = initial_state(d, c, alpha0);
    let lambda_0 = lambda_0_of(d, c, start.s);
    start.mean_li = glauert_inflow(ct_start, c.mu, lambda_0, 1.0);
    var ky = 0.0;
    if c.inflow != INFLOW_UNIFORM {
        let g = drees(c.mu, lambda_0 + start.mean_li);
        start.kx = g.x;
        ky = g.y;
    }
    for (var a = 0u; a < ANNULI_PER_THREAD; a++) {
        base_li[a] = start.mean_li;
        trial_li[a] = start.mean_li;
    }
    var judge: Judge;
    judge.settle = MAX_SETTLE_STEPS;
    var plan: Plan;
    plan.point = start;
    var first = true;
    for (var guard = 0u; guard < MAX_PASSES; guard++) {
        let acc = pass_part(d, c, lay, plan.point.s, plan.point.kx, ky, lid);
        let tot = reduce_totals(lid, acc);
        if lid == 0u {
            wg_plan = judge_pass(&judge, d, c, lay, plan.point, tot, first);
        }
        first = false;
        plan = workgroupUniformLoad(&wg_plan);
        if plan.accepted != 0u {
            base_li = trial_li;
            base_balance = trial_balance;
        }
        if plan.stop != 0u {
            break;
        }
        if plan.accepted != 0u || plan.replan != 0u {
            if lid == 0u {
                wg_steps = base_steps(&judge, lay);
            }
            let steps = workgroupUniformLoad(&wg_steps);
            if steps.ok == 0u {
                break;
            }
            let mine = annuli_steps(d, lay, steps, lid);
            var vals: array<vec4<f32>, RED_VECS>;
            vals[0] = vec4<f32>(mine, 0.0, 0.0);
            let m = reduce_round(lid, vals, 3u);
            if lid == 0u {
                wg_plan = decide_step(&judge, lay, m[0].xy);
            }
            plan = workgroupUniformLoad(&wg_plan);
            if plan.stop != 0u {
                break;
            }
        }
        set_trial_inflow(d, lay, plan, lid);
    }
    var out: TrimOutcome;
    if lid == 0u {
        out.state = judge.base.s;
        out.loads = loads_of(judge.base_tot);
        out.converged = plan.converged != 0u;
        out.iterations = judge.iterations;
        let l = out.loads;
        wg_fallback = select(0u, 1u, !(finite(l.ct) && finite(l.cq) && finite(l.ch) && finite(l.cp_induced)
            && finite(l.lambda_bar) && finite(l.lambda_i_mean) && finite(l.stall_fraction)
            && finite(l.flap.x) && finite(l.flap.y) && finite(l.flap.z)));
    }
    if workgroupUniformLoad(&wg_fallback) != 0u {
        // Should the solve ever leave the finite range, report Glauert's mean inflow at
        // the closed-form state: finite numbers, flagged not converged.
        let li = glauert_inflow(ct_start, c.mu, lambda_0, KAPPA_F);
        for (var a = 0u; a < ANNULI_PER_THREAD; a++) {
            trial_li[a] = li;
        }
        let acc = pass_part(d, c, lay, start.s, 0.0, 0.0, lid);
        let tot = reduce_totals(lid, acc);
        if lid == 0u {
            out.state = start.s;
            out.loads = loads_of(tot);
            out.converged = false;
        }
    }
    return out;
}

// The record of one forward-flight design from its trim (`evaluate_forward`).
fn forward_record(d: Design, c: FlightCase, t: TrimOutcome, loops_cut: bool) -> ForwardRecord {
    let s = t.state;
    let l = t.loads;
    let mu = c.mu;
    var bits = 0u;
    if !t.converged {
        bits |= STATUS_NOT_CONVERGED;
    }
    if l.stall_fraction > STALL_FLAG_FRACTION {
        bits |= STATUS_STALLED;
    }
    let advancing_tip_mach = tip_mach(d) * (1.0 + mu);
    if advancing_tip_mach > d.polar.mach_crit {
        bits |= STATUS_ADVANCING_TIP_MACH;
    }
    let ct = l.ct;
    let cp = l.cq;
    let cp_climb = d.lambda_c * ct;
    let cp_induced = l.cp_induced + cp_climb;
    let cp_parasite = mu * (ct * tan(s.alpha) - l.ch);
    let lambda_0 = lambda_0_of(d, c, s);
    var rec: ForwardRecord;
    if loops_cut {
        rec.flags = RECORD_LOOPS_CUT;
    }
    var head: SharedRecord;
    head.status = bits;
    set_shared(&head, COL_COLLECTIVE_DEG, s.theta_75 / DEG_TO_RAD);
    set_design_columns(&head, d, ct, cp);
    if ct > KAPPA_CT_MIN {
        // glauert_inflow > 0 for ct > 0; the floor only guards f32 underflow.
        set_shared(&head, COL_KAPPA, l.cp_induced / max(ct * glauert_inflow(ct, mu, lambda_0, 1.0), 1e-30));
    }
    set_shared(&head, COL_CP_INDUCED, cp_induced);
    set_shared(&head, COL_CP_PROFILE, cp - cp_induced - cp_parasite);
    set_shared(&head, COL_INDUCED_VELOCITY_MPS, l.lambda_i_mean * d.tip_speed_mps);
    set_shared(&head, COL_MAX_ALPHA_DEG, l.max_alpha / DEG_TO_RAD);
    set_shared(&head, COL_STALL_FRACTION, l.stall_fraction);
    rec.head = head;
    let airspeed = mu * d.tip_speed_mps / cos(s.alpha);
    set_forward(&rec, COL_AIRSPEED_MPS, airspeed);
    set_forward(&rec, COL_AIRSPEED_KT, airspeed / KNOT_MPS);
    set_forward(&rec, COL_CP_PARASITE, cp_parasite);
    set_forward(&rec, COL_CP_CLIMB, cp_climb);
    let effective = cp - cp_parasite;
    if effective > 0.0 {
        set_forward(&rec, COL_L_OVER_DE, ct * mu / effective);
    }
    set_forward(&rec, COL_THETA_1C_DEG, s.theta_1c / DEG_TO_RAD);
    set_forward(&rec, COL_THETA_1S_DEG, s.theta_1s / DEG_TO_RAD);
    set_forward(&rec, COL_BETA0_DEG, s.beta0 / DEG_TO_RAD);
    set_forward(&rec, COL_BETA1C_DEG, s.beta1c / DEG_TO_RAD);
    set_forward(&rec, COL_BETA1S_DEG, s.beta1s / DEG_TO_RAD);
    set_forward(&rec, COL_DISK_ANGLE_DEG, s.alpha / DEG_TO_RAD);
    set_forward(&rec, COL_CH, l.ch);
    set_forward(&rec, COL_INFLOW_RATIO, l.lambda_bar);
    set_forward(&rec, COL_ADVANCING_TIP_MACH, advancing_tip_mach);
    set_forward(&rec, COL_REVERSE_FLOW_FRACTION, l.reverse_fraction);
    set_forward(&rec, COL_TRIM_ITERATIONS, f32(t.iterations));
    return rec;
}

// One design per workgroup: index = chunk base + workgroup index (`design_params`).
@compute @workgroup_size(FORWARD_WORKGROUP_SIZE)
fn forward_main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let local = wid.x + wid.y * groups.x;
    if local >= header.count {
        return;
    }
    let p = design_params(local);
    let d = design_from_params(p, chunk_options());
    let c = flight_case(p);
    let t = trim(d, c, lid);
    // Canary: a loop of a trip count the compiler cannot know (azimuth_stations >= 4).
    // llvmpipe (Mesa's gallivm) caps the loop iterations of an invocation at 65535 in
    // all, after which every loop exits after one pass: the canary then counts 1, and the
    // record says so (the host refuses such results).
    var canary = 0u;
    for (var i = 0u; i < c.azimuth_stations; i++) {
        canary += 1u;
    }
    if canary != c.azimuth_stations {
        atomicOr(&wg_loops_cut, 1u);
    }
    workgroupBarrier();
    if lid == 0u {
        results[local] = forward_record(d, c, t, atomicLoad(&wg_loops_cut) != 0u);
    }
}
