//! Blade tables (`[blade] table`) and several airfoils (`[airfoil.NAME]`) on the CPU
//! path (the GPU twin is held to it in `gpu_vs_cpu.rs`,
//! `random_blade_table_designs_match_the_cpu`): a table describing a linearly twisted,
//! linearly tapered blade gives the parametric blade's results; the sweep axes transform
//! a table as documented; two airfoils blended between stations give the hand-built mean
//! of their polars; airfoils merged on one grid keep their own loads; the sweep-file
//! rules.

mod common;
use common::{evaluate, sweep};
use rotorsweep::cpu::polar::{table_polar, table_polar_blend};
use rotorsweep::cpu::stations::hover_stations;
use rotorsweep::model::blade::FoilBlend;
use rotorsweep::model::schema::{DesignResult, COLUMNS};
use rotorsweep::model::table::{Curve, PolarCurves, PolarTable, ReScaling, ReynoldsCurves};
use rotorsweep::sweep::parse::parse_str;
use rotorsweep::sweep::Sweep;
use std::path::{Path, PathBuf};

/// A fresh folder for the files of test `name`.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-blade-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Parses `text` as the sweep file `dir/sweep.toml` (its tables beside it).
fn sweep_in(dir: &Path, text: &str) -> Sweep {
    parse_str(&dir.join("sweep.toml"), text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// A blade table of `n` rows from `r0` to the tip with chord `chord(r)` [c/R] and twist
/// `twist(r)` [deg], and the airfoil `foil(r)` when given.
fn blade_csv(
    n: usize,
    r0: f64,
    chord: impl Fn(f64) -> f64,
    twist: impl Fn(f64) -> f64,
    foil: Option<&dyn Fn(f64) -> &'static str>,
) -> String {
    let mut s =
        String::from(if foil.is_some() { "r_R,c_R,twist_deg,airfoil\n" } else { "r_R,c_R,twist_deg\n" });
    for i in 0..n {
        let r = r0 + (1.0 - r0) * i as f64 / (n - 1) as f64;
        s.push_str(&format!("{r:?},{:?},{:?}", chord(r), twist(r)));
        if let Some(f) = foil {
            s.push_str(&format!(",{}", f(r)));
        }
        s.push('\n');
    }
    s
}

/// Every output column of two results within `eps` relative (absolute below 1e-12).
fn assert_same(a: &[DesignResult], b: &[DesignResult], eps: f64, what: &str) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.status, y.status, "{what} #{k}: status");
        for c in COLUMNS {
            match ((c.get)(x), (c.get)(y)) {
                (Some(u), Some(v)) => {
                    let d = (u - v).abs() / v.abs().max(1e-12);
                    assert!(d <= eps, "{what} #{k}: {} {u} vs {v} ({d:.1e})", c.name);
                }
                (None, None) => {}
                (u, v) => panic!("{what} #{k}: {} {u:?} vs {v:?}", c.name),
            }
        }
    }
}

/// The rotor of the comparisons: blades, radius, and what follows `[rotor]`'s geometry.
const ROTOR: &str = "radius_m = 8.18\nblades = 4\ntip_speed_mps = [180.0, 221.0]";

/// The modes of the comparisons: hover trimmed and at fixed collectives (climb and
/// descent), and forward flight.
fn modes() -> Vec<(&'static str, String)> {
    vec![
        ("hover trim", "[operating]\nthrust_coefficient = [0.002, 0.006, 0.011]\nclimb_speed_mps = [0.0, 5.0]".into()),
        ("hover collective", "[operating]\ncollective_deg = [0.0, 6.0, 14.0]\nclimb_speed_mps = [-4.0, 0.0]\nswirl = true".into()),
        (
            "forward",
            "mode = \"forward\"\n[operating]\nthrust_coefficient = 0.006\nadvance_ratio = [0.1, 0.3]\nflat_plate_area_m2 = 1.5\n[numerics]\nradial_stations = 20\nazimuth_stations = 24".into(),
        ),
    ]
}

/// Splits a mode's text into what goes before `[rotor]` (the `mode` key) and the rest.
fn split(mode: &str) -> (&str, &str) {
    match mode.find('[') {
        Some(i) => (&mode[..i], &mode[i..]),
        None => ("", mode),
    }
}

#[test]
fn a_table_of_a_linear_blade_gives_the_parametric_blade() {
    let dir = folder("linear");
    // Linear twist -10 deg per radius, taper 0.6, solidity 0.08 at 0.75 R, from 0.2 R.
    let (twist, taper, sigma, n) = (-10.0, 0.6, 0.08, 4.0);
    let k = 1.0 - taper;
    let chord = |r: f64| sigma * (1.0 - k * r) / (1.0 - 0.75 * k) * std::f64::consts::PI / n;
    // A constant twist offset: the collective stays the pitch at 0.75 R.
    std::fs::write(dir.join("blade.csv"), blade_csv(9, 0.2, chord, |r| 3.0 + twist * (r - 0.75), None))
        .unwrap();
    for (label, mode) in modes() {
        let (head, rest) = split(&mode);
        let parametric = sweep(&format!(
            "{head}[rotor]\n{ROTOR}\nroot_cutout = 0.2\ntwist_deg = {twist}\ntaper = {taper}\nsolidity = {sigma}\n{rest}"
        ));
        let table =
            sweep_in(&dir, &format!("{head}[blade]\ntable = \"blade.csv\"\n[rotor]\n{ROTOR}\n{rest}"));
        assert_same(&evaluate(&table), &evaluate(&parametric), 1e-9, label);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_sweep_axes_transform_a_table_as_documented() {
    let dir = folder("transforms");
    // A flat, untwisted table: taper and twist_deg make it the parametric blade, and
    // solidity scales its chord (the table's own: 4 * 0.05 / pi = 0.0637 at 0.75 R).
    std::fs::write(dir.join("flat.csv"), blade_csv(5, 0.15, |_| 0.05, |_| 0.0, None)).unwrap();
    let m = modes();
    let (head, rest) = split(&m[0].1);
    for (sigma, sigma_key) in
        [(4.0 * 0.05 / std::f64::consts::PI, String::new()), (0.1, "solidity = [0.1]\n".into())]
    {
        let parametric = sweep(&format!(
            "{head}[rotor]\n{ROTOR}\nroot_cutout = 0.15\ntwist_deg = [-12.0, -4.0]\ntaper = [0.5, 1.0]\nsolidity = {sigma:?}\n{rest}"
        ));
        let table = sweep_in(
            &dir,
            &format!("{head}[blade]\ntable = \"flat.csv\"\n[rotor]\n{ROTOR}\ntwist_deg = [-12.0, -4.0]\ntaper = [0.5, 1.0]\n{sigma_key}{rest}"),
        );
        assert_same(&evaluate(&table), &evaluate(&parametric), 1e-9, &format!("solidity {sigma}"));
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A CSV polar of lift `slope * alpha + cl0`, drag `cd`, over -12..12 deg.
fn polar_csv(slope: f64, cl0: f64, cd: f64) -> String {
    let mut s = String::from("alpha_deg,cl,cd\n");
    for a in -12..=12 {
        s.push_str(&format!("{a},{:?},{cd:?}\n", slope * f64::from(a) + cl0));
    }
    s
}

#[test]
fn two_airfoils_blend_between_stations_as_the_hand_built_mean() {
    let dir = folder("blend");
    std::fs::write(dir.join("root.csv"), polar_csv(0.10, 0.0, 0.012)).unwrap();
    std::fs::write(dir.join("tip.csv"), polar_csv(0.09, 0.25, 0.008)).unwrap();
    // Root airfoil at 0.2 R, tip airfoil at the tip: the weight of the tip's is
    // (r - 0.2) / 0.8, one half at 0.6 R (a station of the five from 0.2 R).
    let foil: &dyn Fn(f64) -> &'static str = &|r| if r < 0.5 { "root" } else { "tip" };
    std::fs::write(dir.join("blade.csv"), blade_csv(2, 0.2, |_| 0.06, |r| -8.0 * r, Some(foil))).unwrap();
    let s = sweep_in(
        &dir,
        &format!(
            "[blade]\ntable = \"blade.csv\"\n[rotor]\n{ROTOR}\n[airfoil.root]\ntable = \"root.csv\"\n[airfoil.tip]\ntable = \"tip.csv\"\n[operating]\nthrust_coefficient = 0.005\n[numerics]\nradial_stations = 5"
        ),
    );
    let mut mid = 0;
    for i in 0..s.len() {
        let mut rows = Vec::new();
        let loads = hover_stations(&s.design(i), i, &mut rows);
        assert!((loads.ct - 0.005).abs() < 1e-9, "trimmed CT {}", loads.ct);
        for row in &rows {
            let w = (row.r - 0.2) / 0.8;
            let a = row.alpha_deg;
            assert!(a.abs() < 11.0, "alpha {a} deg within the tables");
            let (root, tip) = ((0.10 * a, 0.012), (0.09 * a + 0.25, 0.008));
            let cl = (1.0 - w) * root.0 + w * tip.0;
            let cd = (1.0 - w) * root.1 + w * tip.1;
            assert!((row.cl - cl).abs() < 1e-12, "r {}: cl {} vs hand {cl}", row.r, row.cl);
            assert!((row.cd - cd).abs() < 1e-12, "r {}: cd {} vs hand {cd}", row.r, row.cd);
            if (row.r - 0.6).abs() < 1e-12 {
                assert!((row.cl - 0.5 * (root.0 + tip.0)).abs() < 1e-12);
                mid += 1;
            }
        }
    }
    assert_eq!(mid, 2, "the mid-span station of each design");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn blade_and_airfoil_keys_are_checked() {
    let dir = folder("rules");
    std::fs::write(dir.join("p.csv"), polar_csv(0.1, 0.0, 0.01)).unwrap();
    std::fs::write(dir.join("plain.csv"), blade_csv(3, 0.2, |_| 0.05, |_| 0.0, None)).unwrap();
    let foil: &dyn Fn(f64) -> &'static str = &|_| "a";
    std::fs::write(dir.join("named.csv"), blade_csv(3, 0.2, |_| 0.05, |_| 0.0, Some(foil))).unwrap();
    let rotor = "[rotor]\nradius_m = 2.0\nblades = 2\ntip_speed_mps = 150.0\n";
    let base = format!("{rotor}[operating]\nthrust_coefficient = 0.005\n");
    let err = |text: String| parse_str(&dir.join("sweep.toml"), &text).unwrap_err().to_string();
    let e = err(format!(
        "{rotor}solidity = 0.05\n[airfoil.a]\ntable = \"p.csv\"\n[operating]\nthrust_coefficient = 0.005\n"
    ));
    assert!(e.contains("key `airfoil.a`") && e.contains("[blade] table"), "{e}");
    let e = err(format!("[blade]\ntable = \"plain.csv\"\n{rotor}twist_kind = \"ideal\"\n[operating]\nthrust_coefficient = 0.005\n"));
    assert!(e.contains("blade.table") && e.contains("ideal"), "{e}");
    let e = err(format!("[blade]\ntable = \"named.csv\"\n{base}[airfoil]\ntable = \"p.csv\"\n[airfoil.a]\ntable = \"p.csv\"\n"));
    assert!(e.contains("airfoil.table"), "{e}");
    let e = err(format!("[blade]\ntable = \"named.csv\"\n{base}"));
    assert!(e.contains("named.csv:1:1:") && e.contains("[airfoil.NAME]"), "{e}");
    let e = err(format!("[blade]\ntable = \"missing.csv\"\n{base}"));
    assert!(e.contains("key `blade.table`") && e.contains("cannot read the blade table"), "{e}");
    let e =
        err(format!("[blade]\ntable = \"named.csv\"\n{base}[airfoil.a]\ntable = \"p.csv\"\ncolour = 1\n"));
    assert!(e.contains("airfoil.a.colour") && e.contains("table, format"), "{e}");
    std::fs::write(dir.join("tip.csv"), blade_csv(2, 0.97, |_| 0.05, |_| 0.0, None)).unwrap();
    let e = err(format!("[blade]\ntable = \"tip.csv\"\n{base}"));
    assert!(e.contains("key `blade.table`") && e.contains("give [rotor] root_cutout"), "{e}");
    // Without a solidity a blade table's own chord holds; the root cut-out is its first row.
    let s = sweep_in(&dir, &format!("[blade]\ntable = \"plain.csv\"\n{base}"));
    let d = s.design(0);
    assert!((d.solidity - 2.0 * 0.05 / std::f64::consts::PI).abs() < 1e-15 && d.root_cutout == 0.2);
    std::fs::remove_dir_all(&dir).ok();
}

/// Lift `slope * alpha_deg + cl0` and drag `cd` on the angles `alpha`, at Reynolds `re`.
fn curves(re: f64, alpha: &[f64], slope: f64, cl0: f64, cd: f64) -> ReynoldsCurves {
    let c = |v: Vec<f64>| Curve { mach: 0.0, alpha_deg: alpha.to_vec(), values: v };
    ReynoldsCurves {
        re: Some(re),
        line: 1,
        lift: vec![c(alpha.iter().map(|a| slope * a + cl0 + 1e-4 * a * a).collect())],
        drag: vec![c(alpha.iter().map(|a| cd + 1e-4 * a * a).collect())],
    }
}

#[test]
fn airfoils_merged_on_one_grid_keep_their_own_loads() {
    // Different angles and Reynolds numbers: the union grid reproduces each table.
    let root = PolarCurves {
        file: "root.csv".into(),
        format: "CSV",
        sets: vec![
            curves(1e5, &[-12.0, -4.0, 0.0, 5.0, 12.0], 0.09, 0.1, 0.02),
            curves(1e6, &[-12.0, -4.0, 0.0, 5.0, 12.0], 0.1, 0.1, 0.01),
        ],
    }
    .table(0.0)
    .unwrap();
    let tip = PolarCurves {
        file: "tip.csv".into(),
        format: "CSV",
        sets: vec![
            curves(5e4, &[-10.0, -1.0, 3.0, 10.0], 0.08, 0.3, 0.03),
            curves(3e5, &[-10.0, -1.0, 3.0, 10.0], 0.1, 0.25, 0.012),
            curves(2e6, &[-10.0, -1.0, 3.0, 10.0], 0.11, 0.2, 0.008),
        ],
    }
    .table(0.0)
    .unwrap();
    let merged = PolarTable::merge(&[root.clone(), tip.clone()]).unwrap();
    assert_eq!(merged.foils, 2);
    assert_eq!(merged.re, vec![5e4, 1e5, 3e5, 1e6, 2e6]);
    let mut worst: f64 = 0.0;
    for i in 0..400 {
        let a = (-20.0 + 0.1 * f64::from(i)).to_radians();
        for re in [2e4, 7e4, 1e5, 2.2e5, 6e5, 1.5e6, 5e6] {
            let (r, t) = (table_polar(&root, a, 0.0, re), table_polar(&tip, a, 0.0, re));
            for (foil, want) in [
                (FoilBlend { a: 0, b: 0, w: 0.0 }, (r.cl, r.cd)),
                (FoilBlend { a: 1, b: 1, w: 0.0 }, (t.cl, t.cd)),
            ] {
                let got = table_polar_blend(&merged, foil, a, 0.0, re);
                worst = worst.max((got.cl - want.0).abs()).max((got.cd - want.1).abs());
            }
            let mix = table_polar_blend(&merged, FoilBlend { a: 0, b: 1, w: 0.3 }, a, 0.0, re);
            worst = worst.max((mix.cl - (0.7 * r.cl + 0.3 * t.cl)).abs());
            worst = worst.max((mix.dcl - (0.7 * r.dcl + 0.3 * t.dcl)).abs());
        }
    }
    assert!(worst < 1e-12, "worst difference {worst:e}");
    let mut scaled = tip;
    scaled.re_scaling = Some(ReScaling { re_ref: 1e6, exponent: 0.2 });
    let e = PolarTable::merge(&[root, scaled]).unwrap_err();
    assert!(e.contains("re_scaling"), "{e}");
}

#[test]
fn the_shipped_blade_table_rotor_is_the_fm_maps_rotor() {
    // sweeps/uh60_blade_table.toml's table is hover_fm_map.toml's blade at twist -16 deg
    // and taper 1: its designs are that map's taper-1 designs at twist_deg - 16.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let load = |f: &str| rotorsweep::sweep::parse::load(&root.join(f)).unwrap();
    let (table, map) = (load("uh60_blade_table.toml"), load("hover_fm_map.toml"));
    let (t, m) = (evaluate(&table), evaluate(&map));
    let key = |s: &Sweep, i: u64| {
        let p = s.design_params(i);
        let at = |q: rotorsweep::model::params::Param| p[q.index()];
        use rotorsweep::model::params::Param::{Solidity, Taper, TwistDeg};
        (at(TwistDeg), at(Solidity), at(Taper))
    };
    let mut matched = 0;
    for (i, r) in t.iter().enumerate() {
        let (twist, sigma, _) = key(&table, i as u64);
        let j =
            (0..map.len()).find(|&j| key(&map, j) == (twist - 16.0, sigma, 1.0)).expect("the map's design");
        assert_same(std::slice::from_ref(r), std::slice::from_ref(&m[j as usize]), 1e-9, "shipped");
        matched += 1;
    }
    assert_eq!(matched, 375);
}
