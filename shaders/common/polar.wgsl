// The parametric section polar. Twin of `src/cpu/polar.rs` (same names, same branches).

const PI: f32 = 3.14159265358979;
// Machine epsilon of f32 (Brent's tolerance term).
const F32_EPSILON: f32 = 1.1920929e-7;

// Parametric airfoil polar coefficients, angles in radians (twin of `model::design::PolarCoeffs`).
struct PolarCoeffs {
    lift_slope: f32,
    alpha0: f32,
    cd0: f32,
    cd1: f32,
    cd2: f32,
    cl_max: f32,
    cl_min: f32,
    mach_crit: f32,
    compressibility: bool,
    small_angle: bool,
}

// Lift and drag of a section at one angle of attack, with their slopes along it
// (`dcl`, `dcd`: d/d alpha at constant Mach) and along the Mach number (`dcl_dmach`,
// `dcd_dmach`), the distances in angle and in Mach number to the nearest kink, and the
// same along the Reynolds number (`dcl_dre`, `dcd_dre`, `smooth_re`; 0, 0, FAR where
// the polar does not depend on it).
struct SectionLoads {
    cl: f32,
    cd: f32,
    dcl: f32,
    dcd: f32,
    dcl_dmach: f32,
    dcd_dmach: f32,
    smooth_alpha: f32,
    smooth_mach: f32,
    dcl_dre: f32,
    dcd_dre: f32,
    smooth_re: f32,
    stalled: bool,
}

// An infinite distance (f32 max).
const FAR: f32 = 3.0e38;

// Stall angles (twin of the tuple `(alpha_lo, alpha_hi)`).
struct StallAngles {
    alpha_lo: f32,
    alpha_hi: f32,
}

// Wraps an angle to (-pi, pi]. WGSL `%` on floats truncates like Rust's.
fn wrap_angle(alpha: f32) -> f32 {
    var a = alpha % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    return a;
}

// Compressible lift slope a_M (Prandtl-Glauert when compressibility is on).
fn lift_slope_at(p: PolarCoeffs, mach: f32) -> f32 {
    if p.compressibility {
        // mach >= 0 everywhere, and m <= 0.95 keeps the root >= 0.31.
        let m = min(mach, PG_MACH_CAP);
        return p.lift_slope / sqrt(max(1.0 - m * m, 1e-6));
    }
    return p.lift_slope;
}

// d a_M / d M at lift slope `a_m`: a_M M / (1 - M^2) below the cap, 0 above it.
fn lift_slope_dmach(p: PolarCoeffs, a_m: f32, mach: f32) -> f32 {
    if p.compressibility && mach < PG_MACH_CAP {
        // mach < 0.95: the denominator is above 0.0975.
        return a_m * mach / (1.0 - mach * mach);
    }
    return 0.0;
}

// d/dM of `drag_rise`: 80 (M - M_crit)^3 above M_crit.
fn drag_rise_dmach(p: PolarCoeffs, mach: f32) -> f32 {
    if p.compressibility && mach > p.mach_crit {
        let dm = mach - p.mach_crit;
        return 80.0 * dm * dm * dm;
    }
    return 0.0;
}

// Distance of `mach` from the Prandtl-Glauert cap (none without compressibility).
fn mach_kink_distance(p: PolarCoeffs, mach: f32) -> f32 {
    if p.compressibility {
        return abs(mach - PG_MACH_CAP);
    }
    return FAR;
}

// Drag-divergence increment 20 (M - M_crit)^4 above M_crit (compressibility on).
fn drag_rise(p: PolarCoeffs, mach: f32) -> f32 {
    if p.compressibility && mach > p.mach_crit {
        let dm = mach - p.mach_crit;
        return 20.0 * dm * dm * dm * dm;
    }
    return 0.0;
}

// Stall angles at lift slope `a_m` (> 0: `lift_slope` is validated positive).
fn stall_angles(p: PolarCoeffs, a_m: f32) -> StallAngles {
    let a = max(a_m, 1e-6);
    return StallAngles(p.alpha0 + p.cl_min / a, p.alpha0 + p.cl_max / a);
}

// Section lift and drag at angle of attack `alpha` [rad] and local Mach `mach`, with
// their slopes (along the Mach number the lift slope moves, and with it the stall angles).
fn polar(p: PolarCoeffs, alpha_in: f32, mach: f32) -> SectionLoads {
    let a_m = lift_slope_at(p, mach);
    let da_m = lift_slope_dmach(p, a_m, mach);
    let rise = drag_rise(p, mach);
    let drise = drag_rise_dmach(p, mach);
    if p.small_angle {
        // Textbook mode: linear lift, no stall, attached drag polar.
        let cl = a_m * (alpha_in - p.alpha0);
        let cd = p.cd0 + p.cd1 * alpha_in + p.cd2 * alpha_in * alpha_in + rise;
        return SectionLoads(cl, cd, a_m, p.cd1 + 2.0 * p.cd2 * alpha_in, da_m * (alpha_in - p.alpha0), drise,
            FAR, mach_kink_distance(p, mach), 0.0, 0.0, FAR, false);
    }
    // Reduced to (-pi, pi] before sin/cos (WGSL bounds their error only there).
    let alpha = wrap_angle(alpha_in);
    let cl_a = a_m * (alpha - p.alpha0);
    let cd_a = p.cd0 + p.cd1 * alpha + p.cd2 * alpha * alpha;
    let dcd_a = p.cd1 + 2.0 * p.cd2 * alpha;
    let stall = stall_angles(p, a_m);
    // The lift clamp binds, and the blend starts, at the stall angles.
    let smooth_alpha = min(abs(alpha - stall.alpha_hi), abs(alpha - stall.alpha_lo));
    // `past` grows away from the stall angle: d past / d alpha is `side`; along the Mach
    // number the stall angle alpha0 + cl / a_M moves by -cl da_M / a_M^2.
    var past = 0.0;
    var side = 0.0;
    var dpast_dmach = 0.0;
    let a2 = max(a_m * a_m, 1e-12);
    if alpha > stall.alpha_hi {
        past = alpha - stall.alpha_hi;
        side = 1.0;
        dpast_dmach = p.cl_max * da_m / a2;
    } else if alpha < stall.alpha_lo {
        past = stall.alpha_lo - alpha;
        side = -1.0;
        dpast_dmach = -p.cl_min * da_m / a2;
    }
    // The clamp of the attached lift: flat (no slope) where it binds.
    let cl_c = clamp(cl_a, p.cl_min, p.cl_max);
    let unclamped = cl_a >= p.cl_min && cl_a <= p.cl_max;
    let dcl_c = select(0.0, a_m, unclamped);
    let dcl_c_dmach = select(0.0, da_m * (alpha - p.alpha0), unclamped);
    let t = clamp(past / STALL_BLEND, 0.0, 1.0);
    let w = t * t * (3.0 - 2.0 * t);
    // dw / d past, zero where the blend is complete.
    let dw_dpast = select(0.0, 6.0 * t * (1.0 - t) / STALL_BLEND, t < 1.0);
    let dw = dw_dpast * side;
    let dw_dmach = dw_dpast * dpast_dmach;
    let sin_a = sin(alpha);
    let cos_a = cos(alpha);
    let cl_f = 2.0 * sin_a * cos_a;
    let cd_f = p.cd0 + 2.0 * sin_a * sin_a;
    let dcl_f = 2.0 * (cos_a * cos_a - sin_a * sin_a);
    let dcd_f = 2.0 * cl_f;
    let cl = (1.0 - w) * cl_c + w * cl_f;
    let cd = (1.0 - w) * cd_a + w * cd_f + rise;
    let dcl = (1.0 - w) * dcl_c + w * dcl_f + dw * (cl_f - cl_c);
    let dcd = (1.0 - w) * dcd_a + w * dcd_f + dw * (cd_f - cd_a);
    let dcl_dmach = (1.0 - w) * dcl_c_dmach + dw_dmach * (cl_f - cl_c);
    let dcd_dmach = dw_dmach * (cd_f - cd_a) + drise;
    return SectionLoads(cl, cd, dcl, dcd, dcl_dmach, dcd_dmach, smooth_alpha, mach_kink_distance(p, mach), 0.0, 0.0, FAR,
        past > 0.0);
}
