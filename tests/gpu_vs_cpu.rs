//! The GPU path against the CPU reference: the same designs through both, statuses and
//! values compared design by design.
//!
//! Adapter policy: any adapter, software ones included (lavapipe in CI:
//! `VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json WGPU_BACKEND=vulkan`).
//! Without one the comparisons are skipped loudly, unless `ROTORSWEEP_REQUIRE_GPU=1`.
//! Run in release mode (`cargo test --release --test gpu_vs_cpu`): debug builds of the
//! CPU reference make this file several times slower.
//!
//! Status rule: identical bits on every design, except documented near-boundary cases,
//! which must stay below 1 % of the designs:
//! - `stalled` differs and, on the CPU solution at the CPU collective, some station's
//!   angle of attack lies within `STALL_EPS` rad of a stall angle;
//! - `thrust_unreachable` differs and the side that flags it reports a CT within
//!   `REACH_EPS` relative of the target (the target sits on the maximum thrust, or on the
//!   thrust at a collective bound);
//! - status or values differ and, at either path's collective, some station has several
//!   roots of its residual inside the natural bracket `[phi_c, phi_z]` (sign changes on
//!   `ROOT_SAMPLES` samples): Brent may land on any of them, and f32 against f64 rounding
//!   decides which (seen in descent, mostly with stall and swirl). These are bounded
//!   separately (< 2 %): they are an ambiguity of the model, not of the GPU port. The
//!   same count takes trimmed designs whose collectives differ while the GPU's collective
//!   is also a trim solution of the CPU model (CT(theta) not monotonic), or whose CPU
//!   CT(theta) is not monotonic, or jumps, around the two collectives (an annulus jumps
//!   between two solution branches there, and f32 against f64 decides where), and
//!   `not_converged` differs where the target lies inside such a jump on one path.
//!
//! Value rule, on designs with identical status and no failure bit: CT, CP within
//! `REL_EPS` relative (of max(|CPU|, floor): CT floor 1e-4, CP floor 1e-5, for
//! fixed-collective designs near zero thrust), FM within `REL_EPS` relative or absolute,
//! collective within 0.01 deg; `rpm` and `chord_m` (geometry) within 1e-6 relative on every
//! design. Where `|CT| < ZERO_THRUST_CT` (zero thrust: the sign of CT
//! is f32 noise) and only one side has an FM (defined for CT > 0), that FM is compared
//! with 0.
//!
//! Device reductions: on every random sweep, the reductions on the device equal the host
//! reducers over the same GPU records bit for bit (`device_reductions_equal_host`).
//!
//! Tabulated polars: the same rules over random designs on the NACA 0012 table (full
//! circle, one Mach number) and on a Mach-dependent table over -20..20 deg (extended to
//! the full circle), through deep stall, descent and reverse flow inboard.

mod common;
use common::gpu_context;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsweep::cpu::annulus::{element, solve_annulus, Station, PHI_EDGE};
use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::cpu::polar::{section_stall_angles, wrap_angle};
use rotorsweep::cpu::rotor::{rotor_loads, stations, MAX_STATIONS};
use rotorsweep::eval::Evaluator;
use rotorsweep::gpu::GpuEvaluator;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::model::status::{status_text, FAILED, NOT_CONVERGED, STALLED, THRUST_UNREACHABLE};
use rotorsweep::reduce::{Reducer, Reducers};
use rotorsweep::sweep::parse::parse_str;
use rotorsweep::sweep::{Chart, Constraint, HeatmapSpec, Reduce, Sweep};
use std::ops::Range;
use std::path::{Path, PathBuf};

const STALL_EPS: f64 = 1e-4;
const REACH_EPS: f64 = 1e-3;
const REL_EPS: f64 = 1e-3;
const COLLECTIVE_EPS_DEG: f64 = 0.01;
/// `rpm` and `chord_m`, relative: the design's geometry, a few f32 roundings.
const GEOMETRY_EPS: f64 = 1e-6;
const MAX_EXCEPTION_FRACTION: f64 = 0.01;
const MAX_ROOT_EXCEPTION_FRACTION: f64 = 0.02;
const ROOT_SAMPLES: usize = 512;
const ZERO_THRUST_CT: f64 = 1e-6;

/// Results of `range` and the `first` index of every chunk handed to the sink.
fn run(ev: &mut dyn Evaluator, sweep: &Sweep, range: Range<u64>) -> (Vec<DesignResult>, Vec<u64>) {
    let mut out = Vec::new();
    let mut firsts = Vec::new();
    ev.evaluate(sweep, range, &mut |first, chunk| {
        firsts.push(first);
        out.extend_from_slice(chunk);
        Ok(())
    })
    .expect("evaluate");
    (out, firsts)
}

/// Whether some station of the CPU solution at the CPU collective has its angle of
/// attack within `STALL_EPS` of a stall angle.
fn near_stall(sweep: &Sweep, index: u64, cpu: &DesignResult) -> bool {
    let d = sweep.design(index);
    let zero = Station::default();
    let mut st = vec![zero; MAX_STATIONS];
    let n = stations(&d, &mut st);
    let theta_75 = cpu.collective_deg.to_radians();
    st[..n].iter().any(|s| {
        let el = solve_annulus(&d, s, d.theta_at(theta_75, s.r)).element;
        let u = s.r / el.phi.cos().abs().max(1e-12);
        let (lo, hi) = section_stall_angles(&d, s.foil, d.tip_mach() * u, d.re_per_sigma() * s.sigma * u);
        let alpha = wrap_angle(el.alpha);
        (alpha - lo).abs() < STALL_EPS || (alpha - hi).abs() < STALL_EPS
    })
}

/// Whether some station at one of `collectives_deg` has more than one root of its residual
/// inside the natural bracket `[phi_c, phi_z]` of `cpu::annulus::solve_annulus` (or, where
/// that does not hold, between `phi_c` and the edge the walk heads for).
fn multi_root(sweep: &Sweep, index: u64, collectives_deg: [f64; 2]) -> bool {
    let d = sweep.design(index);
    let zero = Station::default();
    let mut st = vec![zero; MAX_STATIONS];
    let n = stations(&d, &mut st);
    collectives_deg.iter().any(|c| {
        let theta_75 = c.to_radians();
        st[..n].iter().any(|s| {
            let theta = d.theta_at(theta_75, s.r);
            let (phi_c, phi_z) = if d.small_angle {
                (d.lambda_c / s.r, theta - d.polar.alpha0)
            } else {
                (d.lambda_c.atan2(s.r), (theta - d.polar.alpha0).clamp(-PHI_EDGE, PHI_EDGE))
            };
            // Where the natural bracket does not hold, the walk's range up to the edge.
            let f_c = element(&d, s, theta, phi_c).0;
            let far = if f_c.signum() * (phi_z - phi_c) > 0.0 { phi_z } else { f_c.signum() * PHI_EDGE };
            let phi_z = far;
            let mut changes = 0;
            let mut prev = f_c;
            for k in 1..=ROOT_SAMPLES {
                let phi = phi_c + (phi_z - phi_c) * k as f64 / ROOT_SAMPLES as f64;
                let f = element(&d, s, theta, phi).0;
                if (f > 0.0) != (prev > 0.0) {
                    changes += 1;
                }
                prev = f;
            }
            changes > 1
        })
    })
}

/// Whether the GPU's trimmed collective is also a trim solution of the CPU model (CT at
/// that collective, on the CPU, within `REACH_EPS` of the target): CT(theta) is not
/// monotonic there, and the two paths found different roots of the trim.
fn other_trim_root(sweep: &Sweep, index: u64, gpu: &DesignResult) -> bool {
    let d = sweep.design(index);
    let Some(target) = d.ct_target else { return false };
    let zero = Station::default();
    let mut st = vec![zero; MAX_STATIONS];
    let n = stations(&d, &mut st);
    let ct = rotor_loads(&d, &st[..n], gpu.collective_deg.to_radians()).ct;
    rel(ct, target, 0.0) <= REACH_EPS
}

/// Whether the CPU's CT(theta) of trimmed design `index` is not monotonic, or jumps,
/// between the two paths' collectives widened on each side by their difference: an
/// annulus switches between two solution branches there, and the trim has more than one
/// root in that range, or none (a target inside the jump: `not_converged`).
fn trim_branch_jump(sweep: &Sweep, index: u64, collectives_deg: [f64; 2]) -> bool {
    const SAMPLES: usize = 40;
    let d = sweep.design(index);
    if d.ct_target.is_none() {
        return false;
    }
    let zero = Station::default();
    let mut st = vec![zero; MAX_STATIONS];
    let n = stations(&d, &mut st);
    let [a, b] = collectives_deg;
    let pad = (a - b).abs().max(0.005);
    let (lo, hi) = (a.min(b) - pad, a.max(b) + pad);
    let ct: Vec<f64> = (0..=SAMPLES)
        .map(|k| rotor_loads(&d, &st[..n], (lo + (hi - lo) * k as f64 / SAMPLES as f64).to_radians()).ct)
        .collect();
    let steps: Vec<f64> = ct.windows(2).map(|w| w[1] - w[0]).collect();
    let rising = steps.iter().filter(|&&s| s > 0.0).count();
    let mut sizes: Vec<f64> = steps.iter().map(|s| s.abs()).collect();
    sizes.sort_by(f64::total_cmp);
    // A jump: one step ten times the typical one.
    (rising != 0 && rising != SAMPLES) || sizes[SAMPLES - 1] > 10.0 * sizes[SAMPLES / 2]
}

/// The thrust target of design `index`, when trimmed.
fn ct_target(sweep: &Sweep, index: u64) -> Option<f64> {
    sweep.design(index).ct_target
}

fn rel(g: f64, c: f64, floor: f64) -> f64 {
    (g - c).abs() / c.abs().max(floor)
}

/// One compared quantity's worst case.
#[derive(Default)]
struct Worst {
    value: f64,
    at: String,
}

impl Worst {
    fn note(&mut self, v: f64, at: impl FnOnce() -> String) {
        if v > self.value || !v.is_finite() {
            self.value = v;
            self.at = at();
        }
    }
}

/// Counts and worst differences over many compared designs.
#[derive(Default)]
struct Report {
    designs: usize,
    compared: usize,
    stall_exceptions: usize,
    reach_exceptions: usize,
    root_exceptions: usize,
    mismatches: Vec<String>,
    ct: Worst,
    cp: Worst,
    fm: Worst,
    collective: Worst,
}

impl Report {
    fn compare(
        &mut self,
        label: &str,
        sweep: &Sweep,
        range: Range<u64>,
        cpu: &[DesignResult],
        gpu: &[DesignResult],
    ) {
        assert_eq!(cpu.len(), gpu.len(), "{label}: result counts");
        for (k, (c, g)) in cpu.iter().zip(gpu).enumerate() {
            let i = range.start + k as u64;
            self.designs += 1;
            let show = || format!("{label} #{i}: cpu {c:?}\n    gpu {g:?}");
            let collectives = [c.collective_deg, g.collective_deg];
            if c.status != g.status {
                let diff = c.status ^ g.status;
                if diff == STALLED && near_stall(sweep, i, c) {
                    self.stall_exceptions += 1;
                } else if diff & !STALLED == THRUST_UNREACHABLE
                    && ct_target(sweep, i).is_some_and(|t| {
                        let flagged = if c.status & THRUST_UNREACHABLE != 0 { c } else { g };
                        rel(flagged.ct, t, 0.0) <= REACH_EPS
                    })
                {
                    self.reach_exceptions += 1;
                } else if multi_root(sweep, i, collectives)
                    || (diff & !STALLED == NOT_CONVERGED && trim_branch_jump(sweep, i, collectives))
                {
                    self.root_exceptions += 1;
                } else {
                    self.mismatches.push(format!(
                        "{label} #{i}: status cpu {} gpu {}\n    cpu {c:?}\n    gpu {g:?}",
                        status_text(c.status),
                        status_text(g.status)
                    ));
                }
                continue;
            }
            let geometry = rel(g.rpm, c.rpm, 0.0).max(rel(g.chord_m, c.chord_m, 0.0));
            if geometry > GEOMETRY_EPS {
                self.mismatches
                    .push(format!("{label} #{i}: rpm or chord_m {geometry:.1e} apart\n{}", show()));
            }
            if c.status & FAILED != 0 {
                continue;
            }
            let ct = rel(g.ct, c.ct, 1e-4);
            let cp = rel(g.cp, c.cp, 1e-5);
            let collective = (g.collective_deg - c.collective_deg).abs();
            let fm = match (c.figure_of_merit, g.figure_of_merit) {
                (Some(a), Some(b)) => (b - a).abs() / a.abs().max(1.0),
                (None, None) => 0.0,
                // FM exists for CT > 0 only: at zero thrust the sign of CT is f32 noise,
                // and the FM of the side that has one is ~0.
                (Some(a), None) | (None, Some(a)) if c.ct.abs() < ZERO_THRUST_CT => a.abs(),
                _ => f64::INFINITY,
            };
            let bad = ct > REL_EPS || cp > REL_EPS || fm > REL_EPS || collective > COLLECTIVE_EPS_DEG;
            if bad
                && (multi_root(sweep, i, collectives)
                    || (ct <= REL_EPS
                        && (other_trim_root(sweep, i, g) || trim_branch_jump(sweep, i, collectives))))
            {
                self.root_exceptions += 1;
                continue;
            }
            self.compared += 1;
            self.ct.note(ct, show);
            self.cp.note(cp, show);
            self.fm.note(fm, show);
            self.collective.note(collective, show);
        }
    }

    /// Every design of `sweep` on both paths, compared; returns the CPU's and the GPU's
    /// results.
    fn compare_sweep(
        &mut self,
        cpu_ev: &mut CpuEvaluator,
        gpu_ev: &mut GpuEvaluator,
        sweep: &Sweep,
    ) -> (Vec<DesignResult>, Vec<DesignResult>) {
        let range = 0..sweep.len();
        let (cpu, _) = run(cpu_ev, sweep, range.clone());
        let (gpu, _) = run(gpu_ev, sweep, range.clone());
        self.compare(&sweep.name, sweep, range, &cpu, &gpu);
        (cpu, gpu)
    }

    fn check(&self) {
        eprintln!(
            "{} designs, {} values compared; exceptions: {} stall-boundary, {} max-thrust-boundary, {} multi-root; {} mismatches",
            self.designs,
            self.compared,
            self.stall_exceptions,
            self.reach_exceptions,
            self.root_exceptions,
            self.mismatches.len()
        );
        for (name, w) in
            [("CT", &self.ct), ("CP", &self.cp), ("FM", &self.fm), ("collective [deg]", &self.collective)]
        {
            eprintln!("worst {name}: {:.3e}  {}", w.value, w.at.lines().next().unwrap_or(""));
        }
        let mut failed = false;
        for m in self.mismatches.iter().take(10) {
            eprintln!("STATUS MISMATCH {m}");
            failed = true;
        }
        for (name, w, eps) in [
            ("CT", &self.ct, REL_EPS),
            ("CP", &self.cp, REL_EPS),
            ("FM", &self.fm, REL_EPS),
            ("collective", &self.collective, COLLECTIVE_EPS_DEG),
        ] {
            if w.value.is_nan() || w.value > eps {
                eprintln!("WORST {name} {:.3e} > {eps:.0e} at {}", w.value, w.at);
                failed = true;
            }
        }
        let boundary = self.stall_exceptions + self.reach_exceptions;
        assert!(
            (boundary as f64) < MAX_EXCEPTION_FRACTION * self.designs as f64,
            "{boundary} boundary exceptions of {} designs",
            self.designs
        );
        // Multi-root annuli are an ambiguity of the model (which root Brent returns is
        // arbitrary on both paths), reported to the lead; bounded separately.
        assert!(
            (self.root_exceptions as f64) < MAX_ROOT_EXCEPTION_FRACTION * self.designs as f64,
            "{} multi-root exceptions of {} designs",
            self.root_exceptions,
            self.designs
        );
        assert!(!failed, "GPU and CPU disagree (see above)");
    }
}

/// `n` uniform random values in `lo..hi`, as a TOML list.
fn list(rng: &mut ChaCha8Rng, n: usize, lo: f64, hi: f64) -> String {
    let v: Vec<String> = (0..n).map(|_| format!("{:?}", rng.random_range(lo..hi))).collect();
    format!("[{}]", v.join(", "))
}

/// A random sweep: 6-7 axes of 2-3 random values across the design space, with a random
/// option set; on the polar table `table` when given (else a random parametric polar),
/// with the `[airfoil]` lines `airfoil_extra`.
fn random_sweep(seed: u64, table: Option<&Path>, airfoil_extra: &str) -> Sweep {
    let text = random_sweep_text(seed, table, airfoil_extra);
    parse_str(Path::new(&format!("random-{seed}.toml")), &text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The text of [`random_sweep`].
fn random_sweep_text(seed: u64, table: Option<&Path>, airfoil_extra: &str) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = &mut rng;
    let n = |r: &mut ChaCha8Rng| r.random_range(2..=3usize);
    // Which parameters are axes: climb speed and the control always, four more of these.
    let mut pool = vec!["solidity", "twist_deg", "taper", "root_cutout", "tip_speed_mps", "blades"];
    if table.is_none() {
        pool.push("airfoil");
    }
    let mut axes = Vec::new();
    for _ in 0..4 {
        let k = r.random_range(0..pool.len());
        axes.push(pool.swap_remove(k));
    }
    let is_axis = |k: &str| axes.contains(&k);
    let value = |r: &mut ChaCha8Rng, key: &str, lo: f64, hi: f64| {
        if is_axis(key) {
            let m = n(r);
            list(r, m, lo, hi)
        } else {
            format!("{:?}", r.random_range(lo..hi))
        }
    };
    let solidity = value(r, "solidity", 0.01, 0.3);
    let twist = value(r, "twist_deg", -40.0, 10.0);
    let taper = value(r, "taper", 0.3, 1.0);
    let root_cutout = value(r, "root_cutout", 0.0, 0.5);
    let tip_speed: f64 = r.random_range(100.0..260.0);
    let tip_speed_text = if is_axis("tip_speed_mps") {
        {
            let m = n(r);
            list(r, m, 100.0, 260.0)
        }
    } else {
        format!("{tip_speed:?}")
    };
    let blades = if is_axis("blades") {
        let m = n(r);
        format!("[{}]", (0..m).map(|_| r.random_range(2..=6u32).to_string()).collect::<Vec<_>>().join(", "))
    } else {
        r.random_range(2..=6u32).to_string()
    };
    let twist_kind = if r.random_bool(0.3) { "ideal" } else { "linear" };
    // The airfoil: one random variation, or an axis of lift slope / cd0 / cl_max.
    let (lift_slope, cd0, cl_max) = if is_axis("airfoil") {
        (list(r, 2, 5.0, 6.5), list(r, 2, 0.007, 0.016), list(r, 2, 1.0, 1.6))
    } else {
        (
            format!("{:?}", r.random_range(5.0..6.5)),
            format!("{:?}", r.random_range(0.007..0.016)),
            format!("{:?}", r.random_range(1.0..1.6)),
        )
    };
    let cl_min = r.random_range(-1.4..-0.8);
    let alpha0 = r.random_range(-3.0..0.5);
    let mach_crit = r.random_range(0.65..0.8);
    let compressibility = r.random_bool(0.5);
    let trimmed = r.random_bool(0.6);
    let control = if trimmed {
        let m = n(r);
        format!("thrust_coefficient = {}", list(r, m, 0.001, 0.02))
    } else {
        let m = n(r);
        format!("collective_deg = {}", list(r, m, -5.0, 25.0))
    };
    // vh of a typical design of the sweep (CT = 0.008 for fixed collective).
    let vh = tip_speed * (0.5 * if trimmed { 0.0105_f64 } else { 0.008 }).sqrt();
    let m = n(r);
    let mut climb: Vec<String> =
        (0..m).map(|_| format!("{:?}", r.random_range(-3.0 * vh..3.0 * vh))).collect();
    if r.random_bool(0.5) {
        climb[0] = "0.0".into();
    }
    let atmosphere = if r.random_bool(0.7) {
        format!("altitude_m = {:?}", r.random_range(0.0..4000.0))
    } else {
        format!(
            "density_kgm3 = {:?}\nsound_speed_mps = {:?}",
            r.random_range(0.8..1.3),
            r.random_range(320.0..345.0)
        )
    };
    let tip_loss = if r.random_bool(0.75) { "prandtl" } else { "none" };
    let hub_loss = r.random_bool(0.3);
    let swirl = r.random_bool(0.3);
    let small_angle = r.random_bool(0.1) && table.is_none();
    let stations = [12, 20, 30][r.random_range(0..3)];
    let airfoil = match table {
        Some(t) => format!("table = {:?}\n{airfoil_extra}", t.display().to_string()),
        None => format!(
            "lift_slope = {lift_slope}\nalpha0_deg = {alpha0:?}\ncd0 = {cd0}\ncl_max = {cl_max}\ncl_min = {cl_min:?}\nmach_crit = {mach_crit:?}\ncompressibility = {compressibility}"
        ),
    };
    format!(
        r#"
name = "random {seed}"
mode = "hover"
[rotor]
radius_m = {radius:?}
blades = {blades}
root_cutout = {root_cutout}
twist_deg = {twist}
twist_kind = "{twist_kind}"
taper = {taper}
solidity = {solidity}
tip_speed_mps = {tip_speed_text}
[airfoil]
{airfoil}
[operating]
{atmosphere}
{control}
climb_speed_mps = [{climb}]
tip_loss = "{tip_loss}"
hub_loss = {hub_loss}
swirl = {swirl}
[numerics]
radial_stations = {stations}
small_angle = {small_angle}
"#,
        radius = r.random_range(0.5..10.0),
        climb = climb.join(", "),
    )
}

#[test]
fn random_designs_match_the_cpu() {
    let Some(ctx) = gpu_context("GPU comparisons") else { return };
    eprintln!("adapter: {:?}", ctx.adapter_info());
    let mut ev = GpuEvaluator::new(ctx);
    let mut cpu_ev = CpuEvaluator::default();
    let mut report = Report::default();
    let (mut t_cpu, mut t_gpu) = (0.0, 0.0);
    for seed in 0..16 {
        let sweep = random_sweep(seed, None, "");
        let range = 0..sweep.len();
        let t = std::time::Instant::now();
        let (cpu, _) = run(&mut cpu_ev, &sweep, range.clone());
        t_cpu += t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        let (gpu, _) = run(&mut ev, &sweep, range.clone());
        t_gpu += t.elapsed().as_secs_f64();
        report.compare(&sweep.name, &sweep, range.clone(), &cpu, &gpu);
        device_reductions_equal_host(&mut ev, &sweep, &gpu);
    }
    eprintln!("cpu {t_cpu:.2} s, gpu {t_gpu:.2} s");
    report.check();
}

/// The reductions on the device (`shaders/reduce.wgsl`, the twin of `reduce::Reducers`)
/// of a random sweep, with maps over its first two axes (max FM with a blade-loading
/// bound on the ranking, min CP, mean power), equal the host reducers over the GPU's own
/// records `gpu` bit for bit.
fn device_reductions_equal_host(ev: &mut GpuEvaluator, sweep: &Sweep, gpu: &[DesignResult]) {
    let mut s = sweep.clone();
    let (x, y) = (s.axes[0].param, s.axes[1].param);
    for (value, reduce) in [("figure_of_merit", Reduce::Max), ("cp", Reduce::Min), ("power_kw", Reduce::Mean)]
    {
        s.output.heatmaps.push(HeatmapSpec {
            x,
            y: Some(y),
            value: value.into(),
            reduce,
            chart: Chart::Heatmap,
        });
    }
    s.output.constraints.push(Constraint { column: "ct_over_sigma".into(), is_max: true, bound: 0.14 });
    let mut device = Reducers::new(&s, false, 0);
    ev.evaluate_reduced(&s, 0..s.len(), &mut device, None, &mut |_| Ok(())).unwrap();
    let mut host = Reducers::new(&s, false, 0);
    for (i, r) in gpu.iter().enumerate() {
        host.add(&s, i as u64, r);
    }
    assert_eq!(device.counts, host.counts, "{}: counts and ranges", s.name);
    assert_eq!(device.topk.ranked(), host.topk.ranked(), "{}: top-k", s.name);
    for (m, (d, h)) in device.maps.iter().zip(&host.maps).enumerate() {
        assert_eq!(d.cells(), h.cells(), "{}: cells of map {m}", s.name);
    }
}

/// The tables of the tabulated comparisons: the Mach table and the Reynolds table
/// written as CSV files into a fresh folder (removed on drop, a failing test's too), and
/// the shipped NACA 0012 file.
struct TableFiles {
    dir: PathBuf,
    mach: PathBuf,
    re: PathBuf,
    naca: PathBuf,
}

impl TableFiles {
    fn new(tag: &str) -> TableFiles {
        let dir = std::env::temp_dir().join(format!("rotorsweep-gpu-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (mach, re) = (dir.join("mach_table.csv"), dir.join("re_table.csv"));
        std::fs::write(&mach, mach_table_csv()).unwrap();
        std::fs::write(&re, reynolds_table_csv()).unwrap();
        let naca = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/polars/naca0012v2.txt");
        TableFiles { dir, mach, re, naca }
    }
}

impl Drop for TableFiles {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.dir).ok();
    }
}

/// A Mach-dependent CSV polar over -20..20 deg only (so extended to the full circle):
/// lift slope and stall falling with Mach, drag rising.
fn mach_table_csv() -> String {
    let mut s = String::from("mach,alpha_deg,cl,cd\n");
    for (m, slope, stall) in [(0.2, 0.105, 14.0), (0.5, 0.118, 11.0), (0.75, 0.13, 7.5)] {
        for k in 0..=40 {
            let a = -20.0 + k as f64;
            let attached = slope * (a + 0.5);
            let cl = if a.abs() <= stall {
                attached
            } else {
                slope * (stall * a.signum() + 0.5) * (1.0 - 0.03 * (a.abs() - stall))
            };
            let cd = 0.008 + 0.3 * m * m * 0.05 + 0.0004 * a * a;
            s.push_str(&format!("{m},{a},{cl},{cd}\n"));
        }
    }
    s
}

#[test]
fn random_tabulated_designs_match_the_cpu() {
    let Some(ctx) = gpu_context("GPU comparisons") else { return };
    let files = TableFiles::new("tables");
    let mut ev = GpuEvaluator::new(ctx);
    let mut cpu_ev = CpuEvaluator::default();
    let mut report = Report::default();
    for seed in 100..110 {
        let table = if seed % 2 == 0 { &files.naca } else { &files.mach };
        let sweep = random_sweep(seed, Some(table), "");
        report.compare_sweep(&mut cpu_ev, &mut ev, &sweep);
    }
    report.check();
}

/// `mach_table_csv` at three Reynolds numbers (2e5, 1e6, 4e6): lift slope rising with Re
/// (x0.9, x1, x1.05), drag falling (x1.5, x1, x0.85).
fn reynolds_table_csv() -> String {
    let mut s = String::from("re,mach,alpha_deg,cl,cd\n");
    for (re, lift, drag) in [(2e5, 0.9, 1.5), (1e6, 1.0, 1.0), (4e6, 1.05, 0.85)] {
        for line in mach_table_csv().lines().skip(1) {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            s.push_str(&format!("{re:e},{},{},{},{}\n", v[0], v[1], lift * v[2], drag * v[3]));
        }
    }
    s
}

/// Random designs on a table of three Reynolds numbers (stations below, between and
/// above them: radii 0.5..10 m), and on the NACA 0012 table with `re_scaling`.
#[test]
fn random_reynolds_designs_match_the_cpu() {
    let Some(ctx) = gpu_context("GPU comparisons") else { return };
    let files = TableFiles::new("re");
    let mut ev = GpuEvaluator::new(ctx);
    let mut cpu_ev = CpuEvaluator::default();
    let mut report = Report::default();
    // The seeds of `random_tabulated_designs_match_the_cpu`: the same random designs,
    // now on tables that depend on the Reynolds number.
    for seed in 100..106 {
        let sweep = if seed % 3 == 2 {
            random_sweep(seed, Some(&files.naca), "re_scaling = { re_ref = 2e6, exponent = 0.2 }")
        } else {
            random_sweep(seed, Some(&files.re), "")
        };
        assert!(sweep.table.as_ref().unwrap().depends_on_re());
        let (cpu, gpu) = report.compare_sweep(&mut cpu_ev, &mut ev, &sweep);
        for (c, g) in cpu.iter().zip(&gpu) {
            assert!((g.re_75 - c.re_75).abs() <= 1e-5 * c.re_75, "re_75 {} vs {}", g.re_75, c.re_75);
        }
    }
    report.check();
}

/// A random blade table in `dir` (3 to 8 rows from 0.1..0.3 R to 0.95..1 R, chords and
/// twists at random, the airfoils `foils` in spanwise order over equal shares of rows) and
/// the random sweep of `seed` on it: its `[airfoil]` replaced by the airfoils' tables, its
/// twist linear, its solidity given or the table's own.
fn random_blade_sweep(seed: u64, dir: &Path, foils: &[(&str, &Path)]) -> Sweep {
    let mut rng = ChaCha8Rng::seed_from_u64(seed + 1000);
    let r = &mut rng;
    let n = r.random_range(3..=8usize);
    let (r0, r1) = (r.random_range(0.1..0.3), r.random_range(0.95..1.0));
    let mut csv = String::from("r_R,c_R,twist_deg,airfoil\n");
    for i in 0..n {
        let x = r0 + (r1 - r0) * i as f64 / (n - 1) as f64;
        let foil = foils[i * foils.len() / n].0;
        let (c, t) = (r.random_range(0.02..0.12), r.random_range(-15.0..15.0));
        csv.push_str(&format!("{x:?},{c:?},{t:?},{foil}\n"));
    }
    let blade = dir.join(format!("blade-{seed}.csv"));
    std::fs::write(&blade, csv).unwrap();
    let mut text = random_sweep_text(seed, Some(foils[0].1), "")
        .replace("twist_kind = \"ideal\"", "twist_kind = \"linear\"");
    let start = text.find("[airfoil]").unwrap();
    let end = text.find("[operating]").unwrap();
    let named: String = foils
        .iter()
        .map(|(name, path)| format!("[airfoil.{name}]\ntable = {:?}\n", path.display().to_string()))
        .collect();
    text.replace_range(start..end, &named);
    text =
        text.replacen("[rotor]", &format!("[blade]\ntable = {:?}\n[rotor]", blade.display().to_string()), 1);
    if r.random_bool(0.5) {
        let line = text.lines().find(|l| l.starts_with("solidity =")).unwrap().to_string();
        text = text.replace(&format!("{line}\n"), "");
    }
    parse_str(&dir.join(format!("random-{seed}.toml")), &text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Random designs of random blade tables with two or three airfoils (a Mach table, a
/// table of three Reynolds numbers, the NACA 0012 file: merged on one grid), against the
/// CPU path.
#[test]
fn random_blade_table_designs_match_the_cpu() {
    let Some(ctx) = gpu_context("GPU comparisons") else { return };
    let files = TableFiles::new("blade");
    let (mach, re, naca) = (&files.mach, &files.re, &files.naca);
    let mut ev = GpuEvaluator::new(ctx);
    let mut cpu_ev = CpuEvaluator::default();
    let mut report = Report::default();
    for seed in 200..204 {
        let foils: Vec<(&str, &Path)> = if seed % 2 == 0 {
            vec![("root", re), ("mid", mach), ("tip", naca)]
        } else {
            vec![("root", naca), ("tip", re)]
        };
        let sweep = random_blade_sweep(seed, &files.dir, &foils);
        assert_eq!(sweep.table.as_ref().unwrap().foils, foils.len());
        report.compare_sweep(&mut cpu_ev, &mut ev, &sweep);
    }
    report.check();
}

/// Ranges of at most `n` designs spread over `sweep` (all of it when small).
fn windows(sweep: &Sweep, n: u64) -> Vec<Range<u64>> {
    let len = sweep.len();
    if len <= 3 * n {
        return std::iter::once(0..len).collect();
    }
    [0, len / 2 - n / 2, len - n].iter().map(|&s| s..s + n).collect()
}

#[test]
fn shipped_sweeps_match_the_cpu() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    if files.is_empty() {
        eprintln!("no sweep files in {}", dir.display());
        return;
    }
    let Some(ctx) = gpu_context("GPU comparisons") else { return };
    let mut ev = GpuEvaluator::new(ctx);
    let mut cpu_ev = CpuEvaluator::default();
    let mut report = Report::default();
    for f in &files {
        let sweep = match rotorsweep::sweep::parse::load(f) {
            Ok(s) if matches!(s.mode, rotorsweep::model::mode::Mode::Forward(_)) => {
                eprintln!("skipping {} (forward flight: compared in tests/gpu_forward.rs)", f.display());
                continue;
            }
            Ok(s) if matches!(s.mode, rotorsweep::model::mode::Mode::Mission(_)) => {
                eprintln!("skipping {} (mission mode: compared in tests/mission.rs)", f.display());
                continue;
            }
            Ok(s) => s,
            Err(e) => {
                eprintln!("skipping {} (not a hover sweep of this build?): {e}", f.display());
                continue;
            }
        };
        for range in windows(&sweep, 200) {
            let (cpu, _) = run(&mut cpu_ev, &sweep, range.clone());
            let (gpu, _) = run(&mut ev, &sweep, range.clone());
            report.compare(&f.file_name().unwrap().to_string_lossy(), &sweep, range, &cpu, &gpu);
        }
    }
    report.check();
}

/// A cheap sweep of `twist x solidity` (fixed collective) plus optional extra axes text.
fn grid_sweep(twist_steps: usize, solidity_steps: usize, extra: &str) -> Sweep {
    let text = format!(
        r#"
[rotor]
radius_m = 5.0
blades = 4
root_cutout = 0.1
twist_deg = {{ from = -20.0, to = 0.0, steps = {twist_steps} }}
solidity = {{ from = 0.04, to = 0.14, steps = {solidity_steps} }}
tip_speed_mps = 200.0
{extra}
[operating]
collective_deg = 9.0
[numerics]
radial_stations = 12
"#
    );
    parse_str(Path::new("grid.toml"), &text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn small_chunks_give_every_design_once_in_order() {
    let Some(ctx) = gpu_context("GPU comparisons") else { return };
    let sweep = grid_sweep(17, 59, "");
    let range = 5..sweep.len(); // 998 designs: 9 chunks of 100 and one of 98
    let (cpu, _) = run(&mut CpuEvaluator::default(), &sweep, range.clone());
    let mut ev = GpuEvaluator::with_chunk_size(ctx, 100);
    let (chunked, firsts) = run(&mut ev, &sweep, range.clone());
    assert_eq!(firsts, (0..10).map(|k| 5 + 100 * k).collect::<Vec<u64>>());
    assert_eq!(chunked.len(), cpu.len());
    for (k, (c, g)) in cpu.iter().zip(&chunked).enumerate() {
        assert_eq!(c.status, g.status, "design {}", range.start + k as u64);
        assert!(
            rel(g.ct, c.ct, 1e-4) <= REL_EPS,
            "design {}: cpu {} gpu {}",
            range.start + k as u64,
            c.ct,
            g.ct
        );
    }
    // A failing sink stops the run with its error, and the evaluator stays usable.
    let mut calls = 0;
    let err = ev.evaluate(&sweep, range.clone(), &mut |_, _| {
        calls += 1;
        if calls == 2 {
            anyhow::bail!("sink full")
        } else {
            Ok(())
        }
    });
    assert!(err.is_err() && calls == 2);
    let (again, _) = run(&mut ev, &sweep, range.clone());
    assert_eq!(again, chunked, "rerun after an error differs");
}

#[test]
fn grids_beyond_two_to_the_32_decode_on_the_device() {
    let Some(ctx) = gpu_context("GPU comparisons") else { return };
    // 2048^3 = 2^33 designs; the last ones need every digit.
    let sweep = grid_sweep(2048, 2048, "taper = { from = 0.5, to = 1.0, steps = 2048 }");
    assert_eq!(sweep.len(), 1 << 33);
    let range = sweep.len() - 130..sweep.len() - 7;
    let (cpu, _) = run(&mut CpuEvaluator::default(), &sweep, range.clone());
    let (gpu, firsts) = run(&mut GpuEvaluator::with_chunk_size(ctx, 50), &sweep, range.clone());
    assert_eq!(firsts, vec![range.start, range.start + 50, range.start + 100]);
    for (k, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
        assert_eq!(c.status, g.status, "design {}", range.start + k as u64);
        assert!(
            rel(g.ct, c.ct, 1e-4) <= REL_EPS,
            "design {}: cpu {} gpu {}",
            range.start + k as u64,
            c.ct,
            g.ct
        );
    }
}
