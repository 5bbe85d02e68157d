// Entry points of the function-level twin tests (`tests/gpu_twins.rs`): each calls one
// shared WGSL function on one sample of `twin_in` and writes what it returns to
// `twin_out`. Composed after the prelude, the common snippets, the parametric polar and
// `forward/inflow.wgsl`. One invocation per workgroup, one sample per invocation.

// The samples: `stride` vec4 of inputs each (the layout is per entry point, see there).
@group(1) @binding(0) var<storage, read> twin_in: array<vec4<f32>>;
// The results: the entry point's own number of vec4 per sample.
@group(1) @binding(1) var<storage, read_write> twin_out: array<vec4<f32>>;

// Bits of the flags word of a packed design (`design_words` in the Rust test).
const TWIN_IDEAL_TWIST: u32 = 1u;
const TWIN_TRIMMED: u32 = 2u;
const TWIN_TIP_LOSS: u32 = 4u;
const TWIN_HUB_LOSS: u32 = 8u;
const TWIN_SWIRL: u32 = 16u;
const TWIN_SMALL_ANGLE: u32 = 32u;
const TWIN_COMPRESSIBILITY: u32 = 64u;

fn twin_bit(flags: u32, bit: u32) -> bool {
    return (flags & bit) != 0u;
}

// The polar of a design packed at `base`: vec4 3..5 of the design words.
fn twin_polar(base: u32) -> PolarCoeffs {
    let a = twin_in[base + 3u];
    let b = twin_in[base + 4u];
    let flags = u32(twin_in[base + 5u].x);
    return PolarCoeffs(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, twin_bit(flags, TWIN_COMPRESSIBILITY),
        twin_bit(flags, TWIN_SMALL_ANGLE));
}

// The design packed in the six vec4 at `base` (the Rust test's `design_words`).
fn twin_design(base: u32) -> Design {
    let v0 = twin_in[base];
    let v1 = twin_in[base + 1u];
    let v2 = twin_in[base + 2u];
    let v5 = twin_in[base + 5u];
    let flags = u32(v5.x);
    return Design(v0.x, v0.y, v0.z, v0.w, twin_bit(flags, TWIN_IDEAL_TWIST), v1.x, v1.y, v1.z, v1.w, v2.x, v5.z, v2.y,
        twin_bit(flags, TWIN_TRIMMED), v2.z, v2.w, twin_polar(base), twin_bit(flags, TWIN_TIP_LOSS),
        twin_bit(flags, TWIN_HUB_LOSS), twin_bit(flags, TWIN_SWIRL), twin_bit(flags, TWIN_SMALL_ANGLE), u32(v5.y));
}

// The station of a sample packed at `base` after its design words: (r, dr, sigma, tip_k),
// (hub_k, ...), one airfoil.
fn twin_station(base: u32) -> Station {
    let a = twin_in[base + 6u];
    let b = twin_in[base + 7u];
    return Station(a.x, a.y, a.z, a.w, b.x, Foil(0u, 0u, 0.0));
}

fn twin_flag(b: bool) -> f32 {
    return select(0.0, 1.0, b);
}

// Prandtl: in (k, |sin phi|, d|sin phi|/dphi, e) with e the host's exp(-k / |sin phi|);
// out (F, dF/dphi, prandtl(k, |sin phi|), acos(e)): the driver's own acos at the host's e.
@compute @workgroup_size(1)
fn twin_prandtl(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let v = twin_in[i];
    let p = prandtl_slope(v.x, v.y, v.z);
    twin_out[i] = vec4<f32>(p.x, p.y, prandtl(v.x, v.y), acos(v.w));
}

// The driver's transcendentals: in (x in [0, 1], x <= 0, angle in (-pi, pi], -);
// out (acos, exp, sin, cos).
@compute @workgroup_size(1)
fn twin_builtins(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let v = twin_in[i];
    twin_out[i] = vec4<f32>(acos(v.x), exp(v.y), sin(v.z), cos(v.z));
}

// Polar: in the design words (6 vec4, only the polar read) and (alpha, mach, -, -);
// out (cl, cd, dcl, dcd), (dcl_dmach, dcd_dmach, smooth_alpha, smooth_mach), (stalled, 0, 0, 0).
@compute @workgroup_size(1)
fn twin_polar_loads(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let v = twin_in[7u * i + 6u];
    let s = polar(twin_polar(7u * i), v.x, v.y);
    twin_out[3u * i] = vec4<f32>(s.cl, s.cd, s.dcl, s.dcd);
    twin_out[3u * i + 1u] = vec4<f32>(s.dcl_dmach, s.dcd_dmach, s.smooth_alpha, s.smooth_mach);
    twin_out[3u * i + 2u] = vec4<f32>(twin_flag(s.stalled), 0.0, 0.0, 0.0);
}

// Element: in the design words (6 vec4), (r, dr, sigma, tip_k), (hub_k, theta, phi, -);
// out (residual, lambda, u2, loss), (cl, cd, cn, cq), (dR/dphi, dR/dtheta, dB/dphi,
// dB/dtheta), (stalled + 2 vortex_ring, dF/dphi, dcl/dphi, dcq/dphi).
@compute @workgroup_size(1)
fn twin_element(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let d = twin_design(8u * i);
    let b = twin_in[8u * i + 7u];
    let e = element(d, twin_station(8u * i), b.y, b.z);
    let s = e.slopes;
    twin_out[4u * i] = vec4<f32>(e.residual, e.el.lambda, e.el.u2, e.el.loss);
    twin_out[4u * i + 1u] = vec4<f32>(e.el.cl, e.el.cd, e.el.cn, e.el.cq);
    twin_out[4u * i + 2u] = vec4<f32>(s.residual_phi, s.residual_theta, s.blade_phi, s.blade_theta);
    twin_out[4u * i + 3u] =
        vec4<f32>(twin_flag(e.el.stalled) + 2.0 * twin_flag(e.el.vortex_ring), s.el.loss, s.el.cl, s.el.cq);
}

// Closed-form estimate: in the design words (6 vec4), (r, dr, sigma, tip_k),
// (hub_k, theta, host lambda, -); out (closed_form_phi, the driver's atan2 at the host's
// lambda, 0, 0).
@compute @workgroup_size(1)
fn twin_closed_form(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let d = twin_design(8u * i);
    let b = twin_in[8u * i + 7u];
    let st = twin_station(8u * i);
    twin_out[i] = vec4<f32>(closed_form_phi(d, st, b.y), atan2(b.z, st.r), 0.0, 0.0);
}

// Axial momentum: in (x on the vortex-ring range, x anywhere, ct, lambda_c),
// (lambda_i, lambda_c, -, -); out (M, dM/dx of vrs_curve, induced_ratio,
// ideal_induced_inflow(ct, lambda_c)), (loading, slope, vortex_ring, 0) of momentum_loading.
@compute @workgroup_size(1)
fn twin_axial(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let a = twin_in[2u * i];
    let b = twin_in[2u * i + 1u];
    let c = vrs_curve(a.x);
    twin_out[2u * i] = vec4<f32>(c.m, c.dm, induced_ratio(a.y), ideal_induced_inflow(a.z, a.w));
    let m = momentum_loading(b.x, b.y);
    twin_out[2u * i + 1u] = vec4<f32>(m.loading, m.slope, twin_flag(m.vortex_ring), 0.0);
}

// Forward inflow: in (ct, mu, lambda_0, kappa), (r, tip_k, hub_k, lambda_i),
// (small_angle, lambda_bar, -, -); out (glauert_inflow, kx, d kx / d lambda_bar, ky),
// (value, d_li, d_lambda_0, 0) of annulus_momentum.
@compute @workgroup_size(1)
fn twin_forward_inflow(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    let a = twin_in[3u * i];
    let b = twin_in[3u * i + 1u];
    let c = twin_in[3u * i + 2u];
    let kx = drees_kx(a.y, c.y);
    twin_out[2u * i] = vec4<f32>(glauert_inflow(a.x, a.y, a.z, a.w), kx.x, kx.y, drees(a.y, c.y).y);
    let m = annulus_momentum(b.x, b.y, b.z, a.y, a.z, b.w, c.x != 0.0);
    twin_out[2u * i + 1u] = vec4<f32>(m.value, m.d_li, m.d_lambda_0, 0.0);
}
