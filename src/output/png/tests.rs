//! Tests of the whole figures: every kind rendered from synthetic data, written as PNG
//! and SVG, decoded and parsed back, checked for determinism, for labels that do not
//! overlap, and for the hatching of masked cells. Set `ROTORSWEEP_FIGURES_OUT` to a
//! folder to keep the figures there for a look.

use super::canvas::{Canvas, Item, Rect, PNG_SCALE};
use super::colormap::ColourMap;
use super::figure::{HEIGHT, WIDTH};
use super::heatmap::{render_heatmap, HeatmapPicture, Marker, Mask};
use super::line_chart::{render_line_chart, LineChart, Series};
use super::pareto::{render_pareto, ParetoPicture};
use super::power_curve::{render_power_curve, PowerCurvePicture};
use std::path::{Path, PathBuf};

/// A folder for one test's figures: `ROTORSWEEP_FIGURES_OUT` when set, else a scratch
/// folder (and whether to remove it afterwards).
fn folder(name: &str) -> (PathBuf, bool) {
    match std::env::var_os("ROTORSWEEP_FIGURES_OUT") {
        Some(dir) => {
            let dir = PathBuf::from(dir);
            std::fs::create_dir_all(&dir).unwrap();
            (dir, false)
        }
        None => {
            let dir = std::env::temp_dir().join(format!("rotorsweep-figures-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            (dir, true)
        }
    }
}

/// A smooth bump over 25 twists x 15 log-spaced solidities, with cells without a
/// design, the optimum off the maximum and the low-solidity corner masked.
fn bump() -> Canvas {
    let xs: Vec<f64> = (0..25).map(|i| -24.0 + i as f64).collect();
    let ys: Vec<f64> = (0..15).map(|i| 0.02 * 1.2f64.powi(i)).collect();
    let mut cells = Vec::new();
    let mut mask = Vec::new();
    for iy in 0..15 {
        for ix in 0..25 {
            let (dx, dy) = (ix as f64 - 8.0, iy as f64 - 3.0);
            let v = 0.62 + 0.14 * (-(dx * dx / 120.0 + dy * dy / 40.0)).exp();
            let invalid = (ix > 21 && iy > 11) || (ix, iy) == (20, 9);
            cells.push(if invalid { None } else { Some(v) });
            mask.push(iy < 3);
        }
    }
    cells[5 * 25 + 22] = Some(f64::NAN);
    let pic = HeatmapPicture {
        title: "Figure of merit, max over taper ratio",
        subtitle: "synthetic bump",
        x_label: "Twist, deg",
        y_label: "Solidity",
        value_label: "Figure of merit",
        x_values: &xs,
        y_values: &ys,
        cells: &cells,
        marker: Some(Marker { ix: 9, iy: 3, legend: "Optimum (max figure of merit, constraints met)" }),
        mask: Some(Mask { cells: &mask, legend: "CT/σ above 0.12 in every design of the cell" }),
        colour_map: None,
    };
    render_heatmap(&pic).unwrap()
}

/// A signed field (a power that changes sign) on descending rows: the diverging map;
/// two masked cells with a legend too long for one line.
fn signed() -> Canvas {
    let xs: Vec<f64> = (0..12).map(|i| 0.025 * i as f64).collect();
    let ys = [1.0, 0.8, 0.6, 0.4];
    let cells: Vec<Option<f64>> =
        (0..48).map(|k| Some(400.0 * (xs[k % 12] - 0.1) * ys[k / 12] - 20.0 * (k / 12) as f64)).collect();
    let mask: Vec<bool> = (0..48).map(|k| k == 47 || k == 46).collect();
    let pic = HeatmapPicture {
        title: "Parasite power",
        subtitle: "",
        x_label: "Advance ratio μ",
        y_label: "Taper ratio",
        value_label: "Parasite power, kW",
        x_values: &xs,
        y_values: &ys,
        cells: &cells,
        marker: Some(Marker { ix: 0, iy: 0, legend: "Optimum (min parasite power)" }),
        mask: Some(Mask { cells: &mask, legend: &"no design meets the constraints ".repeat(6) }),
        colour_map: None,
    };
    render_heatmap(&pic).unwrap()
}

/// A 300 x 200 grid (embedded in the SVG as an image), the optimum in a corner.
fn dense() -> Canvas {
    let xs: Vec<f64> = (0..300).map(|i| 1000.0 + 0.5 * i as f64).collect();
    let ys: Vec<f64> = (0..200).map(|i| 1e-4 * 1.05f64.powi(i)).collect();
    let cells: Vec<Option<f64>> =
        (0..60_000).map(|k| Some(((k % 300) as f64 * 0.05).sin() + (k / 300) as f64 * 0.01)).collect();
    let pic = HeatmapPicture {
        title: "Dense map",
        subtitle: "300 x 200 cells",
        x_label: "Tip speed, m/s",
        y_label: "Blade loading CT/σ",
        value_label: "Value",
        x_values: &xs,
        y_values: &ys,
        cells: &cells,
        marker: Some(Marker { ix: 299, iy: 199, legend: "Optimum" }),
        mask: None,
        colour_map: Some(ColourMap::Sequential),
    };
    render_heatmap(&pic).unwrap()
}

/// A power curve of a typical helicopter rotor.
fn power_curve() -> Canvas {
    let mu: Vec<f64> = (0..21).map(|i| 0.02 * i as f64).collect();
    let induced: Vec<f64> = mu.iter().map(|m| 820.0 / (1.0 + 60.0 * m * m).sqrt()).collect();
    let profile: Vec<f64> = mu.iter().map(|m| 350.0 * (1.0 + 4.6 * m * m)).collect();
    let parasite: Vec<f64> = mu.iter().map(|m| 12000.0 * m * m * m).collect();
    let pic = PowerCurvePicture {
        title: "Power curve of the optimum design (design 8)",
        subtitle: "synthetic rotor",
        x_label: "Advance ratio μ",
        y_label: "Shaft power, kW",
        mu: &mu,
        induced_kw: &induced,
        profile_kw: &profile,
        parasite_kw: &parasite,
        endurance: 8,
        range: 14,
    };
    render_power_curve(&pic).unwrap()
}

/// A Pareto front of 13 designs, the optimum on it.
fn pareto() -> Canvas {
    let points: Vec<(f64, f64, u64)> = (0..13)
        .map(|i| (707.4 + 0.8 * i as f64, 0.733 + 0.0052 * (1.0 - (-(i as f64) / 3.0).exp()), 390 - 17 * i))
        .collect();
    let pic = ParetoPicture {
        title: "Pareto front of 13 designs",
        subtitle: "synthetic mission",
        x_label: "Cruise power, weighted mean at μ = 0.2, 0.35, kW",
        y_label: "Hover figure of merit",
        points: &points,
        optimum: Some(2),
        optimum_legend: "optimum by min mission power (optimum.csv row 1)",
    };
    render_pareto(&pic).unwrap()
}

/// FM against CT, one curve per solidity, a gap in one of them.
fn line_chart(curves: usize) -> Canvas {
    let names: Vec<String> = (0..curves).map(|k| format!("{:.2}", 0.06 + 0.01 * k as f64)).collect();
    let data: Vec<Vec<(f64, Option<f64>)>> = (0..curves)
        .map(|k| {
            let sigma = 0.06 + 0.01 * k as f64;
            (0..12)
                .map(|i| {
                    let ct = 0.002 + 0.0008 * i as f64;
                    let fm = ct.powf(1.5)
                        / 2f64.sqrt()
                        / (1.15 * ct.powf(1.5) / 2f64.sqrt() + sigma * 0.011 / 8.0);
                    (ct, if k == 1 && i == 5 { None } else { Some(fm) })
                })
                .collect()
        })
        .collect();
    let series: Vec<Series> = names.iter().zip(&data).map(|(n, d)| Series { name: n, points: d }).collect();
    let chart = LineChart {
        title: "Figure of merit against thrust coefficient",
        subtitle: "max over twist",
        x_label: "Thrust coefficient CT",
        y_label: "Figure of merit",
        legend_title: "Solidity",
        series: &series,
    };
    render_line_chart(&chart).unwrap()
}

/// Zigzags over the whole plot: no corner is free, the legend goes beside it.
fn crowded() -> Canvas {
    let data: Vec<Vec<(f64, Option<f64>)>> = (0..6)
        .map(|k| {
            (0..120)
                .map(|i| (i as f64, Some(((i as f64) * 0.3 + k as f64).sin() * 10.0 + k as f64)))
                .collect()
        })
        .collect();
    let names = ["a", "b", "c", "d", "e", "f"];
    let series: Vec<Series> = names.iter().zip(&data).map(|(n, d)| Series { name: n, points: d }).collect();
    let chart = LineChart {
        title: "Crowded",
        subtitle: "",
        x_label: "Index",
        y_label: "Value, kW",
        legend_title: "Series",
        series: &series,
    };
    render_line_chart(&chart).unwrap()
}

/// Every sample figure, named.
fn samples() -> Vec<(&'static str, Canvas)> {
    vec![
        ("heatmap_bump", bump()),
        ("heatmap_signed", signed()),
        ("heatmap_dense", dense()),
        ("power_curve", power_curve()),
        ("pareto", pareto()),
        ("plot_three", line_chart(3)),
        ("plot_twelve", line_chart(12)),
        ("plot_crowded", crowded()),
    ]
}

/// Decodes an RGBA PNG: width, height, pixels.
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.color_type, info.bit_depth), (png::ColorType::Rgba, png::BitDepth::Eight));
    buf.truncate(info.line_size * info.height as usize);
    (info.width, info.height, buf)
}

/// The elements of an SVG document (name and attributes), parsed as XML.
fn parse_svg(path: &Path) -> Vec<(String, Vec<(String, String)>)> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut out = Vec::new();
    for event in xml::reader::EventReader::new(file) {
        if let xml::reader::XmlEvent::StartElement { name, attributes, .. } = event.unwrap() {
            let attrs = attributes.into_iter().map(|a| (a.name.local_name, a.value)).collect();
            out.push((name.local_name, attrs));
        }
    }
    out
}

#[test]
fn figures_are_written_as_png_and_svg_and_read_back() {
    let (dir, scratch) = folder("formats");
    for (name, canvas) in samples() {
        canvas.save(&dir.join(name)).unwrap();
        let (w, h, _) = decode(&dir.join(format!("{name}.png")));
        assert_eq!((w, h), ((WIDTH * PNG_SCALE) as u32, (HEIGHT * PNG_SCALE) as u32), "{name}");
        assert_eq!((w, h), (1600, 1200));
        let svg = parse_svg(&dir.join(format!("{name}.svg")));
        let attr =
            |e: &(String, Vec<(String, String)>), k: &str| e.1.iter().find(|a| a.0 == k).map(|a| a.1.clone());
        assert_eq!(svg[0].0, "svg", "{name}");
        assert_eq!(
            (attr(&svg[0], "width"), attr(&svg[0], "height")),
            (Some("800".into()), Some("600".into()))
        );
        let count = |tag: &str| svg.iter().filter(|e| e.0 == tag).count();
        assert!(count("defs") == 1 && count("path") > 20 && count("use") > 50, "{name}");
        // Every text is a group of glyphs labelled with its string, in the order drawn.
        let labels: Vec<String> = svg.iter().filter_map(|e| attr(e, "aria-label")).collect();
        let texts: Vec<String> = canvas.text_boxes().into_iter().map(|t| t.0).collect();
        assert_eq!(labels, texts, "{name}");
        // Glyphs are used only where defined.
        let defined: Vec<String> =
            svg.iter().filter(|e| e.0 == "path").filter_map(|e| attr(e, "id")).collect();
        for e in svg.iter().filter(|e| e.0 == "use") {
            let href = attr(e, "href").unwrap();
            assert!(defined.contains(&href[1..].to_string()), "{name}: {href}");
        }
        if name == "heatmap_dense" {
            assert_eq!(count("image"), 1, "a large grid is one image");
        } else if name.starts_with("heatmap") {
            assert_eq!(count("image"), 0);
            assert!(count("rect") > 48, "{name}: cells are rectangles");
        }
    }
    let svg = std::fs::read_to_string(dir.join("heatmap_bump.svg")).unwrap();
    for text in ["Twist, deg", "Solidity", "Figure of merit", "CT/σ above 0.12 in every design of the cell"]
    {
        assert!(svg.contains(&format!("aria-label=\"{text}\"")), "{text}");
    }
    if scratch {
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn the_same_figure_gives_the_same_bytes() {
    let (dir, scratch) = folder("determinism");
    for (name, canvas) in samples() {
        canvas.save(&dir.join(format!("{name}_a"))).unwrap();
    }
    for (name, canvas) in samples() {
        canvas.save(&dir.join(format!("{name}_b"))).unwrap();
        for ext in ["png", "svg"] {
            let a = std::fs::read(dir.join(format!("{name}_a.{ext}"))).unwrap();
            let b = std::fs::read(dir.join(format!("{name}_b.{ext}"))).unwrap();
            assert!(a == b, "{name}.{ext} differs between two renders");
        }
    }
    if scratch {
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn no_two_labels_overlap() {
    for (name, canvas) in samples() {
        let boxes = canvas.text_boxes();
        assert!(boxes.len() > 10, "{name}: {} texts", boxes.len());
        let frame = Rect::new(0.0, 0.0, WIDTH, HEIGHT);
        for (k, (a, ra)) in boxes.iter().enumerate() {
            assert!(frame.contains(ra), "{name}: {a:?} at {ra:?} leaves the figure");
            for (b, rb) in &boxes[k + 1..] {
                assert!(!ra.intersects(rb), "{name}: {a:?} at {ra:?} overlaps {b:?} at {rb:?}");
            }
        }
    }
}

#[test]
fn contour_labels_and_ticks_are_drawn() {
    let canvas = bump();
    let texts: Vec<String> = canvas.text_boxes().into_iter().map(|t| t.0).collect();
    // Nice ticks: twist every 5 deg, solidity on its log axis at 1-2-5 values.
    for t in ["\u{2212}20", "\u{2212}10", "0", "0.02", "0.05", "0.1"] {
        assert!(texts.iter().any(|s| s == t), "tick {t} missing from {texts:?}");
    }
    // Each contour label repeats a colour-bar tick (the bar lists it once).
    let inline = texts.iter().filter(|s| texts.iter().filter(|t| t == s).count() > 1).count();
    assert!(inline >= 3, "contour labels in {texts:?}");
}

/// The RGB of logical point `(x, y)` of decoded pixels.
fn pixel(pixels: &[u8], x: f32, y: f32) -> [u8; 3] {
    let (px, py) = ((x * PNG_SCALE) as usize, (y * PNG_SCALE) as usize);
    let i = 4 * (py * (WIDTH * PNG_SCALE) as usize + px);
    [pixels[i], pixels[i + 1], pixels[i + 2]]
}

#[test]
fn masked_cells_are_hatched_and_the_others_are_not() {
    // z = x + 1/2: the contour lines (whole numbers) fall on cell edges, away from the
    // pixels sampled.
    let xs: Vec<f64> = (0..8).map(|i| i as f64).collect();
    let ys: Vec<f64> = (0..6).map(|i| i as f64).collect();
    let cells: Vec<Option<f64>> = (0..48).map(|k| Some((k % 8) as f64 + 0.5)).collect();
    let mask: Vec<bool> = (0..48).map(|k| (k % 8) < 3 && (k / 8) >= 4).collect();
    let pic = HeatmapPicture {
        title: "Masked",
        subtitle: "",
        x_label: "x",
        y_label: "y",
        value_label: "z",
        x_values: &xs,
        y_values: &ys,
        cells: &cells,
        marker: None,
        mask: Some(Mask { cells: &mask, legend: "thrust below target" }),
        colour_map: None,
    };
    let canvas = render_heatmap(&pic).unwrap();
    assert!(
        canvas.text_boxes().iter().any(|t| t.0 == "thrust below target"),
        "the legend names the constraint"
    );
    let Some(Item::Cells(grid)) = canvas.items.iter().find(|i| matches!(i, Item::Cells(_))) else {
        panic!("no cells drawn");
    };
    let (dir, scratch) = folder("mask");
    canvas.save(&dir.join("masked")).unwrap();
    let (_, _, pixels) = decode(&dir.join("masked.png"));
    for j in 0..6 {
        for i in 0..8 {
            let colour = grid.colours[j * 8 + i];
            let (x0, x1) = (grid.cols[i].min(grid.cols[i + 1]), grid.cols[i].max(grid.cols[i + 1]));
            let y = (grid.rows[j] + grid.rows[j + 1]) / 2.0;
            let row: Vec<[u8; 3]> =
                (0..40).map(|k| pixel(&pixels, x0 + 3.0 + (x1 - x0 - 6.0) * k as f32 / 39.0, y)).collect();
            if mask[j * 8 + i] {
                let sum = |p: &[u8; 3]| p.iter().map(|&c| u32::from(c)).sum::<u32>();
                let lightest = row.iter().map(sum).max().unwrap_or(0);
                let dark = row.iter().filter(|p| 10 * sum(p) < 7 * lightest).count();
                let washed = row
                    .iter()
                    .filter(|p| **p != colour && p.iter().zip(&colour).all(|(a, b)| a >= b))
                    .count();
                assert!(dark >= 2, "cell ({i}, {j}) is masked but has no hatch line: {row:?}");
                assert!(washed >= 10, "cell ({i}, {j}) is masked but not washed");
            } else {
                assert!(row.iter().all(|p| *p == colour), "cell ({i}, {j}) is not masked but is drawn over");
            }
        }
    }
    if scratch {
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn signed_values_get_the_diverging_map_centred_on_zero() {
    let canvas = signed();
    let Some(Item::Cells(grid)) = canvas.items.iter().find(|i| matches!(i, Item::Cells(_))) else {
        panic!("no cells drawn");
    };
    // Row 1.0 (the top, last in sorted order), column mu = 0.1: the value is 0, white.
    assert_eq!(grid.colours[3 * 12 + 4], [247, 247, 247]);
    // The most negative is blue, the most positive red.
    let (blue, red) = (grid.colours[0], grid.colours[3 * 12 + 11]);
    assert!(blue[2] > blue[0] && red[0] > red[2], "{blue:?} {red:?}");
}

#[test]
fn pictures_refuse_inconsistent_data() {
    let base = HeatmapPicture {
        title: "",
        subtitle: "",
        x_label: "",
        y_label: "",
        value_label: "",
        x_values: &[1.0, 2.0],
        y_values: &[1.0],
        cells: &[Some(1.0)],
        marker: None,
        mask: None,
        colour_map: None,
    };
    assert!(render_heatmap(&base).is_err(), "too few cells");
    let mask = [true];
    let bad_mask =
        HeatmapPicture { cells: &[Some(1.0), None], mask: Some(Mask { cells: &mask, legend: "" }), ..base };
    assert!(render_heatmap(&bad_mask).is_err(), "mask of the wrong size");
    let bad_marker = HeatmapPicture {
        cells: &[Some(1.0), None],
        marker: Some(Marker { ix: 2, iy: 0, legend: "" }),
        ..base
    };
    assert!(render_heatmap(&bad_marker).is_err(), "marker outside");
    let chart =
        LineChart { title: "", subtitle: "", x_label: "", y_label: "", legend_title: "", series: &[] };
    assert!(render_line_chart(&chart).is_err(), "no points");
}

#[test]
fn degenerate_heatmaps_still_render() {
    let one = HeatmapPicture {
        title: "One design",
        subtitle: "",
        x_label: "Twist, deg",
        y_label: "Solidity",
        value_label: "Figure of merit",
        x_values: &[8.0],
        y_values: &[0.1],
        cells: &[Some(0.71)],
        marker: Some(Marker { ix: 0, iy: 0, legend: "Optimum" }),
        mask: None,
        colour_map: None,
    };
    let canvas = render_heatmap(&one).unwrap();
    assert!(canvas.text_boxes().iter().any(|t| t.0 == "8"));
    let none = HeatmapPicture { cells: &[None], marker: None, ..one };
    let canvas = render_heatmap(&none).unwrap();
    let texts: Vec<String> = canvas.text_boxes().into_iter().map(|t| t.0).collect();
    assert!(
        texts.contains(&"no valid design in this slice".to_string())
            && texts.contains(&"no valid design".to_string())
    );
    let repeated =
        HeatmapPicture { x_values: &[2.0, 2.0, 3.0], cells: &[Some(1.0), Some(2.0), Some(3.0)], ..one };
    let marker = Some(Marker { ix: 2, iy: 0, legend: "Optimum" });
    render_heatmap(&HeatmapPicture { marker, ..repeated }).unwrap();
}
