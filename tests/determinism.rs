//! The same sweep gives byte-identical `points.csv` twice, and with 1 and 2 threads, and
//! the same reductions whatever the chunk sizes (chunks are sized by work, by time);
//! the output folder is replaced whole.

use std::path::Path;
use std::process::Command;

fn run(sweep: &str, out: &Path, threads: &str) -> Vec<u8> {
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args([
            "run",
            sweep,
            "--backend",
            "cpu",
            "--quiet",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read(out.join("points.csv")).unwrap()
}

#[test]
fn points_csv_is_byte_identical_across_runs_and_thread_counts() {
    let dir = std::env::temp_dir().join(format!("rotorsweep-det-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let sweep = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/hover_fm_map.toml");
    let a = run(sweep, &dir.join("a"), "2");
    let b = run(sweep, &dir.join("b"), "2");
    let c = run(sweep, &dir.join("c"), "1");
    assert!(a.len() > 1000);
    assert!(a == b, "two runs differ");
    assert!(a == c, "1 and 2 threads differ");
    // A rerun into an existing folder replaces it whole (a stray file disappears).
    std::fs::write(dir.join("a").join("stray.txt"), "x").unwrap();
    let again = run(sweep, &dir.join("a"), "2");
    assert!(again == a);
    assert!(!dir.join("a").join("stray.txt").exists());
    for f in [
        "optimum.csv",
        "summary.json",
        "heatmap_figure_of_merit_max_twist_deg_solidity.csv",
        "heatmap_figure_of_merit_max_twist_deg_solidity.png",
        "heatmap_figure_of_merit_max_twist_deg_solidity.svg",
    ] {
        assert!(dir.join("a").join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// What the reducers hold after `sweep` on a CPU evaluator of chunks of at most `most`.
fn reduced(sweep: &rotorsweep::sweep::Sweep, most: u64) -> String {
    use rotorsweep::eval::Evaluator;
    let mut r = rotorsweep::reduce::Reducers::new(sweep, true, 1000);
    let mut ev = rotorsweep::cpu::evaluator::CpuEvaluator::with_max_chunk(most);
    let mut chunks = 0;
    ev.evaluate_reduced(sweep, 0..sweep.len(), &mut r, None, &mut |_| {
        chunks += 1;
        Ok(())
    })
    .unwrap();
    assert!(chunks as u64 >= sweep.len().div_ceil(most), "chunks of at most {most}");
    let cells: Vec<_> = r.maps.iter().map(|m| format!("{:?}", m.cells())).collect();
    format!("{:?}\n{:?}\n{cells:?}\n{:?}", r.counts, r.topk.ranked(), r.curves)
}

#[test]
fn reductions_do_not_depend_on_the_chunking() {
    for file in ["hover_fm_map.toml", "forward_power_curve.toml"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps").join(file);
        let mut sweep = rotorsweep::sweep::parse::load(&path).unwrap();
        if file.starts_with("forward") {
            // A coarse disk keeps it quick.
            sweep.options.radial_stations = 8;
            if let rotorsweep::model::mode::Mode::Forward(f) = &mut sweep.mode {
                f.azimuth_stations = 12;
            }
        }
        let whole = reduced(&sweep, 1 << 14);
        for most in [1, 7, 100] {
            assert!(reduced(&sweep, most) == whole, "{file}: chunks of {most} reduce differently");
        }
    }
}
