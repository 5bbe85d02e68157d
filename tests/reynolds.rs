//! Reynolds number on the CPU path (the GPU twin is held to it in `gpu_vs_cpu.rs`,
//! `random_reynolds_designs_match_the_cpu`): interpolation of a table in `ln Re`
//! against hand-computed values, a station's Reynolds number against a hand calculation
//! with Sutherland's law, the figure of merit falling with the tip speed (so the Reynolds
//! number) on a table of several Reynolds numbers, `re_scaling`, and the sweep-file keys.
//! Also issue 13's small defects: a zero-thrust hover trim, `stall_fraction <= 1`.

mod common;
use common::{evaluate, sweep};
use rotorsweep::cpu::polar::table_polar;
use rotorsweep::model::status;
use rotorsweep::model::table::{Curve, PolarCurves, ReScaling, ReynoldsCurves};
use rotorsweep::sweep::parse::parse_str;
use std::path::{Path, PathBuf};

fn curve(alpha: &[f64], values: &[f64]) -> Curve {
    Curve { mach: 0.0, alpha_deg: alpha.to_vec(), values: values.to_vec() }
}

/// Lift `slope * alpha_deg`, drag `cd` at Reynolds number `re`, over -10..10 deg.
fn set(re: f64, slope: f64, cd: f64) -> ReynoldsCurves {
    let a = [-10.0, 0.0, 10.0];
    ReynoldsCurves {
        re: Some(re),
        line: 1,
        lift: vec![curve(&a, &[-10.0 * slope, 0.0, 10.0 * slope])],
        drag: vec![curve(&a, &[cd, cd, cd])],
    }
}

#[test]
fn interpolation_in_log_re_matches_hand_values() {
    let c = PolarCurves {
        file: "t.csv".into(),
        format: "CSV",
        sets: vec![set(1e5, 0.08, 0.02), set(1e6, 0.10, 0.01), set(4e6, 0.11, 0.008)],
    };
    let t = c.table(0.0).unwrap();
    let a = 5f64.to_radians();
    let at = |re: f64| table_polar(&t, a, 0.0, re);
    // Re 2e5: v = ln 2 / ln 10 = 0.301029995663981; cl = 0.4 + v (0.5 - 0.4).
    let v = 2f64.ln() / 10f64.ln();
    assert!((at(2e5).cl - (0.4 + 0.1 * v)).abs() < 1e-14, "{}", at(2e5).cl);
    assert!((at(2e5).cd - (0.02 - 0.01 * v)).abs() < 1e-15);
    // The geometric mean of 1e5 and 1e6 is half-way: the arithmetic mean of the values.
    assert!((at(10f64.powf(5.5)).cl - 0.45).abs() < 1e-14);
    // Re 2e6 between 1e6 and 4e6: v = ln 2 / ln 4 = 1/2.
    assert!((at(2e6).cl - 0.525).abs() < 1e-14);
    // At the tables and clamped to the nearest one outside them.
    assert!((at(1e6).cl - 0.5).abs() < 1e-15 && (at(3e4).cl - 0.4).abs() < 1e-15);
    assert!((at(1e8).cl - 0.55).abs() < 1e-15 && at(1e8).dcl_dre == 0.0);
    // The slope along Re against a central difference (of ln Re).
    let (re, h) = (3e5, 1.0);
    let fd = (at(re + h).cl - at(re - h).cl) / (2.0 * h);
    assert!((at(re).dcl_dre - fd).abs() < 1e-6 * fd.abs(), "{} vs {fd}", at(re).dcl_dre);
    assert!((at(re).dcl_dre - 0.1 / (re * 10f64.ln())).abs() < 1e-18);
    // A single-Re table does not depend on Re; with re_scaling, cd (re_ref / Re)^p.
    let mut one = PolarCurves { sets: vec![set(1e6, 0.1, 0.01)], ..c }.table(0.0).unwrap();
    assert_eq!(table_polar(&one, a, 0.0, 1e3), table_polar(&one, a, 0.0, 1e9));
    one.re_scaling = Some(ReScaling { re_ref: 2e6, exponent: 0.2 });
    let s = table_polar(&one, a, 0.0, 1e6);
    assert!((s.cd - 0.01 * 2f64.powf(0.2)).abs() < 1e-15, "{}", s.cd);
    assert!((s.cl - 0.5).abs() < 1e-15);
    let fd = (table_polar(&one, a, 0.0, 1e6 + 1.0).cd - table_polar(&one, a, 0.0, 1e6 - 1.0).cd) / 2.0;
    assert!((s.dcd_dre - fd).abs() < 1e-6 * fd.abs());
}

/// A table file in a scratch folder; returns its path.
fn table_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-reynolds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn station_reynolds_number_matches_a_hand_calculation() {
    // ISA sea level: rho 1.225 kg/m^3, T 288.15 K, Sutherland mu = 1.458e-6 T^1.5 / (T + 110.4).
    let s = sweep("[rotor]\nradius_m = 2.0\nblades = 4\nsolidity = 0.1\ntaper = 0.5\ntip_speed_mps = 150.0\n[operating]\ncollective_deg = 8.0\n");
    let d = s.design(0);
    let mu = 1.458e-6 * 288.15f64.powf(1.5) / (288.15 + 110.4);
    assert!((mu - 1.7894e-5).abs() < 1e-9);
    assert!((d.density_kgm3 - 1.225).abs() < 1e-4);
    // c(0.75) = sigma(0.75) pi R / N: taper 0.5 gives sigma(0.75) = sigma_e (the chord at
    // 0.75 R is the thrust-weighted one), so c = 0.1 pi 2 / 4 = 0.15708 m.
    let c = 0.1 * std::f64::consts::PI * 2.0 / 4.0;
    let hand = d.density_kgm3 * 0.75 * 150.0 * c / mu;
    assert!((d.re_75() - hand).abs() < 1e-9 * hand, "{} vs {hand}", d.re_75());
    assert!((hand - 1.2096e6).abs() < 1e3, "{hand}");
    let r = evaluate(&s);
    assert_eq!(r[0].re_75, d.re_75());
    // A given atmosphere: viscosity_pa_s as given, else Sutherland at T = a^2 / (1.4 R).
    let given = |extra: &str| {
        sweep(&format!("[rotor]\nradius_m = 2.0\nblades = 4\nsolidity = 0.1\ntip_speed_mps = 150.0\n[operating]\ndensity_kgm3 = 1.0\nsound_speed_mps = 330.0\n{extra}collective_deg = 8.0\n"))
            .design(0)
            .viscosity_pa_s
    };
    assert_eq!(given("viscosity_pa_s = 1.5e-5\n"), 1.5e-5);
    let t = 330.0f64.powi(2) / (1.4 * 287.05287);
    assert!((given("") - 1.458e-6 * t.powf(1.5) / (t + 110.4)).abs() < 1e-18);
}

/// A CSV polar at Re 5e4, 1e5, 2e5 and 4e5 (drone-propeller range): drag falling and lift
/// slope rising with Re, no Mach dependence.
fn drone_table() -> String {
    let mut s = String::from("re,alpha_deg,cl,cd\n");
    for (re, slope, cd0) in [(5e4, 0.08, 0.030), (1e5, 0.09, 0.020), (2e5, 0.095, 0.014), (4e5, 0.1, 0.011)] {
        for k in 0..=30 {
            let a = -15.0 + k as f64;
            let cl = if a.abs() <= 11.0 { slope * a } else { slope * 11.0 * a.signum() };
            s.push_str(&format!("{re:e},{a},{cl},{}\n", cd0 + 0.0004 * a * a));
        }
    }
    s
}

fn drone_sweep(table: &Path, extra: &str) -> String {
    format!("[rotor]\nradius_m = 0.15\nblades = 2\nsolidity = 0.1\ntwist_deg = -12.0\ntip_speed_mps = [20.0, 40.0, 80.0, 160.0]\n[airfoil]\ntable = {:?}\n{extra}[operating]\nthrust_coefficient = 0.008\n", table.display().to_string())
}

#[test]
fn figure_of_merit_falls_with_the_tip_speed_on_a_multi_re_table() {
    let multi = table_file("drone.csv", &drone_table());
    let s = parse_str(Path::new("drone.toml"), &drone_sweep(&multi, "")).unwrap();
    let r = evaluate(&s);
    let fm: Vec<f64> = r.iter().map(|x| x.figure_of_merit.unwrap()).collect();
    let re: Vec<f64> = r.iter().map(|x| x.re_75).collect();
    assert!(re[0] < 5e4 && re[3] > 1.5e5, "{re:?}");
    assert!(r.iter().all(|x| x.status == 0), "{r:?}");
    // Below 5e4 (20 m/s at the tip, inboard at 40 m/s) the lowest table holds: FM rises
    // little there, then by 0.06 per doubling.
    assert!(
        fm.windows(2).all(|w| w[1] > w[0]) && fm[3] - fm[0] > 0.1,
        "FM must rise with tip speed (Re): {fm:?}"
    );
    // One Reynolds number (the 1e5 rows alone): non-dimensional, FM is the same at every
    // tip speed.
    let one: String = drone_table()
        .lines()
        .filter(|l| !l.starts_with(|c: char| c.is_ascii_digit()) || l.starts_with("1e5"))
        .map(|l| format!("{l}\n"))
        .collect();
    let single = table_file("drone_1e5.csv", &one);
    let r1 = evaluate(&parse_str(Path::new("drone.toml"), &drone_sweep(&single, "")).unwrap());
    let f1: Vec<f64> = r1.iter().map(|x| x.figure_of_merit.unwrap()).collect();
    assert!(f1.iter().all(|f| (f - f1[0]).abs() < 1e-9), "{f1:?}");
    // re_scaling on it makes FM rise with tip speed too.
    let scaled = evaluate(
        &parse_str(
            Path::new("drone.toml"),
            &drone_sweep(&single, "re_scaling = { re_ref = 1e5, exponent = 0.5 }\n"),
        )
        .unwrap(),
    );
    let fs: Vec<f64> = scaled.iter().map(|x| x.figure_of_merit.unwrap()).collect();
    assert!(fs.windows(2).all(|w| w[1] > w[0]), "{fs:?}");
}

/// A table of several identical Reynolds numbers is the single table (interpolation adds
/// nothing), on every design.
#[test]
fn identical_re_rows_give_the_single_table() {
    let body: Vec<String> =
        drone_table().lines().filter(|l| l.starts_with("1e5")).map(String::from).collect();
    let one = format!("re,alpha_deg,cl,cd\n{}\n", body.join("\n"));
    let three = format!(
        "re,alpha_deg,cl,cd\n{}\n{}\n{}\n",
        body.join("\n"),
        body.join("\n").replace("1e5,", "3e5,"),
        body.join("\n").replace("1e5,", "9e5,")
    );
    let a =
        evaluate(&parse_str(Path::new("d.toml"), &drone_sweep(&table_file("one.csv", &one), "")).unwrap());
    let b = evaluate(
        &parse_str(Path::new("d.toml"), &drone_sweep(&table_file("three.csv", &three), "")).unwrap(),
    );
    for (x, y) in a.iter().zip(&b) {
        assert!((x.ct - y.ct).abs() <= 1e-12 * x.ct && (x.cp - y.cp).abs() <= 1e-12 * x.cp, "{x:?} {y:?}");
    }
}

#[test]
fn reynolds_keys_are_checked() {
    let multi = table_file("keys.csv", &drone_table());
    let err = |text: &str| parse_str(Path::new("k.toml"), text).unwrap_err().to_string();
    let e = err(&drone_sweep(&multi, "re_scaling = { re_ref = 1e5, exponent = 0.5 }\n"));
    assert!(e.contains("airfoil.re_scaling") && e.contains("holds 4"), "{e}");
    let e = err(&drone_sweep(&multi, "re_scaling = { re_ref = 1e5 }\n"));
    assert!(e.contains("give both re_ref and exponent"), "{e}");
    let e = err(&drone_sweep(&multi, "re_scaling = { re_ref = 1e5, exponent = 2.0 }\n"));
    assert!(e.contains("exponent must be"), "{e}");
    let base = "[rotor]\nradius_m = 1.0\nblades = 2\nsolidity = 0.1\ntip_speed_mps = 100.0\n";
    let e = err(&format!("{base}[airfoil]\nre_scaling = {{ re_ref = 1e5, exponent = 0.5 }}\n[operating]\ncollective_deg = 5.0\n"));
    assert!(e.contains("applies to a tabulated polar only"), "{e}");
    let e = err(&format!("{base}[operating]\nviscosity_pa_s = 1.8e-5\ncollective_deg = 5.0\n"));
    assert!(e.contains("operating.viscosity_pa_s") && e.contains("density_kgm3"), "{e}");
}

#[test]
fn a_zero_thrust_hover_point_trims() {
    let s = sweep("[rotor]\nradius_m = 8.18\nblades = 4\nroot_cutout = 0.15\ntwist_deg = [-16.0, 0.0, 8.0]\nsolidity = 0.08\ntip_speed_mps = 221.0\n[operating]\nthrust_coefficient = [0.0, 0.0001]\n");
    let r = evaluate(&s);
    for pair in r.chunks(2) {
        let (zero, small) = (&pair[0], &pair[1]);
        assert_eq!(zero.status, 0, "{zero:?}");
        assert!(zero.ct.abs() < 1e-15, "{}", zero.ct);
        assert_eq!(zero.kappa, None);
        assert!(zero.figure_of_merit.is_none_or(|f| f < 1e-12));
        assert!(zero.cp > 0.0 && zero.collective_deg < small.collective_deg);
    }
    // Forward flight refuses it.
    let e = parse_str(Path::new("f.toml"), "mode = \"forward\"\n[rotor]\nradius_m = 8.0\nblades = 4\nsolidity = 0.08\ntip_speed_mps = 220.0\n[operating]\nthrust_coefficient = 0.0\nadvance_ratio = 0.2\ndisk_angle_deg = 3.0\n").unwrap_err().to_string();
    assert!(e.contains("zero thrust target is a hover point"), "{e}");
}

#[test]
fn stall_fraction_never_exceeds_one() {
    let s = sweep("[rotor]\nradius_m = 5.0\nblades = 3\nroot_cutout = [0.0, 0.13, 0.2]\nsolidity = 0.1\ntip_speed_mps = 200.0\n[operating]\ncollective_deg = [40.0, 60.0, 85.0]\n[numerics]\nradial_stations = 37\n");
    let r = evaluate(&s);
    assert!(r.iter().any(|x| x.stall_fraction == 1.0), "{r:?}");
    assert!(r.iter().all(|x| x.stall_fraction <= 1.0 && x.status & status::STALLED != 0));
}

#[test]
fn several_files_of_one_reynolds_number_are_one_multi_re_table() {
    // The drone table as four CSV files with a `Reynolds number,N` preamble each (the
    // airfoiltools layout), listed in `table = [...]`, against the one file with an `re`
    // column: the same table, so the same rotors, exactly.
    let whole = drone_table();
    let mut files = Vec::new();
    for re in ["5e4", "1e5", "2e5", "4e5"] {
        let rows: Vec<&str> = whole.lines().filter(|l| l.starts_with(&format!("{re},"))).collect();
        let body: Vec<String> = rows.iter().map(|l| l.split_once(',').unwrap().1.to_string()).collect();
        let text = format!("Reynolds number,{re}\nalpha_deg,cl,cd\n{}\n", body.join("\n"));
        files.push(table_file(&format!("drone-{re}.csv"), &text).display().to_string());
    }
    let one = table_file("drone.csv", &whole);
    let list = format!("{files:?}");
    let listed = drone_sweep(&one, "").replace(&format!("{:?}", one.display().to_string()), &list);
    let (a, b) = (sweep(&listed), sweep(&drone_sweep(&one, "")));
    assert_eq!(a.table.as_ref().unwrap().re, vec![5e4, 1e5, 2e5, 4e5]);
    assert_eq!(a.inputs.len(), 4);
    assert_eq!(evaluate(&a), evaluate(&b));
    // Each file of a list holds one table at one Reynolds number.
    let err = |text: String| parse_str(Path::new("drone.toml"), &text).unwrap_err().to_string();
    let e = err(listed.replace(&files[1], &one.display().to_string()));
    assert!(e.contains("drone.csv:") && e.contains("one table at one Reynolds number"), "{e}");
    let no_re = table_file("no-re.csv", "alpha_deg,cl,cd\n-10,-1,0.02\n10,1,0.02\n").display().to_string();
    let e = err(listed.replace(&files[2], &no_re));
    assert!(e.contains("no-re.csv:") && e.contains("without a Reynolds number"), "{e}");
    let e = err(listed.replace(&files[2], &files[1]));
    assert!(e.contains("airfoil.table") && e.contains("same Reynolds number"), "{e}");
}
