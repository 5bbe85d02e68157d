//! The blade table on the device: appended to the base-values buffer after the
//! parameters, read by `shaders/common/blade.wgsl` (every kernel has that buffer, so a
//! blade table needs no binding of its own).

use crate::model::blade::{BladeTable, MAX_BLADE_ROWS};

/// Halvings of the row search that the WGSL `blade_interval` unrolls.
pub const BLADE_HALVINGS: u32 = 8;
const _: () = assert!(MAX_BLADE_ROWS - 1 <= 1 << BLADE_HALVINGS);

/// What follows the parameters in the base-values buffer: the row count n (0 without a
/// blade table), then r/R, c/R, twist [rad] and the airfoil index of every row, a column
/// after another (f32: the indices are exact).
pub fn blade_values(blade: Option<&BladeTable>) -> Vec<f32> {
    let Some(b) = blade else { return vec![0.0] };
    let mut v = vec![b.r.len() as f32];
    for column in [&b.r, &b.chord, &b.twist] {
        v.extend(column.iter().map(|&x| x as f32));
    }
    v.extend(b.foil.iter().map(|&f| f as f32));
    v
}
