// The blade element and momentum balance of one annulus in axial flight at one inflow
// angle, with the exact derivatives of its residual. Twin of `src/cpu/element.rs` (see
// there for the partials `_p`, along phi at constant angle of attack, and `_a`, along the
// angle of attack). The GPU computes sin and cos directly (they are cheap there: the
// CPU's `Angle::step` is not needed) and always computes the slopes.

// One radial station: the fixed geometry of its annulus.
struct Station {
    r: f32,
    dr: f32,
    sigma: f32,
    tip_k: f32,
    hub_k: f32,
    foil: Foil,
}

// The flow at one station for one inflow angle.
struct Element {
    phi: f32,
    lambda: f32,
    u2: f32,
    alpha: f32,
    cl: f32,
    cd: f32,
    loss: f32,
    cn: f32,
    cq: f32,
    stalled: bool,
    vortex_ring: bool,
}

// d/dphi at constant pitch of the values of an Element (twin of `ElementSlopes`).
struct ElementSlopes {
    lambda: f32,
    u2: f32,
    cl: f32,
    cd: f32,
    loss: f32,
    cn: f32,
    cq: f32,
}

// The exact derivatives at one point (twin of `Slopes`; `smooth_phi` is the CPU's
// `Kinks::smooth`, computed here at once; `smooth` is a WGSL keyword).
struct Slopes {
    residual_phi: f32,
    residual_theta: f32,
    blade_phi: f32,
    blade_theta: f32,
    el: ElementSlopes,
    smooth_phi: f32,
}

// Residual with its element and slopes (twin of `Evaluation`).
struct ElementEval {
    residual: f32,
    el: Element,
    slopes: Slopes,
}

// Station `i` of `radial_stations` equal annuli from the cut-out to the tip: the body of
// the CPU's `stations` loop (`src/cpu/rotor.rs`).
fn station_at(d: Design, i: u32) -> Station {
    let n = f32(d.radial_stations);
    let r0 = d.root_cutout;
    let dr = (1.0 - r0) / n;
    let half_n = 0.5 * d.blades;
    let r = r0 + (f32(i) + 0.5) * dr;
    var tip_k = 0.0;
    if d.tip_loss {
        tip_k = half_n * (1.0 - r) / r;
    }
    var hub_k = 0.0;
    if d.hub_loss && r0 > 0.0 {
        hub_k = half_n * (r - r0) / r0;
    }
    return Station(r, dr, sigma_at(d, r), tip_k, hub_k, foil_at(r));
}

// Prandtl's factor and its derivative along phi (twin of `prandtl_slope`).
fn prandtl_slope(k: f32, abs_sin_phi: f32, dabs_sin_phi: f32) -> vec2<f32> {
    // f32 twin of the CPU's 1e-300: below it k / |sin phi| is huge and F = 1 anyway.
    if k <= 0.0 || abs_sin_phi <= 1e-30 {
        return vec2<f32>(1.0, 0.0);
    }
    let inv_sin = 1.0 / abs_sin_phi;
    let f = k * inv_sin;
    if f > F32_PRANDTL_F_ONE {
        return vec2<f32>(1.0, 0.0);
    }
    // exp(-f) is in (0, 1) here; the clamps keep acos and sqrt in their domains.
    let e = clamp(exp(-f), 0.0, 1.0);
    let de = e * f * dabs_sin_phi * inv_sin;
    return vec2<f32>((2.0 / PI) * acos(e), -(2.0 / PI) * de / sqrt(max(1.0 - e * e, 1e-12)));
}

// Prandtl's loss factor (2/pi) acos(exp(-k / |sin phi|)), 1 where k = 0.
fn prandtl(k: f32, abs_sin_phi: f32) -> f32 {
    return prandtl_slope(k, abs_sin_phi, 0.0).x;
}

// `x / y` guarded: `FAR` where `y` vanishes (a distance over a zero rate).
fn over(x: f32, y: f32) -> f32 {
    if abs(y) > 1e-30 {
        return x / abs(y);
    }
    return FAR;
}

// Blade element and momentum at inflow angle `phi`, with the residual's exact slopes.
fn element(d: Design, st: Station, theta: f32, phi: f32) -> ElementEval {
    let r = st.r;
    // phi is within +-F32_PHI_EDGE in full-angle mode: sin/cos need no further reduction.
    var sin_phi = phi;
    var cos_phi = 1.0;
    var ds = 1.0;
    var dc = 0.0;
    if !d.small_angle {
        sin_phi = sin(phi);
        cos_phi = cos(phi);
        ds = cos_phi;
        dc = -sin_phi;
    }
    let alpha = theta - phi;
    let abs_sin = abs(sin_phi);
    let dabs_sin = select(ds, -ds, sin_phi < 0.0);
    let pt = prandtl_slope(st.tip_k, abs_sin, dabs_sin);
    let ph = prandtl_slope(st.hub_k, abs_sin, dabs_sin);
    let loss = pt.x * ph.x;
    let loss_p = pt.y * ph.x + pt.x * ph.y;
    // Local Mach from the resultant without swirl: M_tip r / |cos phi|.
    let cos_abs = abs(cos_phi);
    let mach = tip_mach(d) * r / max(cos_abs, 1e-12);
    var mach_p = 0.0;
    if cos_abs > 1e-12 {
        mach_p = -mach * dc / cos_phi;
    }
    // The Reynolds number from the same resultant, proportional to the Mach number.
    let re = re_per_sigma(d) * st.sigma * r / max(cos_abs, 1e-12);
    var re_p = 0.0;
    if cos_abs > 1e-12 {
        re_p = -re * dc / cos_phi;
    }
    let sec = section_polar(d, st.foil, alpha, mach, re);
    let cl = sec.cl;
    let cd = sec.cd;
    let cl_p = sec.dcl_dmach * mach_p + sec.dcl_dre * re_p;
    let cd_p = sec.dcd_dmach * mach_p + sec.dcd_dre * re_p;
    let cl_a = sec.dcl;
    let cd_a = sec.dcd;
    var cn = cl;
    var cn_p = cl_p;
    var cn_a = cl_a;
    var cq = cl * phi + cd;
    var cq_p = cl_p * phi + cl + cd_p;
    var cq_a = cl_a * phi + cd_a;
    if !d.small_angle {
        cn = cl * cos_phi - cd * sin_phi;
        cn_p = cl_p * cos_phi + cl * dc - cd_p * sin_phi - cd * ds;
        cn_a = cl_a * cos_phi - cd_a * sin_phi;
        cq = cl * sin_phi + cd * cos_phi;
        cq_p = cl_p * sin_phi + cl * ds + cd_p * cos_phi + cd * dc;
        cq_a = cl_a * sin_phi + cd_a * cos_phi;
    }
    // Swirl does not enter the element (its loss is added to the power: `swirl_loss`).
    var lambda = r * phi;
    var lambda_p = r;
    var u2 = r * r;
    var u2_p = 0.0;
    if !d.small_angle {
        // cos(phi) >= cos(F32_PHI_EDGE) > 0 here; the floor only documents it.
        let c = max(cos_phi, 1e-6);
        let inv_cos = 1.0 / c;
        lambda = r * sin_phi * inv_cos;
        u2 = r * r * inv_cos * inv_cos;
        lambda_p = (r * ds - lambda * dc) * inv_cos;
        u2_p = -2.0 * u2 * dc * inv_cos;
    }
    // r > 0 at every midpoint station.
    let k_blade = st.sigma / (8.0 * r);
    let blade = k_blade * u2 * cn;
    let blade_p = k_blade * (u2_p * cn + u2 * cn_p);
    let blade_a = k_blade * (u2 * cn_a);
    let mom = momentum_loading(lambda - d.lambda_c, d.lambda_c);
    let residual = blade - loss * mom.loading;
    let residual_p = blade_p - loss_p * mom.loading - loss * mom.slope * lambda_p;
    // At constant phi, lambda does not move: the momentum term has no alpha partial.
    let residual_a = blade_a;
    let lambda_phi = lambda_p;
    // Kinks along phi (the CPU's `Kinks::smooth`): the polar's (half its distance in
    // angle: its stall angles move with the Mach number), the momentum branches.
    let lambda_i = lambda - d.lambda_c;
    var momentum_smooth = FAR;
    if d.lambda_c != 0.0 {
        momentum_smooth = over(min(abs(lambda_i + 0.5 * d.lambda_c), abs(lambda_i)), lambda_phi);
    }
    let smooth_polar = min(min(0.5 * sec.smooth_alpha, over(sec.smooth_mach, mach_p)), over(sec.smooth_re, re_p));
    let smooth_phi = min(smooth_polar, momentum_smooth);
    let el = Element(phi, lambda, u2, alpha, cl, cd, loss, cn, cq, sec.stalled, mom.vortex_ring);
    let el_slopes = ElementSlopes(lambda_phi, u2_p, cl_p - cl_a, cd_p - cd_a, loss_p, cn_p - cn_a, cq_p - cq_a);
    let slopes = Slopes(residual_p - residual_a, residual_a, blade_p - blade_a, blade_a, el_slopes, smooth_phi);
    return ElementEval(residual, el, slopes);
}

// The swirl ratio a' = k/(1 + k), k = sigma cl / (8 r F cos phi) held at SWIRL_K_MIN (twin
// of `swirl_ratio`); 0 without swirl and in the textbook mode.
fn swirl_ratio(d: Design, st: Station, el: Element) -> f32 {
    if !d.swirl || d.small_angle {
        return 0.0;
    }
    let denom = 8.0 * st.r * el.loss * cos(el.phi);
    // f32 twin of the CPU's 1e-300.
    if denom > 1e-30 {
        // k >= -1/2, so 1 + k >= 1/2.
        let k = max(st.sigma * el.cl / denom, SWIRL_K_MIN);
        return k / (1.0 + k);
    }
    return 0.0;
}

// dCP/dr of the wake's rotation, 4 F |lambda| a'^2 r^3 (twin of `swirl_loss`).
fn swirl_loss(d: Design, st: Station, el: Element) -> f32 {
    let a = swirl_ratio(d, st, el);
    return 4.0 * el.loss * abs(el.lambda) * a * a * st.r * st.r * st.r;
}

// The element at phi + dx, to first order in dx (twin of `Element::advanced`).
fn advanced(e: Element, s: ElementSlopes, dx: f32) -> Element {
    return Element(e.phi + dx, e.lambda + s.lambda * dx, e.u2 + s.u2 * dx, e.alpha - dx, e.cl + s.cl * dx,
        e.cd + s.cd * dx, e.loss + s.loss * dx, e.cn + s.cn * dx, e.cq + s.cq * dx, e.stalled, e.vortex_ring);
}
