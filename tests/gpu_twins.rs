//! Function-level twin tests: each shared WGSL function against its Rust twin on sampled
//! inputs, so that a constant or a branch that drifts between the two paths fails here,
//! in the function where it lives, instead of as a tolerance miss of a whole design.
//!
//! The entry points (`tests/gpu_twins.wgsl`) are composed with the kernels' own text:
//! the generated prelude, `shader::COMMON`, the parametric polar and
//! `forward/inflow.wgsl`. Every input is an f32 value, and the Rust (f64) function is
//! called with exactly that value, so an error is the f32 arithmetic of the WGSL function
//! (and the driver's `sin`, `cos`, `exp`, `acos`, `sqrt`), never the rounding of an input.
//! The samples (seeded) cover each function's whole range: deep stall, reverse flow
//! and wrapped angles of attack, Mach numbers past the drag rise and the
//! Prandtl-Glauert cap, inflow angles near 0 and near +-90 deg, every axial flow state
//! (climb, vortex ring, windmill brake, upwash), `|x|` up to 1e4 for the induced ratio,
//! thrust of both signs, `mu` up to 0.5 and `alpha_tpp` of both signs.
//!
//! An error is `|gpu - cpu| / max(|cpu|, floor)`: relative, with a floor on the
//! quantity's own scale where it may cross zero (a sum's terms, `sigma u^2 / (8 r)` for
//! the loadings, 1 per rad for slopes along an angle). Tolerances (f32 epsilon is 1.2e-7;
//! measured worst errors on lavapipe in the commit message):
//! - **Prandtl's factor** `4e-6`, with the driver's own `acos` (at the host's
//!   `e = exp(-k / |sin phi|)`) in the Rust formula: lavapipe's `acos` is off by up to
//!   1.25e-4 (`driver_builtins` reports it; Vulkan allows far more), which is the
//!   driver's, not the twin's. `F` is compared as `|dF| sqrt(1 - e^2)`: its f32 condition
//!   number is `1 / sqrt(1 - e^2)` (the rounding of `e` near 1, where `F -> 0`). The
//!   slope `1e-5`, relative to `0.1 |d ln |sin phi| / d phi|` at least (the WGSL returns
//!   `(1, 0)` past `f = 17`, where the slope it drops is below 4.5e-7 of that scale).
//! - **Parametric polar** `2e-6` for values, slopes and kink distances, less what the
//!   f32 rounding of the angle of attack and of its wrap (`2^-23 max(|alpha|, 1)`)
//!   explains through the Rust slope along it (steep in the stall blend).
//! - **VRS curve, induced ratio, ideal inflow** `2e-6` (`dM/dx` `4e-6`: Horner with
//!   cancellation); the **momentum loading** `3e-5` (the WGSL vortex-ring inversion stops
//!   at a step of 1e-6 in `x`, CPU 1e-15). `|x|` stops at 1e4: beyond, the Rust
//!   `-x/2 + sqrt(x^2/4 + 1)` cancels in f64 (relative error `~1e-16 x^2`), while the
//!   WGSL uses the reciprocal form.
//! - **Element** without losses (`F = 1`): values `4e-5` (the loading's `3e-5` plus the
//!   blade element), slopes `1e-4`; inflow angles within +-69 deg (beyond, with swirl,
//!   `1 - a'` cancels in f32 as `k'` grows like `1 / cos phi`, the same formula on both
//!   sides). With Prandtl's factor (where `F >= 0.1`), and the **annulus momentum** with
//!   it: `2e-3`, the driver's `acos` error over `F`. Both without losses: `4e-6` / `1e-5`.
//! - **Closed-form estimate** (`closed_form_phi`, the annulus solves' start and the point
//!   the bracket search chooses from) `1e-6` without losses, relative to the angle or to
//!   the scale of the root's terms where they cancel, less the driver's `atan2` error at
//!   the host's inflow ratio (lavapipe's, 2e-5 relative on these samples); with losses
//!   `2e-3`, the driver's `acos` in the loss factor, as in the element.
//! - **Forward inflow**: Glauert's root `2e-6` relative to `sqrt(kappa |ct| / 2)` (its
//!   Newton stops at a relative step of 2e-7), Drees' `kx` `2e-6`, its slope `1e-5`, `ky`
//!   exactly.
//! - Flags (stall, vortex ring) exactly.
//!
//! Slopes and flags are compared only where the Rust function says the point is not
//! within 1e-4 of a kink (a slope jump, or a flag change, that f32 rounding may put on
//! the other side); values are compared everywhere (they are continuous at the kinks).
//!
//! One GPU device per test binary (shared by the tests). Without an adapter the tests
//! skip loudly, unless `ROTORSWEEP_REQUIRE_GPU=1`, which makes that a failure.

use rand::{Rng, SeedableRng};
use rotorsweep::cpu::annulus::{closed_form, closed_form_inflow};
use rotorsweep::cpu::element::{evaluate, prandtl, prandtl_slope, Angle, Evaluation, Station};
use rotorsweep::cpu::forward::inflow::{annulus_momentum, drees, drees_kx, glauert_inflow, KAPPA_F};
use rotorsweep::cpu::inflow::{ideal_induced_inflow, induced_ratio, momentum_loading, vrs_curve};
use rotorsweep::cpu::polar::{lift_slope_at, polar, STALL_BLEND};
use rotorsweep::gpu::context::{enumerate_adapters, pick};
use rotorsweep::gpu::shader::{compose, Kernel, PolarSource};
use rotorsweep::gpu::AdapterPolicy;
use rotorsweep::model::design::{Design, PolarCoeffs};
use std::borrow::Cow;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// Relative tolerance of the element and the annulus momentum with Prandtl's factor F
/// (compared where F >= 0.1): the driver's `acos` in F (lavapipe: 1.25e-4 absolute,
/// `driver_builtins`) over F, times 2/pi, with a margin.
const ELEMENT_LOSS_TOL: f64 = 2e-3;
/// The entry points.
const TWINS_WGSL: &str = include_str!("gpu_twins.wgsl");
/// Samples per twin (one workgroup each: below the 65535 workgroups of one dimension).
const SAMPLES: usize = 4096;

/// The shared device and the composed module.
struct Twins {
    device: wgpu::Device,
    queue: wgpu::Queue,
    module: wgpu::ShaderModule,
}

/// The binary's one device, or `None` (after a loud notice) without an adapter.
fn twins() -> Option<&'static Twins> {
    static TWINS: OnceLock<Option<Twins>> = OnceLock::new();
    TWINS
        .get_or_init(|| {
            let mut adapters = enumerate_adapters();
            let Some(i) = pick(&adapters, AdapterPolicy::Gpu) else {
                if std::env::var("ROTORSWEEP_REQUIRE_GPU").as_deref() == Ok("1") {
                    panic!("ROTORSWEEP_REQUIRE_GPU=1 but no wgpu adapter was found");
                }
                eprintln!("\n*** GPU twin tests SKIPPED: no wgpu adapter ***\n");
                return None;
            };
            let adapter = adapters.swap_remove(i);
            eprintln!("GPU twins on {}", adapter.get_info().name);
            let (device, queue) =
                pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
                    label: Some("gpu twins"),
                    ..Default::default()
                }))
                .expect("GPU device");
            let inflow = Kernel::Forward.source()[0];
            assert_eq!(inflow.0, "forward/inflow.wgsl");
            let source = compose(&[inflow, ("tests/gpu_twins.wgsl", TWINS_WGSL)], PolarSource::Parametric);
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("gpu twins"),
                source: wgpu::ShaderSource::Wgsl(Cow::Owned(source)),
            });
            Some(Twins { device, queue, module })
        })
        .as_ref()
}

impl Twins {
    /// Runs `entry` on `n` samples of `input` and returns its `out_stride` vec4 per sample.
    fn run(&self, entry: &str, input: &[[f32; 4]], n: usize, out_stride: usize) -> Vec<[f32; 4]> {
        use wgpu::util::DeviceExt;
        let d = &self.device;
        let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: None,
            module: &self.module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        });
        let input = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("twin_in"),
            contents: bytemuck::cast_slice(input),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let size = (n * out_stride * 16) as u64;
        let output = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("twin_out"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("twin staging"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(entry),
            layout: &pipeline.get_bind_group_layout(1),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
            ],
        });
        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(entry) });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(1, &group, &[]);
            pass.dispatch_workgroups(n as u32, 1, 1);
        }
        enc.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
        self.queue.submit([enc.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        staging.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        d.poll(wgpu::PollType::wait_indefinitely()).expect("GPU poll");
        rx.recv().expect("map callback").expect("GPU readback");
        let out = bytemuck::cast_slice(&staging.get_mapped_range(..).expect("mapped range")).to_vec();
        staging.unmap();
        out
    }
}

/// The worst error of one output over the samples, against its tolerance.
struct Stat {
    name: &'static str,
    tol: f64,
    worst: f64,
    at: String,
    count: usize,
}

impl Stat {
    fn new(name: &'static str, tol: f64) -> Stat {
        Stat { name, tol, worst: 0.0, at: String::new(), count: 0 }
    }

    /// Adds `|gpu - cpu| / max(|cpu|, floor)`; `at` describes the sample.
    fn add(&mut self, gpu: f32, cpu: f64, floor: f64, at: impl FnOnce() -> String) {
        self.add_cond(gpu, cpu, 0.0, floor, at);
    }

    /// Adds `|gpu - cpu|` less `allowance` (what the rounding of an input to f32 explains:
    /// the Rust slope along it times its rounding), over `max(|cpu|, floor)`.
    fn add_cond(&mut self, gpu: f32, cpu: f64, allowance: f64, floor: f64, at: impl FnOnce() -> String) {
        let err = ((f64::from(gpu) - cpu).abs() - allowance).max(0.0) / cpu.abs().max(floor);
        self.count += 1;
        // A NaN error is the worst.
        if err.is_nan() || err > self.worst {
            self.worst = err;
            self.at = format!("{} (gpu {gpu:e}, cpu {cpu:e})", at());
        }
    }

    /// Adds a distance that may be infinite on the CPU (`FAR`, 3e38, on the GPU).
    fn add_far(&mut self, gpu: f32, cpu: f64, floor: f64, at: impl FnOnce() -> String) {
        if cpu.is_infinite() {
            self.flag(u8::from(gpu < 1e38).into(), false, at);
        } else {
            self.add(gpu, cpu, floor, at);
        }
    }

    /// Adds a flag: error 0 where the two agree, else 1.
    fn flag(&mut self, gpu: f32, cpu: bool, at: impl FnOnce() -> String) {
        self.add(gpu, f64::from(u8::from(cpu)), 1.0, at);
    }
}

/// Prints every stat of `twin` and fails on the ones over tolerance.
fn report(twin: &str, stats: &[Stat]) {
    let mut failed = Vec::new();
    for s in stats {
        eprintln!(
            "{twin:>15} {:<22} worst {:9.2e} tol {:7.1e} over {:5} samples at {}",
            s.name, s.worst, s.tol, s.count, s.at
        );
        if s.worst.is_nan() || s.worst > s.tol {
            failed.push(format!("{}: {:e} > {:e} at {}", s.name, s.worst, s.tol, s.at));
        }
    }
    assert!(failed.is_empty(), "{twin}: WGSL and Rust differ:\n{}", failed.join("\n"));
}

/// An f32 value as the f64 the Rust twin gets.
fn f(x: f64) -> f64 {
    x as f32 as f64
}

/// `x` log-uniform in `lo..hi`.
fn log_uniform(r: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    (r.random_range(lo.ln()..hi.ln())).exp()
}

/// A random parametric design (every field f32-representable); only what the element and
/// the polar read matters.
fn random_design(r: &mut impl Rng) -> Design<'static> {
    let small_angle = r.random_bool(0.15);
    let climb = match r.random_range(0..5) {
        0 | 1 => 0.0,
        2 => r.random_range(0.0..0.05),
        _ => r.random_range(-0.08..0.0),
    };
    Design {
        blade: None,
        radius_m: f(r.random_range(3.0..9.0)),
        blades: f64::from(r.random_range(2..=5u32)),
        root_cutout: f(r.random_range(0.05..0.25)),
        twist: f(r.random_range(-0.3..0.0)),
        ideal_twist: false,
        taper: f(r.random_range(0.5..1.0)),
        solidity: f(r.random_range(0.04..0.14)),
        tip_speed_mps: f(r.random_range(150.0..240.0)),
        density_kgm3: f(r.random_range(0.9..1.3)),
        sound_speed_mps: f(r.random_range(320.0..345.0)),
        // Sea-level air; the parametric polar does not read the Reynolds number.
        viscosity_pa_s: f(1.7894e-5),
        lambda_c: f(climb),
        ct_target: Some(0.007),
        collective: None,
        polar: PolarCoeffs {
            lift_slope: f(r.random_range(5.0..6.8)),
            alpha0: f(r.random_range(-0.05..0.01)),
            cd0: f(r.random_range(0.006..0.015)),
            cd1: f(r.random_range(-0.02..0.02)),
            cd2: f(r.random_range(0.0..1.5)),
            cl_max: f(r.random_range(1.0..1.7)),
            cl_min: f(r.random_range(-1.5..-0.8)),
            mach_crit: f(r.random_range(0.65..0.85)),
            compressibility: r.random_bool(0.5),
            small_angle,
        },
        tip_loss: true,
        hub_loss: true,
        swirl: r.random_bool(0.5),
        small_angle,
        radial_stations: 20,
        table: None,
    }
}

/// A station of design `d` at a random radius (f32-representable), with its tip and hub
/// loss factors where `losses`, else none.
fn random_station(r: &mut impl Rng, d: &Design, losses: bool) -> Station {
    let rr = f(r.random_range(0.1..0.99));
    let half_n = 0.5 * d.blades;
    Station {
        r: rr,
        dr: f(0.04),
        sigma: f(d.sigma_at(rr)),
        tip_k: if losses { f(half_n * (1.0 - rr) / rr) } else { 0.0 },
        hub_k: if losses { f(half_n * (rr - d.root_cutout) / d.root_cutout) } else { 0.0 },
        ..Station::default()
    }
}

/// Sample `i` of an annulus twin: a random design, a station of it (every other one
/// without losses: F = 1 exactly, no `acos`), whether it has losses, and a pitch.
fn annulus_sample(r: &mut impl Rng, i: usize) -> (Design<'static>, Station, f64, bool) {
    let d = random_design(r);
    let losses = i % 2 == 1;
    let st = random_station(r, &d, losses);
    let theta = f(r.random_range(-0.2..0.55));
    (d, st, theta, losses)
}

/// The eight vec4 of an annulus sample that `twin_design` and `twin_station` decode, with
/// the pitch and one more value (`extra`) beside the hub-loss factor.
fn annulus_words(d: &Design, st: &Station, theta: f64, extra: f64) -> Vec<[f32; 4]> {
    let mut words = design_words(d).to_vec();
    words.push(v4(st.r, st.dr, st.sigma, st.tip_k));
    words.push(v4(st.hub_k, theta, extra, 0.0));
    words
}

/// The six vec4 of a design that `twin_design` in the WGSL decodes.
fn design_words(d: &Design) -> [[f32; 4]; 6] {
    let p = &d.polar;
    let bits = [
        d.ideal_twist,
        d.ct_target.is_some(),
        d.tip_loss,
        d.hub_loss,
        d.swirl,
        d.small_angle,
        p.compressibility,
    ];
    let flags = bits.iter().enumerate().map(|(i, &b)| u32::from(b) << i).sum::<u32>();
    let g = |x: f64| x as f32;
    [
        [g(d.radius_m), g(d.blades), g(d.root_cutout), g(d.twist)],
        [g(d.taper), g(d.solidity), g(d.tip_speed_mps), g(d.density_kgm3)],
        [g(d.sound_speed_mps), g(d.lambda_c), g(d.ct_target.unwrap_or(0.0)), g(d.collective.unwrap_or(0.0))],
        [g(p.lift_slope), g(p.alpha0), g(p.cd0), g(p.cd1)],
        [g(p.cd2), g(p.cl_max), g(p.cl_min), g(p.mach_crit)],
        [flags as f32, d.radial_stations as f32, g(d.viscosity_pa_s), 0.0],
    ]
}

/// `v` as f32 (inputs are sampled in f64 and rounded once).
fn v4(a: f64, b: f64, c: f64, d: f64) -> [f32; 4] {
    [a as f32, b as f32, c as f32, d as f32]
}

/// The largest rounding of an angle of attack on its way into the WGSL polar (its own,
/// and its wrap to (-pi, pi] with f32 2 pi): 2^-23 max(|alpha|, 1).
fn max_alpha_rounding(alpha: f64) -> f64 {
    alpha.abs().max(1.0) / f64::from(1u32 << 23)
}

/// Whether a slope of the element or the polar may differ by a branch at a point the
/// Rust function puts `smooth` from its nearest kink.
fn near_kink(smooth: f64) -> bool {
    smooth < 1e-4
}

#[test]
fn driver_builtins() {
    let Some(gpu) = twins() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
    let r = &mut rng;
    let input: Vec<[f32; 4]> = (0..SAMPLES)
        .map(|_| v4(r.random_range(0.0..1.0), r.random_range(-17.0..0.0), r.random_range(-PI..PI), 0.0))
        .collect();
    let out = gpu.run("twin_builtins", &input, SAMPLES, 1);
    // Absolute errors, reported (and bounded loosely: these are the driver's, not a twin's).
    let mut stats = [
        Stat::new("acos (abs)", 1e-3),
        Stat::new("exp (rel)", 1e-5),
        Stat::new("sin (abs)", 1e-5),
        Stat::new("cos (abs)", 1e-5),
    ];
    for (x, o) in input.iter().zip(&out) {
        let x = x.map(f64::from);
        let at = || format!("x {:?}", x);
        stats[0].add(o[0], x[0].acos(), 1.0, at);
        stats[1].add(o[1], x[1].exp(), 0.0, at);
        stats[2].add(o[2], x[2].sin(), 1.0, at);
        stats[3].add(o[3], x[2].cos(), 1.0, at);
    }
    report("builtins", &stats);
}

#[test]
fn prandtl_factor_twin() {
    let Some(gpu) = twins() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let r = &mut rng;
    let input: Vec<[f32; 4]> = (0..SAMPLES)
        .map(|i| {
            let k = f(if i % 16 == 0 { 0.0 } else { log_uniform(r, 1e-4, 60.0) });
            let s = f(if i % 16 == 1 { 0.0 } else { log_uniform(r, 1e-6, 1.0) });
            let e = if k > 0.0 && s > 0.0 { (-k / s).exp() } else { 0.0 };
            v4(k, s, r.random_range(-1.0..1.0), e)
        })
        .collect();
    let out = gpu.run("twin_prandtl", &input, SAMPLES, 1);
    let mut stats = [
        Stat::new("F", 4e-6),
        Stat::new("prandtl()", 4e-6),
        Stat::new("dF/dphi", 1e-5),
        Stat::new("driver acos (abs)", 1e-3),
    ];
    for (x, o) in input.iter().zip(&out) {
        let [k, s, ds, e] = x.map(f64::from);
        let at = || format!("k {k:e}, |sin phi| {s:e}, d|sin| {ds:e}");
        let (fc, dfc) = prandtl_slope(k, s, ds);
        // Where the WGSL computes acos, the reference is the Rust formula with the driver's
        // acos (at the host's e): what is compared is the function, not the driver.
        let early = o[0] == 1.0 && o[1] == 0.0;
        let reference = if early { fc } else { (2.0 / PI) * f64::from(o[3]) };
        // F's f32 condition number: 1 / sqrt(1 - e^2) (see the module doc).
        let cond = 1.0 / (1.0 - e * e).sqrt().max(1e-12);
        stats[0].add(o[0], reference, cond, at);
        stats[1].add(o[2], reference, cond, at);
        stats[2].add(o[1], dfc, (dfc.abs() * cond * cond).max(0.1 * ds.abs() / s.max(1e-30)), at);
        stats[3].add(o[3], e.acos(), 1.0, at);
    }
    report("prandtl", &stats);
}

#[test]
fn polar_twin() {
    let Some(gpu) = twins() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let r = &mut rng;
    let mut designs = Vec::new();
    let mut input = Vec::new();
    for _ in 0..SAMPLES {
        let d = random_design(r);
        let p = &d.polar;
        let hi = p.alpha0 + p.cl_max / p.lift_slope;
        let alpha = match r.random_range(0..10) {
            // Everywhere, wrapped angles and reverse flow included.
            0..=4 => r.random_range(-3.0 * PI..3.0 * PI),
            // Attached flow.
            5..=7 => r.random_range(-0.35..0.35),
            // Through the blend past the upper stall angle.
            _ => hi + r.random_range(-0.5..1.5) * STALL_BLEND,
        };
        let mach = r.random_range(0.0..1.2);
        input.extend(design_words(&d));
        input.push(v4(alpha, mach, 0.0, 0.0));
        designs.push(d);
    }
    let out = gpu.run("twin_polar_loads", &input, SAMPLES, 3);
    let mut stats = [
        Stat::new("cl", 2e-6),
        Stat::new("cd", 2e-6),
        Stat::new("dcl/dalpha", 2e-6),
        Stat::new("dcd/dalpha", 2e-6),
        Stat::new("dcl/dM", 2e-6),
        Stat::new("dcd/dM", 2e-6),
        Stat::new("smooth_alpha", 2e-6),
        Stat::new("smooth_mach", 2e-6),
        Stat::new("stalled", 0.0),
    ];
    for (i, d) in designs.iter().enumerate() {
        let (alpha, mach) = (f64::from(input[7 * i + 6][0]), f64::from(input[7 * i + 6][1]));
        let o = &out[3 * i..3 * i + 3];
        let c = polar(&d.polar, alpha, mach);
        // The Rust slopes along alpha by central differences, times the f32 rounding of
        // the angle (and of its wrap to (-pi, pi], by f32 2 pi): 2^-23 max(|alpha|, 1).
        let h = 1e-6;
        let (up, down) = (polar(&d.polar, alpha + h, mach), polar(&d.polar, alpha - h, mach));
        let da = max_alpha_rounding(alpha) / (2.0 * h);
        let allow = |u: f64, w: f64| (u - w).abs() * da;
        let at = || format!("alpha {alpha:e}, M {mach:e}, {:?}", d.polar);
        stats[0].add_cond(o[0][0], c.cl, allow(up.cl, down.cl), 1e-3, at);
        stats[1].add_cond(o[0][1], c.cd, allow(up.cd, down.cd), 1e-3, at);
        // Distances, compared absolutely (rad and Mach number).
        if c.smooth_alpha.is_infinite() {
            stats[6].add_far(o[1][2], c.smooth_alpha, 1.0, at);
        } else {
            stats[6].add_cond(o[1][2], c.smooth_alpha, 2.0 * max_alpha_rounding(alpha), 1.0, at);
        }
        stats[7].add_far(o[1][3], c.smooth_mach, 1.0, at);
        if !near_kink(c.smooth_alpha) && !near_kink(c.smooth_mach) {
            stats[2].add_cond(o[0][2], c.dcl, allow(up.dcl, down.dcl), 1.0, at);
            stats[3].add_cond(o[0][3], c.dcd, allow(up.dcd, down.dcd), 1.0, at);
            stats[4].add_cond(o[1][0], c.dcl_dmach, allow(up.dcl_dmach, down.dcl_dmach), 1.0, at);
            stats[5].add_cond(o[1][1], c.dcd_dmach, allow(up.dcd_dmach, down.dcd_dmach), 1.0, at);
            stats[8].flag(o[2][0], c.stalled, at);
        }
    }
    report("polar", &stats);
}

#[test]
fn element_twin() {
    let Some(gpu) = twins() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let r = &mut rng;
    let mut cases = Vec::new();
    let mut input = Vec::new();
    for i in 0..SAMPLES {
        let (d, st, theta, losses) = annulus_sample(r, i);
        let phi = f(match r.random_range(0..10) {
            _ if d.small_angle => r.random_range(-0.3..0.5),
            0..=3 => r.random_range(-0.3..0.5),
            4 | 5 => r.random_range(-1e-3..1e-3),
            6 => 0.0,
            // Deep stall and reverse flow, up to +-69 deg (beyond, with swirl, `1 - a'`
            // cancels in f32 as k' grows like 1 / cos phi: see the module doc).
            _ => r.random_range(-1.2..1.2),
        });
        input.extend(annulus_words(&d, &st, theta, phi));
        cases.push((d, st, theta, phi, losses));
    }
    let out = gpu.run("twin_element", &input, SAMPLES, 4);
    let names = [
        "residual",
        "lambda",
        "u2",
        "loss",
        "cl",
        "cd",
        "cn",
        "cq",
        "dR/dphi",
        "dR/dtheta",
        "dB/dphi",
        "dB/dtheta",
        "flags",
        "dF/dphi",
        "dcl/dphi",
        "dcq/dphi",
    ];
    let tol = |j: usize, losses: bool| match (j, losses) {
        (12, _) => 0.0,
        (_, true) => ELEMENT_LOSS_TOL,
        (0..=7, false) => 4e-5,
        (_, false) => 1e-4,
    };
    let mut stats: Vec<Stat> = [false, true]
        .iter()
        .flat_map(|&l| names.iter().enumerate().map(move |(j, n)| Stat::new(n, tol(j, l))))
        .collect();
    for (i, (d, st, theta, phi, losses)) in cases.iter().enumerate() {
        let mut ev = Evaluation::default();
        evaluate::<true>(d, st, *theta, Angle::new(d, *phi), &mut ev);
        let (e, s) = (&ev.el, &ev.slopes);
        // Scales: the blade loading per unit normal coefficient, sigma u^2 / (8 r), and the
        // force coefficients' |cl| + |cd| (cn and cq are sums of their products).
        let unit = st.sigma * e.u2 / (8.0 * st.r);
        let coeff = e.cl.abs() + e.cd.abs();
        // The residual's two terms, B and F L.
        let blade = unit * e.cn;
        let terms = blade.abs() + (blade - ev.residual).abs();
        let cpu = [
            (ev.residual, terms.max(1e-2 * unit)),
            (e.lambda, 1e-3),
            (e.u2, 1e-3),
            (e.loss, 1e-3),
            (e.cl, 1e-3),
            (e.cd, 1e-3),
            (e.cn, coeff),
            (e.cq, coeff),
            (s.residual_phi, unit),
            (s.residual_theta, unit),
            (s.blade_phi, unit),
            (s.blade_theta, unit),
            (f64::from(u8::from(e.stalled) + 2 * u8::from(e.vortex_ring)), 1.0),
            // As in the Prandtl twin: against 0.1 |d ln |sin phi| / d phi|.
            (s.el.loss, (0.1 / phi.tan().abs()).max(1e-3)),
            (s.el.cl, 1.0),
            (s.el.cq, 1.0),
        ];
        let gpu: Vec<f32> = out[4 * i..4 * i + 4].iter().flatten().copied().collect();
        let at = || format!("theta {theta:e}, phi {phi:e}, {st:?}, {d:?}");
        let smooth = !near_kink(s.kinks.smooth());
        if *losses && e.loss < 0.1 {
            continue;
        }
        let group = &mut stats[names.len() * usize::from(*losses)..][..names.len()];
        for (j, ((c, floor), g)) in cpu.iter().zip(&gpu).enumerate() {
            if j < 8 || smooth {
                group[j].add(*g, *c, *floor, at);
            }
        }
    }
    let (off, on) = stats.split_at(names.len());
    report("element", off);
    report("element+losses", on);
}

/// The closed-form estimate (the start of the annulus solves, and the point from which
/// the bracket search chooses among several roots) on random designs and stations, with
/// and without losses, at pitches of both signs. Samples whose radicand lies within 1e-3
/// of its own terms' scale of 0 are left out: there the estimate jumps to `lambda_c`, and
/// f32 rounding may put a sample on the other side. Errors are relative to the angle, or
/// to the scale of the root's terms (over `r`) where they cancel.
#[test]
fn closed_form_twin() {
    let Some(gpu) = twins() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let r = &mut rng;
    let mut cases = Vec::new();
    let mut input = Vec::new();
    for i in 0..SAMPLES {
        let (d, st, theta, losses) = annulus_sample(r, i);
        input.extend(annulus_words(&d, &st, theta, closed_form(&d, &st, theta)));
        cases.push((d, st, theta, losses));
    }
    let out = gpu.run("twin_closed_form", &input, SAMPLES, 1);
    let mut stats = [Stat::new("phi", 1e-6), Stat::new("phi+losses", ELEMENT_LOSS_TOL)];
    let (mut near_switch, mut no_root) = (0, 0);
    for (i, (d, st, theta, losses)) in cases.iter().enumerate() {
        let lambda = closed_form(d, st, *theta);
        let phi = Angle::of_inflow(d, lambda, st.r).phi;
        // The driver's own atan2 error at the host's inflow ratio (sent as f32, so its
        // rounding is in it too; lavapipe's atan2 is far above f32 rounding): the
        // driver's, not the twin's.
        let driver = if d.small_angle { 0.0 } else { (f64::from(out[i][1]) - phi).abs() };
        // The radicand of each iteration (the loss factor of the second from the first's
        // inflow angle), against the scale of its terms.
        let a = lift_slope_at(&d.polar, d.tip_mach() * st.r);
        let pitch = theta - d.polar.alpha0;
        let radicand = |loss: f64| {
            let b = st.sigma * a / (16.0 * loss) - 0.5 * d.lambda_c;
            let c = st.sigma * a * pitch * st.r / (8.0 * loss);
            (b * b + c, b * b + c.abs())
        };
        let (rad, scale) = radicand(1.0);
        let first = closed_form_inflow(d, st, a, pitch, 1.0);
        let sin = Angle::of_inflow(d, first, st.r).sin.abs();
        let loss = (prandtl(st.tip_k, sin) * prandtl(st.hub_k, sin)).max(0.05);
        let (rad2, scale2) = radicand(loss);
        if rad.abs() < 1e-3 * scale || rad2.abs() < 1e-3 * scale2 {
            near_switch += 1;
            continue;
        }
        no_root += usize::from(rad <= 0.0 || rad2 <= 0.0);
        // Where F is small the driver's acos error dominates (as in the element twin).
        if *losses && loss < 0.1 {
            continue;
        }
        // The scale of the root's terms as an angle: `sqrt(rad)` and `b`, which cancel
        // where the root is small, and the rounding of the radicand's own terms through the
        // square root, `scale / (2 sqrt(rad))`, where they cancel inside it.
        let b = (st.sigma * a / 16.0 - 0.5 * d.lambda_c).abs();
        let terms = if rad > 0.0 { (rad.sqrt() + b + 0.5 * scale / rad.sqrt()) / st.r } else { 0.0 };
        let at = || format!("theta {theta:e}, {st:?}, {d:?}");
        stats[usize::from(*losses)].add_cond(out[i][0], phi, driver, terms.max(1e-3), at);
    }
    eprintln!(
        "closed form: {no_root} samples without a root (lambda_c), {near_switch} near the switch left out"
    );
    report("closed form", &stats);
}

#[test]
fn axial_momentum_twin() {
    let Some(gpu) = twins() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let r = &mut rng;
    let input: Vec<[f32; 4]> = (0..SAMPLES)
        .flat_map(|i| {
            let x_ratio = match i % 3 {
                0 => r.random_range(-5.0..5.0),
                1 => log_uniform(r, 1.0, 1e4),
                _ => -log_uniform(r, 1.0, 1e4),
            };
            [
                v4(r.random_range(-2.0..0.0), x_ratio, log_uniform(r, 1e-5, 0.03), r.random_range(-0.2..0.1)),
                v4(r.random_range(-0.1..0.1), r.random_range(-0.2..0.2), 0.0, 0.0),
            ]
        })
        .collect();
    let out = gpu.run("twin_axial", &input, SAMPLES, 2);
    let mut stats = [
        Stat::new("vrs M", 2e-6),
        Stat::new("vrs dM/dx", 4e-6),
        Stat::new("induced_ratio", 2e-6),
        Stat::new("ideal inflow", 2e-6),
        Stat::new("loading", 3e-5),
        Stat::new("slope", 3e-5),
        Stat::new("vortex_ring", 0.0),
    ];
    for i in 0..SAMPLES {
        let [x, x_ratio, ct, lc_ideal] = input[2 * i].map(f64::from);
        let [li, lc, _, _] = input[2 * i + 1].map(f64::from);
        let (o, p) = (out[2 * i], out[2 * i + 1]);
        let at = || format!("x {x:e}, x_ratio {x_ratio:e}, ct {ct:e}, lc {lc_ideal:e}, li {li:e}, lc {lc:e}");
        let (m, dm) = vrs_curve(x);
        stats[0].add(o[0], m, 1.0, at);
        stats[1].add(o[1], dm, 1.0, at);
        stats[2].add(o[2], induced_ratio(x_ratio), 0.0, at);
        stats[3].add(o[3], ideal_induced_inflow(ct, lc_ideal), 1e-6, at);
        let c = momentum_loading(li, lc);
        let scale = li.abs().max(lc.abs());
        stats[4].add(p[0], c.loading, 1e-6 * scale * scale, at);
        stats[5].add(p[1], c.slope, 1e-6 * scale, at);
        // The flag changes at lambda_i = 0 and at lambda_c = -2 lambda_i (the branches' values meet).
        if (lc / li).abs() > 1e-4 && (lc + 2.0 * li).abs() > 1e-6 {
            stats[6].flag(p[2], c.vortex_ring, at);
        }
    }
    report("axial momentum", &stats);
}

#[test]
fn forward_inflow_twin() {
    let Some(gpu) = twins() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let r = &mut rng;
    let input: Vec<[f32; 4]> = (0..SAMPLES)
        .flat_map(|i| {
            let ct = if i % 10 == 0 { 0.0 } else { log_uniform(r, 1e-5, 0.03) * [1.0, -1.0][i % 2] };
            let mu = if i % 5 == 0 { 0.0 } else { r.random_range(0.0..0.5) };
            let alpha_tpp: f64 = r.random_range(-0.26..0.26);
            let lc = if r.random_bool(0.7) { 0.0 } else { r.random_range(-0.05..0.05) };
            let kappa = if r.random_bool(0.5) { KAPPA_F } else { 1.0 };
            let rr = r.random_range(0.1..1.0);
            // Every other sample without losses (F = 1, no acos).
            let losses = i % 4 >= 2;
            let tip_k = if losses { 1.5 * (1.0 - rr) / rr } else { 0.0 };
            let hub_k = if losses && r.random_bool(0.3) { 1.5 * (rr - 0.1) / 0.1 } else { 0.0 };
            let small = if r.random_bool(0.2) { 1.0 } else { 0.0 };
            [
                v4(ct, mu, mu * alpha_tpp.tan() + lc, kappa),
                v4(rr, tip_k, hub_k, r.random_range(-0.05..0.1)),
                v4(small, r.random_range(-0.05..0.15), 0.0, 0.0),
            ]
        })
        .collect();
    let out = gpu.run("twin_forward_inflow", &input, SAMPLES, 2);
    let mut stats = [
        Stat::new("glauert_inflow", 2e-6),
        Stat::new("drees kx", 2e-6),
        Stat::new("drees dkx", 1e-5),
        Stat::new("drees ky", 0.0),
        Stat::new("momentum", 4e-6),
        Stat::new("d/d lambda_i", 1e-5),
        Stat::new("d/d lambda_0", 1e-5),
        Stat::new("momentum+losses", ELEMENT_LOSS_TOL),
        Stat::new("d/d li +losses", ELEMENT_LOSS_TOL),
        Stat::new("d/d l0 +losses", ELEMENT_LOSS_TOL),
    ];
    for i in 0..SAMPLES {
        let [ct, mu, l0, kappa] = input[3 * i].map(f64::from);
        let [rr, tip_k, hub_k, li] = input[3 * i + 1].map(f64::from);
        let [small, lb, _, _] = input[3 * i + 2].map(f64::from);
        let (o, p) = (out[2 * i], out[2 * i + 1]);
        let at =
            || format!("ct {ct:e}, mu {mu:e}, l0 {l0:e}, kappa {kappa}, r {rr:e}, li {li:e}, lbar {lb:e}");
        stats[0].add(o[0], glauert_inflow(ct, mu, l0, kappa), (0.5 * kappa * ct.abs()).sqrt().max(1e-30), at);
        let (kx, dkx) = drees_kx(mu, lb);
        stats[1].add(o[1], kx, 1e-3, at);
        stats[2].add(o[2], dkx, 1e-2, at);
        stats[3].add(o[3], drees(mu, lb).1, 1.0, at);
        let m = annulus_momentum(rr, tip_k, hub_k, mu, l0, li, small != 0.0);
        let lambda = l0 + li;
        let abs_sin = if small != 0.0 { (lambda / rr).abs() } else { lambda.abs() / rr.hypot(lambda) };
        let loss = prandtl(tip_k, abs_sin) * prandtl(hub_k, abs_sin);
        if tip_k + hub_k > 0.0 && loss < 0.1 {
            continue;
        }
        // Scale: 4 r q (the momentum per unit lambda_i, F = 1).
        let unit = 4.0 * rr * mu.hypot(lambda);
        let k = if tip_k + hub_k > 0.0 { 7 } else { 4 };
        stats[k].add(p[0], m.value, 1e-3 * unit, at);
        stats[k + 1].add(p[1], m.d_li, unit, at);
        stats[k + 2].add(p[2], m.d_lambda_0, unit, at);
    }
    report("forward inflow", &stats);
}
