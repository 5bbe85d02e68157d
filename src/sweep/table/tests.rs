//! The readers on small tables of each format: values at the nodes, layouts, errors.

use super::*;
use crate::cpu::polar::table_polar;

fn parse(text: &str) -> Result<PolarTable, InputError> {
    parse_table(Path::new("polar.dat"), text, &ReadOptions::default())
}

fn fault(text: &str, line: usize, needle: &str) {
    let e = parse(text).expect_err("a bad table is refused").to_string();
    assert!(e.starts_with(&format!("polar.dat:{line}:")), "{e}");
    assert!(e.contains(needle), "{e}");
    assert!(!e.contains('\n'));
}

const CSV: &str = "alpha_deg,cl,cd\n-10,-1.0,0.02\n0,0.0,0.01\n10,1.0,0.02\n";

#[test]
fn csv_exact_at_nodes_and_linear_between() {
    let t = parse(CSV).unwrap();
    assert_eq!(t.format, "CSV");
    for (a, cl, cd) in [(-10.0, -1.0, 0.02), (0.0, 0.0, 0.01), (10.0, 1.0, 0.02)] {
        let s = table_polar(&t, f64::to_radians(a), 0.3, 0.0);
        assert!((s.cl - cl).abs() < 1e-12 && (s.cd - cd).abs() < 1e-12, "{a}: {s:?}");
    }
    let s = table_polar(&t, 2.5f64.to_radians(), 0.0, 0.0);
    assert!((s.cl - 0.25).abs() < 1e-12 && (s.cd - 0.0125).abs() < 1e-12, "{s:?}");
    assert!(t.extended());
}

#[test]
fn csv_with_mach_interpolates_linearly_in_mach_and_clamps() {
    let text = "mach,alpha_deg,cl,cd\n0.2,-180,0,0.02\n0.2,180,0,0.02\n0.6,-180,0,0.04\n0.6,0,0.4,0.03\n0.6,180,0,0.04\n";
    let t = parse(text).unwrap();
    assert_eq!(t.mach, vec![0.2, 0.6]);
    assert!(!t.extended());
    let at = |m: f64| table_polar(&t, 0.0, m, 0.0);
    assert!((at(0.4).cl - 0.2).abs() < 1e-12 && (at(0.4).cd - 0.025).abs() < 1e-12);
    assert!((at(0.0).cl - 0.0).abs() < 1e-12 && (at(0.9).cl - 0.4).abs() < 1e-12);
}

#[test]
fn xfoil_csv_reads_as_published() {
    let p = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/polars/naca0015_xfoil_re200k_ncrit5.csv");
    let text = std::fs::read_to_string(p).unwrap();
    let t = parse(&text).unwrap();
    let s = table_polar(&t, 7f64.to_radians(), 0.1, 0.0);
    assert!(s.cl > 0.6 && s.cl < 1.0 && !s.stalled, "{s:?}");
    assert!(t.extended() && t.stall_hi[0].to_degrees() > 10.0);
}

#[test]
fn text_format_reads_the_ccblade_file() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/polars/naca0012v2.txt"))
        .unwrap();
    let t = parse(&text).unwrap();
    assert_eq!(t.format, "CCBlade");
    assert!(!t.extended());
    // Nodes of the file: 180 0.0 0.001 and -174.92857142857144 0.25007462966349114 0.005166086475097268.
    let s = table_polar(&t, std::f64::consts::PI, 0.0, 0.0);
    assert!((s.cl - 0.0).abs() < 1e-12 && (s.cd - 0.001).abs() < 1e-12);
    let s = table_polar(&t, (-174.92857142857144f64).to_radians(), 0.5, 0.0);
    assert!((s.cl - 0.25007462966349114).abs() < 1e-12 && (s.cd - 0.005166086475097268).abs() < 1e-12);
    assert!(s.stalled);
    assert!((t.nominal.lift_slope - 6.0).abs() < 1.0, "{:?}", t.nominal);
}

const C81_WS: &str = "TEST AIRFOIL 2 3 2 3\n0.3 0.6\n-180 0.0 0.0\n0 0.1 0.2\n180 0.0 0.0\n0.3 0.6\n-180 0.02 0.03\n0 0.01 0.02\n180 0.02 0.03\n";

#[test]
fn c81_whitespace_and_fixed_width() {
    let t = parse(C81_WS).unwrap();
    assert_eq!(t.format, "C81");
    assert_eq!(t.mach, vec![0.3, 0.6]);
    let s = table_polar(&t, 0.0, 0.45, 0.0);
    assert!((s.cl - 0.15).abs() < 1e-12 && (s.cd - 0.015).abs() < 1e-12, "{s:?}");
    // Classic layout: name in 30 columns, I2 counts, F7 fields that run together.
    let f7 = |v: &[f64]| v.iter().map(|x| format!("{x:7.4}")).collect::<String>();
    let mut text = format!("{:<30}{:>2}{:>2}{:>2}{:>2}\n", "NACA 0012 C81", 2, 3, 2, 3);
    text += &format!("       {}\n", f7(&[0.3, 0.6]));
    for row in [[-180.0, -0.0123, -0.0456], [0.0, 0.1, 0.2], [180.0, 0.0, 0.0]] {
        text += &format!("{:7.1}{}\n", row[0], f7(&row[1..]));
    }
    text += &format!("       {}\n", f7(&[0.3, 0.6]));
    for row in [[-180.0, 0.0123, 0.0456], [0.0, 0.01, 0.02], [180.0, 0.02, 0.03]] {
        text += &format!("{:7.1}{}\n", row[0], f7(&row[1..]));
    }
    let t = parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(t.format, "C81");
    // (-180 deg wraps to +180: just above it.)
    let s = table_polar(&t, -std::f64::consts::PI + 1e-12, 0.6, 0.0);
    assert!((s.cl + 0.0456).abs() < 1e-9 && (s.cd - 0.0456).abs() < 1e-9, "{s:?}");
}

#[test]
fn c81_continuation_lines_after_nine_values() {
    let machs: Vec<f64> = (0..11).map(|i| 0.1 * f64::from(i)).collect();
    let f7 = |v: &[f64]| v.iter().map(|x| format!("{x:7.3}")).collect::<String>();
    let mut text = format!("{:<30}{:>2}{:>2}{:>2}{:>2}\n", "WIDE", 11, 2, 11, 2);
    for _ in 0..2 {
        text += &format!("       {}\n       {}\n", f7(&machs[..9]), f7(&machs[9..]));
        for a in [-180.0, 180.0] {
            text += &format!("{a:7.1}{}\n       {}\n", f7(&machs[..9]), f7(&machs[9..]));
        }
    }
    let t = parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(t.mach.len(), 11);
    assert!((table_polar(&t, 0.0, 0.55, 0.0).cl - 0.55).abs() < 1e-6);
}

#[test]
fn bad_tables_name_file_and_line() {
    fault("alpha_deg,cl,cd\n0,0.0,0.01\n-5,0.1,0.02\n", 3, "alpha must increase");
    fault("alpha_deg,cl,cd\n0,0.0,0.01\n5,NaN,0.02\n", 3, "not a finite number");
    fault("alpha_deg,cl\n0,0.0\n5,0.5\n", 1, "missing column `cd`");
    fault("x,y\n1,2\n", 1, "missing columns");
    fault("alpha_deg,cl,cd\n0,0.0,0.01\n", 2, "fewer than two rows");
    fault("naca\n1e6\n0.0\n0 0.0\n", 4, "missing columns");
    fault("naca\n1e6\n0.0\n0 0 0.01\n-1 0 0.01\n", 5, "alpha must increase");
    // A C81 block with the wrong count: the header says 3 rows of CL, the file has 2.
    fault("T 2 3 2 3\n0.3 0.6\n-180 0.0 0.0\n180 0.0 0.0\n0.3 0.6\n", 5, "C81 CL block");
    fault("T 2 2 2 2\n0.3 0.6\n-180 0.0 0.0\n180 0.0\n", 4, "alpha row 2 holds 2 values");
    // Counts beyond the file's length, negative or absurd values.
    fault("T 2 99999999999 2 3\n0.3 0.6\n-180 0.0 0.0\n", 1, "the file has 2 lines");
    fault("T 100 3 2 3\n0.3 0.6\n", 1, "at most 64 Mach numbers");
    fault("alpha_deg,cl,cd\n0,0.0,-0.01\n5,0.5,0.02\n", 2, "cd -0.01 is negative");
    fault("alpha_deg,cl,cd\n0,0.0,0.01\n5,1e6,0.02\n", 3, "cl 1000000 is outside");
    fault("alpha_deg,cl,cd,mach\n0,0.0,0.01,-1\n5,0.5,0.02,-1\n", 2, "Mach number -1");
    fault("T 1 2 1 2\n0.3\n-180 0.0\n180 0.0\n0.3\n-180 -0.02\n180 0.0\n", 6, "cd -0.02 is negative");
    let options = ReadOptions { cd_offset: -0.015, ..ReadOptions::default() };
    let e = parse_table(Path::new("polar.dat"), CSV, &options).unwrap_err().to_string();
    assert!(e.starts_with("polar.dat:3:") && e.contains("with cd_offset = -0.015"), "{e}");
}

#[test]
fn sweep_keys_of_a_table() {
    use crate::sweep::parse::parse_str;
    let sweep = |airfoil: &str, numerics: &str| {
        let text = format!("[rotor]\nradius_m = 1.0\nblades = 3\nsolidity = 0.08\ntip_speed_mps = 150.0\n[airfoil]\n{airfoil}\n[operating]\ncollective_deg = 8.0\n[numerics]\n{numerics}\n");
        parse_str(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/t.toml")), &text)
    };
    // Relative to the sweep file's folder; nominal values stand in for the keys.
    let s = sweep("table = \"polars/naca0012v2.txt\"\ncd_offset = 0.014", "").unwrap();
    let t = s.table.as_ref().unwrap();
    assert!((s.base[crate::model::params::Param::LiftSlope.index()] - t.nominal.lift_slope).abs() < 1e-15);
    assert!(!s.options.compressibility);
    assert!((table_polar(t, 0.0, 0.0, 0.0).cd - (0.0072009427609759 + 0.014)).abs() < 1e-9);
    let d = s.design(0);
    assert!(d.table.is_some());
    for (airfoil, numerics, needle) in [
        ("table = \"polars/naca0012v2.txt\"\ncd0 = 0.01", "", "airfoil.cd0"),
        ("table = \"polars/naca0012v2.txt\"\ncompressibility = true", "", "airfoil.compressibility"),
        ("table = \"polars/naca0012v2.txt\"", "small_angle = true", "numerics.small_angle"),
        ("table = \"polars/missing.csv\"", "", "no such file"),
        ("cd_offset = 0.01", "", "applies to a tabulated polar only"),
    ] {
        let e = sweep(airfoil, numerics).expect_err(needle).to_string();
        assert!(e.contains(needle) && e.contains("t.toml:"), "{e}");
    }
}

#[test]
fn csv_lines_count_comments_blank_lines_and_quotes() {
    let text = "# a comment, with commas\n\n\"alpha\",\"cl\",\"cd\",\"note\"\n# c2\n-10,-1.0,0.02,\"a, b\"\n\n0,0.0,0.01,x\n5,NaN,0.02,y\n";
    fault(text, 8, "(read as CSV) cl `NaN` is not a finite number");
    let t = parse("Mach,0.3\nReynolds number,5e5\nalpha,cl,cd\n-10,-1,0.02\n10,1,0.02\n").unwrap();
    assert_eq!((t.mach.clone(), t.re), (vec![0.3], vec![5e5]));
    fault("Re,-5\nalpha,cl,cd\n-10,-1,0.02\n10,1,0.02\n", 1, "Reynolds number -5 is outside");
    fault(
        "re,alpha,cl,cd\n2e5,-10,-1,0.02\n3e5,10,1,0.02\n",
        2,
        "fewer than two rows at Mach 0 and Reynolds number 2e5",
    );
}

#[test]
fn ccblade_variants_old_mac_line_ends_and_one_number_line() {
    let t = parse("name, with commas\r1e6\r0.0\r-10 -1 0.02\r0 0 0.01\r10 1 0.02\r").unwrap();
    assert_eq!((t.format, t.re), ("CCBlade", vec![1e6]));
    // One line of one number: the Reynolds number; tabs between the values.
    let t = parse("name\n2e5\n-10\t-1\t0.02\n10\t1\t0.02\n").unwrap();
    assert_eq!((t.re, t.mach.clone()), (vec![2e5], vec![0.0]));
    fault(
        "name\nabc\n-10 -1 0.02\n10 1 0.02\n",
        2,
        "(read as CCBlade: no format's signature found) Reynolds number `abc` is not a number",
    );
    fault("name\n1e6\n0.0\n", 4, "fewer than two rows");
}

/// An AeroDyn file of `tables` (Re in millions, keyword of the control line).
fn aerodyn(tables: &[(&str, &str)]) -> String {
    let mut t = format!("! AirfoilInfo v1.00\n\"DEFAULT\"   InterpOrd   - Interpolation order\n{}   NumTabs   - Number of airfoil tables\n", tables.len());
    for (re, ctrl) in tables {
        t += &format!("{re}   Re   - Reynolds number in millions\n0   {ctrl}   - control setting\nFalse   InclUAdata\n3   NumAlf   - rows\n-10 -1 0.02 0 ! a row with a comment\n0 0 0.01 0\n10 1 0.02 0\n");
    }
    t
}

#[test]
fn aerodyn_keywords_and_its_refusals() {
    let t = parse(&aerodyn(&[("0.5", "Ctrl")])).unwrap();
    assert_eq!((t.format, t.re), ("AeroDyn", vec![5e5]));
    let two = aerodyn(&[("0.5", "UserProp"), ("0.5", "UserProp")]);
    fault(&two, 11, "(read as AeroDyn) table 2 has the Reynolds number of table 1 (0.5 million): tables that differ by UserProp only are not read");
    fault(
        &aerodyn(&[("0.5", "UserProp")]).replace("3   NumAlf", "99   NumAlf"),
        7,
        "NumAlf = 99: must be >= 1, and the file has 3 lines after this one",
    );
    fault(
        &aerodyn(&[("0.5", "UserProp")]).replace("   NumAlf", "   NumRows"),
        4,
        "table 1 of NumTabs = 1 has no `NumAlf` line",
    );
    fault(
        &aerodyn(&[("0.5", "UserProp")]).replace("0 0 0.01 0", "0 0"),
        9,
        "row 2 of NumAlf = 3 (line 7) holds 2 values",
    );
}

#[test]
fn xfoil_layouts_sorted_rows_and_refusals() {
    let ruled = "  alpha    CL        CD\n ------ -------- ---------\n   0.000   0.0000   0.01000\n  10.000   1.0000   0.02000\n   0.000   0.5000   0.01000\n -10.000  -1.0000   0.02000\n";
    assert_eq!(detect(ruled), Some(TableFormat::Xfoil));
    let t = parse(ruled).unwrap();
    assert!(t.re.is_empty());
    // Sorted, and the repeated 0 deg keeps its first row.
    let s = table_polar(&t, 0.0, 0.0, 0.0);
    assert!(s.cl.abs() < 1e-12 && (s.cd - 0.01).abs() < 1e-12, "{s:?}");
    let type4 = "xflr5 v6.47\n\n Calculated polar for: X\n\n  alpha     Re      CL        CD\n ------- -------- -------- ---------\n   2.000   100000   0.2000   0.01000\n   2.000   200000   0.2100   0.00900\n";
    fault(type4, 5, "(read as XFLR5) a column of Reynolds numbers");
    fault("       XFOIL         Version 6.99\n no table\n", 1, "(read as XFOIL) no table header line");
}

#[test]
fn an_empty_table_is_refused_on_line_one() {
    fault("\u{feff}\n  \n", 1, "the polar table is empty");
    for &(_, f) in TableFormat::SPELLINGS {
        let options = ReadOptions { format: Some(f), ..ReadOptions::default() };
        let e = parse_table(Path::new("polar.dat"), "", &options).unwrap_err().to_string();
        assert!(e.starts_with("polar.dat:1:1: the polar table is empty"), "{e}");
    }
}
