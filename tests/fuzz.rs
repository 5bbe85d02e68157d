//! A fuzzed parser (proptest): sweep files and polar tables (CSV, C81, CCBlade text),
//! generated and mutated, must give a one-line error or a valid run — never a panic, an
//! abort or a hang — and a valid run gives finite numbers.
//!
//! - `sweep_files_load_or_fail_in_one_line`: the library's `parse_str` on generated
//!   sweep files (a valid hover, forward or mission sweep with a few keys replaced,
//!   removed or added, with odd values: huge, tiny, negative, non-finite literals, wrong
//!   types, ranges, lists), then the CPU path on three designs of every sweep accepted
//!   (skipped where a design would be expensive: many stations on a forward disk);
//! - `mutated_shipped_sweeps_load_or_fail_in_one_line`: the same on the shipped sweeps
//!   with random bytes cut, inserted and repeated;
//! - `polar_tables_read_or_fail_in_one_line`: the table readers on generated and mutated
//!   tables of each format; an accepted table gives finite, non-negative-drag loads;
//! - `the_binary_exits_1_with_one_line_or_runs`: `rotorsweep run` on small generated
//!   sweeps (a quarter with a generated table), under a time limit: exit 0 with an output
//!   folder, or exit 1 with one line; never another status (a panic is 101, an abort a
//!   signal).
//!
//! Each runs a bounded number of seeded cases (the same every run). Longer runs:
//! `PROPTEST_CASES=20000 cargo test --release --test fuzz` (the binary test runs an
//! eighth of that), another seed with `PROPTEST_RNG_SEED=<u64>`.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::cpu::polar::table_polar;
use rotorsweep::eval::{Evaluator, Precision};
use rotorsweep::model::mode::Mode;
use rotorsweep::model::spelling::Spelled;
use rotorsweep::output::rows::fill_row;
use rotorsweep::sweep::parse::parse_str;
use rotorsweep::sweep::table::{parse_table, AngleUnit, ReadOptions, TableFormat};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Cases per test unless `PROPTEST_CASES` says otherwise.
const DEFAULT_CASES: u32 = 1000;

fn runner(divide: u32) -> TestRunner {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(DEFAULT_CASES);
    let config = Config { cases: (cases / divide).max(8), failure_persistence: None, ..Config::default() };
    let rng = match std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse::<u64>().ok()) {
        Some(seed) => {
            let mut bytes = [0u8; 32];
            bytes[..8].copy_from_slice(&seed.to_le_bytes());
            TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)
        }
        None => TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    };
    TestRunner::new_with_rng(config, rng)
}

/// Number literals: in range, at and past the bounds, TOML's odd spellings.
fn number() -> BoxedStrategy<String> {
    let odd = [
        "0",
        "-0.0",
        "1",
        "-1",
        "2",
        "1e-300",
        "1e300",
        "1e31",
        "-1e31",
        "1e-75",
        "-1e29",
        "inf",
        "-inf",
        "nan",
        "+nan",
        "1e308",
        "-1e308",
        "5e-324",
        "9223372036854775807",
        "-9223372036854775808",
        "99999999999999999999999",
        "0x1f",
        "0o17",
        "0b101",
        "1_000",
        "2.5",
        "0.95",
        "1000",
        "2000",
        "20000",
        "-20000",
        "1e9",
        "1e-4",
        "64",
        "65",
    ];
    prop_oneof![
        3 => (-300.0f64..300.0).prop_map(|v| format!("{v:?}")),
        2 => (0.0f64..1.0).prop_map(|v| format!("{v:?}")),
        2 => prop::sample::select(odd.to_vec()).prop_map(String::from),
        1 => any::<f64>().prop_map(|v| if v.is_finite() { format!("{v:?}") } else { "1.5".into() }),
        1 => any::<i64>().prop_map(|v| v.to_string()),
    ]
    .boxed()
}

/// A value of a numeric key: a number, a list, a range, or something else entirely.
fn value(small: bool) -> BoxedStrategy<String> {
    let steps = if small { 3u32 } else { 40 };
    let steps = prop_oneof![
        Just("1".to_string()),
        Just("0".to_string()),
        Just("-3".to_string()),
        Just("16777217".to_string()),
        (2..=steps).prop_map(|n| n.to_string())
    ];
    let spacing = prop::option::of(prop::sample::select(vec!["\"log\"", "\"linear\"", "\"cubic\"", "3"]));
    let range = (number(), number(), steps, spacing).prop_map(|(a, b, n, sp)| {
        let sp = sp.map_or(String::new(), |s| format!(", spacing = {s}"));
        format!("{{ from = {a}, to = {b}, steps = {n}{sp} }}")
    });
    let list_len = if small { 3 } else { 6 };
    prop_oneof![
        5 => number(),
        1 => prop::collection::vec(number(), 0..list_len).prop_map(|v| format!("[{}]", v.join(", "))),
        1 => range,
        1 => prop::sample::select(vec!["\"x\"", "true", "{}", "[[1]]", "1979-05-27", "\"\"", "{ from = 1 }", "[1, \"a\"]"])
            .prop_map(String::from),
    ]
    .boxed()
}

/// The keys a generated edit may touch, by section, with their own kinds of value.
fn key_value(small: bool) -> BoxedStrategy<(String, String, String)> {
    let numeric = [
        ("rotor", "radius_m"),
        ("rotor", "blades"),
        ("rotor", "root_cutout"),
        ("rotor", "twist_deg"),
        ("rotor", "taper"),
        ("rotor", "solidity"),
        ("rotor", "tip_speed_mps"),
        ("rotor", "lock_number"),
        ("airfoil", "lift_slope"),
        ("airfoil", "alpha0_deg"),
        ("airfoil", "cd0"),
        ("airfoil", "cd1"),
        ("airfoil", "cd2"),
        ("airfoil", "cl_max"),
        ("airfoil", "cl_min"),
        ("airfoil", "mach_crit"),
        ("airfoil", "cd_offset"),
        ("operating", "altitude_m"),
        ("operating", "density_kgm3"),
        ("operating", "sound_speed_mps"),
        ("operating", "thrust_coefficient"),
        ("operating", "weight_n"),
        ("operating", "disk_loading_nm2"),
        ("operating", "collective_deg"),
        ("operating", "climb_speed_mps"),
        ("operating", "advance_ratio"),
        ("operating", "flat_plate_area_m2"),
        ("operating", "disk_angle_deg"),
        ("mission", "cruise_advance_ratios"),
        ("mission", "hover_weight"),
        ("mission", "cruise_weights"),
        ("output", "max_points"),
        ("output", "top"),
        ("rotor", "blade_count"),
    ];
    let stations = prop_oneof![
        8 => (2u32..12).prop_map(|n| n.to_string()),
        1 => prop::sample::select(vec!["0", "1", "1025", "-4", "3.5", "\"ten\""]).prop_map(String::from)
    ];
    let words: Vec<(&str, &str, Vec<&str>)> = vec![
        ("", "mode", vec!["\"hover\"", "\"forward\"", "\"mission\"", "\"glide\"", "1"]),
        ("rotor", "twist_kind", vec!["\"ideal\"", "\"linear\"", "\"odd\""]),
        ("airfoil", "compressibility", vec!["false", "true", "1"]),
        ("airfoil", "table", vec!["\"t.csv\"", "\"missing.csv\"", "\".\"", "\"\"", "\"/dev/null\""]),
        ("operating", "tip_loss", vec!["\"none\"", "\"prandtl\"", "\"odd\""]),
        ("operating", "hub_loss", vec!["true", "false"]),
        ("operating", "swirl", vec!["true", "false"]),
        ("operating", "inflow", vec!["\"glauert\"", "\"uniform\"", "\"bemt\"", "\"odd\""]),
        ("numerics", "small_angle", vec!["true", "false"]),
        ("output", "points", vec!["false", "true"]),
        (
            "output",
            "objective",
            vec![
                "\"min:power_kw\"",
                "\"max:figure_of_merit\"",
                "\"max:nope\"",
                "\"power_kw\"",
                "\"min:radius_m\"",
            ],
        ),
        (
            "output",
            "constraints",
            vec![
                "{ ct_over_sigma_max = 0.1 }",
                "{ power_kw_min = 1e300 }",
                "{ nope_max = 1 }",
                "{ ct_max = \"x\" }",
            ],
        ),
    ];
    prop_oneof![
        6 => (prop::sample::select(numeric.to_vec()), value(small))
            .prop_map(|((s, k), v)| (s.to_string(), k.to_string(), v)),
        2 => (prop::sample::select(vec!["radial_stations", "azimuth_stations"]), stations)
            .prop_map(|(k, v)| ("numerics".to_string(), k.to_string(), v)),
        3 => prop::sample::select(words).prop_flat_map(|(s, k, vs)| {
            prop::sample::select(vs).prop_map(move |v| (s.to_string(), k.to_string(), v.to_string()))
        }),
    ]
    .boxed()
}

/// A valid sweep of each mode (small grid, coarse numerics), as section -> lines.
fn base(mode: usize) -> Vec<(String, Vec<(String, String)>)> {
    let kv = |v: &[(&str, &str)]| v.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect::<Vec<_>>();
    let rotor = kv(&[
        ("radius_m", "8.0"),
        ("blades", "4"),
        ("solidity", "[0.06, 0.08]"),
        ("tip_speed_mps", "220.0"),
        ("twist_deg", "[-12.0, -6.0]"),
    ]);
    let (top, operating, extra) = match mode {
        0 => ("hover", kv(&[("thrust_coefficient", "0.006")]), vec![]),
        1 => (
            "forward",
            kv(&[("weight_n", "70000.0"), ("flat_plate_area_m2", "2.0"), ("advance_ratio", "0.2")]),
            vec![],
        ),
        _ => (
            "mission",
            kv(&[("weight_n", "70000.0"), ("flat_plate_area_m2", "2.0")]),
            vec![("mission".to_string(), kv(&[("cruise_advance_ratios", "[0.2, 0.3]")]))],
        ),
    };
    let mut v = vec![
        (String::new(), kv(&[("mode", &format!("\"{top}\""))])),
        ("rotor".to_string(), rotor),
        ("airfoil".to_string(), vec![]),
        ("operating".to_string(), operating),
        ("numerics".to_string(), kv(&[("radial_stations", "8"), ("azimuth_stations", "8")])),
        ("output".to_string(), vec![]),
    ];
    v.extend(extra);
    v
}

/// A generated sweep file: a valid one with a few keys set (or removed), and sometimes
/// a heatmap.
fn sweep_text(small: bool) -> BoxedStrategy<String> {
    let edit = (key_value(small), prop::bool::weighted(0.1));
    (0usize..3, prop::collection::vec(edit, 0..5), prop::bool::weighted(0.3))
        .prop_map(|(mode, edits, heatmap)| {
            let mut sections = base(mode);
            for ((section, key, value), remove) in edits {
                let pos = match sections.iter().position(|s| s.0 == section) {
                    Some(p) => p,
                    None => {
                        sections.push((section.clone(), Vec::new()));
                        sections.len() - 1
                    }
                };
                let lines = &mut sections[pos].1;
                lines.retain(|(k, _)| *k != key);
                if !remove {
                    lines.push((key, value));
                }
            }
            let mut t = String::new();
            for (section, lines) in &sections {
                if !section.is_empty() {
                    t.push_str(&format!("[{section}]\n"));
                }
                for (k, v) in lines {
                    t.push_str(&format!("{k} = {v}\n"));
                }
            }
            if heatmap {
                t.push_str("[[output.heatmap]]\nx = \"twist_deg\"\ny = \"solidity\"\nvalue = \"power_kw\"\nreduce = \"mean\"\n");
            }
            t
        })
        .boxed()
}

/// Random byte edits of `text`: cuts, insertions and repeats.
fn mutated(texts: Vec<String>) -> BoxedStrategy<String> {
    let alphabet = prop::sample::select(b"=[]{}\".,-+e0123456789 \n#abcxyz_\xff\xc3".to_vec());
    let edit = (any::<prop::sample::Index>(), 0usize..12, prop::collection::vec(alphabet, 0..8), 0u8..3);
    (prop::sample::select(texts), prop::collection::vec(edit, 1..6))
        .prop_map(|(text, edits)| {
            let mut b = text.into_bytes();
            for (at, len, insert, kind) in edits {
                let i = at.index(b.len() + 1);
                let j = (i + len).min(b.len());
                match kind {
                    0 => drop(b.drain(i..j)),
                    1 => drop(b.splice(i..i, insert)),
                    _ => {
                        let piece = b[i..j].to_vec();
                        b.splice(i..i, piece);
                    }
                }
            }
            String::from_utf8_lossy(&b).into_owned()
        })
        .boxed()
}

/// Whether evaluating a design of `s` is cheap enough for a fuzz case.
fn cheap(s: &rotorsweep::sweep::Sweep) -> bool {
    let radial = u64::from(s.options.radial_stations);
    let azimuth = match &s.mode {
        Mode::Forward(f) => u64::from(f.azimuth_stations),
        Mode::Mission(m) => u64::from(m.forward.azimuth_stations) * m.cruise.len() as u64,
        Mode::Hover => 1,
    };
    radial * azimuth <= 4096
}

/// Counts of the cases of one test, by outcome.
struct Tally([AtomicU64; 3]);

impl Tally {
    const fn new() -> Tally {
        Tally([AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0)])
    }

    fn add(&self, k: usize) {
        self.0[k].fetch_add(1, Ordering::Relaxed);
    }

    /// Prints the counts of `what` under the names of the outcomes.
    fn report(&self, what: &str, names: &[&str]) {
        let parts: Vec<String> = self
            .0
            .iter()
            .zip(names)
            .map(|(n, name)| format!("{} {name}", n.load(Ordering::Relaxed)))
            .collect();
        eprintln!("{what}: {}", parts.join(", "));
    }
}

/// The outcomes of a sweep file.
const SWEEP_OUTCOMES: [&str; 3] =
    ["accepted and evaluated", "accepted (expensive, not evaluated)", "refused"];

/// The property of one sweep file: a one-line error naming it, or a sweep whose designs
/// evaluate to finite numbers.
fn check_sweep(text: &str, tally: &Tally) -> Result<(), TestCaseError> {
    let path = Path::new("fuzz.toml");
    match parse_str(path, text) {
        Err(e) => {
            tally.add(2);
            let msg = e.to_string();
            prop_assert!(!msg.contains('\n'), "more than one line: {msg}");
            prop_assert!(msg.starts_with("fuzz.toml"), "does not name the file: {msg}");
        }
        Ok(s) if cheap(&s) => {
            tally.add(0);
            let mut ev = CpuEvaluator::default();
            let mut fields = Vec::new();
            for i in [0, s.len() / 2, s.len() - 1] {
                let mut bad = None;
                ev.evaluate(&s, i..i + 1, &mut |first, rows| {
                    fill_row(&mut fields, &s, first, &rows[0], Precision::F64);
                    bad = fields.iter().find(|f| f.parse::<f64>().is_ok_and(|v| !v.is_finite())).cloned();
                    Ok(())
                })
                .map_err(|e| TestCaseError::fail(format!("{e:#}")))?;
                prop_assert!(bad.is_none(), "design {i}: non-finite {bad:?}\n{text}");
            }
        }
        Ok(_) => tally.add(1),
    }
    Ok(())
}

#[test]
fn sweep_files_load_or_fail_in_one_line() {
    let tally = Tally::new();
    runner(1).run(&sweep_text(false), |text| check_sweep(&text, &tally)).unwrap();
    tally.report("generated sweep files", &SWEEP_OUTCOMES);
}

#[test]
fn mutated_shipped_sweeps_load_or_fail_in_one_line() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps");
    let texts: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "toml"))
        .map(|e| std::fs::read_to_string(e.path()).unwrap())
        .collect();
    // Coarse numerics, so that an accepted mutant evaluates quickly.
    let texts = texts
        .into_iter()
        .map(|t| {
            t.replace("radial_stations = 40", "radial_stations = 8")
                .replace("azimuth_stations = 36", "azimuth_stations = 8")
        })
        .collect();
    let tally = Tally::new();
    runner(1).run(&mutated(texts), |text| check_sweep(&text, &tally)).unwrap();
    tally.report("mutated shipped sweeps", &SWEEP_OUTCOMES);
}

/// Table text of each format, generated.
fn table_text() -> BoxedStrategy<String> {
    let row = prop::collection::vec(number(), 1..5).prop_map(|v| v.join(","));
    let csv_header = prop_oneof![
        4 => prop::sample::select(vec!["alpha_deg,cl,cd", "\u{feff}alpha_deg,cl,cd", "Alpha,Cl,Cd,Cdp,Cm"]),
        1 => prop::sample::select(vec!["mach,alpha_deg,cl,cd", "alpha,cl", "x,y", "cl,cd,alpha"]),
    ];
    let cd = prop_oneof![9 => 0.0f64..0.5, 1 => -0.05f64..0.0];
    let increasing = (prop::collection::vec((0.1f64..30.0, -2.0f64..2.0, cd), 2..20), -180.0f64..0.0)
        .prop_map(|(rows, start)| {
            let mut a = start;
            rows.iter()
                .map(|(step, cl, cd)| {
                    a += step;
                    format!("{a:?},{cl:?},{cd:?}")
                })
                .collect::<Vec<_>>()
                .join("\n")
        });
    let csv =
        (csv_header, prop_oneof![prop::collection::vec(row, 0..12).prop_map(|r| r.join("\n")), increasing])
            .prop_map(|(h, rows)| format!("{h}\n{rows}\n"));
    let count = prop_oneof![
        (0u64..5).prop_map(|n| n.to_string()),
        Just("99999999999999".to_string()),
        Just("65".to_string())
    ];
    let c81_line = prop::collection::vec(number(), 1..6).prop_map(|v| v.join(" "));
    let c81 = (prop::collection::vec(count, 4), prop::collection::vec(c81_line, 0..12))
        .prop_map(|(c, lines)| format!("T {}\n{}\n", c.join(" "), lines.join("\n")));
    // A well-formed C81 table (counts that match), CL then CD.
    let c81_valid = (1usize..4, 2usize..7, -180.0f64..-10.0, 0.0f64..0.9).prop_map(|(nm, na, start, m0)| {
        let machs: Vec<String> = (0..nm).map(|k| format!("{:?}", m0 + 0.1 * k as f64)).collect();
        let mut t = format!("T {nm} {na} {nm} {na}\n");
        for coef in [1.0, 0.01] {
            t += &format!("{}\n", machs.join(" "));
            for k in 0..na {
                let a = start + k as f64 * (-start * 2.0 / (na - 1) as f64);
                let v: Vec<String> =
                    (0..nm).map(|j| format!("{:?}", coef * (1.0 + (k + j) as f64 / 10.0))).collect();
                t += &format!("{a:?} {}\n", v.join(" "));
            }
        }
        t
    });
    let text_line = prop::collection::vec(number(), 1..5).prop_map(|v| v.join(" "));
    let text = (number(), number(), prop::collection::vec(text_line, 0..12))
        .prop_map(|(re, mach, rows)| format!("airfoil\n{re}\n{mach}\n{}\n", rows.join("\n")));
    prop_oneof![2 => csv, 1 => c81, 1 => c81_valid, 1 => text].boxed()
}

/// Small tables in the formats `table_text` does not generate (AeroDyn with two tables,
/// XFOIL, XFLR5 CSV, CCBlade.jl radians), to be mutated.
const FORMAT_SAMPLES: [&str; 4] = [
    "! AirfoilInfo v1.01, comments, with commas\n\"DEFAULT\" InterpOrd ! x\n 2 NumTabs ! tables\n 0.1 Re ! millions\n 0 UserProp\n True InclUAdata\n -2 alpha0 ! UA\n 3 NumAlf ! rows\n! Alpha Cl Cd\n -10 -0.9 0.02 0\n 0 0.2 0.01 0\n 10 1.2 0.03 0\n 0.2 Re\n 0 UserProp\n False InclUAdata\n 3 NumAlf\n -10 -0.8 0.02\n 0 0.2 0.01\n 10 1.3 0.02\n",
    "\n       XFOIL         Version 6.99\n\n Calculated polar for: NACA 0012\n\n 1 1 Reynolds number fixed          Mach number fixed\n\n Mach =   0.000     Re =     0.200 e 6     Ncrit =   9.000\n\n   alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr\n  ------ -------- --------- --------- -------- -------- --------\n   0.000   0.0000   0.01018   0.00387   0.0000   0.9053   0.9053\n   4.000   0.4500   0.01100   0.00400  -0.0100   0.8000   0.9500\n  -4.000  -0.4500   0.01100   0.00400   0.0100   0.9500   0.8000\n",
    "xflr5 v6.47\n\n Calculated polar for: NACA 0012, smoothed\n\n Mach =   0.000     Re =     0.100 e 6     Ncrit =   9.000\n\nalpha,CL,CD,CDp,Cm,Top Xtr,Bot Xtr,Cpmin,Chinge,XCp\n -4.000,-0.4500, 0.01100, 0.00400, 0.0100,1.0000,0.0100,-1.0,0.0,0.25\n  0.000, 0.0000, 0.01000, 0.00400, 0.0000,1.0000,0.0100,-1.0,0.0,0.25\n  4.000, 0.4500, 0.01100, 0.00400,-0.0100,1.0000,0.0100,-1.0,0.0,0.25\n",
    "NACA 4412 w/ rotation\n1000000\n0\n-3.1415926535897931\t0\t0.0636\n0\t0.404\t0.0218\n3.1415926535897931\t0\t0.0001\n",
];

#[test]
fn polar_tables_read_or_fail_in_one_line() {
    let shipped =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/polars/naca0012v2.txt"))
            .unwrap();
    let offset = prop_oneof![3 => Just(0.0), 1 => -0.02f64..0.05, 1 => -1.0f64..1.0];
    let mut texts = vec![shipped];
    texts.extend(FORMAT_SAMPLES.map(String::from));
    // Mostly detected; an explicit format or radians now and then.
    let format = prop_oneof![4 => Just(None), 1 => prop::sample::select(TableFormat::SPELLINGS.iter().map(|(_, f)| *f).collect::<Vec<_>>()).prop_map(Some)];
    let unit = prop_oneof![4 => Just(AngleUnit::Deg), 1 => Just(AngleUnit::Rad)];
    let options = (offset, format, unit).prop_map(|(cd_offset, format, angle_unit)| ReadOptions {
        format,
        angle_unit,
        cd_offset,
    });
    let strategy = (prop_oneof![3 => table_text(), 2 => mutated(texts)], options);
    let tally = Tally::new();
    runner(1)
        .run(&strategy, |(text, options)| {
            match parse_table(Path::new("t.dat"), &text, &options) {
                Err(e) => {
                    tally.add(1);
                    let msg = e.to_string();
                    prop_assert!(!msg.contains('\n') && msg.starts_with("t.dat"), "{msg}");
                }
                Ok(t) => {
                    tally.add(0);
                    for a in [-3.2, -std::f64::consts::PI, -1.0, 0.0, 0.1, 1.0, std::f64::consts::PI, 7.0] {
                        for m in [0.0, 0.5, 3.0] {
                            let s = table_polar(&t, a, m, 1e5);
                            prop_assert!(
                                s.cl.is_finite() && s.cd.is_finite() && s.cd >= 0.0,
                                "{a} {m}: {s:?}\n{text}"
                            );
                        }
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    tally.report("polar tables", &["read", "refused"]);
}

#[test]
fn the_binary_exits_1_with_one_line_or_runs() {
    let dir = std::env::temp_dir().join(format!("rotorsweep-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let strategy = (sweep_text(true), prop::option::weighted(0.25, table_text()));
    let case = AtomicU64::new(0);
    let tally = Tally::new();
    runner(8)
        .run(&strategy, |(text, table)| {
            let here = dir.join(case.fetch_add(1, Ordering::Relaxed).to_string());
            std::fs::create_dir_all(&here).unwrap();
            let text = match &table {
                Some(t) => {
                    std::fs::write(here.join("t.csv"), t).unwrap();
                    text.replacen("[airfoil]\n", "[airfoil]\ntable = \"t.csv\"\n", 1)
                }
                None => text,
            };
            std::fs::write(here.join("sweep.toml"), &text).unwrap();
            let mut child = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
                .args(["run", "sweep.toml", "--backend", "cpu", "--quiet", "--out", "out"])
                .current_dir(&here)
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            let started = Instant::now();
            let status = loop {
                if let Some(s) = child.try_wait().unwrap() {
                    break s;
                }
                if started.elapsed() > Duration::from_secs(120) {
                    let _ = child.kill();
                    return Err(TestCaseError::fail(format!("a hang (120 s):\n{text}")));
                }
                std::thread::sleep(Duration::from_millis(5));
            };
            let stderr = std::io::read_to_string(child.stderr.take().unwrap()).unwrap();
            match status.code() {
                Some(0) => {
                    tally.add(0);
                    prop_assert!(here.join("out/summary.json").is_file(), "exit 0 without an output");
                }
                Some(1) => {
                    tally.add(1);
                    let errors: Vec<&str> = stderr.lines().filter(|l| !l.starts_with("notice:")).collect();
                    prop_assert!(errors.len() == 1 && errors[0].starts_with("Error: "), "{stderr}\n{text}");
                    prop_assert!(!here.join("out").exists(), "a failed run left an output:\n{text}");
                }
                other => return Err(TestCaseError::fail(format!("exit {other:?}: {stderr}\n{text}"))),
            }
            std::fs::remove_dir_all(&here).unwrap();
            Ok(())
        })
        .unwrap();
    tally.report("rotorsweep run", &["exit 0", "exit 1, one line"]);
    let _ = std::fs::remove_dir_all(&dir);
}
