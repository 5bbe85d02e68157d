//! The tabulated polar as the GPU path's storage buffer (`bindings::POLAR_TABLE`
//! of the table pipeline, read by `shaders/common/section_table.wgsl`).

use crate::gpu::layout::TableHeader;
use crate::model::table::{PolarTable, MAX_TABLE_MACHS, MAX_TABLE_RES};
use std::f64::consts::PI;

/// Largest number of bins of the angle lookup (2^18: bins of 0.0014 deg).
pub const MAX_TABLE_BINS: usize = 1 << 18;

/// Halvings of the Mach search that the WGSL `mach_interval` unrolls.
pub const MACH_HALVINGS: u32 = 6;
const _: () = assert!(MAX_TABLE_MACHS - 1 <= 1 << MACH_HALVINGS);
/// Halvings of the Reynolds-number search that the WGSL `re_interval` unrolls.
pub const RE_HALVINGS: u32 = 5;
const _: () = assert!(MAX_TABLE_RES - 1 <= 1 << RE_HALVINGS);

/// Bins of the angle lookup: the fewest equal bins over -pi..pi no wider than the closest
/// two angles of `alpha`, so that each bin holds at most one angle.
fn bin_count(alpha: &[f64]) -> Result<usize, String> {
    let (i, gap) = alpha
        .windows(2)
        .map(|w| w[1] - w[0])
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a table has at least two angles");
    let n = (2.0 * PI / gap).ceil();
    // gap > 0: the angles are strictly increasing.
    if n > MAX_TABLE_BINS as f64 {
        return Err(format!(
            "polar table angles {} and {} deg are too close for the GPU path's lookup (closest allowed: {:.4} deg); use --backend cpu",
            alpha[i].to_degrees(),
            alpha[i + 1].to_degrees(),
            360.0 / MAX_TABLE_BINS as f64
        ));
    }
    Ok((n as usize).max(1))
}

/// The buffer's header and values: the Mach numbers, the angles, cl and cd (airfoil-major,
/// then Re, then Mach), the stall angles lo and hi per airfoil, Re and Mach row, `ln Re` per Re row
/// (0 for the one row of a table without Re interpolation), and for each bin the interval
/// holding the bin's start (as f32: exact below 2^24). Errors are phrased for the user.
pub fn table_buffer(t: &PolarTable) -> Result<(TableHeader, Vec<f32>), String> {
    let n_bins = bin_count(&t.alpha)?;
    let na = t.alpha.len();
    let width = 2.0 * PI / n_bins as f64;
    let mut v: Vec<f32> = Vec::new();
    for part in [&t.mach, &t.alpha, &t.cl, &t.cd, &t.stall_lo, &t.stall_hi] {
        v.extend(part.iter().map(|&x| x as f32));
    }
    let n_re = t.re_rows();
    if t.re.len() > 1 {
        v.extend(t.re.iter().map(|&r| r.ln() as f32));
    } else {
        v.push(0.0);
    }
    v.extend((0..n_bins).map(|b| {
        let start = -PI + b as f64 * width;
        (t.alpha.partition_point(|&a| a <= start).clamp(1, na - 1) - 1) as f32
    }));
    let head = TableHeader {
        n_alpha: na as u32,
        n_mach: t.mach.len() as u32,
        n_bins: n_bins as u32,
        bin_scale: (n_bins as f64 / (2.0 * PI)) as f32,
        n_re: n_re as u32,
        re_scaled: u32::from(t.re_scaling.is_some()),
        ln_re_ref: t.re_scaling.map_or(0.0, |s| s.re_ref.ln() as f32),
        re_exponent: t.re_scaling.map_or(0.0, |s| s.exponent as f32),
        n_foils: t.foils as u32,
    };
    Ok((head, v))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::table::Curve;

    fn table(alpha_deg: &[f64]) -> PolarTable {
        let cl: Vec<f64> = alpha_deg.iter().map(|a| a.to_radians().sin()).collect();
        let cd = vec![0.01; alpha_deg.len()];
        let c = |values: Vec<f64>| Curve { mach: 0.0, alpha_deg: alpha_deg.to_vec(), values };
        PolarTable::build("t.csv".into(), "csv", vec![c(cl)], vec![c(cd)], 0.0).unwrap()
    }

    #[test]
    fn every_bin_holds_at_most_one_angle_and_starts_in_its_interval() {
        let t = table(&[-10.0, -2.0, -1.75, 0.0, 0.5, 4.0, 12.0]);
        let (head, v) = table_buffer(&t).unwrap();
        let na = t.alpha.len();
        let nm = t.mach.len();
        let bins = &v[nm + na + 2 * nm * na + 2 * nm + 1..];
        assert_eq!(bins.len(), head.n_bins as usize);
        let width = 2.0 * PI / f64::from(head.n_bins);
        assert!(width <= 0.25f64.to_radians() + 1e-15);
        for (b, &i) in bins.iter().enumerate() {
            let (lo, hi) = (-PI + b as f64 * width, -PI + (b + 1) as f64 * width);
            let i = i as usize;
            assert!(t.alpha[i] <= lo + 1e-15 && (t.alpha[i + 1] > lo || i == na - 2), "bin {b}");
            assert!(t.alpha.iter().filter(|&&a| a > lo && a < hi).count() <= 1, "bin {b}");
        }
    }

    #[test]
    fn angles_too_close_for_the_lookup_are_refused() {
        let e = table_buffer(&table(&[-10.0, 0.0, 0.0001, 10.0])).unwrap_err();
        assert!(e.contains("too close") && e.contains("--backend cpu"), "{e}");
    }
}
