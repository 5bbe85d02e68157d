// One design, decoded from its parameter values. Twin of `Design::new` and its methods
// in `src/model/design.rs`, with the ISA atmosphere and Sutherland's viscosity of
// `src/model/atmosphere.rs`.

const DEG_TO_RAD: f32 = 0.0174532925199;

// The non-numeric settings of the sweep (the host's `Options`, from the chunk header).
struct Options {
    flags: u32,
    control: u32,
    radial_stations: u32,
}

// A design in non-dimensional form (twin of `model::design::Design`; the two `Option`s
// become `trimmed` with `ct_target` or `collective`).
struct Design {
    radius_m: f32,
    blades: f32,
    root_cutout: f32,
    twist: f32,
    ideal_twist: bool,
    taper: f32,
    solidity: f32,
    tip_speed_mps: f32,
    density_kgm3: f32,
    sound_speed_mps: f32,
    viscosity_pa_s: f32,
    lambda_c: f32,
    trimmed: bool,
    ct_target: f32,
    collective: f32,
    polar: PolarCoeffs,
    tip_loss: bool,
    hub_loss: bool,
    swirl: bool,
    small_angle: bool,
    radial_stations: u32,
}

// Density [kg/m^3], speed of sound [m/s] and viscosity [Pa s] (twin of the tuple of
// `Design::new`).
struct Atmosphere {
    density_kgm3: f32,
    sound_speed_mps: f32,
    viscosity_pa_s: f32,
}

// Sutherland's law (twin of `atmosphere::sutherland`; t > 0).
fn sutherland(t_k: f32) -> f32 {
    return SUTHERLAND_C1 * t_k * sqrt(t_k) / (t_k + SUTHERLAND_S);
}

// ISA troposphere at `altitude_m` (validated to -500..11000 m, so t > 0).
fn isa(altitude_m: f32) -> Atmosphere {
    let t = T0_K - LAPSE_KPM * altitude_m;
    let p = P0_PA * pow(max(t / T0_K, 1e-6), G0 / (LAPSE_KPM * R_AIR));
    return Atmosphere(p / (R_AIR * t), sqrt(GAMMA_AIR * R_AIR * t), sutherland(t));
}

// The sweep's options of the chunk header.
fn chunk_options() -> Options {
    return Options(header.flags, header.control, header.radial_stations);
}

fn has_flag(o: Options, bit: u32) -> bool {
    return (o.flags & bit) != 0u;
}

// Builds the design from its parameter values and the sweep's options (`Design::new`).
fn design_from_params(p: array<f32, N_PARAMS>, o: Options) -> Design {
    var atm: Atmosphere;
    if has_flag(o, OPT_EXPLICIT_ATMOSPHERE) {
        // Viscosity not given (0): Sutherland at the temperature a^2 / (gamma R).
        let a = p[P_SOUND_SPEED_MPS];
        var mu = p[P_VISCOSITY_PA_S];
        if !(mu > 0.0) {
            mu = sutherland(a * a / (GAMMA_AIR * R_AIR));
        }
        atm = Atmosphere(p[P_DENSITY_KGM3], a, mu);
    } else {
        atm = isa(p[P_ALTITUDE_M]);
    }
    let radius_m = p[P_RADIUS_M];
    let tip_speed_mps = p[P_TIP_SPEED_MPS];
    let disk_area = PI * radius_m * radius_m;
    // Positive: radius, tip speed and density are validated > 0.
    let dynamic = max(atm.density_kgm3 * disk_area * tip_speed_mps * tip_speed_mps, 1e-30);
    var trimmed = true;
    var ct_target = 0.0;
    var collective = 0.0;
    if o.control == CONTROL_TRIM_THRUST_COEFFICIENT {
        ct_target = p[P_THRUST_COEFFICIENT];
    } else if o.control == CONTROL_TRIM_WEIGHT_N {
        ct_target = p[P_WEIGHT_N] / dynamic;
    } else if o.control == CONTROL_TRIM_DISK_LOADING_NM2 {
        ct_target = p[P_DISK_LOADING_NM2] * disk_area / dynamic;
    } else {
        trimmed = false;
        collective = p[P_COLLECTIVE_DEG] * DEG_TO_RAD;
    }
    let small_angle = has_flag(o, OPT_SMALL_ANGLE);
    let polar = PolarCoeffs(
        p[P_LIFT_SLOPE],
        p[P_ALPHA0_DEG] * DEG_TO_RAD,
        p[P_CD0],
        p[P_CD1],
        p[P_CD2],
        p[P_CL_MAX],
        p[P_CL_MIN],
        p[P_MACH_CRIT],
        has_flag(o, OPT_COMPRESSIBILITY),
        small_angle,
    );
    // A blade table's own solidity where the sweep gives none (twin of `with_tables`).
    var solidity = p[P_SOLIDITY];
    if solidity == 0.0 && blade_rows() > 0u {
        solidity = p[P_BLADES] * blade_at(1u, 0.75) / PI;
    }
    return Design(
        radius_m,
        p[P_BLADES],
        p[P_ROOT_CUTOUT],
        p[P_TWIST_DEG] * DEG_TO_RAD,
        has_flag(o, OPT_IDEAL_TWIST),
        p[P_TAPER],
        solidity,
        tip_speed_mps,
        atm.density_kgm3,
        atm.sound_speed_mps,
        atm.viscosity_pa_s,
        p[P_CLIMB_SPEED_MPS] / max(tip_speed_mps, 1e-30),
        trimmed,
        ct_target,
        collective,
        polar,
        has_flag(o, OPT_TIP_LOSS),
        has_flag(o, OPT_HUB_LOSS),
        has_flag(o, OPT_SWIRL),
        small_angle,
        o.radial_stations,
    );
}

// Tip Mach number (speed of sound validated > 0).
fn tip_mach(d: Design) -> f32 {
    return d.tip_speed_mps / max(d.sound_speed_mps, 1e-30);
}

// Rotor speed [rpm] (twin of `Design::rpm`).
fn rpm(d: Design) -> f32 {
    return 60.0 * d.tip_speed_mps / (2.0 * PI * d.radius_m);
}

// Blade chord at 0.75 R [m] (twin of `Design::chord_75_m`).
fn chord_75_m(d: Design) -> f32 {
    return PI * d.radius_m * d.solidity / d.blades;
}

// rho Omega R pi R / (N mu): a station's Reynolds number over its local solidity and
// resultant u (twin of `Design::re_per_sigma`; blades >= 1, viscosity > 0).
fn re_per_sigma(d: Design) -> f32 {
    return d.density_kgm3 * d.tip_speed_mps * PI * d.radius_m / (max(d.blades, 1.0) * max(d.viscosity_pa_s, 1e-30));
}

// Reynolds number at 0.75 R from the rotational speed (twin of `Design::re_75`).
fn re_75(d: Design) -> f32 {
    return re_per_sigma(d) * sigma_at(d, 0.75) * 0.75;
}

// Local solidity sigma(r) of the linearly tapered blade (taper > 0, so the
// denominator 1 - 0.75 (1 - taper) > 0.25), times a blade table's chord over its chord
// at 0.75 R (c/R > 0).
fn sigma_at(d: Design, r: f32) -> f32 {
    let k = 1.0 - d.taper;
    let linear = d.solidity * (1.0 - k * r) / max(1.0 - 0.75 * k, 1e-6);
    if blade_rows() == 0u {
        return linear;
    }
    return linear * blade_at(1u, r) / blade_at(1u, 0.75);
}

// Blade pitch theta(r) [rad] at collective `theta_75` (r > 0 at every station), with a
// blade table's twist relative to 0.75 R.
fn theta_at(d: Design, theta_75: f32, r: f32) -> f32 {
    if d.ideal_twist {
        return 0.75 * theta_75 / max(r, 1e-12);
    }
    var table = 0.0;
    if blade_rows() > 0u {
        table = blade_twist_from_75(r);
    }
    return theta_75 + d.twist * (r - 0.75) + table;
}

// The linear twist of the closed-form starting guesses (twin of `Design::guess_twist`).
fn guess_twist(d: Design) -> f32 {
    if d.ideal_twist {
        return 0.0;
    }
    return (theta_at(d, 0.0, 1.0) - theta_at(d, 0.0, 0.5)) / 0.5;
}

// d theta(r) / d theta_75: 1 for linear twist, 0.75 / r for ideal twist (twin of
// `Design::theta_slope`).
fn theta_slope(d: Design, r: f32) -> f32 {
    if d.ideal_twist {
        return 0.75 / max(r, 1e-12);
    }
    return 1.0;
}

// The columns that follow from the design and its CT and CP alone (twin of
// `Design::design_columns`), written into a record by both kernels.
fn set_design_columns(rec: ptr<function, SharedRecord>, d: Design, ct: f32, cp: f32) {
    let scale = thrust_scale_n(d);
    set_shared(rec, COL_CT, ct);
    set_shared(rec, COL_CP, cp);
    set_shared(rec, COL_CT_OVER_SIGMA, ct / d.solidity);
    set_shared(rec, COL_THRUST_N, ct * scale);
    set_shared(rec, COL_POWER_KW, cp * scale * d.tip_speed_mps / 1000.0);
    set_shared(rec, COL_TORQUE_NM, cp * scale * d.radius_m);
    set_shared(rec, COL_TIP_MACH, tip_mach(d));
    set_shared(rec, COL_RE_75, re_75(d));
    set_shared(rec, COL_RPM, rpm(d));
    set_shared(rec, COL_CHORD_M, chord_75_m(d));
}

// rho A (Omega R)^2 [N]: thrust per unit CT.
fn thrust_scale_n(d: Design) -> f32 {
    return d.density_kgm3 * PI * d.radius_m * d.radius_m * d.tip_speed_mps * d.tip_speed_mps;
}
