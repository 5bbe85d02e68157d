//! Placing labels and legends where they overlap nothing: the boxes already taken, and
//! the first free one among candidate positions.

use super::canvas::{Point, Rect};

/// The boxes already taken by labels, markers and data.
#[derive(Clone, Debug, Default)]
pub struct Occupied {
    /// The boxes.
    boxes: Vec<Rect>,
}

impl Occupied {
    /// Nothing taken.
    pub fn new() -> Self {
        Occupied::default()
    }

    /// Takes `r`.
    pub fn add(&mut self, r: Rect) {
        self.boxes.push(r);
    }

    /// Takes a small box around each of `points` (data a label must not cover).
    pub fn add_points(&mut self, points: impl IntoIterator<Item = Point>, radius: f32) {
        self.boxes.extend(points.into_iter().map(|p| Rect::centred(p.x, p.y, 2.0 * radius, 2.0 * radius)));
    }

    /// Takes small boxes along the polyline `points`, about every `radius`.
    pub fn add_polyline(&mut self, points: &[Point], radius: f32) {
        for w in points.windows(2) {
            let len = (w[1].x - w[0].x).hypot(w[1].y - w[0].y);
            let n = (len / radius.max(0.5)).ceil().max(1.0) as usize;
            let along = (0..=n).map(|k| {
                let t = k as f32 / n as f32;
                Point { x: w[0].x + t * (w[1].x - w[0].x), y: w[0].y + t * (w[1].y - w[0].y) }
            });
            self.add_points(along, radius);
        }
    }

    /// How many taken boxes `r` overlaps.
    pub fn overlaps(&self, r: &Rect) -> usize {
        self.boxes.iter().filter(|b| b.intersects(r)).count()
    }

    /// Whether `r` overlaps nothing taken.
    pub fn is_free(&self, r: &Rect) -> bool {
        self.overlaps(r) == 0
    }

    /// The first of `candidates` inside `bounds` that overlaps nothing; it is taken.
    pub fn take_first(&mut self, candidates: impl IntoIterator<Item = Rect>, bounds: Rect) -> Option<Rect> {
        let found = candidates.into_iter().find(|c| bounds.contains(c) && self.is_free(c))?;
        self.add(found);
        Some(found)
    }

    /// Of `candidates` (all inside `bounds` are tried), the one overlapping the fewest
    /// taken boxes, the earliest on ties; it is taken. `None` when none lies inside.
    pub fn take_best(&mut self, candidates: impl IntoIterator<Item = Rect>, bounds: Rect) -> Option<Rect> {
        let best = candidates
            .into_iter()
            .filter(|c| bounds.contains(c))
            .enumerate()
            .min_by_key(|(k, c)| (self.overlaps(c), *k))
            .map(|(_, c)| c)?;
        self.add(best);
        Some(best)
    }
}

/// Boxes of `width` x `height` in the corners and edge middles of `area`, `pad` inside
/// it, in matplotlib's order of preference for a legend: upper right, upper left, lower
/// left, lower right, right, left, lower centre, upper centre.
pub fn legend_spots(area: Rect, width: f32, height: f32, pad: f32) -> Vec<Rect> {
    let (l, r) = (area.x0 + pad, area.x1 - pad - width);
    let (t, b) = (area.y0 + pad, area.y1 - pad - height);
    let (cx, cy) = ((area.x0 + area.x1 - width) / 2.0, (area.y0 + area.y1 - height) / 2.0);
    [(r, t), (l, t), (l, b), (r, b), (r, cy), (l, cy), (cx, b), (cx, t)]
        .map(|(x, y)| Rect::new(x, y, x + width, y + height))
        .to_vec()
}

/// Boxes of `width` x `height` beside a marker at `(x, y)` of radius `r`: right, left,
/// above, below, then the four diagonals.
pub fn beside(x: f32, y: f32, r: f32, width: f32, height: f32) -> Vec<Rect> {
    let gap = r + 4.0;
    let (w2, h2) = (width / 2.0, height / 2.0);
    [
        (x + gap + w2, y),
        (x - gap - w2, y),
        (x, y - gap - h2),
        (x, y + gap + h2),
        (x + gap + w2, y - gap - h2),
        (x - gap - w2, y - gap - h2),
        (x + gap + w2, y + gap + h2),
        (x - gap - w2, y + gap + h2),
    ]
    .map(|(cx, cy)| Rect::centred(cx, cy, width, height))
    .to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn takes_the_first_free_spot() {
        let mut o = Occupied::new();
        let bounds = Rect::new(0.0, 0.0, 100.0, 100.0);
        o.add(Rect::new(40.0, 40.0, 60.0, 60.0));
        let spots = beside(50.0, 50.0, 10.0, 20.0, 10.0);
        let got = o.take_first(spots.clone(), bounds).unwrap();
        assert_eq!(got, spots[0]);
        assert!(!got.intersects(&Rect::new(40.0, 40.0, 60.0, 60.0)));
        // The spot just taken is no longer free.
        assert_eq!(o.take_first([got], bounds), None);
        // Outside the bounds nothing is taken.
        assert_eq!(o.take_first([Rect::new(90.0, 0.0, 120.0, 10.0)], bounds), None);
        let corners = legend_spots(bounds, 30.0, 20.0, 5.0);
        assert_eq!(corners[0], Rect::new(65.0, 5.0, 95.0, 25.0));
        o.add(corners[0]);
        assert_eq!(o.take_best(corners.clone(), bounds), Some(corners[1]));
    }
}
