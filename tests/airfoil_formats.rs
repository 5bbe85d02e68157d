//! Airfoil table formats: the same numbers written in each format the readers know (on
//! the layouts of real files: CCBlade.jl's airfoils and `write_af`, OpenFAST's AeroDyn
//! v15 AirfoilInfo files, XFOIL's PACC polars, XFLR5's text and CSV exports, the XFOIL
//! CSV of airfoiltools.com, C81) read back to the same table as their CSV, and to the
//! same CT and CP of a small hover sweep on the CPU path; the format detected from the
//! content; radians; several Reynolds numbers kept and refused for now; bad files of
//! each format refused in one line naming the file, the line and the format.

use rotorsweep::cpu::evaluator::{evaluate_index, DesignScratch};
use rotorsweep::model::spelling::Spelled;
use rotorsweep::model::table::PolarTable;
use rotorsweep::sweep::parse::parse_str;
use rotorsweep::sweep::table::{detect, parse_table, read_curves, AngleUnit, ReadOptions, TableFormat};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The reference polar: (alpha [deg], cl, cd, cm) as text, with the decimals XFOIL writes.
fn rows() -> Vec<[String; 4]> {
    (0..23)
        .map(|i| {
            let a = -20.0 + 2.0 * f64::from(i);
            let cl = if a.abs() <= 12.0 {
                0.11 * (a + 2.0)
            } else {
                (1.45 - 0.03 * (a.abs() - 12.0)) * a.signum() + 0.22
            };
            let cd = 0.0065 + 0.0001 * a * a + 0.00003 * a;
            [format!("{a:.3}"), format!("{cl:.4}"), format!("{cd:.5}"), format!("{:.4}", -0.05 - 0.001 * a)]
        })
        .collect()
}

fn csv_reference() -> String {
    let mut t = String::from("alpha_deg,cl,cd\n");
    for [a, cl, cd, _] in rows() {
        t += &format!("{a},{cl},{cd}\n");
    }
    t
}

/// CSV with a BOM, `#` comments, quoted names and `re` and `mach` columns.
fn csv_bom_comments() -> String {
    let mut t = String::from("\u{feff}# NACA-like test polar, from the reference numbers\n\"Re\",\"Mach\",\"Alpha\",\"Cl\",\"Cd\",\"Cm\"\n");
    for (k, [a, cl, cd, cm]) in rows().into_iter().enumerate() {
        if k == 5 {
            t += "# a comment among the rows\n";
        }
        t += &format!("200000,0,{a},{cl},{cd},{cm}\n");
    }
    t
}

/// The XFOIL CSV of airfoiltools.com: a preamble, then `Alpha,Cl,Cd,Cdp,Cm,Top_Xtr,Bot_Xtr`.
fn airfoiltools() -> String {
    let mut t = String::from("Xfoil polar. Reynolds number fixed. Mach  number fixed\nPolar key,xf-ref-il-200000\nAirfoil,ref-il\nReynolds number,200000\nNcrit,9\nMach,0\nMax Cl/Cd,48.5982\nMax Cl/Cd alpha,7\nUrl,http://airfoiltools.com/polar/csv?polar=xf-ref-il-200000\n\nAlpha,Cl,Cd,Cdp,Cm,Top_Xtr,Bot_Xtr\n");
    for [a, cl, cd, cm] in rows() {
        t += &format!("{a},{cl},{cd},0.00100,{cm},1.0000,0.0373\n");
    }
    t
}

/// CCBlade text: a name line holding commas, the Reynolds and Mach lines, rows.
fn ccblade() -> String {
    let mut t = String::from("REF airfoil with an aspect ratio of 17.  Original Cl, Cd, and Cm versus AOA data, Re = 1 million.\n1e6\n0.0\n");
    for [a, cl, cd, cm] in rows() {
        t += &format!("{a:>8} {cl:>8} {cd:>8} {cm:>8}\n");
    }
    t
}

/// An older CCBlade file: the rows follow the name line.
fn ccblade_old() -> String {
    let mut t = String::from("REF airfoil, no Reynolds or Mach line\n");
    for [a, cl, cd, _] in rows() {
        t += &format!("{a}\t{cl}\t{cd}\n");
    }
    t
}

/// What CCBlade.jl's `write_af` writes: angles in radians, `%.17g`, tabs.
fn ccblade_jl_radians() -> String {
    let mut t = String::from("REF airfoil w/ rotation\n1000000\n0\n");
    for [a, cl, cd, _] in rows() {
        t += &format!("{:?}\t{cl}\t{cd}\n", a.parse::<f64>().unwrap().to_radians());
    }
    t
}

/// One AeroDyn v15 table (`Re` in millions), its unsteady block when `ua`.
fn aerodyn_table(n: usize, re_millions: &str, ua: bool, cl_shift: f64) -> String {
    let mut t = format!("! ------------------------------------------------------------------------------\n! data for table {n}\n! ------------------------------------------------------------------------------\n{re_millions:>11}   Re                ! Reynolds number in millions\n          0   UserProp          ! User property (control) setting\n");
    if ua {
        t += "True          InclUAdata        ! Is unsteady aerodynamics data included in this table? If TRUE, then include 30 UA coefficients below this line\n!........................................\n       -2.0   alpha0            ! 0-lift angle of attack, depends on airfoil.\n          8   alpha1            ! Angle of attack at f=0.7, (approximately the stall angle) for AOA>alpha0. (deg)\n         -8   alpha2            ! Angle of attack at f=0.7, (approximately the stall angle) for AOA<alpha0. (deg)\n     6.2047   C_nalpha          ! Slope of the 2D normal force coefficient curve. (1/rad)\n          3   T_f0              ! Initial value of the time constant associated with Df in the expression of Df and f''. [default = 3]\n      0.006   Cd0               ! 2D drag coefficient value at 0-lift.\n     -0.121   Cm0               ! 2D pitching moment coefficient about 1/4-chord location, at 0-lift, positive if nose up.\n\"DEFAULT\"     UACutout          ! Angle of attack above which unsteady aerodynamics are disabled (deg). [Specifying the string \"Default\" sets UACutout to 45 degrees]\n\"DEFAULT\"     filtCutOff        ! Cut-off frequency (-3 dB corner frequency) for low-pass filtering the AoA input to UA (Hz) [default = 20]\n!........................................\n";
    } else {
        t += "False         InclUAdata        ! Is unsteady aerodynamics data included in this table? If TRUE, then include 30 UA coefficients below this line\n";
    }
    t += &format!("! Table of aerodynamics coefficients\n{:>11}   NumAlf            ! Number of data lines in the following table\n!    Alpha      Cl      Cd        Cm\n!    (deg)      (-)     (-)       (-)\n", rows().len());
    for (k, [a, cl, cd, cm]) in rows().into_iter().enumerate() {
        if k == 11 {
            t += "! a comment among the rows, with commas, Cl, Cd\n";
        }
        let cl = cl.parse::<f64>().unwrap() + cl_shift;
        t += &format!("{a:>10} {cl:>8.4} {cd:>8} {cm:>8}\n");
    }
    t
}

/// An AeroDyn v15 AirfoilInfo file with the tables at `re_millions`.
fn aerodyn(re_millions: &[&str]) -> String {
    let mut t = format!("! ------------ AirfoilInfo v1.01.x Input File ----------------------------------\n! REF airfoil with an aspect ratio of 17.  Original -180 to 180deg Cl, Cd, and Cm versus AOA data, corrected.\n! note that this file uses Marshall Buhl's new input file processing; start all comment lines with !\n! ------------------------------------------------------------------------------\n\"DEFAULT\"     InterpOrd         ! Interpolation order to use for quasi-steady table lookup {{1=linear; 3=cubic spline; \"default\"}} [default=3]\n          1   NonDimArea        ! The non-dimensional area of the airfoil (area/chord^2) (set to 1.0 if unsure or unneeded)\n@\"REF_coords.txt\"    NumCoords         ! The number of coordinates in the airfoil shape file.  Set to zero if coordinates not included.\n{:>11}   NumTabs           ! Number of airfoil tables in this file.\n", re_millions.len());
    for (k, re) in re_millions.iter().enumerate() {
        t += &aerodyn_table(k + 1, re, k % 2 == 0, 0.01 * k as f64);
    }
    t
}

/// The XFOIL header block (`banner` on top) at Re 0.2e6, then the column line.
fn pacc_header(banner: &str, columns: &str) -> String {
    format!("\n{banner}\n\n Calculated polar for: REF 4412, rotated\n\n 1 1 Reynolds number fixed          Mach number fixed         \n\n xtrf =   1.000 (top)        1.000 (bottom)  \n Mach =   0.000     Re =     0.200 e 6     Ncrit =   9.000  9.000\n\n{columns}\n")
}

/// An XFOIL PACC polar: the points in the order computed (0 up, then 0 again and down).
fn xfoil() -> String {
    let mut t = pacc_header("       XFOIL         Version 6.99", "   alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr  Top_Itr  Bot_Itr\n  ------ -------- --------- --------- -------- -------- -------- -------- --------");
    let r = rows();
    let line = |[a, cl, cd, cm]: &[String; 4]| {
        format!("{a:>8} {cl:>8} {cd:>9}   0.00100 {cm:>8}   0.9839   0.7012   2.6874 140.7978\n")
    };
    let zero = r.iter().position(|x| x[0] == "0.000").unwrap();
    for x in &r[zero..] {
        t += &line(x);
    }
    // The angle 0 computed again (a repeat keeps the first row), then the negative side.
    t += &line(&[r[zero][0].clone(), "0.2500".into(), r[zero][2].clone(), r[zero][3].clone()]);
    for x in r[..zero].iter().rev() {
        t += &line(x);
    }
    t
}

/// XFLR5's text export.
fn xflr5_text() -> String {
    let mut t = pacc_header("xflr5 v6.47", "  alpha     CL        CD       CDp       Cm    Top Xtr Bot Xtr   Cpmin    Chinge    XCp    \n ------- -------- --------- --------- -------- ------- ------- -------- --------- ---------");
    for [a, cl, cd, cm] in rows() {
        t += &format!(
            " {a:>7}  {cl:>7}  {cd:>8}   0.00100  {cm:>7}  1.0000  0.0100  -5.0000   0.0000   0.2500\n"
        );
    }
    t + "\n\n"
}

/// XFLR5's CSV export.
fn xflr5_csv() -> String {
    let mut t = pacc_header("xflr5 v6.47", "alpha,CL,CD,CDp,Cm,Top Xtr,Bot Xtr,Cpmin,Chinge,XCp");
    for [a, cl, cd, cm] in rows() {
        t += &format!("{a:>7},{cl:>7},{cd:>8}, 0.00100,{cm:>7},1.0000,0.0100,-5.0000, 0.0000, 0.2500\n");
    }
    t + "\n\n"
}

/// C81 at one Mach number (whitespace-separated).
fn c81() -> String {
    let r = rows();
    let mut t = format!("REF C81 TABLE {} {} {} {}\n 0.0\n", 1, r.len(), 1, r.len());
    for [a, cl, _, _] in &r {
        t += &format!("{a} {cl}\n");
    }
    t += " 0.0\n";
    for [a, _, cd, _] in &r {
        t += &format!("{a} {cd}\n");
    }
    t
}

/// Every fixture: (file name, text, its format, its unit).
fn fixtures() -> Vec<(&'static str, String, TableFormat, AngleUnit)> {
    use AngleUnit::{Deg, Rad};
    vec![
        ("ref.csv", csv_reference(), TableFormat::Csv, Deg),
        ("bom.csv", csv_bom_comments(), TableFormat::Csv, Deg),
        ("airfoiltools.csv", airfoiltools(), TableFormat::Csv, Deg),
        ("ccblade.dat", ccblade(), TableFormat::CCBlade, Deg),
        ("ccblade_old.dat", ccblade_old(), TableFormat::CCBlade, Deg),
        ("naca4412.dat", ccblade_jl_radians(), TableFormat::CCBlade, Rad),
        ("aerodyn.dat", aerodyn(&["0.2"]), TableFormat::AeroDyn, Deg),
        ("xfoil.pol", xfoil(), TableFormat::Xfoil, Deg),
        ("xflr5.txt", xflr5_text(), TableFormat::Xflr5, Deg),
        ("xflr5.csv", xflr5_csv(), TableFormat::Xflr5, Deg),
        ("table.c81", c81(), TableFormat::C81, Deg),
    ]
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorsweep-airfoil-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn options(unit: AngleUnit) -> ReadOptions {
    ReadOptions { angle_unit: unit, ..ReadOptions::default() }
}

/// Asserts two tables hold the same grid, stall angles and nominal values to `tol`.
fn same_grid(a: &PolarTable, b: &PolarTable, tol: f64, what: &str) {
    let close = |x: &[f64], y: &[f64], name: &str| {
        assert_eq!(x.len(), y.len(), "{what}: {name} lengths");
        for (i, (p, q)) in x.iter().zip(y).enumerate() {
            assert!((p - q).abs() <= tol, "{what}: {name}[{i}] {p} vs {q}");
        }
    };
    close(&a.mach, &b.mach, "mach");
    close(&a.alpha, &b.alpha, "alpha");
    close(&a.cl, &b.cl, "cl");
    close(&a.cd, &b.cd, "cd");
    close(&a.stall_lo, &b.stall_lo, "stall_lo");
    close(&a.stall_hi, &b.stall_hi, "stall_hi");
    let n = |t: &PolarTable| [t.nominal.lift_slope, t.nominal.alpha0, t.nominal.cl_max, t.nominal.cl_min];
    close(&n(a), &n(b), "nominal");
    assert_eq!(a.extended(), b.extended(), "{what}");
}

/// (CT, CP) of a small hover sweep (twist x collective) on the table `file` in `dir`.
fn hover(dir: &Path, file: &str, extra: &str) -> Vec<(f64, f64)> {
    let text = format!("[rotor]\nradius_m = 1.0\nblades = 3\nroot_cutout = 0.15\ntwist_deg = [-12.0, -4.0]\nsolidity = 0.08\ntip_speed_mps = 150.0\n[airfoil]\ntable = \"{file}\"\n{extra}[operating]\ncollective_deg = [2.0, 6.0, 10.0]\n[numerics]\nradial_stations = 20\n");
    let sweep = parse_str(&dir.join("sweep.toml"), &text).unwrap_or_else(|e| panic!("{file}: {e}"));
    let mut scratch = DesignScratch::default();
    (0..sweep.len()).map(|i| evaluate_index(&sweep, i, &mut scratch)).map(|r| (r.ct, r.cp)).collect()
}

#[test]
fn every_format_reads_back_to_the_numbers_of_its_csv() {
    let dir = scratch("same");
    let reference = parse_table(Path::new("ref.csv"), &csv_reference(), &ReadOptions::default()).unwrap();
    std::fs::write(dir.join("ref.csv"), csv_reference()).unwrap();
    let ct_cp = hover(&dir, "ref.csv", "");
    assert!(ct_cp.iter().all(|&(ct, cp)| ct > 1e-4 && cp > 1e-5), "{ct_cp:?}");
    for (name, text, format, unit) in fixtures() {
        let t = parse_table(Path::new(name), &text, &options(unit)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(t.format, format.name(), "{name}");
        // Radians come back through a conversion: to rounding.
        let tol = if unit == AngleUnit::Rad { 1e-12 } else { 0.0 };
        same_grid(&t, &reference, tol, name);
        std::fs::write(dir.join(name), &text).unwrap();
        let extra = if unit == AngleUnit::Rad { "angle_unit = \"rad\"\n" } else { "" };
        for (k, (p, q)) in hover(&dir, name, extra).iter().zip(&ct_cp).enumerate() {
            assert!(
                (p.0 - q.0).abs() <= 1e-12 && (p.1 - q.1).abs() <= 1e-12,
                "{name} design {k}: {p:?} vs {q:?}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn reynolds_numbers_come_from_each_format_that_gives_one() {
    let re = |name: &str, text: &str, unit| {
        parse_table(Path::new(name), text, &options(unit)).unwrap().re.first().copied()
    };
    for (name, text, _, unit) in fixtures() {
        let want = match name {
            "ref.csv" | "ccblade_old.dat" | "table.c81" => None,
            "ccblade.dat" | "naca4412.dat" => Some(1e6),
            _ => Some(2e5),
        };
        assert_eq!(re(name, &text, unit), want, "{name}");
    }
    // A Reynolds number of 0 is none given (CCBlade's files write 0.0).
    assert_eq!(re("c.dat", &ccblade().replacen("1e6", "0.0", 1), AngleUnit::Deg), None);
    // XFOIL's polars at Re ~ 1/sqrt(CL) give Re sqrt(CL): no Reynolds number.
    let t2 = xfoil().replace(
        "1 1 Reynolds number fixed          Mach number fixed",
        "2 2 Reynolds number ~ 1/sqrt(CL)  Mach number ~ 1/sqrt(CL)",
    );
    assert_eq!(re("x.pol", &t2, AngleUnit::Deg), None);
}

#[test]
fn the_format_is_detected_from_the_content_not_the_name() {
    for (name, text, format, _) in fixtures() {
        assert_eq!(detect(&text), Some(format), "{name}");
        let t = parse_table(Path::new("polar.csv"), &text, &options(fixtures_unit(name))).unwrap();
        assert_eq!(t.format, format.name(), "{name} read as polar.csv");
    }
    assert_eq!(detect(&aerodyn(&["0.05", "0.1", "0.2"])), Some(TableFormat::AeroDyn));
    assert_eq!(detect("just some words\nand more\n"), None);
    // A name line with commas is no CSV header.
    assert_eq!(detect(&ccblade()), Some(TableFormat::CCBlade));
}

fn fixtures_unit(name: &str) -> AngleUnit {
    fixtures().into_iter().find(|f| f.0 == name).map_or(AngleUnit::Deg, |f| f.3)
}

#[test]
fn an_explicit_format_overrides_the_detection_and_says_so() {
    let p = Path::new("polar.dat");
    let as_xfoil = ReadOptions { format: Some(TableFormat::Xfoil), ..ReadOptions::default() };
    let e = parse_table(p, &ccblade(), &as_xfoil).unwrap_err().to_string();
    assert!(e.starts_with("polar.dat:1:1: (read as XFOIL, as `format = \"xfoil\"` says)"), "{e}");
    let as_ccblade = ReadOptions { format: Some(TableFormat::CCBlade), ..ReadOptions::default() };
    assert_eq!(parse_table(p, &ccblade(), &as_ccblade).unwrap().format, "CCBlade");
    for &(_, f) in TableFormat::SPELLINGS {
        assert_eq!(TableFormat::from_key(f.key()), Some(f));
    }
}

#[test]
fn a_table_in_radians_read_as_degrees_is_refused() {
    let e = parse_table(Path::new("naca4412.dat"), &ccblade_jl_radians(), &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("naca4412.dat:4:1: (read as CCBlade)"), "{e}");
    assert!(e.contains("angle_unit = \"rad\"") && e.contains("3.2"), "{e}");
    // The trap holds for every format: the reference numbers as radians in CSV.
    let small = csv_reference()
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                return format!("{l}\n");
            }
            let (a, rest) = l.split_once(',').unwrap();
            format!("{},{rest}\n", a.parse::<f64>().unwrap() / 10.0)
        })
        .collect::<String>();
    assert!(parse_table(Path::new("t.csv"), &small, &ReadOptions::default())
        .unwrap_err()
        .to_string()
        .contains("angle_unit"));
    // One angle past 3.2 deg, and the table is read as degrees.
    let wide = small.replacen("-2,", "-3.3,", 1);
    assert!(parse_table(Path::new("t.csv"), &wide, &ReadOptions::default()).is_ok());
}

#[test]
fn several_reynolds_numbers_are_kept_one_row_each() {
    let text = aerodyn(&["0.05", "0.1", "0.2"]);
    let curves = read_curves(Path::new("multi.dat"), &text, &ReadOptions::default()).unwrap();
    let res: Vec<Option<f64>> = curves.sets.iter().map(|s| s.re).collect();
    assert_eq!(res, vec![Some(5e4), Some(1e5), Some(2e5)]);
    let reference = read_curves(Path::new("ref.csv"), &csv_reference(), &ReadOptions::default()).unwrap();
    // Table 1 is the reference; tables 2 and 3 have cl shifted by 0.01 and 0.02.
    assert_eq!(curves.sets[0].lift, reference.sets[0].lift);
    assert_eq!(curves.sets[0].drag, reference.sets[0].drag);
    let shift = curves.sets[2].lift[0].values[4] - reference.sets[0].lift[0].values[4];
    assert!((shift - 0.02).abs() < 1e-9, "{shift}");
    // The evaluated table: one Re row per table, in increasing Re, row 0 the reference.
    let t = parse_table(Path::new("multi.dat"), &text, &ReadOptions::default()).unwrap();
    assert_eq!(t.re, vec![5e4, 1e5, 2e5]);
    let one = parse_table(Path::new("ref.csv"), &csv_reference(), &ReadOptions::default()).unwrap();
    assert_eq!((t.alpha.clone(), t.cl[..one.cl.len()].to_vec()), (one.alpha.clone(), one.cl.clone()));
    // A CSV `re` column with two values.
    let two = csv_bom_comments()
        + &rows().iter().map(|[a, cl, cd, cm]| format!("500000,0,{a},{cl},{cd},{cm}\n")).collect::<String>();
    let c = read_curves(Path::new("two.csv"), &two, &ReadOptions::default()).unwrap();
    assert_eq!(c.sets.iter().map(|s| s.re).collect::<Vec<_>>(), vec![Some(2e5), Some(5e5)]);
    assert_eq!(parse_table(Path::new("two.csv"), &two, &ReadOptions::default()).unwrap().re, vec![2e5, 5e5]);
}

/// Runs `rotorsweep run --backend cpu` on a sweep over the table text `table` named
/// `name` (with `extra` [airfoil] keys); returns (exit ok, stderr).
fn run(case: &str, name: &str, table: &str, extra: &str) -> (bool, String) {
    let dir = scratch(case);
    std::fs::write(dir.join(name), table).unwrap();
    let sweep = format!("[rotor]\nradius_m = 1.0\nblades = 3\nsolidity = 0.08\ntip_speed_mps = 150.0\n[airfoil]\ntable = \"{name}\"\n{extra}[operating]\ncollective_deg = 8.0\n");
    std::fs::write(dir.join("sweep.toml"), sweep).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_rotorsweep"))
        .args([
            "run",
            dir.join("sweep.toml").to_str().unwrap(),
            "--backend",
            "cpu",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success() || !out.exists(), "{case}: a failed run writes nothing");
    let _ = std::fs::remove_dir_all(&dir);
    (o.status.success(), stderr)
}

#[test]
fn bad_files_of_each_format_fail_in_one_line_naming_file_line_and_format() {
    let swap = |t: String, from: &str, to: &str| {
        assert!(t.contains(from), "{from}");
        t.replacen(from, to, 1)
    };
    let line_of = |t: &str, needle: &str| t.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let ad = aerodyn(&["0.2"]);
    let cases: Vec<(&str, String, usize, &str, &str)> = vec![
        ("csv", swap(csv_reference(), "-18.000", "-22.000"), 3, "CSV", "alpha must increase"),
        (
            "csv_nan",
            swap(csv_reference(), "0.000,", "0.000,NaN,"),
            line_of(&csv_reference(), "0.000,"),
            "CSV",
            "not a finite number",
        ),
        ("ccblade", swap(ccblade(), "1e6\n0.0\n", "1e6\n0.0\n1 2\n"), 4, "CCBlade", "missing columns"),
        (
            "aerodyn_rows",
            swap(ad.clone(), "23   NumAlf", "25   NumAlf"),
            ad.lines().count(),
            "AeroDyn",
            "the file ends after 23 of the NumAlf = 25 rows",
        ),
        (
            "aerodyn_re",
            swap(ad.clone(), "0.2   Re ", "abc   Re "),
            line_of(&ad, "   Re "),
            "AeroDyn",
            "Re `abc` is not a number",
        ),
        (
            "aerodyn_tabs",
            swap(ad.clone(), "1   NumTabs", "2   NumTabs"),
            ad.lines().count(),
            "AeroDyn",
            "table 2 of NumTabs = 2 has no `Re` line",
        ),
        (
            "xfoil",
            swap(xfoil(), "  -0.2200", " ******"),
            line_of(&xfoil(), "  -0.2200"),
            "XFOIL",
            "CL `******` is not a number",
        ),
        (
            "xfoil_re",
            swap(xfoil(), "0.200 e 6", "x.y e 6"),
            line_of(&xfoil(), "Ncrit"),
            "XFOIL",
            "cannot read the Reynolds number",
        ),
        (
            "xflr5",
            swap(xflr5_text(), "  0.00650", "  -0.0065"),
            line_of(&xflr5_text(), "  0.00650"),
            "XFLR5",
            "cd -0.0065 is negative",
        ),
        (
            "xflr5_csv",
            swap(xflr5_csv(), "  4.000,", "  4.000,1e9,"),
            line_of(&xflr5_csv(), "  4.000,"),
            "XFLR5",
            "cl 1000000000 is outside",
        ),
        ("c81", swap(c81(), "REF C81 TABLE 1 23 1 23", "REF C81 TABLE 1 24 1 23"), 26, "C81", "C81 CL block"),
    ];
    for (case, text, line, format, needle) in cases {
        let (ok, stderr) = run(case, "polar.dat", &text, "");
        assert!(!ok, "{case}: must fail");
        assert_eq!(stderr.lines().count(), 1, "{case}: {stderr}");
        let want = format!("polar.dat:{line}:1: (read as {format}");
        assert!(
            stderr.contains(&want) && stderr.contains(needle),
            "{case}: want {want} .. {needle}: {stderr}"
        );
    }
}

#[test]
fn the_sweep_keys_of_the_reader() {
    let (ok, e) = run("rad", "naca4412.dat", &ccblade_jl_radians(), "");
    assert!(
        !ok && e.contains("naca4412.dat:4:1: (read as CCBlade)") && e.contains("angle_unit = \"rad\""),
        "{e}"
    );
    let (ok, e) = run("rad_ok", "naca4412.dat", &ccblade_jl_radians(), "angle_unit = \"rad\"\n");
    assert!(ok, "{e}");
    let (ok, e) = run("fmt_ok", "polar.txt", &xfoil(), "format = \"xfoil\"\nangle_unit = \"deg\"\n");
    assert!(ok, "{e}");
    let (ok, e) = run("fmt_wrong", "polar.txt", &xfoil(), "format = \"aerodyn\"\n");
    assert!(
        !ok && e
            .contains("polar.txt:1:1: (read as AeroDyn, as `format = \"aerodyn\"` says) no `NumTabs` line"),
        "{e}"
    );
    for (extra, line, needle) in [
        ("format = \"dat\"\n", 8, "unknown format \"dat\"; expected \"csv\", \"ccblade\", \"aerodyn\", \"xfoil\", \"xflr5\" or \"c81\""),
        ("angle_unit = \"grad\"\n", 8, "unknown angle_unit \"grad\"; expected \"deg\" or \"rad\""),
        ("format = 3\n", 8, "must be a string"),
    ] {
        let (ok, e) = run("bad_key", "polar.txt", &xfoil(), extra);
        let key = if extra.starts_with("format") { "key `airfoil.format`" } else { "key `airfoil.angle_unit`" };
        assert!(!ok && e.contains(&format!("sweep.toml:{line}:")) && e.contains(key) && e.contains(needle), "{extra}: {e}");
    }
    // Without `table`, the reader's keys are refused.
    let dir = scratch("no_table");
    let text = "[rotor]\nradius_m = 1.0\nblades = 3\nsolidity = 0.08\ntip_speed_mps = 150.0\n[airfoil]\nangle_unit = \"rad\"\n[operating]\ncollective_deg = 8.0\n";
    let e = parse_str(&dir.join("s.toml"), text).unwrap_err().to_string();
    assert!(
        e.contains("s.toml:7:") && e.contains("airfoil.angle_unit") && e.contains("give `table` too"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shipped_xflr5_exports_read_unchanged() {
    // The NACA 4412 XFLR5 exports of sweeps/polars/naca4412 (CRLF, twelve numbers a row
    // under a ten-name header), read as they are: Re from the header, cl and cd at 0 deg.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/polars/naca4412");
    let path = dir.join("naca4412_re100k_ncrit6.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\r\n") && text.starts_with("xflr5 v6.61"));
    let t = parse_table(&path, &text, &ReadOptions::default()).unwrap();
    assert_eq!((t.format, t.re.clone()), ("XFLR5", vec![1e5]));
    let s = rotorsweep::cpu::polar::table_polar(&t, 0.0, 0.0, 1e5);
    assert!((s.cl - 0.4546).abs() < 1e-12 && (s.cd - 0.01436).abs() < 1e-12, "{} {}", s.cl, s.cd);
}
