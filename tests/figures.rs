//! The figures of shipped sweeps: every picture is written as PNG and SVG, both listed
//! in `summary.json`, both byte-identical across runs, the PNG at 1600 x 1200 and the
//! SVG well-formed XML with its text drawn from embedded glyphs.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the shipped sweep `name` on the CPU path into `out`.
fn run(name: &str, out: &Path) {
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps").join(name);
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args(["run", sweep.to_str().unwrap(), "--backend", "cpu", "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
}

/// The files `summary.json` lists.
fn listed(out: &Path) -> Vec<String> {
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    summary["files"].as_array().unwrap().iter().map(|f| f.as_str().unwrap().to_string()).collect()
}

/// The names of the elements of an SVG file, in document order.
fn svg_elements(path: &Path) -> Vec<String> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    xml::reader::EventReader::new(file)
        .into_iter()
        .filter_map(|e| match e.unwrap() {
            xml::reader::XmlEvent::StartElement { name, .. } => Some(name.local_name),
            _ => None,
        })
        .collect()
}

#[test]
fn shipped_sweeps_write_every_figure_as_png_and_svg_the_same_twice() {
    let dir: PathBuf = std::env::temp_dir().join(format!("rotorsweep-figures-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (sweep, figures) in [
        ("hover_fm_map.toml", &["heatmap_figure_of_merit_max_twist_deg_solidity"][..]),
        ("mission_pareto.toml", &["pareto", "heatmap_mission_power_kw_min_twist_deg_solidity"][..]),
        ("hover_fm_ct.toml", &["plot_figure_of_merit_thrust_coefficient_by_solidity"][..]),
    ] {
        let (a, b) = (dir.join(format!("{sweep}-a")), dir.join(format!("{sweep}-b")));
        run(sweep, &a);
        run(sweep, &b);
        let files = listed(&a);
        for f in &files {
            assert!(a.join(f).is_file(), "{sweep}: summary.json lists {f}, not written");
        }
        for stem in figures {
            for ext in ["png", "svg"] {
                let name = format!("{stem}.{ext}");
                assert!(files.contains(&name), "{sweep}: summary.json misses {name}: {files:?}");
                let (x, y) = (std::fs::read(a.join(&name)).unwrap(), std::fs::read(b.join(&name)).unwrap());
                assert!(x == y, "{sweep}: {name} differs between two runs");
            }
            let png = std::fs::File::open(a.join(format!("{stem}.png"))).unwrap();
            let info = png::Decoder::new(std::io::BufReader::new(png)).read_info().unwrap();
            assert_eq!((info.info().width, info.info().height), (1600, 1200), "{stem}");
            let elements = svg_elements(&a.join(format!("{stem}.svg")));
            assert_eq!(elements[0], "svg");
            assert!(!elements.iter().any(|e| e == "text"), "{stem}: text needs no installed font");
            assert!(elements.iter().filter(|e| *e == "use").count() > 100, "{stem}: glyphs placed");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
