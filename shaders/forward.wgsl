// Forward flight, one invocation per design. Twins: `src/cpu/forward/disk.rs` (the disk
// of blade elements, the inflow solves), `src/cpu/forward/inflow.rs` (`glauert_inflow`,
// `drees`), `src/cpu/forward/trim.rs` (`initial_state`, the damped Newton `trim`) and
// `src/cpu/forward/mod.rs` (`evaluate_forward`); entry point `forward_main`.
//
// Every driver inlines every function, so each heavy function has ONE call site inside
// a loop: `integrate` (the blade elements, with `section_polar`) is called once, in
// `loads`; `loads` (the inflow solve) once, in `trim`. `loads` and `trim` are state
// machines (`phase`: what the evaluation just made is) that visit the CPU's points in the
// CPU's order; the root finder `walk_root` + `brent` is `root_begin` / `root_advance`.

@group(0) @binding(4) var<storage, read_write> results: array<ForwardRecord>;

// ---- cpu/forward/inflow.rs ----

// Glauert's induced power factor kappa_f of `inflow = "glauert"` and `"uniform"`.
const KAPPA_F: f32 = 1.15;
// Iteration bound of the Glauert Newton solve.
const MAX_GLAUERT_ITER: u32 = 100u;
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

// Drees' first-harmonic gradients (kx, ky), the skew limited to 90 deg (lambda_bar >= 0);
// h + lambda_bar >= mu > 0, so nothing divides by zero.
fn drees(mu: f32, lambda_bar_in: f32) -> vec2<f32> {
    if mu <= 0.0 {
        return vec2<f32>(0.0, 0.0);
    }
    let lambda_bar = max(lambda_bar_in, 0.0);
    let h = sqrt(mu * mu + lambda_bar * lambda_bar);
    let tan_half = mu / max(h + lambda_bar, 1e-30);
    return vec2<f32>((4.0 / 3.0) * (tan_half - 1.8 * mu * h), -2.0 * mu);
}

// ---- cpu/forward/disk.rs ----

// Absolute tolerance of the induced inflow solves (CPU 1e-14: f32 resolves lambda ~ 0.05
// to ~4e-9, and a tighter tolerance only spends Brent's bisection steps).
const LAMBDA_TOL: f32 = 1e-7;
// Iteration bound of each Brent inflow solve.
const MAX_INFLOW_ITER: u32 = 100u;
// Steps of the outward bracket search of an inflow solve.
const MAX_INFLOW_BRACKET: u32 = 60u;
// Iteration bound of the Drees (wake skew) fixed point.
const MAX_DREES_ITER: u32 = 50u;
// Tolerance of the Drees fixed point on kx (CPU 1e-13): kx is the image of lambda_bar,
// resolved to ~1e-7 in f32, through a slope of up to ~10 at low mu.
const DREES_TOL: f32 = 2e-5;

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
    converged: bool,
}

// One blade element (the CPU's `Element`).
struct FwdElement {
    fz: f32,
    fq: f32,
    ut: f32,
    alpha: f32,
    u2: f32,
    stalled: bool,
    chordwise: bool,
}

// The inflow field: the trim's current one (`field_*`) and the one of the evaluation in
// progress (`work_*`, where `loads` solves). Private memory: WGSL has no closures and
// the CPU's `InflowField` clones become copies between the two. Sized MAX_FORWARD_STATIONS
// (128), not MAX_STATIONS (1024): llvmpipe compiles dynamically indexed private arrays
// slowly (two arrays of 1024 took ~40 s, of 128 ~1 s).
var<private> field_li: array<f32, MAX_FORWARD_STATIONS>;
var<private> field_kx: f32;
var<private> field_ky: f32;
var<private> work_li: array<f32, MAX_FORWARD_STATIONS>;
var<private> work_kx: f32;
var<private> work_ky: f32;

// lambda_0 = mu tan(alpha_tpp) + lambda_c (|alpha| <= 60 deg: cos > 0).
fn lambda_0_of(d: Design, c: FlightCase, s: State) -> f32 {
    return c.mu * tan(s.alpha) + d.lambda_c;
}

// (sin, cos) of azimuth station k of n.
fn azimuth(k: u32, n: u32) -> vec2<f32> {
    let psi = 2.0 * PI * f32(k) / f32(max(n, 1u));
    return vec2<f32>(sin(psi), cos(psi));
}

// The element at station `st`, azimuth `t` = (sin, cos), state `s`, inflow ratio `lambda`.
fn fwd_element(d: Design, c: FlightCase, st: Station, t: vec2<f32>, s: State, lambda: f32) -> FwdElement {
    let sp = t.x;
    let cp = t.y;
    let r = st.r;
    let theta = theta_at(d, s.theta_75, r) + s.theta_1c * cp + s.theta_1s * sp;
    let beta = s.beta0 + s.beta1c * cp + s.beta1s * sp;
    let dbeta = -s.beta1c * sp + s.beta1s * cp;
    let ut = r + c.mu * sp;
    let up = lambda + r * dbeta + c.mu * beta * cp;
    var phi: f32;
    var u2: f32;
    var sin_phi: f32;
    var cos_phi = 1.0;
    if d.small_angle {
        var ut_safe = ut;
        if abs(ut) < 1e-12 {
            ut_safe = select(1e-12, -1e-12, ut < 0.0);
        }
        phi = up / ut_safe;
        u2 = ut * ut;
        sin_phi = phi;
    } else {
        u2 = ut * ut + up * up;
        let u = sqrt(u2);
        sin_phi = 0.0;
        phi = 0.0;
        if u > 0.0 {
            sin_phi = up / u;
            cos_phi = ut / u;
            phi = atan2(up, ut);
        }
    }
    let mach = tip_mach(d) * sqrt(u2);
    let alpha = theta - phi;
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
    return FwdElement(
        0.5 * st.sigma * u2 * cn,
        0.5 * st.sigma * u2 * cq,
        ut,
        alpha,
        u2,
        sec.stalled,
        ut >= abs(up),
    );
}

// Annulus momentum 4 F lambda_i sqrt(mu^2 + lambda^2) r, F from atan(lambda / r).
fn annulus_momentum(d: Design, c: FlightCase, st: Station, lambda_0: f32, li: f32) -> f32 {
    let lambda = lambda_0 + li;
    var abs_sin: f32;
    if d.small_angle {
        abs_sin = abs(lambda / st.r);
    } else {
        abs_sin = abs(lambda) / sqrt(st.r * st.r + lambda * lambda);
    }
    let loss = prandtl(st.tip_k, abs_sin) * prandtl(st.hub_k, abs_sin);
    return 4.0 * loss * li * sqrt(c.mu * c.mu + lambda * lambda) * st.r;
}

// Integrates the loads of stations lo..hi at state `s` with the inflow `work_*` (no
// solve). Over one station, `ct / dr` is the CPU's `annulus_thrust`.
fn integrate(d: Design, c: FlightCase, s: State, lambda_0: f32, lo: u32, hi: u32) -> DiskLoads {
    let n_psi = max(c.azimuth_stations, 1u);
    let a_ref = max(d.polar.lift_slope * d.solidity, 1e-30);
    // -3e38 stands for the CPU's -inf (every wrapped alpha is > -pi).
    var out = DiskLoads(0.0, 0.0, 0.0, vec3<f32>(0.0), 0.0, 0.0, 0.0, 0.0, 0.0, -3.0e38, true);
    var lambda_thrust = 0.0;
    var thrust_abs = 0.0;
    var lambda_area = 0.0;
    var area = 0.0;
    var q_area = 0.0;
    for (var j = lo; j < min(hi, MAX_FORWARD_STATIONS); j++) {
        let st = station_at(d, j);
        let li = work_li[j];
        let w = st.dr / f32(n_psi);
        let area_w = st.r * w;
        for (var k = 0u; k < n_psi; k++) {
            let t = azimuth(k, n_psi);
            let lambda = lambda_0 + li * (1.0 + work_kx * st.r * t.y + work_ky * st.r * t.x);
            let el = fwd_element(d, c, st, t, s, lambda);
            let beta = s.beta0 + s.beta1c * t.y + s.beta1s * t.x;
            out.ct += el.fz * w;
            out.cq += el.fq * st.r * w;
            out.ch += (el.fq * t.x - el.fz * beta * t.y) * w;
            let m = el.fz * st.r * w / a_ref;
            out.flap += vec3<f32>(m, 2.0 * m * t.y, 2.0 * m * t.x);
            out.cp_induced += (lambda - lambda_0) * el.fz * w;
            lambda_thrust += lambda * abs(el.fz) * w;
            thrust_abs += abs(el.fz) * w;
            lambda_area += lambda * area_w;
            out.lambda_i_mean += (lambda - lambda_0) * area_w;
            area += area_w;
            q_area += el.u2 * area_w;
            if el.ut < 0.0 {
                out.reverse_fraction += area_w;
            } else if el.chordwise {
                if el.stalled {
                    out.stall_fraction += el.u2 * area_w;
                }
                out.max_alpha = max(out.max_alpha, wrap_angle(el.alpha));
            }
        }
    }
    // area > 0 (r > 0, dr > 0) whenever a station was integrated; the floors guard hi = lo.
    if thrust_abs > 1e-12 {
        out.lambda_bar = lambda_thrust / thrust_abs;
    } else {
        out.lambda_bar = lambda_area / max(area, 1e-30);
    }
    out.lambda_i_mean /= max(area, 1e-30);
    out.reverse_fraction /= max(area, 1e-30);
    out.stall_fraction /= max(q_area, 1e-30);
    if out.max_alpha == -3.0e38 {
        out.max_alpha = 0.0;
    }
    return out;
}

// Phases of the root finder (`walk_root` then `brent`): what `x` is.
const RT_ZERO: u32 = 0u;
const RT_WALK: u32 = 1u;
const RT_BRENT: u32 = 2u;

// State of one root solve (`walk_root` of the CPU with its `brent`, tol = LAMBDA_TOL):
// `x` is the next point to evaluate; `done` with `x` the root and `ok` its convergence.
struct RootSolve {
    phase: u32,
    x: f32,
    guess: f32,
    f0: f32,
    dir: f32,
    // The walk's last two points are br.a and br.b; then Brent's state.
    br: Brent,
    step: f32,
    steps: u32,
    it: u32,
    done: bool,
    ok: bool,
}

// A root solve from `guess`: first evaluates f(0).
fn root_begin(guess: f32) -> RootSolve {
    return RootSolve(RT_ZERO, 0.0, guess, 0.0, 1.0, Brent(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0, 0u, 0u, false, false);
}

// Starts Brent on the walk's bracket [br.a, br.b] and takes its first step. This root
// solve keeps Brent's closing step of tol1 (`brent_step`'s `closing_step`; the CPU's
// `brent` returns without it): in f32 the residual's rounding near tol1 makes the
// interpolated step a poor error estimate here, and without the step a stalled,
// non-converging free-flapping design converged on the GPU alone.
fn root_brent_start(rs: ptr<function, RootSolve>) {
    (*rs).br = brent_begin((*rs).br.a, (*rs).br.fa, (*rs).br.b, (*rs).br.fb);
    (*rs).phase = RT_BRENT;
    (*rs).it = 0u;
    // Through a local: naga's SPIR-V writer cannot pass `&(*rs).br` on.
    var br = (*rs).br;
    if (brent_step(&br, LAMBDA_TOL, true) & BRENT_CONVERGED) != 0u {
        (*rs).done = true;
        (*rs).ok = true;
    }
    (*rs).br = br;
    (*rs).x = br.b;
}

// Takes f(x) of the point just evaluated: the walk from the zero-induction point 0
// through `guess` with doubling steps until the sign changes, then Brent. Afterwards
// either `done` or `x` is the next point.
fn root_advance(rs: ptr<function, RootSolve>, f: f32) {
    if (*rs).phase == RT_ZERO {
        (*rs).f0 = f;
        if f == 0.0 {
            (*rs).x = 0.0;
            (*rs).done = true;
            (*rs).ok = true;
        } else {
            // The root lies on the side where f rises to zero.
            (*rs).dir = select(1.0, -1.0, f > 0.0);
            let g = (*rs).guess;
            var b = (*rs).dir * 1e-3;
            if g * (*rs).dir > 0.0 {
                b = 1.02 * g;
            }
            (*rs).br.a = 0.0;
            (*rs).br.fa = f;
            (*rs).br.b = b;
            (*rs).step = abs(b);
            (*rs).steps = 0u;
            (*rs).x = b;
            (*rs).phase = RT_WALK;
        }
    } else if (*rs).phase == RT_WALK {
        (*rs).br.fb = f;
        if ((f > 0.0) == ((*rs).f0 > 0.0)) && f != 0.0 {
            if (*rs).steps == MAX_INFLOW_BRACKET {
                (*rs).x = (*rs).br.b;
                (*rs).done = true;
                (*rs).ok = false;
            } else {
                (*rs).br.a = (*rs).br.b;
                (*rs).br.fa = f;
                (*rs).step *= 2.0;
                (*rs).br.b += (*rs).dir * (*rs).step;
                (*rs).x = (*rs).br.b;
                (*rs).steps += 1u;
            }
        } else {
            root_brent_start(rs);
        }
    } else {
        (*rs).br.fb = f;
        (*rs).it += 1u;
        if (*rs).it >= MAX_INFLOW_ITER {
            (*rs).done = true;
            (*rs).ok = false;
        } else {
            var br = (*rs).br;
            if (brent_step(&br, LAMBDA_TOL, true) & BRENT_CONVERGED) != 0u {
                (*rs).done = true;
                (*rs).ok = true;
            }
            (*rs).br = br;
        }
        (*rs).x = (*rs).br.b;
    }
}

// Phases of `loads`: what the integration just made is.
const LD_ROOT: u32 = 0u;
const LD_DREES: u32 = 1u;
const LD_FALLBACK: u32 = 2u;
const LD_FINAL: u32 = 3u;

// Whether the work field is finite.
fn work_finite(n: u32) -> bool {
    var ok = finite(work_kx) && finite(work_ky);
    for (var j = 0u; j < n; j++) {
        ok = ok && finite(work_li[j]);
    }
    return ok;
}

// Sets the whole work field to `li`.
fn work_fill(n: u32, li: f32) {
    for (var j = 0u; j < n; j++) {
        work_li[j] = li;
    }
}

// Solves the induced inflow at state `s` from the work field (updated) and integrates
// (`Disk::loads`, with `solve_inflow`, `solve_mean`, `solve_annuli`): one loop around a
// single `integrate`. Should a solve leave a non-finite inflow, the field falls back to
// Glauert's mean inflow of the disk's thrust without gradients, flagged not converged.
fn loads(d: Design, c: FlightCase, s: State) -> DiskLoads {
    let lambda_0 = lambda_0_of(d, c, s);
    let mu = c.mu;
    let n = min(d.radial_stations, MAX_FORWARD_STATIONS);
    let bemt = c.inflow == INFLOW_BEMT;
    let uniform = c.inflow == INFLOW_UNIFORM;
    if uniform {
        work_kx = 0.0;
        work_ky = 0.0;
    }
    var converged = true;
    var phase = LD_ROOT;
    var j = 0u;
    var drees_it = 0u;
    var rs = root_begin(work_li[0]);
    var out: DiskLoads;
    // Every phase ends within its bound: per Drees pass n solves of at most
    // 2 + MAX_INFLOW_BRACKET + MAX_INFLOW_ITER points and one integration, then two more.
    let bound = MAX_DREES_ITER * (n * (2u + MAX_INFLOW_BRACKET + MAX_INFLOW_ITER) + 1u) + 3u;
    for (var guard = 0u; guard < bound; guard++) {
        var lo = 0u;
        var hi = n;
        if phase == LD_ROOT {
            if bemt {
                work_li[j] = rs.x;
                lo = j;
                hi = j + 1u;
            } else {
                work_fill(n, rs.x);
            }
        } else if phase == LD_FALLBACK {
            work_fill(n, 0.0);
            work_kx = 0.0;
            work_ky = 0.0;
        }
        let l = integrate(d, c, s, lambda_0, lo, hi);
        var solved = false;
        var finish = false;
        if phase == LD_ROOT {
            var f: f32;
            if bemt {
                let st = station_at(d, j);
                f = annulus_momentum(d, c, st, lambda_0, rs.x) - l.ct / max(st.dr, 1e-30);
            } else {
                f = rs.x * sqrt(mu * mu + (lambda_0 + rs.x) * (lambda_0 + rs.x)) - 0.5 * KAPPA_F * l.ct;
            }
            root_advance(&rs, f);
            if rs.done {
                converged = converged && rs.ok;
                if bemt {
                    work_li[j] = rs.x;
                    j += 1u;
                    if j < n {
                        rs = root_begin(work_li[j]);
                    } else {
                        solved = true;
                    }
                } else {
                    work_fill(n, rs.x);
                    solved = true;
                }
            }
            if solved {
                if uniform {
                    finish = true;
                } else {
                    phase = LD_DREES;
                }
            }
        } else if phase == LD_DREES {
            let k = drees(mu, l.lambda_bar);
            let change = abs(k.x - work_kx) + abs(k.y - work_ky);
            work_kx = k.x;
            work_ky = k.y;
            drees_it += 1u;
            if change <= DREES_TOL {
                finish = true;
            } else if drees_it >= MAX_DREES_ITER {
                converged = false;
                finish = true;
            } else {
                phase = LD_ROOT;
                j = 0u;
                rs = root_begin(work_li[0]);
            }
        } else if phase == LD_FALLBACK {
            var ct = 0.0;
            if finite(l.ct) {
                ct = l.ct;
            }
            work_fill(n, glauert_inflow(ct, mu, lambda_0, KAPPA_F));
            phase = LD_FINAL;
        } else {
            out = l;
            out.converged = converged;
            break;
        }
        if finish {
            if work_finite(n) {
                phase = LD_FINAL;
            } else {
                converged = false;
                phase = LD_FALLBACK;
            }
        }
    }
    return out;
}

// ---- cpu/forward/trim.rs ----

// Convergence tolerance on every scaled residual (CPU 1e-8): the f32 sums over the disk
// resolve CT to ~1e-6 relative and the flap moments to ~1e-7.
const TRIM_TOL: f32 = 1e-5;
// Iteration bound of the Newton solve.
const MAX_NEWTON_ITER: u32 = 40u;
// Finite-difference step of the Jacobian [rad] (CPU 1e-6, where f32 differences would
// be noise: 1e-6 rad changes CT by ~1e-5 of itself).
const FD_STEP: f32 = 5e-4;
// Largest Newton step in any unknown [rad].
const MAX_STEP: f32 = 0.1;
// Step halvings of the backtracking line search.
const MAX_HALVINGS: u32 = 10u;
// Bound of the disk angle searched [rad] (60 deg).
const ALPHA_MAX: f32 = 1.04719755;
// Most unknowns: theta_75, theta_1c, theta_1s, beta0 and the disk angle.
const MAX_UNKNOWNS: u32 = 5u;

// The trimmed (or freely flapping) state.
struct TrimOutcome {
    state: State,
    loads: DiskLoads,
    converged: bool,
    iterations: u32,
}

// Closed-form starting state (small angles, linear lift, uniform Glauert inflow).
fn initial_state(d: Design, c: FlightCase, alpha: f32) -> State {
    let mu = c.mu;
    let gamma = c.lock_number;
    let sa = d.solidity * d.polar.lift_slope;
    var tw = d.twist;
    if d.ideal_twist {
        tw = 0.0;
    }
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

// The state of the unknowns `x` (`unpack`): the rest from `start`.
fn unpack(d: Design, c: FlightCase, start: State, x: array<f32, MAX_UNKNOWNS>, n: u32) -> State {
    var s = start;
    if d.trimmed {
        s.theta_75 = x[0];
        s.theta_1c = x[1];
        s.theta_1s = x[2];
        s.beta0 = x[3];
    } else {
        s.beta0 = x[0];
        s.beta1c = x[1];
        s.beta1s = x[2];
    }
    if c.propulsive {
        s.alpha = clamp(x[n - 1u], -ALPHA_MAX, ALPHA_MAX);
    }
    return s;
}

// The unknowns of state `s` (`pack`).
fn pack(d: Design, c: FlightCase, s: State, n: u32) -> array<f32, MAX_UNKNOWNS> {
    var x: array<f32, MAX_UNKNOWNS>;
    if d.trimmed {
        x[0] = s.theta_75;
        x[1] = s.theta_1c;
        x[2] = s.theta_1s;
        x[3] = s.beta0;
    } else {
        x[0] = s.beta0;
        x[1] = s.beta1c;
        x[2] = s.beta1s;
    }
    if c.propulsive {
        x[n - 1u] = s.alpha;
    }
    return x;
}

// Scaled residuals at state `s` with loads `l`. A division the CPU would make infinite
// (zero weight) gives 3e38+, which `norm` counts as infinite.
fn residual(d: Design, c: FlightCase, s: State, l: DiskLoads, n: u32) -> array<f32, MAX_UNKNOWNS> {
    var r: array<f32, MAX_UNKNOWNS>;
    var i = 0u;
    let gamma = c.lock_number;
    if d.trimmed {
        // ct_target > 0 (validated); the floor only guards the division.
        r[0] = (l.ct - d.ct_target) / max(d.ct_target, 1e-30);
        i = 1u;
    }
    r[i] = s.beta0 - gamma * l.flap.x;
    r[i + 1u] = gamma * l.flap.y;
    r[i + 2u] = gamma * l.flap.z;
    if c.propulsive {
        var w = l.ct;
        if d.trimmed {
            w = d.ct_target;
        }
        // |alpha| <= 60 deg: cos^2 >= 1/4.
        let ca = cos(s.alpha);
        let drag = 0.5 * c.f_over_a * c.mu * c.mu / max(ca * ca, 0.25);
        if abs(w) > 1e-30 {
            r[n - 1u] = tan(s.alpha) - (drag + l.ch) / w;
        } else {
            r[n - 1u] = 3.4e38;
        }
    }
    return r;
}

// Largest |residual|; a non-finite one counts as 3.4e38 (infinite for `finite`).
fn norm(v: array<f32, MAX_UNKNOWNS>, n: u32) -> f32 {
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
fn solve_linear(jac: ptr<function, array<array<f32, MAX_UNKNOWNS>, MAX_UNKNOWNS>>,
                rhs: ptr<function, array<f32, MAX_UNKNOWNS>>, n: u32) -> bool {
    var singular = false;
    for (var col = 0u; col < n; col++) {
        var piv = col;
        for (var row = col + 1u; row < n; row++) {
            if abs((*jac)[row][col]) > abs((*jac)[piv][col]) {
                piv = row;
            }
        }
        if !(abs((*jac)[piv][col]) > 0.0) || !finite((*jac)[piv][col]) {
            singular = true;
            break;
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
    if singular {
        return false;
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

// Phases of `trim`: what the evaluation just made is.
const TR_BASE: u32 = 0u;
const TR_JACOBIAN: u32 = 1u;
const TR_LINE: u32 = 2u;

// Solves the trim (to ct_target, or freely flapping at the fixed collective) by damped
// Newton with a finite-difference Jacobian: one loop around a single `loads`.
fn trim(d: Design, c: FlightCase) -> TrimOutcome {
    let n_st = min(d.radial_stations, MAX_FORWARD_STATIONS);
    let mu = c.mu;
    let n = 3u + select(0u, 1u, d.trimmed) + select(0u, 1u, c.propulsive);
    var alpha0 = c.disk_angle;
    var ct_start = 0.005;
    if d.trimmed {
        ct_start = d.ct_target;
    }
    if c.propulsive {
        alpha0 = atan(0.5 * c.f_over_a * mu * mu / max(ct_start, 1e-5));
    }
    let start = initial_state(d, c, alpha0);
    var x = pack(d, c, start, n);
    // The starting field: Glauert's mean inflow (kappa 1), no gradients.
    let li0 = glauert_inflow(ct_start, mu, lambda_0_of(d, c, start), 1.0);
    for (var j = 0u; j < n_st; j++) {
        field_li[j] = li0;
    }
    field_kx = 0.0;
    field_ky = 0.0;
    var r: array<f32, MAX_UNKNOWNS>;
    var best: DiskLoads;
    var jac: array<array<f32, MAX_UNKNOWNS>, MAX_UNKNOWNS>;
    var dx: array<f32, MAX_UNKNOWNS>;
    var rn = 0.0;
    var t = 1.0;
    var k = 0u;
    var halvings = 0u;
    var iterations = 0u;
    var converged = false;
    var phase = TR_BASE;
    let bound = 1u + MAX_NEWTON_ITER * (n + MAX_HALVINGS + 1u);
    for (var guard = 0u; guard < bound; guard++) {
        var xe = x;
        if phase == TR_JACOBIAN {
            xe[k] += FD_STEP;
        } else if phase == TR_LINE {
            for (var i = 0u; i < n; i++) {
                xe[i] = x[i] + dx[i] * t;
            }
        }
        for (var j = 0u; j < n_st; j++) {
            work_li[j] = field_li[j];
        }
        work_kx = field_kx;
        work_ky = field_ky;
        let s = unpack(d, c, start, xe, n);
        let l = loads(d, c, s);
        let re = residual(d, c, s, l, n);
        var check = false;
        if phase == TR_BASE {
            r = re;
            best = l;
            check = true;
        } else if phase == TR_JACOBIAN {
            for (var i = 0u; i < n; i++) {
                jac[i][k] = (re[i] - r[i]) / FD_STEP;
            }
            k += 1u;
            if k == n {
                for (var i = 0u; i < n; i++) {
                    dx[i] = -r[i];
                }
                if !solve_linear(&jac, &dx, n) {
                    break;
                }
                let biggest = norm(dx, n);
                t = 1.0;
                if biggest > MAX_STEP {
                    t = MAX_STEP / biggest;
                }
                halvings = 0u;
                phase = TR_LINE;
            }
        } else {
            if norm(re, n) < rn {
                x = xe;
                r = re;
                best = l;
                field_kx = work_kx;
                field_ky = work_ky;
                check = true;
            } else {
                t *= 0.5;
                halvings += 1u;
                if halvings > MAX_HALVINGS {
                    break;
                }
            }
        }
        let accepted = phase == TR_LINE && check;
        for (var j = 0u; j < n_st; j++) {
            field_li[j] = select(field_li[j], work_li[j], accepted);
        }
        // The top of the CPU's Newton loop (`while iterations < MAX_NEWTON_ITER`).
        if check {
            if iterations >= MAX_NEWTON_ITER {
                break;
            }
            rn = norm(r, n);
            if !finite(rn) {
                break;
            }
            if rn <= TRIM_TOL && best.converged {
                converged = true;
                break;
            }
            iterations += 1u;
            k = 0u;
            phase = TR_JACOBIAN;
        }
    }
    return TrimOutcome(unpack(d, c, start, x, n), best, converged, iterations);
}

// ---- cpu/forward/mod.rs ----

// Stalled share of the disk's dynamic pressure above which a design is flagged stalled.
const STALL_FLAG_FRACTION: f32 = 0.01;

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

// Evaluates one forward-flight design (`evaluate_forward`).
fn evaluate_forward(d: Design, c: FlightCase) -> ForwardRecord {
    let t = trim(d, c);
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
    var present = 0u;
    var kappa = 0.0;
    if ct > 0.0 {
        // glauert_inflow > 0 for ct > 0; the floor only guards f32 underflow.
        kappa = l.cp_induced / max(ct * glauert_inflow(ct, mu, lambda_0, 1.0), 1e-30);
        present |= PRESENT_KAPPA;
    }
    let effective = cp - cp_parasite;
    var l_over_de = 0.0;
    if effective > 0.0 {
        l_over_de = ct * mu / effective;
        present |= PRESENT_L_OVER_DE;
    }
    // Canary: a loop of a trip count the compiler cannot know (azimuth_stations >= 4).
    // llvmpipe (Mesa's gallivm) caps the loop iterations of an invocation at 65535 in
    // all, after which every loop exits after one pass: the canary then counts 1, and the
    // record says so (the host refuses such results).
    var canary = 0u;
    for (var i = 0u; i < c.azimuth_stations; i++) {
        canary += 1u;
    }
    if canary != c.azimuth_stations {
        present |= PRESENT_LOOPS_CUT;
    }
    let scale = thrust_scale_n(d);
    let hover = HoverRecord(
        s.theta_75 / DEG_TO_RAD,
        ct,
        cp,
        cp_induced,
        cp - cp_induced - cp_parasite,
        ct / d.solidity,
        0.0,
        kappa,
        ct * scale,
        cp * scale * d.tip_speed_mps / 1000.0,
        cp * scale * d.radius_m,
        l.lambda_i_mean * d.tip_speed_mps,
        tip_mach(d),
        l.max_alpha / DEG_TO_RAD,
        l.stall_fraction,
        bits,
        present,
    );
    return ForwardRecord(
        hover,
        s.theta_1c / DEG_TO_RAD,
        s.theta_1s / DEG_TO_RAD,
        s.beta0 / DEG_TO_RAD,
        s.beta1c / DEG_TO_RAD,
        s.beta1s / DEG_TO_RAD,
        s.alpha / DEG_TO_RAD,
        cp_parasite,
        cp_climb,
        l.ch,
        l_over_de,
        advancing_tip_mach,
        l.reverse_fraction,
        l.lambda_bar,
        t.iterations,
    );
}

// One design per invocation: index = chunk base + local index (`design_params`).
@compute @workgroup_size(WORKGROUP_SIZE)
fn forward_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let local = gid.x + gid.y * header.row_len;
    if local >= header.count {
        return;
    }
    let p = design_params(local);
    results[local] = evaluate_forward(design_from_params(p, chunk_options()), flight_case(p));
}
