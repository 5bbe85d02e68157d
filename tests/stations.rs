//! `stations.csv` and the disk figures (docs/outputs.md): the rows are the stations of
//! `optimum.csv`'s designs, in its order, and integrate back to each design's CT and CP
//! (CPU path to 1e-9 relative; after a GPU run to the f32 tolerance); the best forward
//! design's disk renders with its reverse-flow region where `r < -mu sin psi`.
//!
//! Adapter policy as in `tests/gpu_vs_cpu.rs` (lavapipe in CI; skipped loudly without an
//! adapter unless `ROTORSWEEP_REQUIRE_GPU=1`).

mod common;
use common::{gpu_context, sweep};
use rotorsweep::cpu::forward::disk::FlightCase;
use rotorsweep::cpu::forward::spanwise::forward_stations;
use rotorsweep::model::atmosphere::isa;
use rotorsweep::output::png::disk::REVERSE_FLOW;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A hover FM map: twist x solidity, trimmed, tip and hub loss and swirl.
const HOVER: &str = r#"name = "stations hover"
mode = "hover"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
twist_deg = [-16.0, -8.0, 0.0]
taper = [1.0, 0.7]
solidity = [0.06, 0.09]
tip_speed_mps = 221.0
[operating]
thrust_coefficient = 0.0065
hub_loss = true
swirl = true
[numerics]
radial_stations = 24
[output]
top = 5
"#;

/// Level flight at two advance ratios, with reverse flow on the retreating side.
const FORWARD: &str = r#"name = "stations forward"
mode = "forward"
[rotor]
radius_m = 8.18
blades = 4
root_cutout = 0.15
twist_deg = [-12.0, -6.0]
solidity = 0.0826
tip_speed_mps = 221.0
lock_number = 8.0
[operating]
weight_n = 68646.55
advance_ratio = [0.25, 0.35]
flat_plate_area_m2 = 2.2
[numerics]
radial_stations = 12
azimuth_stations = 24
[output]
top = 3
"#;

/// A CSV file as its header and rows of cells.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|rec| rec.unwrap().iter().map(String::from).collect()).collect();
    (header, rows)
}

/// Runs `text` on `backend` into a fresh folder named `name`; returns it.
fn run(name: &str, text: &str, backend: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorsweep-stations-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sweep.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--backend",
            backend,
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

/// Checks `stations.csv` in `out` against `optimum.csv`: the same designs in the same
/// order, `stations` rows each, and the integrals within `tol`; returns the largest
/// relative errors of CT and CP.
fn integrals_match(out: &Path, stations: usize, tol: f64) -> (f64, f64) {
    let (oh, orows) = read_csv(&out.join("optimum.csv"));
    let col = |h: &[String], n: &str| h.iter().position(|c| c == n).unwrap_or_else(|| panic!("no {n}"));
    let (o_index, o_ct, o_cp) = (col(&oh, "design_index"), col(&oh, "ct"), col(&oh, "cp"));
    let (sh, srows) = read_csv(&out.join("stations.csv"));
    let (s_index, dr, dct, dcp) =
        (col(&sh, "design_index"), col(&sh, "dr"), col(&sh, "dct_dr"), col(&sh, "dcp_dr"));
    assert!(!orows.is_empty(), "no optimum");
    assert_eq!(srows.len(), orows.len() * stations, "one row per station of every optimum design");
    let mut sums: HashMap<String, (f64, f64)> = HashMap::new();
    let mut order: Vec<String> = Vec::new();
    for row in &srows {
        let num = |i: usize| row[i].parse::<f64>().unwrap();
        if order.last() != Some(&row[s_index]) {
            order.push(row[s_index].clone());
        }
        let s = sums.entry(row[s_index].clone()).or_default();
        s.0 += num(dct) * num(dr);
        s.1 += num(dcp) * num(dr);
    }
    let optimum: Vec<String> = orows.iter().map(|r| r[o_index].clone()).collect();
    assert_eq!(order, optimum, "stations.csv holds optimum.csv's designs, in its order, each once");
    let (mut worst_ct, mut worst_cp) = (0.0f64, 0.0f64);
    for row in &orows {
        let (ct, cp) = (row[o_ct].parse::<f64>().unwrap(), row[o_cp].parse::<f64>().unwrap());
        let (sct, scp) = sums[&row[o_index]];
        let (ect, ecp) = ((sct - ct).abs() / ct.abs(), (scp - cp).abs() / cp.abs());
        assert!(ect <= tol && ecp <= tol, "design {}: CT {sct} vs {ct}, CP {scp} vs {cp}", row[o_index]);
        (worst_ct, worst_cp) = (worst_ct.max(ect), worst_cp.max(ecp));
    }
    // columns.csv lists every column of stations.csv.
    let (_, crows) = read_csv(&out.join("columns.csv"));
    for name in &sh {
        assert!(
            crows.iter().any(|r| &r[0] == name && r[4].split(' ').any(|f| f == "stations.csv")),
            "columns.csv misses {name} of stations.csv"
        );
    }
    (worst_ct, worst_cp)
}

#[test]
fn hover_stations_integrate_to_ct_and_cp() {
    let out = run("hover", HOVER, "cpu");
    let (ct, cp) = integrals_match(&out, 24, 1e-9);
    eprintln!("hover, CPU: largest relative error of the integral CT {ct:.2e}, CP {cp:.2e}");
    // Swirl is on: a' = swirl_ratio / r is k / (1 + k), k = sigma cl / (8 r F cos phi)
    // (docs/physics.md, "Swirl"), from the row's own values; the angle identity
    // alpha = twist - phi.
    let (h, rows) = read_csv(&out.join("stations.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    for row in &rows {
        let v = |n: &str| row[col(n)].parse::<f64>().unwrap();
        let (r, phi) = (v("r"), v("phi_deg").to_radians());
        let sigma = 4.0 * v("chord_m") / (std::f64::consts::PI * 8.18);
        let k = sigma * v("cl") / (8.0 * r * v("loss_factor") * phi.cos());
        let a_prime = v("swirl_ratio") / r;
        assert!(a_prime > 0.0 && (a_prime - k / (1.0 + k)).abs() < 1e-8, "a' {a_prime} vs {}", k / (1.0 + k));
        assert!((v("alpha_deg") - (v("twist_deg") - v("phi_deg"))).abs() < 1e-9);
        assert!(v("loss_factor") > 0.0 && v("loss_factor") <= 1.0);
        // Re by hand: ISA sea level, W = M a, mu = 1.7894e-5 Pa s (Sutherland at 288.15 K).
        let (rho, a) = isa(0.0);
        let re = rho * v("mach") * a * v("chord_m") / 1.7894e-5;
        assert!((v("re") / re - 1.0).abs() < 1e-4, "re {} vs {re}", v("re"));
    }
}

#[test]
fn forward_stations_integrate_and_the_disk_renders() {
    let out = run("forward", FORWARD, "cpu");
    let (ct, cp) = integrals_match(&out, 12, 1e-9);
    eprintln!("forward, CPU: largest relative error of the integral CT {ct:.2e}, CP {cp:.2e}");
    for f in ["disk_alpha_deg.png", "disk_alpha_deg.svg", "disk_cl.png", "disk_cl.svg"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(out.join("disk_alpha_deg.png")).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1600, 1200));
    let channels = info.line_size / info.width as usize;
    // The reverse-flow grey, above the legend, lies on the retreating (left) side.
    let (mut left, mut right) = (0u32, 0u32);
    for y in 0..1000usize {
        for x in 0..info.width as usize {
            let p = &buf[y * info.line_size + x * channels..][..3];
            if p == REVERSE_FLOW {
                if x < 800 {
                    left += 1;
                } else {
                    right += 1;
                }
            }
        }
    }
    assert!(left > 500 && right * 20 < left, "reverse-flow pixels: {left} left, {right} right");
}

/// The disk's reverse-flow elements (UT < 0) are exactly those inside the circle
/// `r < -mu sin psi`, and there are some.
#[test]
fn the_disk_reverse_flow_region_is_the_circle() {
    let s = sweep(FORWARD);
    let settings = s.mode.forward().expect("forward");
    for index in 0..s.len() {
        let p = s.design_params(index);
        let d = s.design_of(&p);
        let mut rows = Vec::new();
        let (loads, map) = forward_stations(&d, FlightCase::new(&p, settings), settings, index, &mut rows);
        let ct: f64 = rows.iter().map(|r| r.dct_dr * r.dr).sum();
        assert!((ct - loads.ct).abs() <= 1e-12 * loads.ct, "{ct} vs {}", loads.ct);
        let n = map.r.len();
        let mut reverse = 0;
        for k in 0..map.azimuths {
            for j in 0..n {
                let inside = map.in_reverse_circle(k, j);
                assert_eq!(map.ut[k * n + j] < 0.0, inside, "psi {k}, r {}", map.r[j]);
                reverse += usize::from(inside);
            }
        }
        assert!(reverse > 0, "mu {} shows reverse flow", map.mu);
    }
}

#[test]
fn gpu_stations_integrate_to_the_gpu_optimum() {
    if gpu_context("gpu_stations_integrate_to_the_gpu_optimum").is_none() {
        return;
    }
    let out = run("hover-gpu", HOVER, "gpu");
    let (ct, cp) = integrals_match(&out, 24, 2e-3);
    eprintln!("hover, GPU optimum: largest relative error of the integral CT {ct:.2e}, CP {cp:.2e}");
    let out = run("forward-gpu", FORWARD, "gpu");
    let (ct, cp) = integrals_match(&out, 12, 2e-3);
    eprintln!("forward, GPU optimum: largest relative error of the integral CT {ct:.2e}, CP {cp:.2e}");
}
