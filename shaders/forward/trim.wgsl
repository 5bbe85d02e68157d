// Forward-flight trim: one damped Newton solve of the controls, the flapping, the disk
// angle and the inflow field together, with inflow-only steps at the start and after
// coupled steps far from the trim. Twin of `src/cpu/forward/trim.rs` (same names and
// rules; see its docs). The CPU's `newton` loop becomes one loop around a single pass over
// the disk shared by the workgroup: each pass is either a trial point of the line search
// or the first point; invocation 0 judges it and plans the next one (`Plan`), every
// invocation reads the plan with `workgroupUniformLoad`, so every barrier stays in uniform
// control flow. Tolerances are the f32 ones of the generated prelude (`F32_*`).

// The dense values of a point: the state, Drees' kx and the mean inflow (`glauert`,
// `uniform`).
struct Point {
    s: State,
    kx: f32,
    mean_li: f32,
}

// The value of dense unknown `kind` at point `p`.
fn point_get(kind: u32, p: Point) -> f32 {
    switch kind {
        case KIND_THETA75: { return p.s.theta_75; }
        case KIND_THETA1C: { return p.s.theta_1c; }
        case KIND_THETA1S: { return p.s.theta_1s; }
        case KIND_BETA0: { return p.s.beta0; }
        case KIND_BETA1C: { return p.s.beta1c; }
        case KIND_BETA1S: { return p.s.beta1s; }
        case KIND_DISK_ANGLE: { return p.s.alpha; }
        case KIND_DREES_KX: { return p.kx; }
        default: { return p.mean_li; }
    }
}

// Sets dense unknown `kind` of point `p` to `v` (the disk angle clamped to ALPHA_MAX).
fn point_set(kind: u32, v: f32, p: ptr<function, Point>) {
    switch kind {
        case KIND_THETA75: { (*p).s.theta_75 = v; }
        case KIND_THETA1C: { (*p).s.theta_1c = v; }
        case KIND_THETA1S: { (*p).s.theta_1s = v; }
        case KIND_BETA0: { (*p).s.beta0 = v; }
        case KIND_BETA1C: { (*p).s.beta1c = v; }
        case KIND_BETA1S: { (*p).s.beta1s = v; }
        case KIND_DISK_ANGLE: { (*p).s.alpha = clamp(v, -ALPHA_MAX, ALPHA_MAX); }
        case KIND_DREES_KX: { (*p).kx = v; }
        default: { (*p).mean_li = v; }
    }
}

// Whether unknown `kind`'s equation is a trim condition (thrust, flapping, propulsive).
fn is_trim(kind: u32) -> bool {
    return kind != KIND_DREES_KX && kind != KIND_MEAN_INFLOW;
}

// The dense unknowns (the CPU's `layout`).
fn trim_layout(trimmed: bool, propulsive: bool, inflow: u32) -> Layout {
    var lay: Layout;
    var n = 0u;
    if trimmed {
        lay.unknowns[0] = KIND_THETA75;
        lay.unknowns[1] = KIND_THETA1C;
        lay.unknowns[2] = KIND_THETA1S;
        lay.unknowns[3] = KIND_BETA0;
        n = 4u;
    } else {
        lay.unknowns[0] = KIND_BETA0;
        lay.unknowns[1] = KIND_BETA1C;
        lay.unknowns[2] = KIND_BETA1S;
        n = 3u;
    }
    if propulsive {
        lay.unknowns[n] = KIND_DISK_ANGLE;
        n += 1u;
    }
    if inflow != INFLOW_UNIFORM {
        lay.unknowns[n] = KIND_DREES_KX;
        n += 1u;
    }
    if inflow != INFLOW_BEMT {
        lay.unknowns[n] = KIND_MEAN_INFLOW;
        n += 1u;
    }
    lay.len = n;
    lay.per_annulus = inflow == INFLOW_BEMT;
    return lay;
}

// Closed-form starting state (small angles, linear lift, uniform Glauert inflow).
fn initial_state(d: Design, c: FlightCase, alpha: f32) -> State {
    let mu = c.mu;
    let gamma = c.lock_number;
    let sa = d.solidity * d.polar.lift_slope;
    let tw = guess_twist(d);
    var s = State(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, alpha);
    let lambda_0 = lambda_0_of(d, c, s);
    var ct = 0.0;
    if d.trimmed {
        ct = d.ct_target;
    }
    ct = max(ct, 1e-5);
    let lambda = lambda_0 + glauert_inflow(ct, mu, lambda_0, KAPPA_F);
    let m2 = mu * mu;
    if d.trimmed {
        let k = 1.0 / (0.25 + 0.375 * m2);
        let t1s_0 = k * mu * (-0.5 * tw + 0.5 * lambda);
        let t1s_th = -k * 2.0 * mu / 3.0;
        let rhs = 2.0 * d.ct_target / max(sa, 1e-30) - tw / 4.0 * (1.0 + m2) + lambda / 2.0 - mu * t1s_0 / 2.0;
        // (1 + 1.5 mu^2)/3 + mu t1s_th/2 >= 0.3 for mu <= 1; the floor only guards the division.
        let den = (1.0 + 1.5 * m2) / 3.0 + mu * t1s_th / 2.0;
        let theta_0 = rhs / select(den, 1e-6, abs(den) < 1e-6);
        s.theta_1s = t1s_0 + t1s_th * theta_0;
        s.theta_75 = theta_0 + 0.75 * tw;
        s.beta0 = gamma
            * (theta_0 / 8.0 * (1.0 + m2) + tw / 10.0 + m2 * tw / 12.0 + mu * s.theta_1s / 6.0 - lambda / 6.0);
        s.theta_1c = (4.0 / 3.0) * mu * s.beta0 / (1.0 + 0.5 * m2);
    } else {
        let theta_0 = d.collective - 0.75 * tw;
        s.theta_75 = d.collective;
        s.beta0 = gamma * (theta_0 / 8.0 * (1.0 + m2) + tw / 10.0 + m2 * tw / 12.0 - lambda / 6.0);
        // 1 - mu^2/2 >= 1/2 (mu <= 1).
        s.beta1c = -mu * (8.0 / 3.0 * theta_0 + 2.0 * tw - 2.0 * lambda) / max(1.0 - 0.5 * m2, 0.5);
        s.beta1s = -(4.0 / 3.0) * mu * s.beta0 / (1.0 + 0.5 * m2);
    }
    return s;
}

// The dense residuals of a pass with their derivatives (the CPU's `Residuals`).
struct Residuals {
    r: array<f32, MAX_DENSE>,
    d_sums: array<Sums8, MAX_DENSE>,
    direct: array<array<f32, MAX_DENSE>, MAX_DENSE>,
    trim_norm: f32,
    merit: f32,
    inflow_merit: f32,
}

// The column of kind `kind` in `lay`, or MAX_DENSE when it is not an unknown.
fn column(lay: Layout, kind: u32) -> u32 {
    for (var k = 0u; k < lay.len; k++) {
        if lay.unknowns[k] == kind {
            return k;
        }
    }
    return MAX_DENSE;
}

// The residuals of `lay` at point `p` from the totals `tot`, one equation per unknown
// (the CPU's `residuals` with its `row`s). A division the CPU would make infinite gives
// 3.4e38 (not finite for `finite`).
fn residuals(d: Design, c: FlightCase, lay: Layout, p: Point, tot: Acc) -> Residuals {
    var out: Residuals;
    let mu = c.mu;
    let gamma = c.lock_number;
    out.merit = tot.v[ACC_SCALARS].x;
    out.inflow_merit = tot.v[ACC_SCALARS].x;
    let s = p.s;
    var trim_ok = true;
    for (var i = 0u; i < lay.len; i++) {
        let kind = lay.unknowns[i];
        var weight = 1.0;
        switch kind {
            case KIND_THETA75: {
                let ct = max(d.ct_target, 1e-30);
                out.r[i] = (sum_of(tot, SUM_CT) - d.ct_target) / ct;
                out.d_sums[i].a.x = 1.0 / ct;
            }
            case KIND_BETA0: {
                out.r[i] = s.beta0 - gamma * sum_of(tot, SUM_M0);
                out.d_sums[i].a.y = -gamma;
                out.direct[i][i] = 1.0;
            }
            case KIND_THETA1C, KIND_BETA1C: {
                out.r[i] = gamma * sum_of(tot, SUM_M1C);
                out.d_sums[i].a.z = gamma;
            }
            case KIND_THETA1S, KIND_BETA1S: {
                out.r[i] = gamma * sum_of(tot, SUM_M1S);
                out.d_sums[i].a.w = gamma;
            }
            case KIND_DISK_ANGLE: {
                var w = sum_of(tot, SUM_CT);
                var dw_ct = 1.0;
                if d.trimmed {
                    w = d.ct_target;
                    dw_ct = 0.0;
                }
                let ca = cos(s.alpha);
                let sec2 = 1.0 / max(ca * ca, 0.25);
                let tn = tan(s.alpha);
                let force = 0.5 * c.f_over_a * mu * mu * sec2 + sum_of(tot, SUM_CH);
                if abs(w) > 1e-30 {
                    out.r[i] = tn - force / w;
                    out.d_sums[i].b.x = -1.0 / w;
                    out.d_sums[i].a.x = dw_ct * force / (w * w);
                    out.direct[i][i] = sec2 - c.f_over_a * mu * mu * tn * sec2 / w;
                } else {
                    out.r[i] = 3.4e38;
                }
            }
            case KIND_DREES_KX: {
                let mi = mean_inflow(tot);
                let kd = drees_kx(mu, mi.value);
                out.r[i] = p.kx - kd.x;
                out.d_sums[i] = Sums8(-kd.y * mi.d.a, -kd.y * mi.d.b);
                out.direct[i][i] = 1.0;
            }
            default: {
                // The mean inflow: li sqrt(mu^2 + lambda^2) = kappa_f CT / 2.
                let li = p.mean_li;
                let lambda = lambda_0_of(d, c, s) + li;
                let q = sqrt(mu * mu + lambda * lambda);
                var dq = 0.0;
                if q > 0.0 {
                    dq = lambda / q;
                }
                out.r[i] = li * q - 0.5 * KAPPA_F * sum_of(tot, SUM_CT);
                out.d_sums[i].a.x = -0.5 * KAPPA_F;
                out.direct[i][i] = q + li * dq;
                let a = column(lay, KIND_DISK_ANGLE);
                if a < MAX_DENSE {
                    let ca = cos(s.alpha);
                    out.direct[i][a] = li * dq * mu / max(ca * ca, 0.25);
                }
                weight = 1.0 / max(q, 1e-12);
            }
        }
        let square = (out.r[i] * weight) * (out.r[i] * weight);
        out.merit += square;
        if is_trim(kind) {
            trim_ok = trim_ok && finite(out.r[i]);
            out.trim_norm = max(out.trim_norm, abs(out.r[i]));
        } else {
            out.inflow_merit += square;
        }
    }
    if !trim_ok || !finite(out.merit) {
        out.trim_norm = 3.4e38;
        out.merit = 3.4e38;
    }
    return out;
}

// Largest |v| of the first n; a non-finite one counts as 3.4e38.
fn norm(v: array<f32, MAX_DENSE>, n: u32) -> f32 {
    var m = 0.0;
    var ok = true;
    for (var i = 0u; i < n; i++) {
        ok = ok && finite(v[i]);
        m = max(m, abs(v[i]));
    }
    return select(3.4e38, m, ok);
}

// Solves jac dx = rhs by Gaussian elimination with partial pivoting (the CPU's LU
// solve); false where a pivot is zero (singular) or the result is not finite.
fn solve_linear(jac: ptr<function, array<array<f32, MAX_DENSE>, MAX_DENSE>>,
                rhs: ptr<function, array<f32, MAX_DENSE>>, n: u32) -> bool {
    for (var col = 0u; col < n; col++) {
        var piv = col;
        for (var row = col + 1u; row < n; row++) {
            if abs((*jac)[row][col]) > abs((*jac)[piv][col]) {
                piv = row;
            }
        }
        if !(abs((*jac)[piv][col]) > 0.0) || !finite((*jac)[piv][col]) {
            return false;
        }
        if piv != col {
            let row_c = (*jac)[col];
            (*jac)[col] = (*jac)[piv];
            (*jac)[piv] = row_c;
            let b_c = (*rhs)[col];
            (*rhs)[col] = (*rhs)[piv];
            (*rhs)[piv] = b_c;
        }
        let p = (*jac)[col][col];
        for (var row = col + 1u; row < n; row++) {
            let f = (*jac)[row][col] / p;
            for (var k = col; k < n; k++) {
                (*jac)[row][k] -= f * (*jac)[col][k];
            }
            (*rhs)[row] -= f * (*rhs)[col];
        }
    }
    for (var i = n; i > 0u; i--) {
        let row = i - 1u;
        var acc = (*rhs)[row];
        for (var k = row + 1u; k < n; k++) {
            acc -= (*jac)[row][k] * (*rhs)[k];
        }
        (*rhs)[row] = acc / (*jac)[row][row];
    }
    return norm(*rhs, n) < 3.4e38;
}

// A dense Newton step (the CPU's `dense_step`): `inflow_only` holds the controls (their
// rows and columns become the identity, their steps 0). `ok` false: singular or not finite.
struct DenseStep {
    dy: array<f32, MAX_DENSE>,
    ok: bool,
}

fn dense_step(lay: Layout, res: Residuals, tot: Acc, inflow_only: bool) -> DenseStep {
    var a: array<array<f32, MAX_DENSE>, MAX_DENSE>;
    var b: array<f32, MAX_DENSE>;
    let n = lay.len;
    for (var i = 0u; i < n; i++) {
        if inflow_only && is_trim(lay.unknowns[i]) {
            a[i][i] = 1.0;
            continue;
        }
        let ds = res.d_sums[i];
        b[i] = -res.r[i] + dot(ds.a, tot.v[ACC_SCHUR_H]) + dot(ds.b, tot.v[ACC_SCHUR_H + 1u]);
        for (var k = 0u; k < n; k++) {
            if inflow_only && is_trim(lay.unknowns[k]) {
                continue;
            }
            a[i][k] = res.direct[i][k] + dot(ds.a, tot.v[ACC_DMS + 2u * k]) + dot(ds.b, tot.v[ACC_DMS + 2u * k + 1u]);
        }
    }
    var out: DenseStep;
    out.ok = solve_linear(&a, &b, n);
    out.dy = b;
    return out;
}

// The Newton step of one annulus' inflow, scaled by `t`, after the dense step `dy`.
fn annulus_step(b: Balance, dy: array<f32, MAX_DENSE>, n: u32, t: f32) -> f32 {
    var coupled = 0.0;
    for (var k = 0u; k < n; k++) {
        coupled += b.d_dense[k] * dy[k];
    }
    return -t * (b.h + coupled) / b.d_li;
}

// The largest inflow step of the mean inflow and Drees' kx step and the largest angle
// step of dense step `dy` (the CPU's `step_sizes` without the per-annulus part).
fn dense_sizes(lay: Layout, dy: array<f32, MAX_DENSE>) -> vec3<f32> {
    var out = vec3<f32>(0.0);
    for (var m = 0u; m < lay.len; m++) {
        let v = abs(dy[m]);
        let kind = lay.unknowns[m];
        if kind == KIND_DREES_KX {
            out.y = v;
        } else if kind == KIND_MEAN_INFLOW {
            out.x = max(out.x, v);
        } else {
            out.z = max(out.z, v);
        }
    }
    return out;
}

// What invocation 0 decided, for every invocation: whether the solve ended (and
// converged), whether the pass just made is the new base, whether the base's steps are
// to be planned again (`replan`: an inflow-only line search gave up), and the next trial
// point (its dense values, the step `dy` with its scale `t`, for the per-annulus inflows).
struct Plan {
    stop: u32,
    converged: u32,
    accepted: u32,
    replan: u32,
    point: Point,
    t: f32,
    dy: array<f32, MAX_DENSE>,
}

// The full and inflow-only steps at the base, for every invocation's annuli.
struct Steps {
    full: array<f32, MAX_DENSE>,
    balance: array<f32, MAX_DENSE>,
    ok: u32,
}

var<workgroup> wg_plan: Plan;
var<workgroup> wg_steps: Steps;

// Invocation 0's state of the solve (the CPU's `newton` locals).
struct Judge {
    base: Point,
    base_tot: Acc,
    res: Residuals,
    settle: u32,
    iterations: u32,
    halvings: u32,
    coupled: bool,
    trim_before: f32,
    dy: array<f32, MAX_DENSE>,
    t: f32,
    full: DenseStep,
    balance: DenseStep,
}

// The solve's outcome, on invocation 0.
struct TrimOutcome {
    state: State,
    loads: DiskLoads,
    converged: bool,
    iterations: u32,
}

// The next trial point from the base along `dy` scaled by `t`.
fn trial_point(lay: Layout, base: Point, dy: array<f32, MAX_DENSE>, t: f32) -> Point {
    var p = base;
    for (var m = 0u; m < lay.len; m++) {
        let kind = lay.unknowns[m];
        point_set(kind, point_get(kind, base) + t * dy[m], &p);
    }
    return p;
}

// Invocation 0: judges the pass just made at the trial point (`tot`): the first pass,
// or a line-search trial that lowers the merit, becomes the base; a failed trial halves
// the step (or ends the solve). Returns the plan with `accepted` and `stop` set.
fn judge_pass(j: ptr<function, Judge>, d: Design, c: FlightCase, lay: Layout, trial: Point, tot: Acc, first: bool) -> Plan {
    var plan: Plan;
    let r = residuals(d, c, lay, trial, tot);
    var accept = first;
    if !first {
        var now = r.inflow_merit;
        var before = (*j).res.inflow_merit;
        if (*j).coupled {
            now = r.merit;
            before = (*j).res.merit;
        }
        accept = finite(now) && finite(r.merit) && (now < before || now <= F32_MERIT_FLOOR);
    }
    if accept {
        if !first && (*j).coupled && (*j).trim_before > CORRECT_ABOVE {
            (*j).settle = CORRECTION_STEPS;
        }
        (*j).base = trial;
        (*j).base_tot = tot;
        (*j).res = r;
        plan.accepted = 1u;
        return plan;
    }
    (*j).t *= 0.5;
    (*j).halvings += 1u;
    if (*j).halvings > MAX_HALVINGS {
        if (*j).coupled {
            plan.stop = 1u;
            return plan;
        }
        // An inflow-only step that does not lower the merit: go on with coupled ones.
        (*j).settle = 0u;
        plan.replan = 1u;
        return plan;
    }
    plan.point = trial_point(lay, (*j).base, (*j).dy, (*j).t);
    plan.t = (*j).t;
    plan.dy = (*j).dy;
    return plan;
}

// Invocation 0: the steps at the base.
fn base_steps(j: ptr<function, Judge>, lay: Layout) -> Steps {
    (*j).full = dense_step(lay, (*j).res, (*j).base_tot, false);
    (*j).balance = dense_step(lay, (*j).res, (*j).base_tot, true);
    var s: Steps;
    s.full = (*j).full.dy;
    s.balance = (*j).balance.dy;
    s.ok = select(0u, 1u, (*j).full.ok && (*j).balance.ok && finite((*j).res.merit) && finite((*j).res.trim_norm));
    return s;
}

// Invocation 0: convergence, and the next step from the base, given the largest
// per-annulus inflow steps of the full (`annuli.x`) and inflow-only (`annuli.y`) steps.
fn decide_step(j: ptr<function, Judge>, lay: Layout, annuli: vec2<f32>) -> Plan {
    var plan: Plan;
    let bs = dense_sizes(lay, (*j).balance.dy);
    let balance_step = max(bs.x, annuli.y);
    if (*j).res.trim_norm <= F32_TRIM_TOL && balance_step <= F32_LAMBDA_TOL && bs.y <= F32_DREES_TOL {
        plan.stop = 1u;
        plan.converged = 1u;
        return plan;
    }
    let coupled = (*j).settle == 0u || max(balance_step, bs.y) <= SETTLE_RATIO * (*j).res.trim_norm;
    if coupled {
        (*j).settle = 0u;
        if (*j).iterations == MAX_NEWTON_ITER {
            plan.stop = 1u;
            return plan;
        }
        (*j).iterations += 1u;
        (*j).dy = (*j).full.dy;
    } else {
        (*j).settle -= 1u;
        (*j).dy = (*j).balance.dy;
    }
    (*j).coupled = coupled;
    var sizes = dense_sizes(lay, (*j).dy);
    sizes.x = max(sizes.x, select(annuli.y, annuli.x, coupled));
    if !finite(sizes.x) {
        plan.stop = 1u;
        return plan;
    }
    var t = min(1.0, MAX_STEP / max(sizes.z, 1e-30));
    t = min(t, min(MAX_INFLOW_STEP / max(sizes.x, 1e-30), MAX_KX_STEP / max(sizes.y, 1e-30)));
    (*j).t = t;
    (*j).halvings = 0u;
    (*j).trim_before = (*j).res.trim_norm;
    plan.point = trial_point(lay, (*j).base, (*j).dy, t);
    plan.t = t;
    plan.dy = (*j).dy;
    return plan;
}
