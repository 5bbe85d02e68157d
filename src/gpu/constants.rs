//! Model constants of the CPU path that the WGSL kernels share, emitted into the generated
//! prelude (one source of truth), with the f32 tolerances where the GPU path's differ from
//! the f64 ones (`F32_*`, each with its reason). The atmosphere, the polar's blend, the
//! loss and swirl bounds, the vortex-ring curve, the annulus solve's and the hover trim's
//! bounds and steps, and the forward-flight kernel's layout constants (`KIND_*`, `SUM_*`,
//! `MAX_DENSE`, `N_SUMS`, its workgroup size) all come from here; the kernels declare none
//! of them.

use crate::cpu::forward::disk::MIN_BALANCE_SLOPE;
use crate::cpu::forward::inflow::{KAPPA_F, MAX_GLAUERT_ITER};
use crate::cpu::forward::trim::{
    ALPHA_MAX, CORRECTION_STEPS, CORRECT_ABOVE, MAX_HALVINGS, MAX_INFLOW_STEP, MAX_KX_STEP, MAX_NEWTON_ITER,
    MAX_PASSES, MAX_SETTLE_STEPS, MAX_STEP, SETTLE_RATIO,
};
use crate::cpu::forward::unknowns::{Sum, Unknown, KIND_ANNULUS_INFLOW, MAX_DENSE, N_SUMS};
use crate::cpu::forward::STALL_FLAG_FRACTION;
use crate::cpu::{annulus, brackets, element, hover, inflow, polar, rotor, trim};
use crate::model::atmosphere::{G0, GAMMA_AIR, LAPSE_KPM, P0_PA, R_AIR, SUTHERLAND_C1, SUTHERLAND_S, T0_K};
use crate::model::table::RE_SCALING_FLOOR;

/// Invocations of the forward-flight kernel's workgroup: one workgroup per design.
pub const FORWARD_WORKGROUP_SIZE: u32 = 64;
// `reduce_round` in shaders/forward/disk.wgsl writes out the six levels of a 64-wide tree.
const _: () = assert!(FORWARD_WORKGROUP_SIZE == 64);
// shaders/forward keeps the eight sums in two vec4 (`Sums8`), `mean_inflow` and the
// residual rows by component: CT, M0, M1c, M1s | CH, lambda-thrust, thrust, lambda-area.
const _: () = assert!(
    Sum::Ct as usize == 0
        && Sum::M0 as usize == 1
        && Sum::M1c as usize == 2
        && Sum::M1s as usize == 3
        && Sum::Ch as usize == 4
        && Sum::LambdaThrust as usize == 5
        && Sum::Thrust as usize == 6
        && Sum::LambdaArea as usize == 7
);
/// Annuli each invocation of the forward-flight kernel owns at most.
pub const ANNULI_PER_THREAD: u32 = 4;
/// Most radial stations of a forward-flight sweep on the GPU path.
pub const MAX_FORWARD_STATIONS: usize = (FORWARD_WORKGROUP_SIZE * ANNULI_PER_THREAD) as usize;

/// f32 tolerance on every scaled trim residual (CPU `TRIM_TOL` 1e-8: the f32 sums over the
/// disk resolve CT to about 1e-6 relative).
pub const F32_TRIM_TOL: f64 = 1e-5;
/// f32 tolerance on the inflow-only Newton step of every induced inflow (CPU 1e-14: f32
/// resolves an inflow ratio of 0.05 to about 4e-9, and its residual sums to about 1e-7).
pub const F32_LAMBDA_TOL: f64 = 2e-6;
/// f32 tolerance on Drees' kx step (CPU 1e-13).
pub const F32_DREES_TOL: f64 = 2e-5;
/// f32 merit below which a step is accepted without decrease (CPU 1e-28).
pub const F32_MERIT_FLOOR: f64 = 1e-12;

/// f32 Prandtl exponent beyond which the loss factor is 1.0 (CPU `PRANDTL_F_ONE` 37):
/// (2/pi) e^-f < 2^-25 there.
pub const F32_PRANDTL_F_ONE: f64 = 17.0;
/// f32 closest approach of phi to +-pi/2 in full-angle mode [rad] (pi/2 - 1e-4): the CPU's
/// pi/2 - 1e-9 rounds to f32(pi/2) > pi/2, where cos(phi) < 0; this keeps cos(phi) >= ~1e-4.
pub const F32_PHI_EDGE: f64 = std::f64::consts::FRAC_PI_2 - 1e-4;
/// f32 size below which a Newton correction of the annulus solve is taken unseen, where
/// K dx^2 < tol1 / 4 (the CPU's `DX_LINEAR` 1e-7 scaled with sqrt(`F32_PHI_TOL`)).
pub const F32_DX_LINEAR: f64 = 3e-4;
/// f32 absolute tolerance of the inflow angle [rad]: f32 resolves phi to ~1e-7, the CPU's
/// `PHI_TOL` 1e-13 is out of reach.
pub const F32_PHI_TOL: f64 = 1e-6;
/// f32 collective tolerance of the trim's bracketed refinement [rad]; the CPU's 1e-12 is
/// below f32 resolution of theta.
pub const F32_THETA_TOL: f64 = 1e-6;
/// f32 relative tolerance on CT at the trimmed collective: the CPU's 1e-10 is below the
/// f32 noise of the rotor integral (~1e-6 relative); 1e-4 is well inside the 1e-3 the GPU
/// path is held to.
pub const F32_CT_REL_TOL: f64 = 1e-4;
/// f32 largest Newton step on the collective at the trimmed collective [rad]: the CPU's
/// 1e-9 is below f32 resolution; 1e-5 rad (6e-4 deg) holds the collective well inside the
/// 0.01 deg the GPU path is held to where CT(theta) is flat.
pub const F32_THETA_STEP_TOL: f64 = 1e-5;
/// f32 `DX_LOOSE` (CPU 1e-5): `F32_DX_LINEAR`, whose slopes the trim's Newton step takes.
pub const F32_DX_LOOSE: f64 = F32_DX_LINEAR;
/// f32 `LOOSE_TOL` (CPU 1e-10): 1e-6 rad, beside the 1e-7 of `tol1 / 4`.
pub const F32_LOOSE_TOL: f64 = 1e-6;
/// f32 `LOOSE_CT_REL` (CPU 1e-6): ten times `F32_CT_REL_TOL`.
pub const F32_LOOSE_CT_REL: f64 = 1e-3;
/// Golden-section iterations of the GPU's maximum-thrust search (CPU `GOLDEN_ITER` 34):
/// 0.618^24 ~ 1e-5 of the interval (at most 0.1 rad), 1e-6 rad, is already below the
/// 1e-4 rad to which f32 CT's rounding fixes a maximum.
pub const F32_GOLDEN_ITER: u32 = 24;

/// Every generated `f32` constant of the hover model with its WGSL name: the CPU's value
/// under the CPU's name, or an `F32_*` value above where f32 needs another.
fn hover_f32_constants() -> Vec<(&'static str, f64)> {
    vec![
        ("T0_K", T0_K),
        ("P0_PA", P0_PA),
        ("LAPSE_KPM", LAPSE_KPM),
        ("R_AIR", R_AIR),
        ("G0", G0),
        ("GAMMA_AIR", GAMMA_AIR),
        ("SUTHERLAND_C1", SUTHERLAND_C1),
        ("SUTHERLAND_S", SUTHERLAND_S),
        ("RE_SCALING_FLOOR", RE_SCALING_FLOOR),
        ("STALL_BLEND", polar::STALL_BLEND),
        ("PG_MACH_CAP", polar::PG_MACH_CAP),
        ("SWIRL_K_MIN", element::SWIRL_K_MIN),
        ("VRS_FADE_START", inflow::VRS_FADE_START),
        ("GUESS_STEP", brackets::GUESS_STEP),
        ("K_BLIND", annulus::K_BLIND),
        ("THETA_MAX", trim::THETA_MAX),
        ("THETA_MIN", trim::THETA_MIN),
        ("MAX_UP_STEP", trim::MAX_UP_STEP),
        ("DOWN_STEP", trim::DOWN_STEP),
        ("JUMP_RATIO", trim::JUMP_RATIO),
        ("CT_TOL_FLOOR", trim::CT_TOL_FLOOR),
        ("KAPPA_CT_MIN", hover::KAPPA_CT_MIN),
        ("F32_PRANDTL_F_ONE", F32_PRANDTL_F_ONE),
        ("F32_PHI_EDGE", F32_PHI_EDGE),
        ("F32_DX_LINEAR", F32_DX_LINEAR),
        ("F32_DX_LOOSE", F32_DX_LOOSE),
        ("F32_LOOSE_TOL", F32_LOOSE_TOL),
        ("F32_LOOSE_CT_REL", F32_LOOSE_CT_REL),
        ("F32_PHI_TOL", F32_PHI_TOL),
        ("F32_THETA_TOL", F32_THETA_TOL),
        ("F32_CT_REL_TOL", F32_CT_REL_TOL),
        ("F32_THETA_STEP_TOL", F32_THETA_STEP_TOL),
    ]
}

/// Every generated `u32` constant of the hover model with its WGSL name (the trim's
/// `MAX_BRACKET_STEPS` is `TRIM_MAX_BRACKET_STEPS`: WGSL has one namespace and the annulus
/// solve has its own).
fn hover_u32_constants() -> Vec<(&'static str, u32)> {
    vec![
        ("MAX_BRENT_ITER", brackets::MAX_BRENT_ITER),
        ("MAX_NEWTON_EVALS", annulus::MAX_NEWTON_EVALS),
        ("MAX_BRACKET_STEPS", annulus::MAX_BRACKET_STEPS),
        ("TRIM_MAX_BRACKET_STEPS", trim::MAX_BRACKET_STEPS),
        ("MAX_REFINE_PASSES", trim::MAX_REFINE_PASSES),
        ("TRAIL_SHORT", rotor::TRAIL_SHORT as u32),
        ("F32_GOLDEN_ITER", F32_GOLDEN_ITER),
    ]
}

/// Every generated `f32` constant of the forward-flight kernel with its WGSL name.
fn f32_constants() -> Vec<(&'static str, f64)> {
    vec![
        ("KAPPA_F", KAPPA_F),
        ("MIN_BALANCE_SLOPE", MIN_BALANCE_SLOPE),
        ("STALL_FLAG_FRACTION", STALL_FLAG_FRACTION),
        ("MAX_STEP", MAX_STEP),
        ("MAX_INFLOW_STEP", MAX_INFLOW_STEP),
        ("MAX_KX_STEP", MAX_KX_STEP),
        ("ALPHA_MAX", ALPHA_MAX),
        ("SETTLE_RATIO", SETTLE_RATIO),
        ("CORRECT_ABOVE", CORRECT_ABOVE),
        ("F32_TRIM_TOL", F32_TRIM_TOL),
        ("F32_LAMBDA_TOL", F32_LAMBDA_TOL),
        ("F32_DREES_TOL", F32_DREES_TOL),
        ("F32_MERIT_FLOOR", F32_MERIT_FLOOR),
    ]
}

/// Every generated `u32` constant with its WGSL name.
fn u32_constants() -> Vec<(String, u32)> {
    let mut v: Vec<(String, u32)> = [
        ("MAX_GLAUERT_ITER", MAX_GLAUERT_ITER),
        ("MAX_NEWTON_ITER", MAX_NEWTON_ITER),
        ("MAX_PASSES", MAX_PASSES),
        ("MAX_HALVINGS", MAX_HALVINGS),
        ("MAX_SETTLE_STEPS", MAX_SETTLE_STEPS),
        ("CORRECTION_STEPS", CORRECTION_STEPS),
        ("MAX_DENSE", MAX_DENSE as u32),
        ("N_SUMS", N_SUMS as u32),
        ("FORWARD_WORKGROUP_SIZE", FORWARD_WORKGROUP_SIZE),
        ("ANNULI_PER_THREAD", ANNULI_PER_THREAD),
        ("MAX_FORWARD_STATIONS", MAX_FORWARD_STATIONS as u32),
        ("KIND_ANNULUS_INFLOW", KIND_ANNULUS_INFLOW as u32),
    ]
    .into_iter()
    .map(|(n, v)| (n.to_string(), v))
    .collect();
    for u in Unknown::ALL {
        v.push((format!("KIND_{}", u.wgsl_name()), *u as u32));
    }
    for s in Sum::ALL {
        v.push((format!("SUM_{}", s.wgsl_name()), *s as u32));
    }
    v
}

/// WGSL declarations of every constant above (part of the generated prelude).
pub fn wgsl_constants() -> String {
    let vrs_k = inflow::VRS_K.map(|k| format!("{k:e}")).join(", ");
    let mut s = format!("const VRS_K = array<f32, {}>({vrs_k});\n", inflow::VRS_K.len());
    for (name, v) in hover_f32_constants().into_iter().chain(f32_constants()) {
        // `{:e}` prints the shortest text that reads back to the f64; WGSL rounds it to f32.
        s.push_str(&format!("const {name}: f32 = {v:e};\n"));
    }
    for (name, v) in hover_u32_constants().into_iter().map(|(n, v)| (n.to_string(), v)).chain(u32_constants())
    {
        s.push_str(&format!("const {name}: u32 = {v}u;\n"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_and_sum_has_a_distinct_constant() {
        let text = wgsl_constants();
        for name in
            ["KIND_THETA75", "KIND_MEAN_INFLOW", "SUM_LAMBDA_AREA", "SUM_CT", "KAPPA_F", "F32_TRIM_TOL"]
        {
            assert!(text.contains(&format!("const {name}:")), "{name} missing from\n{text}");
        }
        let kinds: Vec<u32> = Unknown::ALL.iter().map(|u| *u as u32).collect();
        assert_eq!(kinds, (0..Unknown::ALL.len() as u32).collect::<Vec<_>>());
        assert_eq!(Unknown::ALL.len(), KIND_ANNULUS_INFLOW);
        assert_eq!(Sum::ALL.len(), N_SUMS);
    }
}
