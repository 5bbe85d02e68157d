//! Mission mode (`mode = "mission"`): each design hovers at its weight and cruises at
//! each cruise advance ratio in propulsive trim. The hover and cruise numbers are those
//! of hover-mode and forward-mode evaluations of the same rotor; the mission powers are
//! their documented weighted means; the Pareto front and the constrained optimum are what
//! a brute-force search over `points.csv` finds; bad `[mission]` input is one line naming
//! the key; the GPU path gives the same results and the same Pareto designs.

mod common;
use common::{evaluate, rel, sweep};
use rotorsweep::eval::Evaluator;
use rotorsweep::gpu::GpuEvaluator;
use rotorsweep::model::status::{self, cruise_flags, status_text};
use rotorsweep::sweep::parse::parse_str;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The UH-60-like rotor at 7,000 kg with f = 2.2 m^2 on a coarse disk; `axes` replaces
/// the default twist and solidity lines.
fn rotor(axes: &str) -> String {
    format!(
        r#"[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
{axes}
tip_speed_mps = 221.0
[operating]
weight_n = 68646.55
flat_plate_area_m2 = 2.2
[numerics]
radial_stations = 12
azimuth_stations = 16
"#
    )
}

const AXES: &str = "twist_deg = [-16.0, -8.0]\nsolidity = [0.06, 0.08]";

/// A mission sweep of `rotor(axes)` with `mission` as its `[mission]` table and `extra`
/// appended (an `[output]` table, say).
fn mission_text(axes: &str, mission: &str, extra: &str) -> String {
    format!("mode = \"mission\"\n{}[mission]\n{mission}\n{extra}", rotor(axes))
}

#[test]
fn hover_and_cruise_columns_are_the_hover_and_forward_evaluations_of_the_rotor() {
    let mission = sweep(&mission_text(
        AXES,
        "cruise_advance_ratios = [0.15, 0.3]\nhover_weight = 2.0\ncruise_weights = [1.0, 3.0]",
        "",
    ));
    assert_eq!((mission.output.objective.as_str(), mission.output.maximize), ("mission_power_kw", false));
    let m = evaluate(&mission);
    // The same rotor in hover mode: `[operating]` without the forward-flight key.
    let hover = evaluate(&sweep(&rotor(AXES).replace("flat_plate_area_m2 = 2.2\n", "")));
    let forward: Vec<_> = [0.15, 0.3]
        .iter()
        .map(|mu| {
            let text = rotor(AXES).replace("[operating]\n", &format!("[operating]\nadvance_ratio = {mu}\n"));
            evaluate(&sweep(&format!("mode = \"forward\"\n{text}")))
        })
        .collect();
    let close = |a: f64, b: f64| a == b || rel(a, b) < 1e-9;
    for (i, (r, h)) in m.iter().zip(&hover).enumerate() {
        assert_eq!(h.status & status::FAILED, 0, "design {i}: hover trims: {h:?}");
        assert!(rel(h.thrust_n, 68646.55) < 1e-9, "design {i}: hover trimmed to weight_n");
        for (a, b) in [
            (r.collective_deg, h.collective_deg),
            (r.ct, h.ct),
            (r.cp, h.cp),
            (r.figure_of_merit.unwrap(), h.figure_of_merit.unwrap()),
            (r.kappa.unwrap(), h.kappa.unwrap()),
            (r.power_kw, h.power_kw),
            (r.thrust_n, h.thrust_n),
            (r.stall_fraction, h.stall_fraction),
        ] {
            assert!(close(a, b), "design {i}: mission {a} vs hover {b}");
        }
        assert!(r.forward.is_none(), "design {i}: the forward columns stay empty");
        let mr = r.mission.expect("mission outputs");
        assert!(mr.cruise_point(1).is_some() && mr.cruise_point(2).is_none(), "two cruise points");
        let mut bits = h.status;
        for (k, f) in forward.iter().enumerate() {
            let f = &f[i];
            assert!(rel(f.thrust_n, 68646.55) < 1e-8, "design {i}: cruise {k} trimmed to the weight");
            assert!(close(mr.cruise_point(k).unwrap(), f.power_kw), "design {i}: cruise {k} power");
            bits |= cruise_flags(f.status);
        }
        assert_eq!(mr.cruise_point(2), None);
        assert_eq!(r.status, bits, "design {i}: {} vs {}", status_text(r.status), status_text(bits));
        // The documented weighted means: cruise over the cruise weights, mission over all.
        let (p1, p2) = (forward[0][i].power_kw, forward[1][i].power_kw);
        assert!(close(mr.cruise_power_kw, (1.0 * p1 + 3.0 * p2) / 4.0), "design {i}: cruise power");
        assert!(close(mr.mission_power_kw, (2.0 * h.power_kw + p1 + 3.0 * p2) / 6.0), "design {i}: mission");
    }
}

#[test]
fn a_cruise_point_that_does_not_trim_fails_the_design_with_finite_numbers() {
    // Solidity 0.035 lifts 7,000 kg in hover but not at mu = 0.35 (retreating-blade stall).
    let s = sweep(&mission_text(
        "twist_deg = -12.0\nsolidity = [0.035, 0.06]",
        "cruise_advance_ratios = [0.2, 0.35]",
        "",
    ));
    let rs = evaluate(&s);
    let (thin, normal) = (&rs[0], &rs[1]);
    assert_eq!(
        thin.status & (status::THRUST_UNREACHABLE | status::NOT_CONVERGED),
        0,
        "hover trims: {thin:?}"
    );
    assert_ne!(thin.status & status::CRUISE_NOT_CONVERGED, 0, "{}", status_text(thin.status));
    assert_ne!(thin.status & status::FAILED, 0, "a cruise failure fails the design");
    assert_eq!(normal.status & status::FAILED, 0, "{}", status_text(normal.status));
    for r in &rs {
        let m = r.mission.unwrap();
        let (c1, c2) = (m.cruise_point(0).unwrap(), m.cruise_point(1).unwrap());
        assert!([m.cruise_power_kw, m.mission_power_kw, c1, c2].iter().all(|v| v.is_finite()));
    }
}

fn bin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorsweep")).args(args).output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorsweep-mission-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `text` through the binary (CPU path) into `dir/out`, with `args` added.
fn run_text(dir: &Path, text: &str, args: &[&str]) -> (PathBuf, Output) {
    let file = dir.join("sweep.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let mut all = vec!["run", file.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let o = bin(&all);
    (out, o)
}

/// A CSV file as its header and its rows (fields as text).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rd = csv::Reader::from_path(path).unwrap();
    let header = rd.headers().unwrap().iter().map(str::to_string).collect();
    let rows = rd.records().map(|r| r.unwrap().iter().map(str::to_string).collect()).collect();
    (header, rows)
}

/// The Pareto test grid: one solidity too low to cruise at mu = 0.35, one above the
/// blade-loading constraint (CT/sigma 0.13 > 0.12), and designs that trade hover figure
/// of merit against cruise power along twist.
const PARETO_GRID: &str =
    "twist_deg = { from = -22.0, to = -4.0, steps = 10 }\ntaper = [0.6, 1.0]\nsolidity = [0.035, 0.042, 0.05, 0.06]";
const PARETO_MISSION: &str =
    "cruise_advance_ratios = [0.2, 0.35]\nhover_weight = 1.0\ncruise_weights = [2.0, 1.0]";
const PARETO_OUTPUT: &str = "[output]\ntop = 5\nconstraints = { ct_over_sigma_max = 0.12 }\n";

/// (figure of merit, cruise power, design index) of the feasible rows of `points.csv`:
/// no failure flag and CT/sigma <= 0.12.
fn feasible(header: &[String], rows: &[Vec<String>]) -> Vec<(f64, f64, u64)> {
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    let (fm, kw, loading, st, idx) = (
        col("figure_of_merit"),
        col("cruise_power_kw"),
        col("ct_over_sigma"),
        col("status"),
        col("design_index"),
    );
    let failed = ["thrust_unreachable", "not_converged", "cruise_not_converged"];
    rows.iter()
        .filter(|r| !r[st].split('|').any(|f| failed.contains(&f)))
        .filter(|r| r[loading].parse::<f64>().unwrap() <= 0.12)
        .map(|r| (r[fm].parse().unwrap(), r[kw].parse().unwrap(), r[idx].parse().unwrap()))
        .collect()
}

/// Whether `a` dominates `b`: at least as good in both (FM up, cruise power down), better in one.
fn dominates(a: (f64, f64, u64), b: (f64, f64, u64)) -> bool {
    a.0 >= b.0 && a.1 <= b.1 && (a.0 > b.0 || a.1 < b.1)
}

#[test]
fn the_pareto_front_is_the_non_dominated_set_of_points_csv() {
    let dir = scratch("pareto");
    let (out, o) =
        run_text(&dir, &mission_text(PARETO_GRID, PARETO_MISSION, PARETO_OUTPUT), &["--backend", "cpu"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&out.join("points.csv"));
    assert!(!String::from_utf8_lossy(&std::fs::read(out.join("points.csv")).unwrap()).contains("NaN"));
    let statuses: Vec<&str> = rows.iter().map(|r| r[header.len() - 2].as_str()).collect();
    assert!(statuses.iter().any(|s| s.contains("cruise_not_converged")), "the grid holds cruise failures");
    let all = feasible(&header, &rows);
    assert!(all.len() > 10 && all.len() < rows.len(), "{} feasible of {}", all.len(), rows.len());

    let (pheader, front_rows) = read_csv(&out.join("pareto.csv"));
    let (oheader, _) = read_csv(&out.join("optimum.csv"));
    assert_eq!(pheader, oheader, "pareto.csv has the columns of optimum.csv");
    assert_eq!(pheader, header);
    let by_index: HashMap<&str, &Vec<String>> = rows.iter().map(|r| (r[r.len() - 1].as_str(), r)).collect();
    for r in &front_rows {
        assert_eq!(&by_index[r[r.len() - 1].as_str()], &r, "a front row is its points.csv row");
    }
    let front = feasible(&pheader, &front_rows);
    assert_eq!(front.len(), front_rows.len(), "every front design is feasible");
    assert!(front.len() >= 3, "a front, not a single best design: {front:?}");
    assert!(
        front.windows(2).all(|w| w[0].1 < w[1].1 && w[0].0 < w[1].0),
        "by increasing cruise power: {front:?}"
    );
    for &p in &front {
        assert!(!all.iter().any(|&q| dominates(q, p)), "front point {p:?} is dominated");
    }
    for &q in &all {
        let covered = front.iter().any(|&p| dominates(p, q) || (p.0 == q.0 && p.1 == q.1 && p.2 <= q.2));
        assert!(covered, "feasible design {q:?} is neither dominated by nor equal to a front point");
    }

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["mode"], "mission");
    let files: Vec<&str> = summary["files"].as_array().unwrap().iter().map(|f| f.as_str().unwrap()).collect();
    assert!(
        files.contains(&"pareto.csv") && files.contains(&"pareto.png") && files.contains(&"pareto.svg"),
        "{files:?}"
    );
    assert_eq!(summary["pareto"]["points"].as_u64(), Some(front.len() as u64));
    assert_eq!(summary["mission"]["cruise_advance_ratios"], serde_json::json!([0.2, 0.35]));
    let png =
        png::Decoder::new(std::io::BufReader::new(std::fs::File::open(out.join("pareto.png")).unwrap()));
    let info = png.read_info().unwrap();
    assert_eq!((info.info().width, info.info().height), (1600, 1200));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sharded_mission_runs_merge_to_the_same_front() {
    let dir = scratch("shards");
    let text = mission_text(PARETO_GRID, PARETO_MISSION, PARETO_OUTPUT);
    let (whole, o) = run_text(&dir, &text, &["--backend", "cpu"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = dir.join("sweep.toml");
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| {
            let out = dir.join(format!("shard-{i}"));
            let o = bin(&[
                "run",
                file.to_str().unwrap(),
                "--backend",
                "cpu",
                "--quiet",
                "--shard",
                &format!("{i}/3"),
                "--out",
                out.to_str().unwrap(),
            ]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            out
        })
        .collect();
    let merged = dir.join("merged");
    let mut args = vec!["merge".to_string(), "--out".into(), merged.display().to_string()];
    args.extend(shards.iter().rev().map(|s| s.display().to_string()));
    let o = bin(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["pareto.csv", "optimum.csv", "points.csv", "pareto.png", "pareto.svg"] {
        assert!(
            std::fs::read(whole.join(f)).unwrap() == std::fs::read(merged.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn max_figure_of_merit_under_a_cruise_power_bound_is_the_brute_force_pick() {
    // The bound: halfway from the least cruise power to that of the best hover design,
    // so that it binds.
    let unbounded = sweep(&mission_text(PARETO_GRID, PARETO_MISSION, ""));
    let ok: Vec<(f64, f64)> = evaluate(&unbounded)
        .iter()
        .filter(|r| r.status & status::FAILED == 0)
        .map(|r| (r.figure_of_merit.unwrap(), r.mission.unwrap().cruise_power_kw))
        .collect();
    let least = ok.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let best_fm = ok.iter().max_by(|a, b| a.0.total_cmp(&b.0)).unwrap().1;
    let bound = (least + best_fm) / 2.0;
    let output = format!(
        "[output]\ntop = 3\nobjective = \"max:figure_of_merit\"\nconstraints = {{ cruise_power_kw_max = {bound:?} }}\n"
    );
    let dir = scratch("objective");
    let (out, o) = run_text(&dir, &mission_text(PARETO_GRID, PARETO_MISSION, &output), &["--backend", "cpu"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&out.join("points.csv"));
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    let (fm, kwc, st, idx) =
        (col("figure_of_merit"), col("cruise_power_kw"), col("status"), col("design_index"));
    let failed = ["thrust_unreachable", "not_converged", "cruise_not_converged"];
    let ok: Vec<(f64, f64, u64)> = rows
        .iter()
        .filter(|r| !r[st].split('|').any(|f| failed.contains(&f)))
        .map(|r| (r[fm].parse().unwrap(), r[kwc].parse().unwrap(), r[idx].parse().unwrap()))
        .collect();
    let best = |within: bool| {
        ok.iter()
            .filter(|r| !within || r.1 <= bound)
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.2.cmp(&a.2)))
            .copied()
            .unwrap()
    };
    let (pick, free) = (best(true), best(false));
    assert!(free.1 > bound, "the bound binds: the unconstrained best {free:?} exceeds {bound}");
    let (_, optimum) = read_csv(&out.join("optimum.csv"));
    assert_eq!(
        optimum[0][idx].parse::<u64>().unwrap(),
        pick.2,
        "optimum {:?} vs brute force {pick:?}",
        optimum[0]
    );
    assert!(optimum.iter().all(|r| r[kwc].parse::<f64>().unwrap() <= bound));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_mission_input_is_one_line_naming_the_key() {
    let m = "cruise_advance_ratios = [0.2, 0.3]";
    let bad: Vec<(String, &str)> = vec![
        (mission_text(AXES, "hover_weight = 1.0", ""), "mission.cruise_advance_ratios"),
        (format!("mode = \"mission\"\n{}", rotor(AXES)), "mission.cruise_advance_ratios"),
        (mission_text(AXES, "cruise_advance_ratios = [0.0, 0.3]", ""), "mission.cruise_advance_ratios"),
        (mission_text(AXES, "cruise_advance_ratios = [1.5]", ""), "mission.cruise_advance_ratios"),
        (mission_text(AXES, "cruise_advance_ratios = []", ""), "mission.cruise_advance_ratios"),
        (
            mission_text(AXES, "cruise_advance_ratios = [0.1, 0.2, 0.3, 0.4, 0.5]", ""),
            "mission.cruise_advance_ratios",
        ),
        (mission_text(AXES, "cruise_advance_ratios = \"fast\"", ""), "mission.cruise_advance_ratios"),
        (mission_text(AXES, &format!("{m}\ncruise_weights = [1.0]"), ""), "mission.cruise_weights"),
        (mission_text(AXES, &format!("{m}\ncruise_weights = [-1.0, 1.0]"), ""), "mission.cruise_weights"),
        (mission_text(AXES, &format!("{m}\ncruise_weights = [0.0, 0.0]"), ""), "mission.cruise_weights"),
        (mission_text(AXES, &format!("{m}\nhover_weight = -0.5"), ""), "mission.hover_weight"),
        (mission_text(AXES, &format!("{m}\nhover_weight = \"long\""), ""), "mission.hover_weight"),
        (mission_text(AXES, &format!("{m}\ncruise_speed_mps = 60.0"), ""), "mission.cruise_speed_mps"),
        (format!("{}[mission]\n{m}\n", rotor(AXES).replace("flat_plate_area_m2 = 2.2\n", "")), "mission"),
        (mission_text(AXES, m, "").replace("flat_plate_area_m2 = 2.2\n", ""), "operating.flat_plate_area_m2"),
        (
            mission_text(AXES, m, "").replace("[operating]\n", "[operating]\ndisk_angle_deg = 2.0\n"),
            "operating.disk_angle_deg",
        ),
        (
            mission_text(AXES, m, "").replace("[operating]\n", "[operating]\nadvance_ratio = 0.2\n"),
            "operating.advance_ratio",
        ),
        (
            mission_text(AXES, m, "").replace("weight_n = 68646.55", "collective_deg = 8.0"),
            "operating.collective_deg",
        ),
        (
            mission_text(AXES, m, "").replace("[operating]\n", "[operating]\nclimb_speed_mps = 2.0\n"),
            "operating.climb_speed_mps",
        ),
        (
            mission_text(AXES, m, "").replace("[operating]\n", "[operating]\nswirl = true\n"),
            "operating.swirl",
        ),
        (mission_text(AXES, m, "[output]\nobjective = \"min:cruise3_power_kw\"\n"), "output.objective"),
        (
            mission_text(AXES, m, "[output]\nconstraints = { l_over_de_min = 4.0 }\n"),
            "output.constraints.l_over_de_min",
        ),
        (
            format!(
                "{}[output]\nobjective = \"min:mission_power_kw\"\n",
                rotor(AXES).replace("flat_plate_area_m2 = 2.2\n", "")
            ),
            "output.objective",
        ),
    ];
    for (text, key) in &bad {
        let e = parse_str(Path::new("bad.toml"), text).expect_err(text).to_string();
        assert!(e.contains("bad.toml") && e.contains(&format!("`{key}`")) && !e.contains('\n'), "{key}: {e}");
    }
    // Through the binary: exit 1, one line with file, line and key, no output folder.
    let dir = scratch("bad");
    let (out, o) = run_text(
        &dir,
        &mission_text(AXES, "cruise_advance_ratios = [0.2, 0.3]\ncruise_weights = [1.0]", ""),
        &["--backend", "cpu"],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("sweep.toml:17:") && stderr.contains("mission.cruise_weights"), "{stderr}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mission_mode_on_the_gpu_path_matches_the_cpu_path_and_finds_the_same_pareto_designs() {
    let Some(ctx) = common::gpu_context("GPU mission comparison") else { return };
    let axes = "twist_deg = { from = -20.0, to = -8.0, steps = 4 }\nsolidity = [0.06, 0.07, 0.08]\ntaper = [1.0, 0.7]";
    let text = mission_text(
        axes,
        "cruise_advance_ratios = [0.2, 0.3]\nhover_weight = 0.2\ncruise_weights = [0.5, 0.3]",
        "",
    );
    let s = sweep(&text);
    let cpu = evaluate(&s);
    let mut gpu = Vec::new();
    GpuEvaluator::new(ctx)
        .evaluate(&s, 0..s.len(), &mut |_, chunk| {
            gpu.extend_from_slice(chunk);
            Ok(())
        })
        .expect("the GPU path evaluates mission sweeps");
    assert_eq!(gpu.len(), cpu.len());
    for (i, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
        assert_eq!(status_text(g.status), status_text(c.status), "design {i}");
        let (cm, gm) = (c.mission.expect("mission outputs"), g.mission.expect("mission outputs"));
        for (what, a, b) in [
            ("hover power", g.power_kw, c.power_kw),
            ("cruise power", gm.cruise_power_kw, cm.cruise_power_kw),
            ("mission power", gm.mission_power_kw, cm.mission_power_kw),
        ] {
            assert!(rel(a, b) < 1e-3, "design {i}: {what} {a} (GPU) vs {b} (CPU)");
        }
        let (cf, gf) = (c.figure_of_merit.unwrap(), g.figure_of_merit.unwrap());
        assert!((cf - gf).abs() < 1e-4, "design {i}: FM {gf} (GPU) vs {cf} (CPU)");
    }
    // Through the binary: the same Pareto designs on both paths.
    let front = |backend: &str| {
        let dir = scratch(&format!("pareto-{backend}"));
        let (out, o) = run_text(&dir, &text, &["--backend", backend]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (header, rows) = read_csv(&out.join("pareto.csv"));
        let k = header.iter().position(|h| h == "design_index").expect("design_index column");
        let _ = std::fs::remove_dir_all(&dir);
        rows.iter().map(|r| r[k].clone()).collect::<Vec<_>>()
    };
    let (on_cpu, on_gpu) = (front("cpu"), front("gpu"));
    assert!(!on_cpu.is_empty());
    assert_eq!(on_gpu, on_cpu, "Pareto designs (GPU vs CPU)");
}
