//! Criterion benchmarks of the CPU path's forward flight: one blade element (with its
//! derivatives), one pass over the 40 x 36 disk, and one trimmed design (propulsive trim,
//! `bemt` inflow) of the UH-60-like rotor. `cargo bench --bench forward`; end-to-end rates
//! of both paths come from `rotorsweep bench`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rotorsweep::cpu::annulus::Station;
use rotorsweep::cpu::forward::disk::{
    fill_rings, fill_trig, AnnulusBalance, Disk, FlightCase, Inflow, State,
};
use rotorsweep::cpu::forward::trim::layout;
use rotorsweep::cpu::forward::{evaluate_forward, ForwardScratch};
use rotorsweep::cpu::rotor::stations;
use rotorsweep::model::design::Design;
use rotorsweep::model::mode::Mode;
use rotorsweep::model::options::ForwardInflow;
use rotorsweep::sweep::{parse::parse_str, Sweep};
use std::hint::black_box;
use std::path::Path;

/// The UH-60-like rotor in level flight at mu 0.25 (7,000 kg, f = 2.2 m^2), 40 x 36 disk.
fn sweep() -> Sweep {
    let text =
        "mode = \"forward\"\n[rotor]\nradius_m = 8.18\nblades = 4\nroot_cutout = 0.15\ntwist_deg = -16.0\n\
                solidity = 0.0826\ntip_speed_mps = 221.0\n[operating]\nweight_n = 68646.55\n\
                flat_plate_area_m2 = 2.2\nadvance_ratio = 0.25\n[numerics]\nradial_stations = 40\n\
                azimuth_stations = 36\n[output]\npoints = false\n";
    parse_str(Path::new("<bench>"), text).expect("bench sweep parses")
}

fn forward(c: &mut Criterion) {
    let s = sweep();
    let Mode::Forward(settings) = s.mode else { unreachable!("a forward sweep") };
    let p = s.design_params(0);
    let d = Design::new(&p, &s.options);
    let case = FlightCase::new(&p, settings);
    let zero = Station::default();
    let mut st = vec![zero; 40];
    let n = stations(&d, &mut st);
    let (mut rings, mut trig) = (Vec::new(), Vec::new());
    fill_rings(&d, &st[..n], 36, &mut rings);
    fill_trig(36, &mut trig);
    let disk = Disk { d: &d, rings: &rings, case, trig: &trig };
    let state = State {
        theta_75: 0.12,
        theta_1c: 0.03,
        theta_1s: -0.06,
        beta0: 0.05,
        alpha: 0.07,
        ..Default::default()
    };
    let mut g = c.benchmark_group("forward flight, 40 x 36 disk");
    g.bench_function("one blade element with its derivatives", |b| {
        b.iter(|| disk.element(black_box(&rings[30]), black_box(trig[7]), black_box(&state), black_box(0.02)))
    });
    let mut field = Inflow { li: vec![0.015; n], kx: 0.8, ky: -0.5 };
    field.li[0] = 0.01;
    let l = layout(true, true, ForwardInflow::Bemt);
    let mut balances = vec![AnnulusBalance::default(); n];
    g.throughput(Throughput::Elements((n * trig.len()) as u64));
    g.bench_function("one pass over the disk (1,440 elements)", |b| {
        b.iter(|| disk.pass(black_box(&l), black_box(&state), black_box(&field), &mut balances))
    });
    g.throughput(Throughput::Elements(1));
    let mut scratch = ForwardScratch::default();
    g.bench_function("one trimmed design (propulsive, bemt)", |b| {
        b.iter(|| evaluate_forward(black_box(&d), case, settings, &mut scratch))
    });
    g.finish();
}

criterion_group!(benches, forward);
criterion_main!(benches);
