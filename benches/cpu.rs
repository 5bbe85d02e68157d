//! Criterion benchmarks of the CPU reference path's kernels and of the host reducers:
//! one annulus solve, one hover design (fixed collective and trimmed), and the reducers'
//! cost per design; first, the residual evaluations per annulus and per design over the
//! bench grid (from the counts the solves return). `cargo bench --bench cpu`; end-to-end
//! rates of both paths come from `rotorsweep bench`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use rotorsweep::cpu::annulus::{solve_annulus, Station};
use rotorsweep::cpu::hover::{evaluate_hover, Scratch};
use rotorsweep::cpu::rotor::{rotor_loads, stations, WarmStart, MAX_STATIONS};
use rotorsweep::cpu::trim::trim;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::reduce::{Reducer, Reducers};
use rotorsweep::sweep::{parse::parse_str, Sweep};
use std::hint::black_box;
use std::path::Path;

/// The UH-60-like rotor of the shipped sweeps at 40 stations, fixed collective or trimmed,
/// with an FM map and a ranking (for the reducers).
fn rotor(control: &str) -> Sweep {
    let text = format!(
        "[rotor]\nradius_m = 8.18\nblades = 4\nroot_cutout = 0.15\ntwist_deg = {{ from = -24.0, to = 0.0, steps = 25 }}\n\
         solidity = {{ from = 0.05, to = 0.12, steps = 15 }}\ntaper = [1.0, 0.8, 0.6]\ntip_speed_mps = 221.0\n\
         [operating]\n{control}\n[numerics]\nradial_stations = 40\n[output]\npoints = false\ntop = 20\n\
         objective = \"max:figure_of_merit\"\nconstraints = {{ ct_over_sigma_max = 0.12 }}\n\
         [[output.heatmap]]\nx = \"twist_deg\"\ny = \"solidity\"\nvalue = \"figure_of_merit\"\nreduce = \"max\"\n"
    );
    parse_str(Path::new("<bench>"), &text).expect("bench sweep parses")
}

/// Residual evaluations over every design of the bench grid, fixed collective and
/// trimmed: per annulus, per design, and the trim's rotor passes per design.
fn evaluations(_: &mut Criterion) {
    let zero = Station::default();
    let mut st = [zero; MAX_STATIONS];
    let mut warm = [WarmStart::default(); MAX_STATIONS];
    for (label, control) in
        [("fixed collective", "collective_deg = 10.0"), ("trimmed", "thrust_coefficient = 0.0065")]
    {
        let s = rotor(control);
        let (mut evals, mut annuli, mut passes) = (0u64, 0u64, 0u64);
        for i in 0..s.len() {
            let d = s.design(i);
            let n = stations(&d, &mut st);
            annuli += n as u64;
            match d.ct_target {
                Some(ct) => {
                    let t = trim(&d, &st[..n], &mut warm[..n], ct);
                    evals += u64::from(t.evaluations);
                    passes += u64::from(t.passes);
                }
                None => evals += u64::from(rotor_loads(&d, &st[..n], d.collective.unwrap()).evaluations),
            }
        }
        let designs = s.len() as f64;
        println!(
            "residual evaluations, {label}, {} designs: {:.2} per annulus, {:.1} per design, {:.2} rotor passes per design",
            s.len(),
            evals as f64 / annuli as f64,
            evals as f64 / designs,
            if passes > 0 { passes as f64 / designs } else { 1.0 }
        );
    }
}

fn annulus(c: &mut Criterion) {
    let s = rotor("collective_deg = 10.0");
    let d = s.design(200);
    let zero = Station::default();
    let mut st = [zero; MAX_STATIONS];
    let n = stations(&d, &mut st);
    let mid = st[n / 2];
    c.bench_function("annulus solve (mid-span station)", |b| {
        b.iter(|| solve_annulus(black_box(&d), black_box(&mid), black_box(0.17)))
    });
}

fn hover_design(c: &mut Criterion) {
    let mut g = c.benchmark_group("hover design, 40 stations");
    g.throughput(Throughput::Elements(1));
    for (label, control) in
        [("fixed collective", "collective_deg = 10.0"), ("trimmed", "thrust_coefficient = 0.0065")]
    {
        let s = rotor(control);
        let d = s.design(600);
        let mut scratch = Scratch::default();
        g.bench_function(label, |b| b.iter(|| evaluate_hover(black_box(&d), &mut scratch)));
    }
    g.finish();
}

fn reducers(c: &mut Criterion) {
    let s = rotor("thrust_coefficient = 0.0065");
    let mut scratch = Scratch::default();
    let results: Vec<DesignResult> =
        (0..s.len()).map(|i| evaluate_hover(&s.design(i), &mut scratch)).collect();
    let mut g = c.benchmark_group("host reducers");
    g.throughput(Throughput::Elements(results.len() as u64));
    g.bench_function("counts, top-20, FM map: 1,125 designs", |b| {
        b.iter_batched(
            || Reducers::new(&s, false, 0),
            |mut r| {
                for (i, res) in results.iter().enumerate() {
                    r.add(&s, i as u64, res);
                }
                r
            },
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, evaluations, annulus, hover_design, reducers);
criterion_main!(benches);
