//! Clipping of polylines and bands to the plotting rectangle.

/// Clips a polyline to the rectangle `x.0 ≤ x ≤ x.1`, `y.0 ≤ y ≤ y.1` (Liang–Barsky per
/// segment), returning the visible runs. plotters does not clip paths to the plotting area, so
/// a curve leaving an explicit axis range would otherwise be drawn over the margins.
pub(crate) fn clip_polyline(
    points: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| (x.0..=x.1).contains(&p.0) && (y.0..=y.1).contains(&p.1);
    if points.len() == 1 {
        return if inside(points[0]) {
            vec![points.to_vec()]
        } else {
            Vec::new()
        };
    }
    let mut runs = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        match clip_segment(w[0], w[1], x, y) {
            Some((a, b, start_clipped, end_clipped)) => {
                if start_clipped || current.is_empty() {
                    if !current.is_empty() {
                        runs.push(std::mem::take(&mut current));
                    }
                    current.push(a);
                }
                current.push(b);
                if end_clipped {
                    runs.push(std::mem::take(&mut current));
                }
            }
            None => {
                if !current.is_empty() {
                    runs.push(std::mem::take(&mut current));
                }
            }
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

/// The visible part of segment `p → q`, with flags telling whether its start / end was moved.
#[allow(clippy::type_complexity)]
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64), bool, bool)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (denom, num) in [
        (-dx, p.0 - x.0),
        (dx, x.1 - p.0),
        (-dy, p.1 - y.0),
        (dy, y.1 - p.1),
    ] {
        if denom == 0.0 {
            if num < 0.0 {
                return None;
            }
        } else {
            let t = num / denom;
            if denom < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (p.0 + t * dx, p.1 + t * dy);
    Some((at(t0), at(t1), t0 > 0.0, t1 < 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clips_and_splits() {
        let r = ((0.0, 10.0), (0.0, 1.0));
        // Fully inside: unchanged.
        let pts = vec![(0.0, 0.0), (5.0, 0.5), (10.0, 1.0)];
        assert_eq!(clip_polyline(&pts, r.0, r.1), vec![pts.clone()]);
        // Goes above y = 1 between x = 2 and 4 and comes back: two runs.
        let pts = vec![(0.0, 0.0), (2.0, 1.0), (3.0, 2.0), (4.0, 1.0), (6.0, 0.0)];
        let runs = clip_polyline(&pts, r.0, r.1);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(0.0, 0.0), (2.0, 1.0), (2.0, 1.0)]);
        assert_eq!(runs[1][0], (4.0, 1.0));
        assert_eq!(*runs[1].last().unwrap(), (6.0, 0.0));
        // Entirely outside.
        assert!(clip_polyline(&[(0.0, 5.0), (1.0, 6.0)], r.0, r.1).is_empty());
        // Crossing the top: cut at the boundary.
        let runs = clip_polyline(&[(0.0, 0.0), (1.0, 2.0)], r.0, r.1);
        assert_eq!(runs, vec![vec![(0.0, 0.0), (0.5, 1.0)]]);
    }
}
