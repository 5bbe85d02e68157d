//! Status flags of an evaluated design, as bits: shared with the WGSL kernels
//! through the generated prelude (`wgsl_constants`).

/// Trim could not reach the thrust target: the reported state is the rotor at its
/// maximum thrust, never a silently clipped target.
pub const THRUST_UNREACHABLE: u32 = 1;
/// An annulus inflow solve or the trim did not converge within its iteration bound.
pub const NOT_CONVERGED: u32 = 2;
/// At least one radial station is beyond a stall angle.
pub const STALLED: u32 = 4;
/// Descent in the vortex ring / turbulent wake state (-2 <= Vc/vh < 0): the empirical
/// induced-velocity curve was used.
pub const VORTEX_RING: u32 = 8;

/// Forward flight: the advancing-tip Mach number `M_tip (1 + mu)` exceeds `mach_crit`.
pub const ADVANCING_TIP_MACH: u32 = 16;

/// Mission mode: the trim (or an inflow solve) of a cruise point did not converge.
pub const CRUISE_NOT_CONVERGED: u32 = 32;
/// Mission mode: a cruise point is flagged `stalled` (retreating-blade or advancing-tip stall).
pub const CRUISE_STALLED: u32 = 64;
/// Mission mode: a cruise point's advancing-tip Mach number exceeds `mach_crit`.
pub const CRUISE_ADVANCING_TIP_MACH: u32 = 128;

/// Every flag with its name, in the order names are joined in `status`.
pub const FLAGS: &[(u32, &str)] = &[
    (THRUST_UNREACHABLE, "thrust_unreachable"),
    (NOT_CONVERGED, "not_converged"),
    (STALLED, "stalled"),
    (VORTEX_RING, "vortex_ring"),
    (ADVANCING_TIP_MACH, "advancing_tip_mach"),
    (CRUISE_NOT_CONVERGED, "cruise_not_converged"),
    (CRUISE_STALLED, "cruise_stalled"),
    (CRUISE_ADVANCING_TIP_MACH, "cruise_advancing_tip_mach"),
];

/// Flags that make a design's numbers unusable as a solution: such designs never
/// enter `optimum.csv` or heatmaps.
pub const FAILED: u32 = THRUST_UNREACHABLE | NOT_CONVERGED | CRUISE_NOT_CONVERGED;

/// The mission flags of a cruise point's forward-flight status bits: a failure flag
/// (forward flight sets `not_converged`: its trim is a local Newton solve, an unreachable
/// target shows as `not_converged`) gives `cruise_not_converged`, `stalled` gives
/// `cruise_stalled`, `advancing_tip_mach` gives `cruise_advancing_tip_mach`.
pub fn cruise_flags(forward: u32) -> u32 {
    let mut bits = 0;
    if forward & FAILED != 0 {
        bits |= CRUISE_NOT_CONVERGED;
    }
    if forward & STALLED != 0 {
        bits |= CRUISE_STALLED;
    }
    if forward & ADVANCING_TIP_MACH != 0 {
        bits |= CRUISE_ADVANCING_TIP_MACH;
    }
    bits
}

/// The `status` column: `ok`, or the names of the set flags joined with `|`.
pub fn status_text(bits: u32) -> String {
    if bits == 0 {
        return "ok".to_string();
    }
    FLAGS.iter().filter(|(bit, _)| bits & bit != 0).map(|(_, name)| *name).collect::<Vec<_>>().join("|")
}

/// WGSL declarations of the flags, prepended to each kernel.
pub fn wgsl_constants() -> String {
    FLAGS.iter().map(|(bit, name)| format!("const STATUS_{}: u32 = {bit}u;\n", name.to_uppercase())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_joins_flags() {
        assert_eq!(status_text(0), "ok");
        assert_eq!(status_text(STALLED | VORTEX_RING), "stalled|vortex_ring");
    }

    #[test]
    fn cruise_flags_map_forward_flags() {
        assert_eq!(cruise_flags(0), 0);
        assert_eq!(
            cruise_flags(NOT_CONVERGED | ADVANCING_TIP_MACH),
            CRUISE_NOT_CONVERGED | CRUISE_ADVANCING_TIP_MACH
        );
        assert_eq!(cruise_flags(STALLED), CRUISE_STALLED);
        assert_ne!(cruise_flags(NOT_CONVERGED) & FAILED, 0);
    }
}
