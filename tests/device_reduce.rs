//! Reductions on the device (`shaders/reduce.wgsl`) against the host reducers, over grids
//! of many chunks: counts, ranges, top-k and heatmap cells of the device equal what the
//! host reducers make of the same GPU records, bit for bit (the mean's fixed-point sum is
//! exact, the keys order f32 exactly); and against the CPU path, the same top-k designs
//! in the same order and every envelope cell within the GPU tolerance.
//!
//! Adapter policy as in `gpu_vs_cpu.rs`: any adapter (lavapipe in CI); skipped loudly
//! without one unless `ROTORSWEEP_REQUIRE_GPU=1`.

mod common;
use common::{gpu_context, sweep};
use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::eval::{reduce_on_host, Evaluator};
use rotorsweep::gpu::reduce::DeviceReduction;
use rotorsweep::gpu::shader::Kernel;
use rotorsweep::gpu::GpuEvaluator;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::reduce::Reducers;
use rotorsweep::sweep::{Reduce, Sweep};

/// Relative tolerance of GPU against CPU values (`gpu_vs_cpu.rs`: 1e-3, with floors).
const REL_EPS: f64 = 1e-3;

fn gpu(chunk: u32) -> Option<GpuEvaluator> {
    gpu_context("device-reduction comparisons").map(|c| GpuEvaluator::with_chunk_size(c, chunk))
}

/// Reduced on the device (records never read back).
fn on_device(ev: &mut GpuEvaluator, s: &Sweep) -> Reducers {
    let kernel = if s.mode == rotorsweep::model::mode::Mode::Hover { Kernel::Hover } else { Kernel::Forward };
    assert!(DeviceReduction::plan(s, kernel, u64::MAX).is_some(), "the device takes these reductions");
    let mut r = Reducers::new(s, false, 0);
    let mut chunks = 0;
    ev.evaluate_reduced(s, 0..s.len(), &mut r, None, &mut |_| {
        chunks += 1;
        Ok(())
    })
    .unwrap();
    assert!(chunks >= 4, "several chunks ({chunks})");
    r
}

/// Reduced on the host from every record of `ev`.
fn on_host(ev: &mut dyn Evaluator, s: &Sweep) -> Reducers {
    let mut r = Reducers::new(s, false, 0);
    reduce_on_host(ev, s, 0..s.len(), &mut r, None, &mut |_| Ok(())).unwrap();
    r
}

/// Device and host reductions of the same records are identical.
fn assert_identical(device: &Reducers, host: &Reducers, what: &str) {
    assert_eq!(device.counts, host.counts, "{what}: counts and ranges");
    assert_eq!(device.topk.ranked(), host.topk.ranked(), "{what}: top-k");
    for (m, (d, h)) in device.maps.iter().zip(&host.maps).enumerate() {
        assert_eq!(d.cells(), h.cells(), "{what}: cells of heatmap {m}");
    }
}

fn close(a: f64, b: f64, floor: f64) -> bool {
    (a - b).abs() <= REL_EPS * a.abs().max(b.abs()).max(floor)
}

/// Device reductions against the CPU path: the same ranking (designs and order) and every
/// cell's count, value (within `REL_EPS` of max(|value|, `floor`)) and, for max/min, the
/// design achieving it.
fn assert_like_cpu(device: &Reducers, cpu: &Reducers, floor: f64, what: &str) {
    let d: Vec<u64> = device.topk.ranked().iter().map(|r| r.index).collect();
    let c: Vec<u64> = cpu.topk.ranked().iter().map(|r| r.index).collect();
    assert_eq!(d, c, "{what}: top-k designs, in order");
    for (a, b) in device.topk.ranked().iter().zip(cpu.topk.ranked()) {
        assert!(
            close(a.objective, b.objective, floor),
            "{what}: objective {} vs {}",
            a.objective,
            b.objective
        );
    }
    assert_eq!(device.counts.per_flag, cpu.counts.per_flag, "{what}: status counts");
    for (m, (d, c)) in device.maps.iter().zip(&cpu.maps).enumerate() {
        for iy in 0..d.ny {
            for ix in 0..d.nx {
                let (dc, cc) = (d.cells()[iy * d.nx + ix], c.cells()[iy * c.nx + ix]);
                assert_eq!(dc.count, cc.count, "{what}: map {m} cell ({ix}, {iy}) count");
                match (d.value(ix, iy), c.value(ix, iy)) {
                    (Some(a), Some(b)) => {
                        assert!(close(a, b, floor), "{what}: map {m} ({ix}, {iy}): {a} vs {b}")
                    }
                    (a, b) => assert_eq!(a.is_some(), b.is_some(), "{what}: map {m} ({ix}, {iy})"),
                }
                if d.spec.reduce != Reduce::Mean {
                    assert_eq!(dc.index, cc.index, "{what}: map {m} ({ix}, {iy}) design");
                }
            }
        }
    }
}

fn cpu_reduced(s: &Sweep) -> Reducers {
    on_host(&mut CpuEvaluator::default(), s)
}

/// A trimmed hover grid: power ranked under a blade-loading bound, with max, min and mean
/// envelopes (a column and an input value), 378 designs in chunks of 37.
const TRIMMED: &str = r#"
[rotor]
radius_m = 7.0
blades = 4
root_cutout = 0.12
twist_deg = { from = -20.0, to = 0.0, steps = 9 }
solidity = { from = 0.05, to = 0.11, steps = 7 }
taper = [0.6, 1.0]
tip_speed_mps = 215.0
[operating]
thrust_coefficient = [0.005, 0.007, 0.012]
[output]
top = 15
objective = "min:power_kw"
constraints = { ct_over_sigma_max = 0.13, figure_of_merit_min = 0.5 }
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "figure_of_merit"
reduce = "max"
[[output.heatmap]]
x = "solidity"
y = "taper"
value = "power_kw"
reduce = "mean"
[[output.heatmap]]
x = "thrust_coefficient"
y = "twist_deg"
value = "collective_deg"
reduce = "min"
[[output.plot]]
x = "thrust_coefficient"
series = "solidity"
value = "figure_of_merit"
[[output.plot]]
x = "twist_deg"
value = "power_kw"
reduce = "min"
"#;

#[test]
fn trimmed_grid_device_equals_host_and_cpu() {
    let Some(mut ev) = gpu(37) else { return };
    let s = sweep(TRIMMED);
    let device = on_device(&mut ev, &s);
    assert_identical(&device, &on_host(&mut ev, &s), "trimmed");
    assert_eq!(device.topk.ranked().len(), 15);
    assert_like_cpu(&device, &cpu_reduced(&s), 1e-5, "trimmed vs CPU");
}

/// Fixed collective through stall and negative thrust (failed designs absent, FM empty
/// where CT <= 0): FM ranked, 2,400 designs in chunks of 101; the mean of the collective
/// sums negative and positive values.
const FIXED: &str = r#"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
twist_deg = { from = -24.0, to = 0.0, steps = 12 }
solidity = { from = 0.05, to = 0.12, steps = 10 }
tip_speed_mps = 221.0
[operating]
collective_deg = { from = -4.0, to = 22.0, steps = 20 }
climb_speed_mps = 0.0
[output]
top = 40
objective = "max:figure_of_merit"
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "cp"
reduce = "min"
[[output.heatmap]]
x = "collective_deg"
y = "solidity"
value = "cp_profile"
reduce = "mean"
[[output.heatmap]]
x = "collective_deg"
y = "twist_deg"
value = "figure_of_merit"
reduce = "max"
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "collective_deg"
reduce = "mean"
"#;

#[test]
fn fixed_collective_grid_device_equals_host_and_cpu() {
    let Some(mut ev) = gpu(101) else { return };
    let s = sweep(FIXED);
    let device = on_device(&mut ev, &s);
    assert_identical(&device, &on_host(&mut ev, &s), "fixed");
    assert_eq!(device.topk.ranked().len(), 40);
    assert_like_cpu(&device, &cpu_reduced(&s), 1e-4, "fixed vs CPU");
}

#[test]
fn ties_go_to_the_lower_design_index() {
    // The objective is an input: every design of the highest tip speed ties, so the
    // selection runs into the index digits of its key (and the last chunk of the grid
    // holds fewer eligible designs than `top`: taken whole).
    let Some(mut ev) = gpu(64) else { return };
    // Maps of an input tie in every cell too: the lowest index achieving it must win.
    let tied_maps = "[[output.heatmap]]\nx = \"twist_deg\"\ny = \"solidity\"\nvalue = \"tip_speed_mps\"\n\
                     reduce = \"max\"\n[[output.heatmap]]\nx = \"collective_deg\"\ny = \"twist_deg\"\n\
                     value = \"tip_speed_mps\"\nreduce = \"min\"\n";
    let text = format!("{FIXED}{tied_maps}")
        .replace("tip_speed_mps = 221.0", "tip_speed_mps = [200.0, 221.0, 180.0]")
        .replace(
            "top = 40\nobjective = \"max:figure_of_merit\"",
            "top = 25\nobjective = \"max:tip_speed_mps\"\nconstraints = { figure_of_merit_min = 0.3 }",
        );
    let s = sweep(&text);
    let device = on_device(&mut ev, &s);
    let host = on_host(&mut ev, &s);
    assert_identical(&device, &host, "ties");
    let ranked = device.topk.ranked();
    assert_eq!(ranked.len(), 25);
    assert!(ranked.iter().all(|r| r.objective == 221.0));
    assert!(ranked.windows(2).all(|w| w[0].index < w[1].index), "ties in index order");
    let cpu = cpu_reduced(&s);
    for m in [4, 5] {
        assert_eq!(device.maps[m].cells(), cpu.maps[m].cells(), "tied map {m} against the CPU path");
    }
}

#[test]
fn a_sweep_without_heatmaps_reduces_on_the_device_too() {
    let Some(mut ev) = gpu(50) else { return };
    let text = &TRIMMED[..TRIMMED.find("[[output.heatmap]]").expect("TRIMMED has heatmaps")];
    let s = sweep(text);
    assert!(s.output.heatmaps.is_empty());
    let device = on_device(&mut ev, &s);
    assert_identical(&device, &on_host(&mut ev, &s), "no heatmaps");
    assert_eq!(device.topk.ranked().len(), 15);
}

#[test]
fn more_places_than_feasible_designs_keeps_every_feasible_one() {
    let Some(mut ev) = gpu(50) else { return };
    let s = sweep(&TRIMMED.replace("top = 15", "top = 1000"));
    let device = on_device(&mut ev, &s);
    let host = on_host(&mut ev, &s);
    assert_identical(&device, &host, "top 1000");
    assert!(device.topk.ranked().len() < 378 && !device.topk.ranked().is_empty());
}

#[test]
fn records_read_back_for_points_do_not_change_the_reductions() {
    let Some(mut ev) = gpu(37) else { return };
    let s = sweep(TRIMMED);
    let device = on_device(&mut ev, &s);
    let mut with_rows = Reducers::new(&s, false, 0);
    let mut rows: Vec<DesignResult> = Vec::new();
    ev.evaluate_reduced(
        &s,
        0..s.len(),
        &mut with_rows,
        Some(&mut |_, r: &[DesignResult]| {
            rows.extend_from_slice(r);
            Ok(())
        }),
        &mut |_| Ok(()),
    )
    .unwrap();
    assert_eq!(rows.len() as u64, s.len());
    assert_identical(&with_rows, &device, "with rows");
}

/// Forward flight on a coarse disk with Glauert inflow at a given disk angle (lavapipe cuts
/// longer kernels), the forward columns ranked and mapped.
const FORWARD: &str = r#"
mode = "forward"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
twist_deg = [-16.0, -8.0]
solidity = [0.07, 0.09]
tip_speed_mps = 221.0
[operating]
thrust_coefficient = 0.007
advance_ratio = [0.1, 0.2, 0.3]
disk_angle_deg = -4.0
inflow = "glauert"
[numerics]
radial_stations = 8
azimuth_stations = 12
[output]
top = 4
objective = "max:l_over_de"
[[output.heatmap]]
x = "advance_ratio"
y = "solidity"
value = "theta_1s_deg"
reduce = "max"
[[output.heatmap]]
x = "advance_ratio"
y = "twist_deg"
value = "cp_parasite"
reduce = "mean"
"#;

#[test]
fn forward_grid_device_equals_host() {
    let Some(mut ev) = gpu(3) else { return };
    let s = sweep(FORWARD);
    let device = on_device(&mut ev, &s);
    assert_identical(&device, &on_host(&mut ev, &s), "forward");
    assert_eq!(device.topk.ranked().len(), 4);
    assert!(device.counts.ranges.iter().filter(|r| r.is_some()).count() > 20, "forward columns ranged");
}

#[test]
fn an_evaluator_is_reusable_after_a_failed_run() {
    let Some(mut ev) = gpu(37) else { return };
    let s = sweep(TRIMMED);
    // A sink that fails on the second chunk, with records and reduced data in flight.
    let mut calls = 0;
    let mut r = Reducers::new(&s, false, 0);
    let failed = ev.evaluate_reduced(
        &s,
        0..s.len(),
        &mut r,
        Some(&mut |_, _: &[DesignResult]| {
            calls += 1;
            anyhow::ensure!(calls < 2, "the sink gives up");
            Ok(())
        }),
        &mut |_| Ok(()),
    );
    assert!(failed.unwrap_err().to_string().contains("the sink gives up"));
    // On llvmpipe the fine disk is cut short and refused (elsewhere it runs): a failure
    // inside the chunk's readback, with both staging buffers mapped.
    let fine = sweep(&FORWARD.replace(
        "radial_stations = 8\nazimuth_stations = 12",
        "radial_stations = 40\nazimuth_stations = 36",
    ));
    let mut r = Reducers::new(&fine, false, 0);
    let _ = ev.evaluate_reduced(&fine, 0..fine.len(), &mut r, Some(&mut |_, _| Ok(())), &mut |_| Ok(()));
    let device = on_device(&mut ev, &s);
    assert_identical(&device, &on_host(&mut ev, &s), "after failed runs");
}
