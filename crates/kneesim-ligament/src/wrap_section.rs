//! The two-dimensional problem under every wrap: the shortest path from `p` to `s` around a
//! circle (a cylinder's cross-section; an ellipsoid's central section, scaled to the unit
//! sphere), on a chosen side.

use nalgebra::Vector2;

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A path in the section plane: straight to `t1`, along the boundary (`arc` long) to `t2`,
/// straight to the end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SectionPath {
    pub t1: Vector2<f64>,
    pub t2: Vector2<f64>,
    /// Length along the boundary from `t1` to `t2`.
    pub arc: f64,
    /// A point of the boundary halfway along the arc (for the quadrant test).
    pub middle: Vector2<f64>,
}

impl SectionPath {
    /// Total length with end points `p` and `s`.
    pub fn length(&self, p: &Vector2<f64>, s: &Vector2<f64>) -> f64 {
        (self.t1 - p).norm() + self.arc + (s - self.t2).norm()
    }
}

pub(crate) use kneesim_anatomy::segment_cuts_circle;

/// The path around the circle of radius `r` about the origin passing with the circle on
/// side `side` of the direction of travel (+1: the circle to the right, the path bulging to
/// the left of the line `p`→`s`; −1 the other way). Both ends must lie outside the circle.
pub(crate) fn around_circle(p: &Vector2<f64>, s: &Vector2<f64>, r: f64, side: f64) -> SectionPath {
    // The tangent point from q whose tangent line has the circle on the right (+1) or left.
    let tangent = |q: &Vector2<f64>, circle_right: f64| {
        let d = q.norm();
        let beta = (r / d).clamp(-1.0, 1.0).acos();
        let u = q / d;
        let rot =
            |a: f64| Vector2::new(u.x * a.cos() - u.y * a.sin(), u.x * a.sin() + u.y * a.cos());
        let (a, b) = (rot(beta) * r, rot(-beta) * r);
        // The centre (origin) lies to the right of q→t when cross(t − q, −q) < 0.
        if (cross2(&(a - q), &(-q)) < 0.0) == (circle_right > 0.0) {
            a
        } else {
            b
        }
    };
    let t1 = tangent(p, side);
    // Leaving t2 towards s keeps the circle on the same side: seen from s back to t2, on the
    // other side.
    let t2 = tangent(s, -side);
    let a1 = t1.y.atan2(t1.x);
    let a2 = t2.y.atan2(t2.x);
    // Circle on the right of travel: clockwise.
    let sweep = if side > 0.0 {
        (a1 - a2).rem_euclid(std::f64::consts::TAU)
    } else {
        (a2 - a1).rem_euclid(std::f64::consts::TAU)
    };
    let mid_angle = a1 - side * 0.5 * sweep;
    SectionPath {
        t1,
        t2,
        arc: r * sweep,
        middle: Vector2::new(mid_angle.cos(), mid_angle.sin()) * r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn half_way_round_a_circle_from_two_far_points() {
        // p and s on the x axis far apart through the circle: by symmetry each tangent is at
        // angle acos(r/d) and the arc is π − 2·acos(r/d)... on either side.
        let (r, d) = (0.02, 0.1);
        let p = Vector2::new(-d, 0.0);
        let s = Vector2::new(d, 0.0);
        for side in [1.0, -1.0] {
            let path = around_circle(&p, &s, r, side);
            let beta = (r / d).acos();
            assert!((path.arc - r * (PI - 2.0 * beta)).abs() < 1e-12);
            assert!(((path.t1 - p).norm() - (d * d - r * r).sqrt()).abs() < 1e-12);
            // The path bulges to the left (+y) for side +1.
            assert_eq!(path.middle.y.signum(), side);
        }
    }
}
