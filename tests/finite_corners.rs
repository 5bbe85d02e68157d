//! Finite everywhere: every numeric key at the smallest and the largest value the parser
//! accepts (the documented bounds of `Param::range`), one key at a time, in hover
//! (trimmed and at a fixed collective) and in forward flight, gives finite numbers in
//! every output column on the CPU path and on the GPU path, with the same failure flags
//! on both; the mission weights at their bounds give finite mission powers.

mod common;

use rotorsweep::cpu::evaluator::CpuEvaluator;
use rotorsweep::eval::{Evaluator, Precision};
use rotorsweep::gpu::GpuEvaluator;
use rotorsweep::model::atmosphere::isa;
use rotorsweep::model::params::Param;
use rotorsweep::model::schema::DesignResult;
use rotorsweep::model::status::{status_text, FAILED};
use rotorsweep::output::rows::{fill_row, header};
use rotorsweep::sweep::parse::parse_str;
use rotorsweep::sweep::Sweep;
use std::collections::BTreeMap;
use std::path::Path;

/// The sweep's base: section -> key -> value text.
type Keys = BTreeMap<&'static str, BTreeMap<String, String>>;

fn hover(control: &str) -> Keys {
    let mut k = Keys::new();
    let rotor = [("radius_m", "8.0"), ("blades", "4"), ("solidity", "0.08"), ("tip_speed_mps", "220.0")];
    k.insert("rotor", rotor.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect());
    k.insert("airfoil", BTreeMap::new());
    let (key, value) = control.split_once('=').unwrap();
    k.insert("operating", [(key.trim().to_string(), value.trim().to_string())].into());
    k.insert("numerics", [("radial_stations".to_string(), "10".to_string())].into());
    k
}

fn forward() -> Keys {
    let mut k = hover("thrust_coefficient = 0.006");
    let op = k.get_mut("operating").unwrap();
    op.insert("flat_plate_area_m2".into(), "2.0".into());
    op.insert("advance_ratio".into(), "0.2".into());
    let numerics = k.get_mut("numerics").unwrap();
    numerics.insert("radial_stations".into(), "6".into());
    numerics.insert("azimuth_stations".into(), "8".into());
    k
}

fn text(mode: &str, keys: &Keys) -> String {
    let mut t = format!("mode = \"{mode}\"\n");
    for (section, values) in keys {
        t.push_str(&format!("[{section}]\n"));
        for (k, v) in values {
            t.push_str(&format!("{k} = {v}\n"));
        }
    }
    t
}

/// The smallest and the largest accepted value of `p` (for a weight or a disk loading:
/// on the base rotor, where they are bounded as a thrust coefficient).
fn corners(p: Param) -> [f64; 2] {
    let r = p.range();
    if matches!(p, Param::WeightN | Param::DiskLoadingNm2) {
        let ct = Param::ThrustCoefficient.range();
        let area = if p == Param::WeightN { std::f64::consts::PI * 64.0 } else { 1.0 };
        let scale = isa(0.0).0 * area * 220.0 * 220.0;
        // Just inside: the parser's bound is on the rounded product.
        return [(ct.min * scale * (1.0 + 1e-9)).max(r.min), (ct.max * scale * (1.0 - 1e-9)).min(r.max)];
    }
    let step = |v: f64, up: bool| {
        if v == 0.0 {
            if up {
                f64::MIN_POSITIVE
            } else {
                -f64::MIN_POSITIVE
            }
        } else if (v > 0.0) == up {
            f64::from_bits(v.to_bits() + 1)
        } else {
            f64::from_bits(v.to_bits() - 1)
        }
    };
    let lo = if r.min_exclusive { step(r.min, true) } else { r.min };
    let hi = if r.max_exclusive { step(r.max, false) } else { r.max };
    [lo, hi]
}

/// The sweeps that put `p` at its corners, with the mode each runs in.
fn cases(p: Param) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for v in corners(p) {
        let value = format!("{v:?}");
        let section = p.section().name();
        let set = |mut k: Keys, extra: &[(&str, &str)]| {
            let s = k.get_mut(section).unwrap();
            s.insert(p.key().to_string(), value.clone());
            for (a, b) in extra {
                s.insert(a.to_string(), b.to_string());
            }
            k
        };
        let targets = [Param::ThrustCoefficient, Param::WeightN, Param::DiskLoadingNm2, Param::CollectiveDeg];
        let bases: Vec<(&str, Keys)> = match p {
            _ if targets.contains(&p) => {
                vec![("hover", hover(&format!("{} = {value}", p.key())))]
            }
            Param::DensityKgm3 => {
                vec![("hover", set(hover("thrust_coefficient = 0.006"), &[("sound_speed_mps", "340.0")]))]
            }
            Param::SoundSpeedMps => {
                vec![("hover", set(hover("thrust_coefficient = 0.006"), &[("density_kgm3", "1.2")]))]
            }
            Param::ViscosityPaS => {
                let given = [("density_kgm3", "1.2"), ("sound_speed_mps", "340.0")];
                vec![("hover", set(hover("thrust_coefficient = 0.006"), &given))]
            }
            // |climb speed| <= 10 tip speeds: at the largest tip speed, the key's own bounds.
            Param::ClimbSpeedMps => {
                let mut k = set(hover("collective_deg = 8.0"), &[]);
                k.get_mut("rotor").unwrap().insert("tip_speed_mps".into(), "2000.0".into());
                let mut t = set(hover("thrust_coefficient = 0.006"), &[]);
                t.get_mut("rotor").unwrap().insert("tip_speed_mps".into(), "2000.0".into());
                vec![("hover", k), ("hover", t)]
            }
            Param::AdvanceRatio => vec![("forward", set(forward(), &[]))],
            // f <= the disk area: the largest f on a rotor of 60 m (11,310 m^2).
            Param::FlatPlateAreaM2 => {
                let mut k = set(forward(), &[]);
                k.get_mut("rotor").unwrap().insert("radius_m".into(), "60.0".into());
                vec![("forward", k)]
            }
            // f <= the disk area: the smallest rotor flies with f at a hundredth of its disk.
            Param::RadiusM => {
                let f = format!("{:?}", (0.01 * std::f64::consts::PI * v * v).min(2.0));
                let mut k = set(forward(), &[]);
                k.get_mut("operating").unwrap().insert("flat_plate_area_m2".into(), f);
                vec![
                    ("hover", set(hover("thrust_coefficient = 0.006"), &[])),
                    ("hover", set(hover("collective_deg = 8.0"), &[])),
                    ("forward", k),
                ]
            }
            Param::DiskAngleDeg => {
                let mut k = forward();
                k.get_mut("operating").unwrap().remove("flat_plate_area_m2");
                vec![("forward", set(k, &[]))]
            }
            // The drag polar must stay >= 0 (cd1^2 <= 4 cd0 cd2 about): cd0 = 0 without
            // cd1, cd1 = +-1 with a large cd0.
            _ => {
                let extra: &[(&str, &str)] = match p {
                    Param::Cd0 => &[("cd1", "0.0")],
                    Param::Cd1 => &[("cd0", "0.5")],
                    _ => &[],
                };
                vec![
                    ("hover", set(hover("thrust_coefficient = 0.006"), extra)),
                    ("hover", set(hover("collective_deg = 8.0"), extra)),
                    ("forward", set(forward(), extra)),
                ]
            }
        };
        for (mode, keys) in bases {
            out.push((format!("{}.{} = {value} ({mode})", section, p.key()), text(mode, &keys)));
        }
    }
    out
}

fn results(ev: &mut dyn Evaluator, s: &Sweep) -> anyhow::Result<Vec<DesignResult>> {
    let mut all = Vec::new();
    ev.evaluate(s, 0..s.len(), &mut |_, chunk| {
        all.extend_from_slice(chunk);
        Ok(())
    })?;
    Ok(all)
}

/// The non-finite fields of every row, as `column = value`.
fn non_finite(s: &Sweep, rows: &[DesignResult], precision: Precision) -> Vec<String> {
    let names = header(s);
    let mut bad = Vec::new();
    let mut fields = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        fill_row(&mut fields, s, i as u64, r, precision);
        for (name, f) in names.iter().zip(&fields) {
            if f.parse::<f64>().is_ok_and(|v| !v.is_finite()) {
                bad.push(format!("{name} = {f}"));
            }
        }
    }
    bad
}

#[test]
fn every_key_at_its_bounds_gives_finite_numbers_on_both_paths() {
    let mut gpu = common::gpu_context("finite corners on the GPU path").map(GpuEvaluator::new);
    let mut failures = Vec::new();
    let (mut runs, mut refused) = (0, 0);
    for &p in Param::ALL {
        for (label, text) in cases(p) {
            let s = parse_str(Path::new("corner.toml"), &text)
                .unwrap_or_else(|e| panic!("{label}: the corner must be accepted: {e}\n{text}"));
            let cpu = results(&mut CpuEvaluator::default(), &s).unwrap();
            let bad = non_finite(&s, &cpu, Precision::F64);
            if !bad.is_empty() {
                failures.push(format!("{label}, CPU: {}", bad.join(", ")));
            }
            runs += 1;
            let Some(ev) = gpu.as_mut() else { continue };
            // llvmpipe ends long forward-flight loops early; the GPU path refuses those
            // chunks (docs/gpu.md, "Forward flight on the GPU path"): nothing to compare.
            let gpu_rows = match results(ev, &s) {
                Ok(rows) => rows,
                Err(e) if e.to_string().contains("loops early") => {
                    refused += 1;
                    continue;
                }
                Err(e) => panic!("{label}: {e:#}"),
            };
            let bad = non_finite(&s, &gpu_rows, Precision::F32);
            if !bad.is_empty() {
                failures.push(format!("{label}, GPU: {}", bad.join(", ")));
            }
            // The same failures (a warning may differ at a corner: a station within
            // f32 rounding of a stall angle).
            for (c, g) in cpu.iter().zip(&gpu_rows) {
                if c.status & FAILED != g.status & FAILED {
                    failures.push(format!(
                        "{label}: status {} on the CPU path, {} on the GPU path",
                        status_text(c.status),
                        status_text(g.status)
                    ));
                }
            }
        }
    }
    assert!(runs > 100, "{runs} corner sweeps");
    assert!(refused * 4 < runs, "{refused} of {runs} refused by the GPU adapter");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn mission_weights_at_their_bounds_give_finite_powers() {
    let base = text("mission", &{
        let mut k = forward();
        k.get_mut("operating").unwrap().remove("advance_ratio");
        k
    });
    let max = rotorsweep::model::mission::MAX_WEIGHT;
    for (hover_weight, cruise) in [(0.0, format!("[{max:?}, {max:?}]")), (max, "[0.0, 1e-300]".to_string())] {
        let text = format!(
            "{base}[mission]\ncruise_advance_ratios = [0.2, 0.3]\nhover_weight = {hover_weight:?}\ncruise_weights = {cruise}\n"
        );
        let s = parse_str(Path::new("mission.toml"), &text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let rows = results(&mut CpuEvaluator::default(), &s).unwrap();
        let bad = non_finite(&s, &rows, Precision::F64);
        assert!(bad.is_empty(), "hover_weight {hover_weight}, cruise_weights {cruise}: {}", bad.join(", "));
    }
}
