//! One axis of a heatmap's grid: the values sorted, the cell edges between them
//! (arithmetic or geometric midpoints), and whether the axis is linear, logarithmic,
//! or a list of categories (values that repeat or are not numbers).

use crate::output::png::ticks::format_value;

/// The cells along one axis.
#[derive(Clone, Debug)]
pub struct CellAxis {
    /// Sorted position to index into the picture's values.
    pub order: Vec<usize>,
    /// Index into the picture's values to sorted position.
    pub rank: Vec<usize>,
    /// Cell centres in sorted order (positions on the axis: values, or indices for
    /// categories).
    pub centres: Vec<f64>,
    /// Cell edges, one more than cells.
    pub edges: Vec<f64>,
    /// Logarithmic spacing (equal ratios).
    pub log: bool,
    /// Labels of the cells when the axis is a list of categories.
    pub categories: Option<Vec<String>>,
}

/// Whether the steps between `v` are all equal to their mean within a relative 1e-6.
fn equal_steps(v: &[f64]) -> bool {
    let steps: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    steps.iter().all(|s| (s - mean).abs() <= 1e-6 * mean.abs())
}

impl CellAxis {
    /// The axis of `values`.
    pub fn new(values: &[f64]) -> Self {
        let n = values.len();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
        let sorted: Vec<f64> = order.iter().map(|&k| values[k]).collect();
        let distinct = sorted.windows(2).all(|w| w[1] > w[0]);
        if n < 2 || !distinct || sorted.iter().any(|v| !v.is_finite()) {
            return CellAxis::categories(values);
        }
        let logs: Vec<f64> = sorted.iter().map(|v| v.ln()).collect();
        let log = n >= 3 && sorted[0] > 0.0 && !equal_steps(&sorted) && equal_steps(&logs);
        let (space, back): (Vec<f64>, fn(f64) -> f64) =
            if log { (logs, f64::exp) } else { (sorted.clone(), |v| v) };
        let mut edges = vec![back(space[0] - (space[1] - space[0]) / 2.0)];
        edges.extend(space.windows(2).map(|w| back((w[0] + w[1]) / 2.0)));
        edges.push(back(space[n - 1] + (space[n - 1] - space[n - 2]) / 2.0));
        let mut rank = vec![0; n];
        for (pos, &k) in order.iter().enumerate() {
            rank[k] = pos;
        }
        CellAxis { order, rank, centres: sorted, edges, log, categories: None }
    }

    /// An axis of equal cells in the values' own order, labelled by value.
    fn categories(values: &[f64]) -> Self {
        let n = values.len();
        CellAxis {
            order: (0..n).collect(),
            rank: (0..n).collect(),
            centres: (0..n).map(|k| k as f64).collect(),
            edges: (0..=n).map(|k| k as f64 - 0.5).collect(),
            log: false,
            categories: Some(values.iter().map(|&v| format_value(v)).collect()),
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.order.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_log_and_category_axes() {
        let lin = CellAxis::new(&[0.0, 1.0, 2.0, 3.0]);
        assert!(!lin.log && lin.categories.is_none());
        assert_eq!(lin.edges, [-0.5, 0.5, 1.5, 2.5, 3.5]);
        let geo: Vec<f64> = (0..4).map(|i| 0.01 * 10f64.powi(i)).collect();
        let log = CellAxis::new(&geo);
        assert!(log.log);
        assert!((log.edges[1] - 0.01 * 10f64.sqrt()).abs() < 1e-12);
        // Descending values are placed by value; ranks map the picture's order.
        let down = CellAxis::new(&[1.0, 0.8, 0.6]);
        assert_eq!(down.order, [2, 1, 0]);
        assert_eq!(down.rank, [2, 1, 0]);
        assert!((down.edges[0] - 0.5).abs() < 1e-12 && (down.edges[3] - 1.1).abs() < 1e-12);
        // Irregular lists get their own midpoints.
        let odd = CellAxis::new(&[1.0, 2.0, 4.5]);
        assert!(!odd.log && (odd.edges[2] - 3.25).abs() < 1e-12);
        // One value, or repeated values: categories.
        assert_eq!(CellAxis::new(&[8.0]).categories, Some(vec!["8".to_string()]));
        let rep = CellAxis::new(&[2.0, 2.0, 3.0]);
        assert_eq!(rep.edges, [-0.5, 0.5, 1.5, 2.5]);
        assert_eq!(rep.order, [0, 1, 2]);
    }
}
