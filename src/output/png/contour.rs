//! Contour lines: marching squares over a grid of values (cells without a value break
//! the lines), joined into polylines, and labels placed inline where a line runs
//! straight enough, the line cut under each label, no label overlapping another.

use super::canvas::{Point, Rect};
use super::place::Occupied;
use super::text::{font, Align, Placed};
use std::collections::HashMap;

/// One contour line in grid coordinates: `x` is the column index, `y` the row index
/// (fractional between the grid points).
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Its points; a closed line repeats its first point at the end.
    pub points: Vec<(f64, f64)>,
    /// Whether the line closes on itself.
    pub closed: bool,
}

/// The lines where the `nx` x `ny` grid `z` (row-major, `z[j * nx + i]`) crosses
/// `level`. Values equal to the level count as below it; saddles are resolved by the
/// mean of the four corners.
pub fn contour(z: &[Option<f64>], nx: usize, ny: usize, level: f64) -> Vec<Line> {
    if nx < 2 || ny < 2 || z.len() != nx * ny {
        return Vec::new();
    }
    let n_h = (nx - 1) * ny;
    let h = |i: usize, j: usize| j * (nx - 1) + i;
    let v = |i: usize, j: usize| n_h + j * nx + i;
    let mut points: HashMap<usize, (f64, f64)> = HashMap::new();
    let mut segments: Vec<[usize; 2]> = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let Some(vals) = corners
                .iter()
                .map(|&(a, b)| z[b * nx + a].filter(|x| x.is_finite()))
                .collect::<Option<Vec<f64>>>()
            else {
                continue;
            };
            let above: Vec<bool> = vals.iter().map(|&x| x > level).collect();
            // Edges: bottom (0-1), right (1-2), top (3-2), left (0-3), with their ids.
            let edges = [(0, 1, h(i, j)), (1, 2, v(i + 1, j)), (3, 2, h(i, j + 1)), (0, 3, v(i, j))];
            let mut crossing = Vec::with_capacity(4);
            for (k, &(a, b, id)) in edges.iter().enumerate() {
                if above[a] != above[b] {
                    let t = (level - vals[a]) / (vals[b] - vals[a]);
                    let (pa, pb) = (corners[a], corners[b]);
                    let p = (
                        pa.0 as f64 + t * (pb.0 as f64 - pa.0 as f64),
                        pa.1 as f64 + t * (pb.1 as f64 - pa.1 as f64),
                    );
                    points.insert(id, p);
                    crossing.push((k, id));
                }
            }
            match crossing.len() {
                2 => segments.push([crossing[0].1, crossing[1].1]),
                4 => {
                    // A saddle: cut off the corners on the other side of the centre.
                    let centre = vals.iter().sum::<f64>() / 4.0 > level;
                    let id = |k: usize| edges[k].2;
                    for (corner, (e1, e2)) in [(0, (3, 0)), (1, (0, 1)), (2, (1, 2)), (3, (2, 3))] {
                        if above[corner] != centre {
                            segments.push([id(e1), id(e2)]);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    join(&segments, &points)
}

/// Joins segments (pairs of edge ids) sharing an edge into polylines.
fn join(segments: &[[usize; 2]], points: &HashMap<usize, (f64, f64)>) -> Vec<Line> {
    let mut at: HashMap<usize, Vec<usize>> = HashMap::new();
    for (s, seg) in segments.iter().enumerate() {
        for &e in seg {
            at.entry(e).or_default().push(s);
        }
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        // Walk forward from the segment's second end, then backward from its first.
        let mut walk = |from: usize| {
            let mut chain = vec![from];
            let mut edge = from;
            while let Some(&next) = at[&edge].iter().find(|&&s| !used[s]) {
                used[next] = true;
                edge = if segments[next][0] == edge { segments[next][1] } else { segments[next][0] };
                chain.push(edge);
            }
            chain
        };
        let forward = walk(segments[start][1]);
        let mut edges: Vec<usize> = walk(segments[start][0]).into_iter().rev().collect();
        edges.extend(forward);
        let closed = edges.len() > 2 && edges.first() == edges.last();
        lines.push(Line { points: edges.iter().map(|e| points[e]).collect(), closed });
    }
    lines
}

/// A contour line on the canvas, with its labels.
#[derive(Clone, Debug, Default)]
pub struct Labelled {
    /// The pieces of line to draw (cut under the labels).
    pub pieces: Vec<Vec<Point>>,
    /// The labels: text anchor (centre) and angle in degrees counter-clockwise.
    pub labels: Vec<(Point, f32)>,
}

/// `pts` without the points closer than `step` to the last one kept (the ends kept):
/// a dense grid's contours lose points no picture can show.
pub fn thin(pts: Vec<Point>, step: f32) -> Vec<Point> {
    let Some(&last) = pts.last() else {
        return pts;
    };
    let mut out: Vec<Point> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last().is_none_or(|q| (p.x - q.x).hypot(p.y - q.y) >= step) {
            out.push(p);
        }
    }
    if out.last() != Some(&last) {
        if out.len() > 1 {
            out.pop();
        }
        out.push(last);
    }
    out
}

/// Cumulative arc lengths along `pts`.
fn arc_lengths(pts: &[Point]) -> Vec<f32> {
    let mut s = vec![0.0];
    for w in pts.windows(2) {
        let last = s[s.len() - 1];
        s.push(last + (w[1].x - w[0].x).hypot(w[1].y - w[0].y));
    }
    s
}

/// The point at arc length `at` along `pts`.
fn point_at(pts: &[Point], cum: &[f32], at: f32) -> Point {
    let k = cum.partition_point(|&c| c < at).clamp(1, pts.len() - 1);
    let seg = cum[k] - cum[k - 1];
    let t = if seg > 0.0 { ((at - cum[k - 1]) / seg).clamp(0.0, 1.0) } else { 0.0 };
    let (a, b) = (pts[k - 1], pts[k]);
    Point { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) }
}

/// The part of `pts` from arc length `from` to `to`.
fn sub_line(pts: &[Point], cum: &[f32], from: f32, to: f32) -> Vec<Point> {
    let mut out = vec![point_at(pts, cum, from)];
    out.extend(pts.iter().zip(cum).filter(|(_, &c)| c > from && c < to).map(|(p, _)| *p));
    out.push(point_at(pts, cum, to));
    out
}

/// Labels `line` (on the canvas) with `text` at font size `size` where it runs
/// straight for the label's length, inside `bounds` and clear of `occupied` (the label
/// box is taken); at most one label per line. Lines shorter than three label lengths
/// stay unlabelled.
pub fn label_line(
    line: &[Point],
    closed: bool,
    text: &str,
    size: f32,
    bounds: Rect,
    occupied: &mut Occupied,
) -> Labelled {
    let whole = Labelled { pieces: vec![line.to_vec()], labels: Vec::new() };
    if line.len() < 2 {
        return whole;
    }
    let cum = arc_lengths(line);
    let length = cum[cum.len() - 1];
    let w = font().width(text, size) + 0.8 * size;
    if length < 3.0 * w {
        return whole;
    }
    for frac in [0.5, 0.375, 0.625, 0.25, 0.75, 0.125, 0.875] {
        let s = (frac * length).clamp(w, length - w);
        let (a, b) = (point_at(line, &cum, s - w / 2.0), point_at(line, &cum, s + w / 2.0));
        let chord = (b.x - a.x).hypot(b.y - a.y);
        let span = sub_line(line, &cum, s - w / 2.0, s + w / 2.0);
        let bend = span.iter().map(|p| distance_to_chord(*p, a, b)).fold(0.0f32, f32::max);
        if chord < 0.92 * w || bend > 0.3 * size {
            continue;
        }
        let mut angle = (-(b.y - a.y)).atan2(b.x - a.x).to_degrees();
        if angle > 90.0 {
            angle -= 180.0;
        } else if angle <= -90.0 {
            angle += 180.0;
        }
        let centre = point_at(line, &cum, s);
        let ink = Placed::new(text, centre.x, centre.y, size, Align::Centre, angle).ink_box().inflate(1.5);
        if !bounds.contains(&ink) || !occupied.is_free(&ink) {
            continue;
        }
        occupied.add(ink);
        let (cut0, cut1) = (s - w / 2.0, s + w / 2.0);
        let mut pieces = Vec::new();
        if closed {
            let mut rest = sub_line(line, &cum, cut1, length);
            rest.extend(sub_line(line, &cum, 0.0, cut0).into_iter().skip(1));
            pieces.push(rest);
        } else {
            pieces.push(sub_line(line, &cum, 0.0, cut0));
            pieces.push(sub_line(line, &cum, cut1, length));
        }
        return Labelled { pieces, labels: vec![(centre, angle)] };
    }
    whole
}

/// Distance from `p` to the line through `a` and `b`.
fn distance_to_chord(p: Point, a: Point, b: Point) -> f32 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len = dx.hypot(dy);
    if len == 0.0 {
        return (p.x - a.x).hypot(p.y - a.y);
    }
    ((p.x - a.x) * dy - (p.y - a.y) * dx).abs() / len
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cone `z = |(x, y) - c|` sampled on an `n` x `n` grid of spacing `h`.
    fn cone(n: usize, h: f64, c: (f64, f64)) -> Vec<Option<f64>> {
        (0..n * n).map(|k| Some(((k % n) as f64 * h - c.0).hypot((k / n) as f64 * h - c.1))).collect()
    }

    #[test]
    fn the_level_sets_of_a_cone_are_circles() {
        let (n, h, c) = (41, 0.25, (5.1, 4.9));
        let z = cone(n, h, c);
        for r in [1.0, 2.5, 4.0] {
            let lines = contour(&z, n, n, r);
            assert_eq!(lines.len(), 1, "one line at r = {r}");
            let line = &lines[0];
            assert!(line.closed && line.points.first() == line.points.last(), "closed at r = {r}");
            // Linear interpolation along grid edges of a convex function: within h^2/(8 r).
            for &(i, j) in &line.points {
                let d = (i * h - c.0).hypot(j * h - c.1);
                assert!((d - r).abs() < h * h / (8.0 * r) + 1e-9, "r = {r}: point at distance {d}");
            }
            // The points go all the way round: about 2 pi r / h of them.
            let expected = 2.0 * std::f64::consts::PI * r / h;
            assert!(line.points.len() as f64 > expected, "{} points at r = {r}", line.points.len());
        }
    }

    #[test]
    fn missing_cells_break_lines_and_planes_give_straight_lines() {
        // z = x: the level 2.5 runs up the middle of column 2..3.
        let (nx, ny) = (6, 5);
        let mut z: Vec<Option<f64>> = (0..nx * ny).map(|k| Some((k % nx) as f64)).collect();
        let lines = contour(&z, nx, ny, 2.5);
        assert_eq!(lines.len(), 1);
        assert!(!lines[0].closed);
        assert!(lines[0].points.iter().all(|p| (p.0 - 2.5).abs() < 1e-12));
        assert_eq!(lines[0].points.len(), ny);
        // A missing value in row 2 breaks the line in two.
        z[2 * nx + 2] = None;
        let lines = contour(&z, nx, ny, 2.5);
        assert_eq!(lines.len(), 2, "{lines:?}");
    }

    #[test]
    fn thinning_keeps_the_ends_and_drops_crowded_points() {
        let pts: Vec<Point> = (0..=100).map(|k| Point { x: 0.1 * k as f32, y: 0.0 }).collect();
        let thinned = thin(pts.clone(), 1.0);
        assert_eq!(thinned.first(), pts.first());
        assert_eq!(thinned.last(), pts.last());
        assert!(thinned.len() <= 12 && thinned.len() >= 10, "{}", thinned.len());
        assert_eq!(thin(pts[..1].to_vec(), 1.0).len(), 1);
    }

    #[test]
    fn labels_cut_the_line_and_avoid_each_other() {
        let line: Vec<Point> = (0..=100).map(|k| Point { x: 10.0 + 4.0 * k as f32, y: 200.0 }).collect();
        let bounds = Rect::new(0.0, 0.0, 500.0, 400.0);
        let mut occupied = Occupied::new();
        let first = label_line(&line, false, "0.72", 10.0, bounds, &mut occupied);
        assert_eq!(first.labels.len(), 1);
        let (centre, angle) = first.labels[0];
        assert!((centre.x - 210.0).abs() < 1.0 && angle.abs() < 1e-3, "{centre:?} {angle}");
        assert_eq!(first.pieces.len(), 2);
        assert!(first.pieces[0].last().unwrap().x < centre.x - 10.0);
        assert!(first.pieces[1][0].x > centre.x + 10.0);
        // The same line again: the middle is taken, the label moves along.
        let second = label_line(&line, false, "0.72", 10.0, bounds, &mut occupied);
        assert_eq!(second.labels.len(), 1);
        assert!((second.labels[0].0.x - centre.x).abs() > 20.0);
        // A short line stays unlabelled and whole.
        let short = label_line(&line[..8], false, "0.72", 10.0, bounds, &mut occupied);
        assert!(short.labels.is_empty() && short.pieces.len() == 1);
    }
}
