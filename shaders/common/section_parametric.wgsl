// Section loads of the parametric polar: the `None` arm of `cpu::polar::section`. The
// kernel is composed with this snippet or with `section_table.wgsl` (a tabulated polar),
// never both, so each pipeline compiles one polar only.
// The parametric polar depends on neither the Reynolds number `re` nor the airfoils
// `foil` of a blade table.
fn section_polar(d: Design, foil: Foil, alpha: f32, mach: f32, re: f32) -> SectionLoads {
    return polar(d.polar, alpha, mach);
}

// The sign of the residual at zero induction of a hovering annulus attached there, by
// the polar's own stall test: the lift's, sign(theta - alpha0); 0 where not known (twin
// of `cpu::annulus::at_rest`, its `Attached` case).
fn attached_at_rest(d: Design, st: Station, theta: f32) -> f32 {
    if d.lambda_c != 0.0 || d.small_angle || d.polar.small_angle {
        return 0.0;
    }
    let stall = stall_angles(d.polar, lift_slope_at(d.polar, tip_mach(d) * st.r));
    let attached = theta > -PI && theta <= PI && theta >= stall.alpha_lo && theta <= stall.alpha_hi;
    let lift_changes_sign = d.polar.cl_min < 0.0 && d.polar.cl_max > 0.0 && d.polar.lift_slope > 0.0;
    let pitch = theta - d.polar.alpha0;
    if attached && lift_changes_sign && st.sigma > 0.0 && abs(pitch) > 1e-9 {
        return sign(pitch);
    }
    return 0.0;
}
