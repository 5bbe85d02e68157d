//! The reducers' one interface (`reduce::Reducer`): for every reducer (counts and ranges,
//! top-k, heatmap max/min/mean cells, power curves, the Pareto front), the states of the
//! parts of a grid, however it is cut (halves, interleaved, random thirds merged in any
//! order), merge to exactly the state of the whole, ties included (results quantized so
//! that objectives, extrema and front points tie, broken by design index); a state
//! survives its JSON (the shard folders' `state.json`) bit for bit, non-finite values and
//! 128-bit sums included; and the states of a sweep's shards, each through JSON and
//! checked against its shard's designs, merge to the unsharded run's state.

mod common;
use common::{evaluate, sweep};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::eval::Evaluator;
use rotorsweep::model::schema::{DesignResult, MissionOutputs};
use rotorsweep::model::status::FAILED;
use rotorsweep::reduce::{Reducer, Reducers, ReducersState, Scope};
use rotorsweep::run::MAX_CURVES;
use rotorsweep::shard::ShardSpec;
use rotorsweep::sweep::Sweep;

/// Hover, trimmed: 378 designs, power ranked under a blade-loading bound, a max, a min and
/// a mean map of outputs and a max map of an input (every cell a tie).
const HOVER: &str = r#"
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
[numerics]
radial_stations = 12
[output]
top = 15
objective = "min:power_kw"
constraints = { ct_over_sigma_max = 0.13 }
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "figure_of_merit"
reduce = "max"
[[output.heatmap]]
x = "solidity"
y = "taper"
value = "power_kw"
reduce = "min"
[[output.heatmap]]
x = "twist_deg"
y = "taper"
value = "power_kw"
reduce = "mean"
[[output.heatmap]]
x = "twist_deg"
y = "thrust_coefficient"
value = "taper"
reduce = "max"
"#;

/// Forward flight along `advance_ratio` (power curves): 4 x 3 curves of 6 points.
const FORWARD: &str = r#"
mode = "forward"
[rotor]
radius_m = 8.18
blades = 4
twist_deg = [-18.0, -14.0, -10.0, -6.0]
solidity = [0.07, 0.08, 0.09]
tip_speed_mps = 221.0
[operating]
weight_n = 68646.55
advance_ratio = { from = 0.0, to = 0.4, steps = 6 }
flat_plate_area_m2 = 2.2
[numerics]
radial_stations = 8
azimuth_stations = 12
[output]
objective = "min:power_kw"
"#;

/// A mission (Pareto front): 6 x 4 designs.
const MISSION: &str = r#"
mode = "mission"
[rotor]
radius_m = 8.18
blades = 4
twist_deg = { from = -20.0, to = -10.0, steps = 6 }
solidity = [0.06, 0.07, 0.08, 0.09]
tip_speed_mps = 221.0
[operating]
weight_n = 68646.55
flat_plate_area_m2 = 2.2
[mission]
cruise_advance_ratios = [0.2, 0.3]
hover_weight = 0.2
cruise_weights = [0.5, 0.3]
[numerics]
radial_stations = 8
azimuth_stations = 12
[output]
objective = "max:figure_of_merit"
[[output.heatmap]]
x = "twist_deg"
y = "solidity"
value = "cruise_power_kw"
reduce = "min"
"#;

/// `v` on a grid of `step`: neighbouring values tie.
fn coarse(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// CPU results of a hover sweep, quantized so that power, figure of merit and CP tie, and
/// every 11th design failed.
fn hover_results(s: &Sweep) -> Vec<DesignResult> {
    let mut rs = evaluate(s);
    for (i, r) in rs.iter_mut().enumerate() {
        r.power_kw = coarse(r.power_kw, 25.0);
        r.figure_of_merit = r.figure_of_merit.map(|fm| coarse(fm, 0.02));
        if i % 11 == 5 {
            r.status |= FAILED;
        }
    }
    rs
}

/// Made-up forward results (no evaluation): coarse powers and CPs, some failed.
fn forward_results(s: &Sweep, seed: u64) -> Vec<DesignResult> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..s.len())
        .map(|_| DesignResult {
            power_kw: rng.random_range(0..8) as f64 * 100.0 + 500.0,
            cp: rng.random_range(1..6) as f64 * 1e-4,
            status: if rng.random_bool(0.1) { FAILED } else { 0 },
            forward: Some(Default::default()),
            ..Default::default()
        })
        .collect()
}

/// Made-up mission results: coarse figures of merit and cruise powers (equal points,
/// dominated ones), some failed, some without a figure of merit.
fn mission_results(s: &Sweep, seed: u64) -> Vec<DesignResult> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..s.len())
        .map(|_| DesignResult {
            figure_of_merit: rng.random_bool(0.9).then(|| rng.random_range(0..6) as f64 / 10.0),
            power_kw: 800.0,
            status: if rng.random_bool(0.1) { FAILED } else { 0 },
            mission: Some(MissionOutputs {
                cruise_power_kw: rng.random_range(0..6) as f64 * 50.0 + 600.0,
                ..Default::default()
            }),
            ..Default::default()
        })
        .collect()
}

/// The reducers of `s` (with power curves) fed the designs `part`, in index order.
fn reduced(s: &Sweep, results: &[DesignResult], part: &[u64]) -> Reducers {
    let mut r = Reducers::new(s, true, MAX_CURVES);
    for &i in part {
        r.add(s, i, &results[i as usize]);
    }
    r
}

/// Every part of the state equal, named.
fn assert_same(got: &ReducersState, want: &ReducersState, what: &str) {
    assert_eq!(got.counts, want.counts, "{what}: counts and ranges");
    assert_eq!(got.topk, want.topk, "{what}: top-k");
    assert_eq!(got.maps.len(), want.maps.len());
    for (k, (g, w)) in got.maps.iter().zip(&want.maps).enumerate() {
        assert_eq!(g, w, "{what}: heatmap {k}");
    }
    assert_eq!(got.curves, want.curves, "{what}: power curves");
    assert_eq!(got.pareto, want.pareto, "{what}: Pareto front");
}

/// Ways to cut `0..n`: halves at several places, even and odd designs, random thirds.
fn partitions(n: u64, rng: &mut impl Rng) -> Vec<Vec<Vec<u64>>> {
    let mut out = Vec::new();
    for cut in [0, 1, n / 3, n / 2, n - 1, n] {
        out.push(vec![(0..cut).collect(), (cut..n).collect()]);
    }
    out.push(vec![(0..n).step_by(2).collect(), (1..n).step_by(2).collect()]);
    for _ in 0..4 {
        let mut parts = vec![Vec::new(); 3];
        for i in 0..n {
            parts[rng.random_range(0..3)].push(i);
        }
        out.push(parts);
    }
    out
}

/// The parts of every partition, reduced apart and merged in a random order, equal the
/// whole; and so does merging into a reducer already fed a part.
fn parts_merge_to_the_whole(s: &Sweep, results: &[DesignResult], what: &str) {
    let all: Vec<u64> = (0..s.len()).collect();
    let whole = reduced(s, results, &all).state();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for (p, mut parts) in partitions(s.len(), &mut rng).into_iter().enumerate() {
        parts.shuffle(&mut rng);
        let mut merged = Reducers::new(s, true, MAX_CURVES);
        for part in &parts {
            merged.merge(&reduced(s, results, part).state());
        }
        assert_same(&merged.state(), &whole, &format!("{what}, partition {p}"));
        let mut fed = reduced(s, results, &parts[0]);
        for part in &parts[1..] {
            fed.merge(&reduced(s, results, part).state());
        }
        assert_same(&fed.state(), &whole, &format!("{what}, partition {p} into a fed reducer"));
    }
}

#[test]
fn hover_parts_merge_to_the_whole_ties_included() {
    let s = sweep(HOVER);
    let results = hover_results(&s);
    let whole = reduced(&s, &results, &(0..s.len()).collect::<Vec<_>>());
    // The quantized results do tie: in the ranking, and inside every cell of the input map.
    let objectives: Vec<f64> = whole.topk.ranked().iter().map(|r| r.objective).collect();
    assert!(objectives.windows(2).any(|w| w[0] == w[1]), "ties in the ranking: {objectives:?}");
    assert!(whole.maps[3].cells().iter().all(|c| c.count > 1), "every input-map cell a tie");
    assert!(whole.counts.failed > 0);
    parts_merge_to_the_whole(&s, &results, "hover");
}

#[test]
fn power_curve_parts_merge_to_the_whole() {
    let s = sweep(FORWARD);
    for seed in 0..5 {
        let results = forward_results(&s, seed);
        let whole = reduced(&s, &results, &(0..s.len()).collect::<Vec<_>>());
        let curves = whole.curves.as_ref().expect("power curves");
        assert!(curves.endurance.iter().all(Option::is_some));
        parts_merge_to_the_whole(&s, &results, &format!("forward, seed {seed}"));
    }
}

#[test]
fn pareto_parts_merge_to_the_whole() {
    let s = sweep(MISSION);
    for seed in 0..5 {
        let results = mission_results(&s, seed);
        let whole = reduced(&s, &results, &(0..s.len()).collect::<Vec<_>>());
        assert!(whole.pareto.as_ref().expect("a front").front().points().len() >= 2);
        parts_merge_to_the_whole(&s, &results, &format!("mission, seed {seed}"));
    }
}

/// `state` through JSON and back: the same state, the same text again.
fn round_trip(state: &ReducersState) -> ReducersState {
    let text = serde_json::to_string(state).unwrap();
    let back: ReducersState = serde_json::from_str(&text).unwrap();
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
    back
}

#[test]
fn states_survive_their_json_bit_for_bit() {
    for (text, results) in [
        (HOVER, None),
        (FORWARD, Some(forward_results(&sweep(FORWARD), 1))),
        (MISSION, Some(mission_results(&sweep(MISSION), 1))),
    ] {
        let s = sweep(text);
        let results = results.unwrap_or_else(|| evaluate(&s));
        let state = reduced(&s, &results, &(0..s.len()).collect::<Vec<_>>()).state();
        assert_eq!(round_trip(&state), state);
    }
    // Awkward values: non-finite and signed-zero results, sums beyond 64 bits.
    let s = sweep(HOVER);
    let mut state = reduced(&s, &evaluate(&s), &(0..s.len()).collect::<Vec<_>>()).state();
    let r = &mut state.topk[0].result;
    (r.kappa, r.figure_of_merit, r.ct, r.power_kw, r.cp) =
        (Some(f64::NAN), None, -0.0, f64::INFINITY, f64::NEG_INFINITY);
    r.torque_nm = f64::from_bits(1);
    state.maps[2].cells[0].1.sum = i128::MAX - 5;
    state.maps[2].cells[1].1.sum = i128::MIN + 3;
    let back = round_trip(&state);
    assert_eq!(format!("{back:?}"), format!("{state:?}"), "NaN, -0.0, infinities, subnormal");
    assert!(back.topk[0].result.kappa.unwrap().is_nan());
    assert_eq!(back.topk[0].result.ct.to_bits(), (-0.0f64).to_bits());
    assert_eq!(back.maps[2].cells[0].1.sum, i128::MAX - 5);
}

/// The states of `n` shards of `s` on the CPU path, each through JSON and checked against
/// its shard's designs, merged; equal to the whole run's state.
fn shard_states_merge_to_the_whole(s: &Sweep, n: u64) {
    let mut cpu = CpuEvaluator::default();
    let mut whole = Reducers::new(s, false, 0);
    cpu.evaluate_reduced(s, 0..s.len(), &mut whole, None, &mut |_| Ok(())).unwrap();
    let mut merged = Reducers::new(s, false, 0);
    for i in (0..n).rev() {
        let ranges = ShardSpec { index: i, count: n }.ranges(s.len());
        let mut shard = Reducers::new(s, false, 0);
        for r in &ranges {
            cpu.evaluate_reduced(s, r.clone(), &mut shard, None, &mut |_| Ok(())).unwrap();
        }
        let state = round_trip(&shard.state());
        let owns = |d: u64| ranges.iter().any(|r| r.contains(&d));
        let designs = ranges.iter().map(|r| r.end - r.start).sum();
        merged.check(s, &state, &Scope { designs, owns: &owns }).unwrap();
        // Another shard's scope refuses it.
        let others = |d: u64| !owns(d);
        assert!(merged.check(s, &state, &Scope { designs, owns: &others }).is_err() || state.topk.is_empty());
        merged.merge(&state);
    }
    assert_same(&merged.state(), &whole.state(), &format!("{} in {n} shards", s.name));
}

#[test]
fn shard_states_merge_to_the_unsharded_state() {
    let hover = sweep(HOVER);
    for n in [3, 7] {
        shard_states_merge_to_the_whole(&hover, n);
    }
    shard_states_merge_to_the_whole(&sweep(MISSION), 4);
}
