//! Forward flight on the CPU path against closed forms (docs/physics.md, "Forward flight").

mod common;
use common::{evaluate, rel, sweep};
use rotorsweep::cpu::forward::inflow::glauert_inflow;
use rotorsweep::model::schema::{DesignResult, ForwardOutputs};
use rotorsweep::model::status;
use rotorsweep::sweep::parse::{load, parse_str};
use std::path::Path;

/// The forward outputs of a result.
fn fwd(r: &DesignResult) -> ForwardOutputs {
    r.forward.expect("a forward-flight result")
}

/// UH-60-like rotor (R 8.18 m, 4 blades, cut-out 0.15, twist -18 deg, sigma 0.0826).
const UH60: &str = r#"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
twist_deg = -18.0
solidity = 0.0826
tip_speed_mps = 221.0
"#;

#[test]
fn at_mu_zero_forward_flight_is_the_hover_bemt() {
    for (operating, swept) in [
        ("thrust_coefficient = [0.004, 0.006, 0.008]", false),
        ("collective_deg = [4.0, 8.0, 12.0]", true),
        ("thrust_coefficient = 0.006\nclimb_speed_mps = 5.0", false),
    ] {
        let hover = sweep(&format!("{UH60}[operating]\n{operating}\n"));
        let forward = sweep(&format!(
            "mode = \"forward\"\n{UH60}[operating]\n{operating}\nadvance_ratio = 0.0\ndisk_angle_deg = 0.0\n"
        ));
        let (h, f) = (evaluate(&hover), evaluate(&forward));
        for (h, f) in h.iter().zip(&f) {
            assert_eq!(f.status & status::FAILED, 0, "{operating}: {f:?}");
            assert!(rel(f.ct, h.ct) < 1e-4, "{operating}: CT {} vs hover {}", f.ct, h.ct);
            assert!(rel(f.cp, h.cp) < 1e-4, "{operating}: CP {} vs hover {}", f.cp, h.cp);
            assert!(rel(f.cp_induced, h.cp_induced) < 1e-4, "{operating}: induced power");
            if !swept {
                assert!((f.collective_deg - h.collective_deg).abs() < 1e-4, "{operating}: collective");
            }
            let g = fwd(f);
            assert!(g.theta_1c_deg.abs() < 1e-8 && g.theta_1s_deg.abs() < 1e-8 && g.beta1c_deg.abs() < 1e-8);
        }
    }
}

#[test]
fn glauert_inflow_solves_the_exact_alpha_zero_quartic() {
    for &ct in &[0.002f64, 0.0065, 0.012] {
        for &mu in &[0.0f64, 0.05, 0.1, 0.2, 0.35, 0.5] {
            // lambda_i^4 + mu^2 lambda_i^2 = CT^2 / 4.
            let exact = ((-mu * mu + (mu.powi(4) + ct * ct).sqrt()) / 2.0).sqrt();
            let li = glauert_inflow(ct, mu, 0.0, 1.0);
            assert!(rel(li, exact) < 1e-10, "CT {ct} mu {mu}: {li} vs {exact}");
        }
    }
    // The evaluated rotor (uniform inflow, disk angle 0): lambda^2 (lambda^2 + mu^2) = (kappa_f CT / 2)^2.
    let s = sweep(&format!(
        "mode = \"forward\"\n{UH60}[operating]\nthrust_coefficient = 0.006\nadvance_ratio = [0.05, 0.15, 0.3]\ndisk_angle_deg = 0.0\ninflow = \"uniform\"\n"
    ));
    for r in evaluate(&s) {
        let l = fwd(&r).inflow_ratio;
        let mu2 = [0.05f64, 0.15, 0.3]
            .iter()
            .map(|m| m * m)
            .find(|m2| rel(l * l * (l * l + m2), (1.15 * r.ct / 2.0).powi(2)) < 1e-10);
        assert!(mu2.is_some(), "lambda {l} does not solve Glauert's equation at CT {}", r.ct);
    }
}

/// Textbook rotor: rectangular, linear twist, no cut-out, no tip loss, linear lift, no drag.
fn textbook(mu: f64, inflow: &str, small_angle: bool, cd0: f64, extra: &str) -> String {
    format!(
        r#"mode = "forward"
[rotor]
radius_m = 8.0
blades = 4
solidity = 0.08
tip_speed_mps = 200.0
twist_deg = -8.0
lock_number = 8.0
[airfoil]
cd0 = {cd0}
cd1 = 0.0
cd2 = 0.0
compressibility = false
cl_max = 5.0
cl_min = -5.0
[operating]
thrust_coefficient = 0.006
advance_ratio = {mu}
tip_loss = "none"
inflow = "{inflow}"
{extra}
[numerics]
small_angle = {small_angle}
radial_stations = 400
azimuth_stations = 72
"#
    )
}

#[test]
fn trimmed_flapping_and_cyclic_match_the_first_harmonic_closed_form() {
    let (sigma, a, gamma, tw) = (0.08f64, 5.73f64, 8.0f64, (-8.0f64).to_radians());
    for mu in [0.05f64, 0.1, 0.15, 0.2] {
        let s = sweep(&textbook(mu, "uniform", true, 0.0, "disk_angle_deg = 0.0"));
        let r = evaluate(&s)[0];
        assert_eq!(r.status & status::FAILED, 0);
        let f = fwd(&r);
        let lambda = f.inflow_ratio;
        let theta_0 = r.collective_deg.to_radians() - 0.75 * tw;
        let t1s = f.theta_1s_deg.to_radians();
        let m2 = mu * mu;
        // Johnson, Helicopter Theory ch. 5 (tip-path plane, uniform inflow, hinge on the axis).
        let ct = 0.5
            * sigma
            * a
            * (theta_0 / 3.0 * (1.0 + 1.5 * m2) + tw / 4.0 * (1.0 + m2) + mu * t1s / 2.0 - lambda / 2.0);
        let t1s_cf = -mu * (8.0 / 3.0 * theta_0 + 2.0 * tw - 2.0 * lambda) / (1.0 + 1.5 * m2);
        let beta0 =
            gamma * (theta_0 / 8.0 * (1.0 + m2) + tw / 10.0 + m2 * tw / 12.0 + mu * t1s / 6.0 - lambda / 6.0);
        let t1c_cf = 4.0 / 3.0 * mu * beta0 / (1.0 + 0.5 * m2);
        assert!(rel(r.ct, ct) < 1e-4, "mu {mu}: CT {} vs {ct}", r.ct);
        assert!(rel(t1s, t1s_cf) < 1e-4, "mu {mu}: theta_1s {t1s} vs {t1s_cf}");
        assert!(
            rel(f.beta0_deg.to_radians(), beta0) < 1e-4,
            "mu {mu}: beta0 {} vs {beta0}",
            f.beta0_deg.to_radians()
        );
        assert!(
            rel(f.theta_1c_deg.to_radians(), t1c_cf) < 1e-4,
            "mu {mu}: theta_1c {} vs {t1c_cf}",
            f.theta_1c_deg.to_radians()
        );
        assert_eq!((f.beta1c_deg, f.beta1s_deg), (0.0, 0.0));
    }
}

#[test]
fn free_flapping_at_fixed_collective_matches_the_closed_form() {
    // Zero cyclic: flapping relative to the no-feathering plane (Johnson ch. 5, to O(mu^2)).
    let (gamma, tw) = (8.0f64, (-8.0f64).to_radians());
    for mu in [0.05f64, 0.1, 0.15] {
        let text = textbook(mu, "uniform", true, 0.0, "disk_angle_deg = 0.0")
            .replace("thrust_coefficient = 0.006", "collective_deg = 8.0");
        let r = evaluate(&sweep(&text))[0];
        assert_eq!(r.status & status::FAILED, 0);
        let f = fwd(&r);
        let lambda = f.inflow_ratio;
        let theta_0 = 8f64.to_radians() - 0.75 * tw;
        let m2 = mu * mu;
        let beta0 = gamma * (theta_0 / 8.0 * (1.0 + m2) + tw / 10.0 + m2 * tw / 12.0 - lambda / 6.0);
        let b1c = -mu * (8.0 / 3.0 * theta_0 + 2.0 * tw - 2.0 * lambda) / (1.0 - 0.5 * m2);
        let b1s = -(4.0 / 3.0) * mu * beta0 / (1.0 + 0.5 * m2);
        let (b0r, b1cr, b1sr) =
            (f.beta0_deg.to_radians(), f.beta1c_deg.to_radians(), f.beta1s_deg.to_radians());
        assert!(rel(b0r, beta0) < 1e-4, "mu {mu}: beta0 {b0r} vs {beta0}");
        assert!(rel(b1cr, b1c) < 1e-4, "mu {mu}: beta1c {b1cr} vs {b1c}");
        assert!(rel(b1sr, b1s) < 1e-4, "mu {mu}: beta1s {b1sr} vs {b1s}");
    }
}

#[test]
fn profile_power_is_sigma_cd0_over_8_times_1_plus_3_mu_squared() {
    // Constant cd0, no radial-flow drag: the blade-element profile power is
    // sigma cd0 / 8 (1 + K mu^2) with K = 3 (the energy method's 4.65 adds radial-flow drag).
    // Exact in the textbook small-angle mode (u = UT); the full-angle model has
    // u^2 = UT^2 + UP^2, a few per cent more.
    let (sigma, cd0) = (0.08f64, 0.01f64);
    let p = |mu: f64, small_angle: bool| {
        let text = textbook(mu, "glauert", small_angle, cd0, "disk_angle_deg = 0.0").replace("400", "200");
        let r = evaluate(&sweep(&text))[0];
        assert_eq!(r.status & status::FAILED, 0);
        r.cp_profile
    };
    let closed = |mu: f64| sigma * cd0 / 8.0 * (1.0 + 3.0 * mu * mu);
    let p0 = p(0.0, true);
    assert!(rel(p0, closed(0.0)) < 1e-4, "hover profile {p0} vs {}", closed(0.0));
    for mu in [0.1f64, 0.2, 0.3, 0.4] {
        let pm = p(mu, true);
        let k = (pm / p0 - 1.0) / (mu * mu);
        assert!(rel(pm, closed(mu)) < 1e-4, "mu {mu}: profile {pm} vs {}", closed(mu));
        assert!((k - 3.0).abs() < 2e-3, "mu {mu}: K = {k}");
        if mu <= 0.3 {
            let full = p(mu, false);
            assert!(
                full > pm && rel(full, closed(mu)) < 0.04,
                "mu {mu}: full-angle profile {full} vs {}",
                closed(mu)
            );
        }
    }
}

/// The UH-60-like rotor in level flight (7,000 kg, f = 2.2 m^2, propulsive trim).
fn level_flight(mu_list: &str, airfoil: &str, inflow: &str) -> String {
    format!(
        "mode = \"forward\"\n{UH60}[airfoil]\n{airfoil}\n[operating]\nweight_n = 68646.55\nflat_plate_area_m2 = 2.2\nadvance_ratio = {mu_list}\ninflow = \"{inflow}\"\n"
    )
}

#[test]
fn total_power_is_within_a_few_per_cent_of_the_energy_method() {
    // CP ~ kappa CT^2 / (2 sqrt(mu^2 + lambda^2)) + sigma cd0 / 8 (1 + 4.65 mu^2) + 1/2 (f/A) mu^3.
    let (sigma, cd0, kappa) = (0.0826f64, 0.011f64, 1.15f64);
    let f_over_a = 2.2 / (std::f64::consts::PI * 8.18f64.powi(2));
    let airfoil = "cd1 = 0.0\ncd2 = 0.0\ncompressibility = false";
    let mus = [0.1f64, 0.15, 0.2, 0.25, 0.3];
    let s = sweep(&level_flight("[0.1, 0.15, 0.2, 0.25, 0.3]", airfoil, "glauert"));
    for (mu, r) in mus.iter().zip(evaluate(&s)) {
        assert_eq!(r.status & status::FAILED, 0);
        let lambda = fwd(&r).inflow_ratio;
        let energy = kappa * r.ct * r.ct / (2.0 * (mu * mu + lambda * lambda).sqrt())
            + sigma * cd0 / 8.0 * (1.0 + 4.65 * mu * mu)
            + 0.5 * f_over_a * mu.powi(3);
        let d = rel(r.cp, energy);
        eprintln!("mu {mu}: CP {:.6e}, energy method {energy:.6e}, difference {:.2} %", r.cp, 100.0 * d);
        assert!(d < 0.05, "mu {mu}: CP {} vs energy method {energy}", r.cp);
        // With the model's own K = 3 (no radial-flow drag) in place of 4.65: within 1.5 %.
        let energy_k3 = energy - sigma * cd0 / 8.0 * 1.65 * mu * mu;
        assert!(rel(r.cp, energy_k3) < 0.015, "mu {mu}: CP {} vs energy method with K = 3 {energy_k3}", r.cp);
    }
}

#[test]
fn parasite_power_grows_as_mu_cubed() {
    let f_over_a = 2.2 / (std::f64::consts::PI * 8.18f64.powi(2));
    let mus = [0.1f64, 0.2, 0.3, 0.4];
    let s = sweep(&level_flight("[0.1, 0.2, 0.3, 0.4]", "", "bemt"));
    let rs = evaluate(&s);
    for (mu, r) in mus.iter().zip(&rs) {
        let f = fwd(r);
        let expect = 0.5 * f_over_a * mu.powi(3) / f.disk_angle_deg.to_radians().cos().powi(2);
        assert!(rel(f.cp_parasite, expect) < 1e-6, "mu {mu}: {} vs {expect}", f.cp_parasite);
    }
    // Doubling mu multiplies it by 8 (times the ratio of cos^2 of the disk angles).
    let cos2 = |r: &DesignResult| fwd(r).disk_angle_deg.to_radians().cos().powi(2);
    let ratio = fwd(&rs[3]).cp_parasite / fwd(&rs[1]).cp_parasite;
    assert!(rel(ratio, 8.0 * cos2(&rs[1]) / cos2(&rs[3])) < 1e-6, "{ratio}");
}

#[test]
fn airspeed_is_the_free_stream_whose_component_in_the_reference_plane_is_mu_omega_r() {
    let mus = [0.0f64, 0.1, 0.2, 0.3, 0.4];
    let rs = evaluate(&sweep(&level_flight("[0.0, 0.1, 0.2, 0.3, 0.4]", "", "bemt")));
    for (mu, r) in mus.iter().zip(&rs) {
        let f = fwd(r);
        let alpha = f.disk_angle_deg.to_radians();
        // V cos(alpha_tpp) = mu Omega R (tip speed 221 m/s), and V sin(alpha_tpp) is the
        // free stream through the disk, mu tan(alpha_tpp) Omega R.
        let in_plane = mu * 221.0;
        assert!((f.airspeed_mps * alpha.cos() - in_plane).abs() < 1e-9 * (1.0 + in_plane), "mu {mu}: {f:?}");
        assert!((f.airspeed_mps * alpha.sin() - in_plane * alpha.tan()).abs() < 1e-9 * (1.0 + in_plane));
        // 1 kt = 1852 m per hour.
        assert!((f.airspeed_kt * 1852.0 / 3600.0 - f.airspeed_mps).abs() < 1e-12 * (1.0 + f.airspeed_mps));
    }
    assert_eq!(fwd(&rs[0]).airspeed_mps, 0.0);
    // mu 0.3 at 221 m/s tip speed is about 66 m/s, some 129 kt.
    assert!((fwd(&rs[3]).airspeed_kt - 128.9).abs() < 1.5, "{:?}", fwd(&rs[3]));
}

#[test]
fn reverse_flow_fraction_is_the_circle_of_diameter_mu() {
    for mu in [0.2f64, 0.4] {
        let text = format!(
            "mode = \"forward\"\n[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = 0.08\ntip_speed_mps = 200.0\n[operating]\ncollective_deg = 6.0\nadvance_ratio = {mu}\ndisk_angle_deg = 2.0\ninflow = \"uniform\"\n[numerics]\nradial_stations = 200\nazimuth_stations = 360\n"
        );
        let r = evaluate(&sweep(&text))[0];
        // Circle of diameter mu on the retreating side over the disk: (pi mu^2 / 4) / pi.
        let frac = fwd(&r).reverse_flow_fraction;
        assert!(rel(frac, mu * mu / 4.0) < 0.01, "mu {mu}: {frac} vs {}", mu * mu / 4.0);
    }
}

#[test]
fn shipped_power_curve_has_its_minimum_between_mu_0_15_and_0_3_and_trims_everywhere() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let s = load(&dir.join("forward_power_curve.toml")).unwrap();
    let rs = evaluate(&s);
    let mu = &s.axis(rotorsweep::model::params::Param::AdvanceRatio).unwrap().1.values;
    let best = (0..rs.len()).min_by(|&a, &b| rs[a].power_kw.total_cmp(&rs[b].power_kw)).unwrap();
    eprintln!("minimum power {:.1} kW at mu = {}", rs[best].power_kw, mu[best]);
    assert!(mu[best] >= 0.15 && mu[best] <= 0.3, "minimum power at mu = {}", mu[best]);
    // Best range (minimum CP / mu) lies beyond the best endurance speed.
    let range = (1..rs.len()).min_by(|&a, &b| (rs[a].cp / mu[a]).total_cmp(&(rs[b].cp / mu[b]))).unwrap();
    assert!(mu[range] > mu[best], "best range mu {} vs best endurance {}", mu[range], mu[best]);
    for name in ["forward_power_curve.toml", "forward_design_map.toml"] {
        let s = load(&dir.join(name)).unwrap();
        let rs = evaluate(&s);
        let failed = rs.iter().filter(|r| r.status & status::NOT_CONVERGED != 0).count();
        let iters: Vec<u32> = rs.iter().map(|r| fwd(r).trim_iterations).collect();
        eprintln!(
            "{name}: {} designs, {failed} not converged, trim iterations {}..{}",
            rs.len(),
            iters.iter().min().unwrap(),
            iters.iter().max().unwrap()
        );
        assert_eq!(failed, 0, "{name}");
        assert!(rs.iter().all(|r| r.cp.is_finite() && r.cp > 0.0 && r.ct.is_finite()), "{name}");
    }
}

#[test]
fn forward_mode_input_errors_name_the_key() {
    let bad = [
        (format!("mode = \"forward\"\n{UH60}[operating]\nthrust_coefficient = 0.006\n"), "operating.flat_plate_area_m2"),
        (format!("mode = \"forward\"\n{UH60}[operating]\nthrust_coefficient = 0.006\ndisk_angle_deg = 1.0\nflat_plate_area_m2 = 2.0\n"), "operating.flat_plate_area_m2"),
        (format!("mode = \"forward\"\n{UH60}[operating]\nthrust_coefficient = 0.006\ndisk_angle_deg = 1.0\nswirl = true\n"), "operating.swirl"),
        (format!("mode = \"forward\"\n{UH60}[operating]\nthrust_coefficient = 0.006\ndisk_angle_deg = 1.0\nclimb_speed_mps = -3.0\n"), "operating.climb_speed_mps"),
        (format!("{UH60}[operating]\nthrust_coefficient = 0.006\ninflow = \"glauert\"\n"), "operating.inflow"),
        (
            format!("mode = \"forward\"\n{UH60}[operating]\ncollective_deg = 8.0\nflat_plate_area_m2 = 2.0\n"),
            "operating.collective_deg",
        ),
        (format!("{UH60}[operating]\nthrust_coefficient = 0.006\ndisk_angle_deg = 2.0\n"), "operating.disk_angle_deg"),
    ];
    for (text, key) in bad {
        let e = parse_str(Path::new("bad.toml"), &text).expect_err(&text).to_string();
        assert!(e.contains("bad.toml") && e.contains(key), "{e}");
    }
}

/// Runs the binary on a shipped sweep into a fresh folder; returns the folder and stderr.
fn run_shipped(name: &str, backend: &str) -> (std::path::PathBuf, std::process::Output) {
    let dir =
        std::env::temp_dir().join(format!("rotorsweep-forward-{name}-{backend}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps").join(name);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args([
            "run",
            sweep.to_str().unwrap(),
            "--backend",
            backend,
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    (dir, o)
}

#[test]
fn power_curve_outputs_report_both_optima_and_draw_the_curve() {
    let (dir, o) = run_shipped("forward_power_curve.toml", "auto");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Best endurance and best range from points.csv, recomputed here.
    let mut rd = csv::Reader::from_path(dir.join("points.csv")).unwrap();
    let h = rd.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (imu, ip, icp) = (col("advance_ratio"), col("power_kw"), col("cp"));
    let rows: Vec<Vec<f64>> = rd
        .records()
        .map(|r| {
            let r = r.unwrap();
            vec![r[imu].parse().unwrap(), r[ip].parse().unwrap(), r[icp].parse().unwrap()]
        })
        .collect();
    let endurance = rows.iter().min_by(|a, b| a[1].total_cmp(&b[1])).unwrap()[0];
    let range =
        rows.iter().filter(|r| r[0] > 0.0).min_by(|a, b| (a[2] / a[0]).total_cmp(&(b[2] / b[0]))).unwrap()[0];
    let text = std::fs::read_to_string(dir.join("power_curves.csv")).unwrap();
    let mut rd = csv::Reader::from_reader(text.as_bytes());
    let h = rd.headers().unwrap().clone();
    let row = rd.records().next().unwrap().unwrap();
    let get = |name: &str| row[h.iter().position(|c| c == name).unwrap()].parse::<f64>().unwrap();
    assert_eq!(get("best_endurance_mu"), endurance);
    assert_eq!(get("best_range_mu"), range);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["mode"], "forward");
    assert_eq!(s["power_curve"]["best_design_curve"]["best_endurance_mu"].as_f64(), Some(endurance));
    assert_eq!(s["power_curve"]["best_design_curve"]["best_range_mu"].as_f64(), Some(range));
    let png =
        png::Decoder::new(std::io::BufReader::new(std::fs::File::open(dir.join("power_curve.png")).unwrap()));
    let info = png.read_info().unwrap();
    assert_eq!((info.info().width, info.info().height), (1600, 1200));
    assert!(dir.join("power_curve.svg").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn design_map_writes_its_heatmap_and_the_gpu_backend_runs_it_or_refuses_it_clearly() {
    let heatmap = "heatmap_power_kw_min_twist_deg_tip_speed_mps.png";
    let (dir, o) = run_shipped("forward_design_map.toml", "cpu");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join(heatmap).is_file());
    std::fs::remove_dir_all(&dir).unwrap();
    let (dir, o) = run_shipped("forward_design_map.toml", "gpu");
    let stderr = String::from_utf8_lossy(&o.stderr);
    if o.status.success() {
        // An adapter without llvmpipe's loop cap runs the 40 x 36 disk.
        assert!(dir.join(heatmap).is_file());
        std::fs::remove_dir_all(&dir).unwrap();
    } else {
        // No adapter, or llvmpipe's loop cap (see shaders/forward.wgsl): the error names
        // the CPU path, and nothing is written.
        let last = stderr.lines().last().unwrap_or_default();
        assert!(last.contains("--backend cpu"), "{stderr}");
        assert!(!dir.exists());
    }
}

#[test]
fn columns_that_are_always_empty_in_a_mode_are_refused_there() {
    let fwd =
        format!("mode = \"forward\"\n{UH60}[operating]\nthrust_coefficient = 0.006\ndisk_angle_deg = 1.0\n");
    let e =
        parse_str(Path::new("bad.toml"), &format!("{fwd}[output]\nobjective = \"max:figure_of_merit\"\n"))
            .expect_err("figure_of_merit in forward mode")
            .to_string();
    assert!(e.contains("output.objective") && e.contains("figure_of_merit"), "{e}");
    let hover = format!("{UH60}[operating]\nthrust_coefficient = 0.006\n");
    let e = parse_str(
        Path::new("bad.toml"),
        &format!("{hover}[output]\nconstraints = {{ l_over_de_min = 3.0 }}\n"),
    )
    .expect_err("l_over_de in hover mode")
    .to_string();
    assert!(e.contains("l_over_de"), "{e}");
    // Forward mode ranks by least power unless told otherwise.
    let s = sweep(&fwd);
    assert_eq!((s.output.objective.as_str(), s.output.maximize), ("power_kw", false));
}

#[test]
fn random_forward_designs_give_finite_numbers_and_mostly_trim() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let (n, mut failed, mut iters) = (120, Vec::new(), 0u32);
    for k in 0..n {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
        let control = if u(0.0, 1.0) < 0.7 {
            format!("thrust_coefficient = {}", u(0.002, 0.011))
        } else {
            format!("collective_deg = {}", u(0.0, 14.0))
        };
        // Propulsive trim (with a thrust target) from an airframe of f/A 0.002..0.02; not for
        // ideal twist (theta_tip / r: 40-60 deg at the root), whose H-force in fast flight
        // can exceed what any disk angle balances.
        let radius = u(2.0, 10.0);
        let twist_kind = if u(0.0, 1.0) < 0.2 { "ideal" } else { "linear" };
        let angle = if control.starts_with("collective") || twist_kind == "ideal" || u(0.0, 1.0) < 0.5 {
            format!("disk_angle_deg = {}", u(-5.0, 10.0))
        } else {
            format!("flat_plate_area_m2 = {}", u(0.002, 0.02) * std::f64::consts::PI * radius * radius)
        };
        let inflow = ["bemt", "glauert", "uniform"][(u(0.0, 3.0) as usize).min(2)];
        let text = format!(
            "mode = \"forward\"\n[rotor]\nradius_m = {}\nblades = {}\nroot_cutout = {}\ntwist_deg = {}\ntwist_kind = \"{twist_kind}\"\ntaper = {}\nsolidity = {}\ntip_speed_mps = {}\nlock_number = {}\n[airfoil]\ncompressibility = {}\n[operating]\naltitude_m = {}\n{control}\nadvance_ratio = {}\n{angle}\ninflow = \"{inflow}\"\nclimb_speed_mps = {}\n[numerics]\nradial_stations = 16\nazimuth_stations = 16\n",
            radius,
            u(2.0, 6.99).floor(),
            u(0.05, 0.3),
            u(-25.0, 5.0),
            u(0.4, 1.0),
            u(0.04, 0.15),
            u(150.0, 240.0),
            u(4.0, 12.0),
            u(0.0, 1.0) < 0.5,
            u(0.0, 4000.0),
            u(0.0, 0.4),
            if u(0.0, 1.0) < 0.2 { u(0.0, 10.0) } else { 0.0 },
        );
        let r = evaluate(&sweep(&text))[0];
        let f = fwd(&r);
        let values = [
            r.ct,
            r.cp,
            r.cp_induced,
            r.cp_profile,
            r.collective_deg,
            r.thrust_n,
            r.power_kw,
            r.max_alpha_deg,
            r.stall_fraction,
            f.theta_1c_deg,
            f.theta_1s_deg,
            f.beta0_deg,
            f.beta1c_deg,
            f.beta1s_deg,
            f.disk_angle_deg,
            f.cp_parasite,
            f.ch,
            f.inflow_ratio,
            f.reverse_flow_fraction,
        ];
        assert!(values.iter().all(|v| v.is_finite()), "design {k}: {r:?}\n{text}");
        assert!(f.l_over_de.is_none_or(f64::is_finite) && r.kappa.is_none_or(f64::is_finite));
        if r.status & status::NOT_CONVERGED != 0 {
            failed.push((k, r.ct_over_sigma));
        }
        iters = iters.max(f.trim_iterations);
    }
    eprintln!(
        "{n} random forward designs: {} not converged {failed:?}, most trim iterations {iters}",
        failed.len()
    );
    // Up to mu = 0.4, only rotors loaded past the stall limit (CT/sigma above 0.1) may
    // fail to trim; every design below it trims.
    assert!(
        failed.iter().all(|&(_, ct_sigma)| ct_sigma > 0.1),
        "{} of {n} did not trim: {failed:?}",
        failed.len()
    );
    assert!(failed.len() * 5 <= n, "{} of {n} did not trim: {failed:?}", failed.len());
}

#[test]
fn forward_runs_are_byte_identical_across_thread_counts() {
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps").join("forward_power_curve.toml");
    let dir = std::env::temp_dir().join(format!("rotorsweep-forward-det-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let run = |name: &str, threads: &str| {
        let out = dir.join(name);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
            .args(["run", sweep.to_str().unwrap(), "--backend", "cpu", "--quiet", "--threads", threads])
            .args(["--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        ["points.csv", "power_curves.csv", "optimum.csv"].map(|f| std::fs::read(out.join(f)).unwrap())
    };
    let (a, b) = (run("a", "2"), run("b", "1"));
    assert!(a == b, "1 and 2 threads differ");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_tabulated_polar_runs_through_forward_flight_and_matches_hover_at_mu_zero() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let rotor = "[rotor]\nradius_m = 1.0\nblades = 3\nroot_cutout = 0.15\ntwist_deg = -8.0\nsolidity = 0.08\ntip_speed_mps = 150.0\n[airfoil]\ntable = \"polars/naca0012v2.txt\"\n";
    let hover =
        parse_str(&dir.join("t.toml"), &format!("{rotor}[operating]\nthrust_coefficient = 0.006\n")).unwrap();
    let forward = parse_str(
        &dir.join("t.toml"),
        &format!("mode = \"forward\"\n{rotor}[operating]\nthrust_coefficient = 0.006\nadvance_ratio = [0.0, 0.2, 0.35]\ndisk_angle_deg = 2.0\n"),
    )
    .unwrap();
    let h = evaluate(&hover)[0];
    let f = evaluate(&forward);
    assert!(rel(f[0].cp, h.cp) < 1e-4, "table polar at mu = 0: CP {} vs hover {}", f[0].cp, h.cp);
    for r in &f {
        assert_eq!(r.status & status::FAILED, 0, "{r:?}");
        assert!(rel(r.ct, 0.006) < 1e-7);
    }
    // The reverse-flow circle (mu = 0.35, cut-out 0.15) goes through the table's full circle.
    assert!(fwd(&f[2]).reverse_flow_fraction > 0.0);
}

#[test]
fn retreating_blade_stall_is_flagged_at_high_thrust_and_speed_only() {
    // Blade loading CT/sigma 0.06 and 0.11 at mu = 0.35: the heavy rotor stalls, the light one does not.
    let s = sweep(&format!(
        "mode = \"forward\"\n{UH60}[airfoil]\ncompressibility = false\n[operating]\nthrust_coefficient = [0.005, 0.0091]\nadvance_ratio = 0.35\ndisk_angle_deg = 4.0\n"
    ));
    let rs = evaluate(&s);
    eprintln!("stall fractions {} {}", rs[0].stall_fraction, rs[1].stall_fraction);
    assert_eq!(rs[0].status & status::STALLED, 0, "{:?}", rs[0]);
    assert!(rs[1].status & status::STALLED != 0 && rs[1].stall_fraction > 0.01, "{:?}", rs[1]);
}
