//! Model constants of the CPU path that the WGSL kernels share, emitted into the generated
//! prelude (one source of truth), with the f32 tolerances where the GPU path's differ from
//! the f64 ones (`F32_*`). The forward-flight kernel's layout constants (`KIND_*`, `SUM_*`,
//! `MAX_DENSE`, `N_SUMS`, its workgroup size) come from the same place.

use crate::cpu::forward::disk::MIN_BALANCE_SLOPE;
use crate::cpu::forward::inflow::{KAPPA_F, MAX_GLAUERT_ITER};
use crate::cpu::forward::trim::{
    ALPHA_MAX, CORRECTION_STEPS, CORRECT_ABOVE, MAX_HALVINGS, MAX_INFLOW_STEP, MAX_KX_STEP, MAX_NEWTON_ITER,
    MAX_PASSES, MAX_SETTLE_STEPS, MAX_STEP, SETTLE_RATIO,
};
use crate::cpu::forward::unknowns::{Sum, Unknown, KIND_ANNULUS_INFLOW, MAX_DENSE, N_SUMS};
use crate::cpu::forward::STALL_FLAG_FRACTION;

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

/// Every generated `f32` constant with its WGSL name.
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
    let mut s = String::new();
    for (name, v) in f32_constants() {
        // `{:e}` prints the shortest text that reads back to the f64; WGSL rounds it to f32.
        s.push_str(&format!("const {name}: f32 = {v:e};\n"));
    }
    for (name, v) in u32_constants() {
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
