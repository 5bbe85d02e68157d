// The rotor disk in forward flight: blade elements over azimuth x radius and one pass over
// them that integrates the loads with every derivative the coupled Newton solve needs.
// Twin of `src/cpu/forward/disk.rs` (same names). One workgroup evaluates one design:
// invocation `lid` owns the annuli lid, lid + FORWARD_WORKGROUP_SIZE, ... (at most
// ANNULI_PER_THREAD) and loops over every azimuth of each; the disk-wide sums are then
// reduced over the workgroup (`reduce_totals`).

// The flight condition of one design (twin of `FlightCase`; the two `Option`s become
// `propulsive` with `f_over_a` or `disk_angle`).
struct FlightCase {
    mu: f32,
    lock_number: f32,
    propulsive: bool,
    f_over_a: f32,
    disk_angle: f32,
    inflow: u32,
    azimuth_stations: u32,
}

// Controls and flapping [rad].
struct State {
    theta_75: f32,
    theta_1c: f32,
    theta_1s: f32,
    beta0: f32,
    beta1c: f32,
    beta1s: f32,
    alpha: f32,
}

// Integrated loads of the disk at one state (flap harmonics as `flap`).
struct DiskLoads {
    ct: f32,
    cq: f32,
    ch: f32,
    flap: vec3<f32>,
    cp_induced: f32,
    lambda_bar: f32,
    lambda_i_mean: f32,
    reverse_fraction: f32,
    stall_fraction: f32,
    max_alpha: f32,
}

// One blade element's forces and their partial derivatives (the CPU's `Element`).
struct FwdElement {
    fz: f32,
    fq: f32,
    fz_up: f32,
    fq_up: f32,
    fz_theta: f32,
    fq_theta: f32,
    ut: f32,
    alpha: f32,
    u2: f32,
    stalled: bool,
    chordwise: bool,
}

// lambda_0 = mu tan(alpha_tpp) + lambda_c (|alpha| <= 60 deg: cos > 0).
fn lambda_0_of(d: Design, c: FlightCase, s: State) -> f32 {
    return c.mu * tan(s.alpha) + d.lambda_c;
}

// (sin, cos) of azimuth station k of n.
fn azimuth(k: u32, n: u32) -> vec2<f32> {
    let psi = 2.0 * PI * f32(k) / f32(max(n, 1u));
    return vec2<f32>(sin(psi), cos(psi));
}

// The element of station `st` (pitch at theta_75 = 0 `theta_base`, slope `theta_slope`)
// at azimuth `t` = (sin, cos), state `s`, inflow ratio `lambda`.
fn fwd_element(d: Design, c: FlightCase, st: Station, theta_base: f32, theta_slope: f32, t: vec2<f32>, s: State, lambda: f32) -> FwdElement {
    let sp = t.x;
    let cp = t.y;
    let r = st.r;
    let theta = theta_base + theta_slope * s.theta_75 + s.theta_1c * cp + s.theta_1s * sp;
    let beta = s.beta0 + s.beta1c * cp + s.beta1s * sp;
    let dbeta = -s.beta1c * sp + s.beta1s * cp;
    let ut = r + c.mu * sp;
    let up = lambda + r * dbeta + c.mu * beta * cp;
    if d.small_angle {
        // Textbook forms: u^2 = UT^2, cos phi = 1, sin phi = phi = UP/UT.
        var ut_safe = ut;
        if abs(ut) < 1e-12 {
            ut_safe = select(1e-12, -1e-12, ut < 0.0);
        }
        let phi = up / ut_safe;
        let u2 = ut * ut;
        let alpha = theta - phi;
        let sec = section_polar(d, st.foil, alpha, tip_mach(d) * sqrt(u2), re_per_sigma(d) * st.sigma * sqrt(u2));
        let q = 0.5 * st.sigma * u2;
        let dcl_up = -sec.dcl / ut_safe;
        let dcd_up = -sec.dcd / ut_safe;
        return FwdElement(
            q * sec.cl,
            q * (sec.cl * phi + sec.cd),
            q * dcl_up,
            q * (dcl_up * phi + sec.cl / ut_safe + dcd_up),
            q * sec.dcl,
            q * (sec.dcl * phi + sec.dcd),
            ut,
            alpha,
            u2,
            sec.stalled,
            ut >= abs(up),
        );
    }
    let u2 = ut * ut + up * up;
    let u = sqrt(u2);
    var phi = 0.0;
    var sin_phi = 0.0;
    var cos_phi = 1.0;
    if u > 0.0 {
        phi = atan2(up, ut);
        sin_phi = up / u;
        cos_phi = ut / u;
    }
    let alpha = theta - phi;
    let sec = section_polar(d, st.foil, alpha, tip_mach(d) * u, re_per_sigma(d) * st.sigma * u);
    let cn = sec.cl * cos_phi - sec.cd * sin_phi;
    let cq = sec.cl * sin_phi + sec.cd * cos_phi;
    let half_sigma = 0.5 * st.sigma;
    // dFz = 1/2 sigma u (cl UT - cd UP), dFq = 1/2 sigma u (cl UP + cd UT), with
    // d alpha / d UP = -UT / u^2 and d u / d UP = UP / u.
    var fz_up = 0.0;
    var fq_up = 0.0;
    if u > 0.0 {
        let k = -ut / u2;
        let dp = k * (sec.dcl * ut - sec.dcd * up) - sec.cd;
        let dq = k * (sec.dcl * up + sec.dcd * ut) + sec.cl;
        fz_up = half_sigma * (sin_phi * u * cn + u * dp);
        fq_up = half_sigma * (sin_phi * u * cq + u * dq);
    }
    return FwdElement(
        half_sigma * u2 * cn,
        half_sigma * u2 * cq,
        fz_up,
        fq_up,
        half_sigma * u * (sec.dcl * ut - sec.dcd * up),
        half_sigma * u * (sec.dcl * up + sec.dcd * ut),
        ut,
        alpha,
        u2,
        sec.stalled,
        ut >= abs(up),
    );
}

// The dense unknowns of a solve (the CPU's `Layout`): kind indices (`KIND_*`), their
// number, and whether each annulus has its own inflow (`bemt`).
struct Layout {
    unknowns: array<u32, MAX_DENSE>,
    len: u32,
    per_annulus: bool,
}

// How a kind of unknown moves the elements of one annulus: coefficients on the azimuth
// functions f = (1, cos, sin) for d theta, d beta, d lambda and g = (1, cos, sin, cos^2,
// cos sin) for d UP (the CPU's `KindCoefficients::of`).
struct KindCoefficients {
    theta: vec3<f32>,
    up: array<f32, 5>,
    beta: vec3<f32>,
    lambda: vec3<f32>,
}

fn kind_coefficients(kind: u32, r: f32, theta_slope: f32, li: f32, kx: f32, ky: f32, mu: f32, dl0_dalpha: f32) -> KindCoefficients {
    var c = KindCoefficients(vec3<f32>(0.0), array<f32, 5>(0.0, 0.0, 0.0, 0.0, 0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    switch kind {
        case KIND_THETA75: {
            c.theta.x = theta_slope;
        }
        case KIND_THETA1C: {
            c.theta.y = 1.0;
        }
        case KIND_THETA1S: {
            c.theta.z = 1.0;
        }
        case KIND_BETA0: {
            c.up[1] = mu;
            c.beta.x = 1.0;
        }
        case KIND_BETA1C: {
            c.up[2] = -r;
            c.up[3] = mu;
            c.beta.y = 1.0;
        }
        case KIND_BETA1S: {
            c.up[1] = r;
            c.up[4] = mu;
            c.beta.z = 1.0;
        }
        case KIND_DISK_ANGLE: {
            c.up[0] = dl0_dalpha;
            c.lambda.x = dl0_dalpha;
        }
        case KIND_DREES_KX: {
            c.up[1] = li * r;
            c.lambda.y = li * r;
        }
        default: {
            // The mean inflow and an annulus' own inflow.
            c.lambda = vec3<f32>(1.0, kx * r, ky * r);
            c.up[0] = 1.0;
            c.up[1] = kx * r;
            c.up[2] = ky * r;
        }
    }
    return c;
}

// One annulus' element sensitivities summed against the azimuth functions (the CPU's
// `AnnulusMoments`): the six force rows dFz, dFz cos, dFz sin, dFq sin - dFz beta cos,
// lambda |dFz|, |dFz| as a vec4 (rows 0-3) and a vec2 (rows 4-5), per azimuth function.
// Written out, not looped: llvmpipe counts every loop iteration of an invocation against
// one cap (see `forward_main`), and these run for every element.
struct Moments {
    theta_a: array<vec4<f32>, 3>,
    theta_b: array<vec2<f32>, 3>,
    up_a: array<vec4<f32>, 5>,
    up_b: array<vec2<f32>, 5>,
    beta: vec3<f32>,
    lambda_thrust: vec3<f32>,
    lambda: vec3<f32>,
}

// Rows 0-3 of a sensitivity pair (dFz, dFq) of an element at azimuth t with flapping beta.
fn rows_a(z: f32, q: f32, t: vec2<f32>, beta: f32) -> vec4<f32> {
    return vec4<f32>(z, t.y * z, t.x * z, t.x * q - beta * t.y * z);
}

// Adds element `el` at azimuth `t` with flapping `beta` and inflow ratio `lambda`.
fn moments_add(m: ptr<function, Moments>, el: FwdElement, t: vec2<f32>, beta: f32, lambda: f32) {
    let sgn = sign(el.fz);
    let th_a = rows_a(el.fz_theta, el.fq_theta, t, beta);
    let th_b = vec2<f32>(lambda * sgn, sgn) * el.fz_theta;
    let up_a = rows_a(el.fz_up, el.fq_up, t, beta);
    let up_b = vec2<f32>(lambda * sgn, sgn) * el.fz_up;
    let f = vec3<f32>(1.0, t.y, t.x);
    (*m).theta_a[0] += th_a;
    (*m).theta_a[1] += f.y * th_a;
    (*m).theta_a[2] += f.z * th_a;
    (*m).theta_b[0] += th_b;
    (*m).theta_b[1] += f.y * th_b;
    (*m).theta_b[2] += f.z * th_b;
    let cc = t.y * t.y;
    let cs = t.y * t.x;
    (*m).up_a[0] += up_a;
    (*m).up_a[1] += t.y * up_a;
    (*m).up_a[2] += t.x * up_a;
    (*m).up_a[3] += cc * up_a;
    (*m).up_a[4] += cs * up_a;
    (*m).up_b[0] += up_b;
    (*m).up_b[1] += t.y * up_b;
    (*m).up_b[2] += t.x * up_b;
    (*m).up_b[3] += cc * up_b;
    (*m).up_b[4] += cs * up_b;
    (*m).beta -= el.fz * t.y * f;
    (*m).lambda_thrust += abs(el.fz) * f;
    (*m).lambda += f;
}

// The derivative rows (the six force rows and lambda) of a kind with coefficients `c`.
fn moments_rows(m: Moments, c: KindCoefficients) -> array<f32, 7> {
    let a = c.theta.x * m.theta_a[0] + c.theta.y * m.theta_a[1] + c.theta.z * m.theta_a[2]
        + c.up[0] * m.up_a[0] + c.up[1] * m.up_a[1] + c.up[2] * m.up_a[2] + c.up[3] * m.up_a[3] + c.up[4] * m.up_a[4];
    let b = c.theta.x * m.theta_b[0] + c.theta.y * m.theta_b[1] + c.theta.z * m.theta_b[2]
        + c.up[0] * m.up_b[0] + c.up[1] * m.up_b[1] + c.up[2] * m.up_b[2] + c.up[3] * m.up_b[3] + c.up[4] * m.up_b[4];
    return array<f32, 7>(
        a.x,
        a.y,
        a.z,
        a.w + dot(c.beta, m.beta),
        b.x + dot(c.lambda, m.lambda_thrust),
        b.y,
        dot(c.lambda, m.lambda),
    );
}

// The derivatives of the disk's eight sums (`SUM_*` order) from an annulus' derivative
// rows, as two vec4 (sums 0-3, 4-7): weights w = dr / N_psi, r w, and the flap moments'
// r w / (sigma_e a).
struct Sums8 {
    a: vec4<f32>,
    b: vec4<f32>,
}

fn weighted_rows(rows: array<f32, 7>, w: f32, r: f32, a_ref: f32) -> Sums8 {
    let rw = r * w;
    let flap = rw / a_ref;
    return Sums8(
        vec4<f32>(w * rows[0], flap * rows[0], 2.0 * flap * rows[1], 2.0 * flap * rows[2]),
        vec4<f32>(w * rows[3], w * rows[4], w * rows[5], rw * rows[6]),
    );
}

// One annulus' balance of `bemt` (the CPU's `AnnulusBalance`).
struct Balance {
    h: f32,
    d_li: f32,
    d_dense: array<f32, MAX_DENSE>,
}

// Each invocation's annuli at the point being evaluated (`trial_*`) and at the base point
// of the Newton step (`base_*`): inflow and balance.
var<private> trial_li: array<f32, ANNULI_PER_THREAD>;
var<private> base_li: array<f32, ANNULI_PER_THREAD>;
var<private> trial_balance: array<Balance, ANNULI_PER_THREAD>;
var<private> base_balance: array<Balance, ANNULI_PER_THREAD>;

// The per-invocation accumulators of a pass, reduced over the workgroup, as vec4s (the
// loops over them then take a quarter of the iterations: llvmpipe caps an invocation's
// loop iterations, see `forward_main`): the sums (`ACC_SUMS`, two vec4), for each dense
// unknown m the derivatives of the sums minus the Schur correction (`ACC_DMS + 2 m`, two
// vec4), the Schur right-hand side (`ACC_SCHUR_H`, two vec4), then `ACC_SCALARS`: the
// annulus merit, the area, the u^2-weighted area, cq; `ACC_SCALARS + 1`: cp_induced, the
// induced inflow, the reverse-flow and the stalled area; the largest angle of attack is
// the last slot's w (`ACC_MAX_VEC`), reduced by max, every other slot by sum.
const ACC_SUMS: u32 = 0u;
const ACC_DMS: u32 = 2u;
const ACC_SCHUR_H: u32 = 16u;
const ACC_SCALARS: u32 = 18u;
const ACC_MAX_VEC: u32 = 23u;
const N_ACC_VECS: u32 = 24u;
// vec4s reduced per round of `reduce_round`, and the rounds of a pass.
const RED_VECS: u32 = 4u;
const ACC_ROUNDS: u32 = 6u;

// Accumulators of a pass (see `ACC_*`).
struct Acc {
    v: array<vec4<f32>, N_ACC_VECS>,
}

// One pass over invocation `lid`'s annuli at state `s` with Drees' gradients (kx, ky) and
// the inflow `trial_li`: its accumulators, with each annulus' balance in `trial_balance`.
fn pass_part(d: Design, c: FlightCase, lay: Layout, s: State, kx: f32, ky: f32, lid: u32) -> Acc {
    var acc: Acc;
    acc.v[ACC_MAX_VEC].w = -3.0e38;
    let mu = c.mu;
    let n_psi = max(c.azimuth_stations, 1u);
    let lambda_0 = lambda_0_of(d, c, s);
    let ca = cos(s.alpha);
    let dl0_dalpha = mu / max(ca * ca, 0.25);
    let a_ref = max(d.polar.lift_slope * d.solidity, 1e-30);
    let n_st = min(d.radial_stations, MAX_FORWARD_STATIONS);
    for (var a = 0u; a < ANNULI_PER_THREAD; a++) {
        let j = lid + a * FORWARD_WORKGROUP_SIZE;
        if j >= n_st {
            break;
        }
        let st = station_at(d, j);
        let r = st.r;
        let theta_base = theta_at(d, 0.0, r);
        let theta_slope = theta_at(d, 1.0, r) - theta_base;
        let w = st.dr / f32(n_psi);
        let li = trial_li[a];
        var m: Moments;
        // The annulus' values (the CPU's `AnnulusValues`) before its weights: dFz, dFz cos,
        // dFz sin, the H-force's dFq sin - dFz beta cos; lambda |dFz|, |dFz|, lambda, dFq;
        // (lambda - lambda_0) dFz, lambda - lambda_0, the reverse-flow count, the stalled u^2.
        var v1 = vec4<f32>(0.0);
        var v2 = vec4<f32>(0.0);
        var v3 = vec4<f32>(0.0);
        var q_sum = 0.0;
        var max_alpha = -3.0e38;
        for (var k = 0u; k < n_psi; k++) {
            let t = azimuth(k, n_psi);
            let shape = 1.0 + kx * r * t.y + ky * r * t.x;
            let lambda = lambda_0 + li * shape;
            let el = fwd_element(d, c, st, theta_base, theta_slope, t, s, lambda);
            let beta = s.beta0 + s.beta1c * t.y + s.beta1s * t.x;
            v1 += vec4<f32>(el.fz, el.fz * t.y, el.fz * t.x, el.fq * t.x - el.fz * beta * t.y);
            v2 += vec4<f32>(lambda * abs(el.fz), abs(el.fz), lambda, el.fq);
            var reverse = 0.0;
            var stalled_q = 0.0;
            if el.ut < 0.0 {
                reverse = 1.0;
            } else if el.chordwise {
                if el.stalled {
                    stalled_q = el.u2;
                }
                max_alpha = max(max_alpha, wrap_angle(el.alpha));
            }
            v3 += vec4<f32>((lambda - lambda_0) * el.fz, lambda - lambda_0, reverse, stalled_q);
            q_sum += el.u2;
            moments_add(&m, el, t, beta, lambda);
        }
        let rw = r * w;
        let flap = rw / a_ref;
        acc.v[ACC_SUMS] += vec4<f32>(w * v1.x, flap * v1.x, 2.0 * flap * v1.y, 2.0 * flap * v1.z);
        acc.v[ACC_SUMS + 1u] += vec4<f32>(w * v1.w, w * v2.x, w * v2.y, rw * v2.z);
        acc.v[ACC_SCALARS] += vec4<f32>(0.0, rw * f32(n_psi), rw * q_sum, rw * v2.w);
        acc.v[ACC_SCALARS + 1u] += vec4<f32>(w * v3.x, rw * v3.y, rw * v3.z, rw * v3.w);
        acc.v[ACC_MAX_VEC].w = max(acc.v[ACC_MAX_VEC].w, max_alpha);
        var thrust_dense: array<f32, MAX_DENSE>;
        for (var i = 0u; i < lay.len; i++) {
            let rows = moments_rows(m, kind_coefficients(lay.unknowns[i], r, theta_slope, li, kx, ky, mu, dl0_dalpha));
            thrust_dense[i] = rows[0];
            let wr = weighted_rows(rows, w, r, a_ref);
            acc.v[ACC_DMS + 2u * i] += wr.a;
            acc.v[ACC_DMS + 2u * i + 1u] += wr.b;
        }
        if lay.per_annulus {
            let mom = annulus_momentum(r, st.tip_k, st.hub_k, mu, lambda_0, li, d.small_angle);
            var b: Balance;
            b.h = mom.value - v1.x / f32(n_psi);
            let scale = 4.0 * r * max(sqrt(mu * mu + (lambda_0 + li) * (lambda_0 + li)), 1e-12);
            let own = moments_rows(m, kind_coefficients(KIND_ANNULUS_INFLOW, r, theta_slope, li, kx, ky, mu, dl0_dalpha));
            b.d_li = max(mom.d_li - own[0] / f32(n_psi), MIN_BALANCE_SLOPE * scale);
            let wo = weighted_rows(own, w, r, a_ref);
            let fa = wo.a / b.d_li;
            let fb = wo.b / b.d_li;
            for (var i = 0u; i < lay.len; i++) {
                var direct = 0.0;
                if lay.unknowns[i] == KIND_DISK_ANGLE {
                    direct = mom.d_lambda_0 * dl0_dalpha;
                }
                b.d_dense[i] = direct - thrust_dense[i] / f32(n_psi);
                acc.v[ACC_DMS + 2u * i] -= fa * b.d_dense[i];
                acc.v[ACC_DMS + 2u * i + 1u] -= fb * b.d_dense[i];
            }
            acc.v[ACC_SCHUR_H] += fa * b.h;
            acc.v[ACC_SCHUR_H + 1u] += fb * b.h;
            acc.v[ACC_SCALARS].x += (b.h / scale) * (b.h / scale);
            trial_balance[a] = b;
        }
    }
    return acc;
}

// Workgroup scratch of the reductions: RED_VECS vec4s per invocation.
var<workgroup> red: array<vec4<f32>, RED_VECS * FORWARD_WORKGROUP_SIZE>;

// One level of the tree: invocations below `stride` combine their vec4s with those
// `stride` above (sum, or max for the components whose bit is set in `max_mask`, four bits
// per vec4), then a barrier.
fn reduce_level(lid: u32, stride: u32, max_mask: u32) {
    if lid < stride {
        for (var v = 0u; v < RED_VECS; v++) {
            let a = red[lid * RED_VECS + v];
            let b = red[(lid + stride) * RED_VECS + v];
            let bits = vec4<u32>(max_mask >> (4u * v)) >> vec4<u32>(0u, 1u, 2u, 3u);
            red[lid * RED_VECS + v] = select(a + b, max(a, b), (bits & vec4<u32>(1u)) != vec4<u32>(0u));
        }
    }
    workgroupBarrier();
}

// Sums (or, for the components whose bit is set in `max_mask`, maxima) of invocation
// `lid`'s `vals` over the workgroup; every invocation gets the totals. The tree's six
// levels (FORWARD_WORKGROUP_SIZE is 64) are written out, not looped, for llvmpipe's cap.
// Uniform control flow: every barrier is reached by all.
fn reduce_round(lid: u32, vals: array<vec4<f32>, RED_VECS>, max_mask: u32) -> array<vec4<f32>, RED_VECS> {
    for (var v = 0u; v < RED_VECS; v++) {
        red[lid * RED_VECS + v] = vals[v];
    }
    workgroupBarrier();
    reduce_level(lid, 32u, max_mask);
    reduce_level(lid, 16u, max_mask);
    reduce_level(lid, 8u, max_mask);
    reduce_level(lid, 4u, max_mask);
    reduce_level(lid, 2u, max_mask);
    reduce_level(lid, 1u, max_mask);
    var out: array<vec4<f32>, RED_VECS>;
    for (var v = 0u; v < RED_VECS; v++) {
        out[v] = red[v];
    }
    workgroupBarrier();
    return out;
}

// The workgroup totals of every invocation's accumulators.
fn reduce_totals(lid: u32, acc: Acc) -> Acc {
    var tot: Acc;
    for (var round = 0u; round < ACC_ROUNDS; round++) {
        var vals: array<vec4<f32>, RED_VECS>;
        for (var v = 0u; v < RED_VECS; v++) {
            vals[v] = acc.v[round * RED_VECS + v];
        }
        var max_mask = 0u;
        if round == ACC_MAX_VEC / RED_VECS {
            max_mask = 8u << (4u * (ACC_MAX_VEC % RED_VECS));
        }
        let out = reduce_round(lid, vals, max_mask);
        for (var v = 0u; v < RED_VECS; v++) {
            tot.v[round * RED_VECS + v] = out[v];
        }
    }
    return tot;
}

// Sum q of the totals.
fn sum_of(tot: Acc, q: u32) -> f32 {
    return tot.v[ACC_SUMS + q / 4u][q % 4u];
}

// The mean inflow ratio lambda_bar of the sums and d lambda_bar / d sums (the CPU's
// `mean_inflow`): thrust weighted, or area weighted on an unloaded disk.
struct MeanInflow {
    value: f32,
    d: Sums8,
}

fn mean_inflow(tot: Acc) -> MeanInflow {
    var out: MeanInflow;
    let thrust = sum_of(tot, SUM_THRUST);
    if thrust > 1e-12 {
        let lt = sum_of(tot, SUM_LAMBDA_THRUST);
        out.value = lt / thrust;
        // SUM_LAMBDA_THRUST and SUM_THRUST are sums 5 and 6: the second vec4's y and z.
        out.d.b = vec4<f32>(0.0, 1.0 / thrust, -lt / (thrust * thrust), 0.0);
    } else {
        let area = max(tot.v[ACC_SCALARS].y, 1e-30);
        out.value = sum_of(tot, SUM_LAMBDA_AREA) / area;
        out.d.b = vec4<f32>(0.0, 0.0, 0.0, 1.0 / area);
    }
    return out;
}

// The loads of a pass's totals.
fn loads_of(tot: Acc) -> DiskLoads {
    var l: DiskLoads;
    let sc = tot.v[ACC_SCALARS];
    let sc2 = tot.v[ACC_SCALARS + 1u];
    let area = max(sc.y, 1e-30);
    l.ct = sum_of(tot, SUM_CT);
    l.cq = sc.w;
    l.ch = sum_of(tot, SUM_CH);
    l.flap = vec3<f32>(sum_of(tot, SUM_M0), sum_of(tot, SUM_M1C), sum_of(tot, SUM_M1S));
    l.cp_induced = sc2.x;
    l.lambda_bar = mean_inflow(tot).value;
    l.lambda_i_mean = sc2.y / area;
    l.reverse_fraction = sc2.z / area;
    l.stall_fraction = min(sc2.w / max(sc.z, 1e-30), 1.0);
    l.max_alpha = tot.v[ACC_MAX_VEC].w;
    if l.max_alpha == -3.0e38 {
        l.max_alpha = 0.0;
    }
    return l;
}
