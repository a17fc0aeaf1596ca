//! [`WrapCylinder`]: a frictionless cylinder a muscle path wraps over, and the [`WrapPath`]
//! it makes.

use nalgebra::{Point3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// A frictionless wrapping cylinder fixed in a body: axis parallel to the body's x axis (the
/// medio-lateral flexion axis) through `centre`, radius `radius_m`. Metres, body frame.
///
/// A muscle path from an origin to an insertion (both fixed in their bodies) is the shortest
/// path that does not enter the cylinder, as OpenSim's `WrapCylinder` computes it (Garner &
/// Pandy 2000, "The obstacle-set method for representing muscle paths in musculoskeletal
/// models", Comput Methods Biomech Biomed Engin 3:1–30): if the straight line misses the
/// cylinder it is the path; otherwise the path runs straight to a tangent point `T₁`, along a
/// helix on the cylinder to a second tangent point `T₂`, and straight to the insertion. In the
/// sagittal (y–z) projection the helix is a circular arc of angle φ and the straight parts are
/// tangents from the two end points; the x coordinate varies linearly with the projected arc
/// length (the geodesic on the unrolled cylinder), so the length is
/// `L = √(L₂² + Δx²)`, `L₂ = |O T₁| + R·φ + |T₂ P|` in projection and `Δx` the medio-lateral
/// distance between the end points.
///
/// The tension `T` of a frictionless path pulls the insertion towards `T₂`; on the body of
/// the cylinder the origin pull and the cylinder's (radial) reaction together are equivalent
/// to the single force `T·(P − T₂)/|P − T₂|` at `T₂`, because the path between the origin and
/// `T₂` is in equilibrium. A radius of zero disables wrapping (straight line).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrapCylinder {
    /// A point on the cylinder axis (m, body frame).
    pub centre: Point3<f64>,
    /// Cylinder radius (m); 0 for no wrapping.
    pub radius_m: f64,
}

/// The path of a muscle from its origin (in the cylinder's body) to its insertion, in the
/// cylinder body's frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrapPath {
    /// Total length of the path (m).
    pub length_m: f64,
    /// Where the path leaves the cylinder towards the insertion (`T₂`); the origin itself when
    /// the path does not wrap. The path's pull on the insertion points from the insertion to
    /// this point.
    pub departure: Point3<f64>,
    /// Length of the path from the origin to [`departure`](Self::departure) (m): the part that
    /// moves with the cylinder's body.
    pub wrapped_length_m: f64,
    /// Wrapping angle φ in the sagittal projection (rad); 0 for a straight path.
    pub wrap_angle_rad: f64,
}

/// The 2-D point of `p` in the cylinder's cross-section plane (y, z).
fn section(p: &Point3<f64>) -> Vector2<f64> {
    Vector2::new(p.y, p.z)
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl WrapCylinder {
    /// A cylinder through `centre` (m) of radius `radius_m` (m), axis along the body's x.
    pub fn new(centre: Point3<f64>, radius_m: f64) -> Self {
        Self { centre, radius_m }
    }

    /// No wrapping: every path is a straight line.
    pub fn none() -> Self {
        Self::new(Point3::origin(), 0.0)
    }

    /// Whether the cylinder wraps anything (positive, finite radius).
    pub fn is_active(&self) -> bool {
        self.radius_m > 0.0 && self.radius_m.is_finite()
    }

    /// The shortest path from `origin` to `insertion` (both m, this body's frame) that does not
    /// enter the cylinder. An end point inside the cylinder (or an inactive cylinder) gives the
    /// straight line.
    pub fn path(&self, origin: &Point3<f64>, insertion: &Point3<f64>) -> WrapPath {
        let straight = WrapPath {
            length_m: (insertion - origin).norm(),
            departure: *origin,
            wrapped_length_m: 0.0,
            wrap_angle_rad: 0.0,
        };
        if !self.is_active() {
            return straight;
        }
        let r = self.radius_m;
        let c = section(&self.centre);
        let (o, p) = (section(origin) - c, section(insertion) - c);
        if o.norm() <= r || p.norm() <= r || !segment_cuts_circle(&o, &p, r) {
            return straight;
        }
        // The path keeps the axis on the side where it lies from the straight line.
        let side = cross2(&(p - o), &(-o)).signum();
        let t1 = tangent_point(&o, r, side);
        let t2 = tangent_point(&p, r, -side);
        let ccw = {
            let a = t2.y.atan2(t2.x) - t1.y.atan2(t1.x);
            a.rem_euclid(std::f64::consts::TAU)
        };
        // Travelling with the axis on the left (side > 0) is counter-clockwise.
        let phi = if side > 0.0 {
            ccw
        } else {
            (std::f64::consts::TAU - ccw).rem_euclid(std::f64::consts::TAU)
        };
        let (first, arc, last) = ((t1 - o).norm(), r * phi, (p - t2).norm());
        let projected = first + arc + last;
        let dx = insertion.x - origin.x;
        let stretch = (1.0 + (dx / projected).powi(2)).sqrt();
        let wrapped = first + arc;
        let t2_3d = Point3::new(origin.x + dx * wrapped / projected, t2.x + c.x, t2.y + c.y);
        WrapPath {
            length_m: projected * stretch,
            departure: t2_3d,
            wrapped_length_m: wrapped * stretch,
            wrap_angle_rad: phi,
        }
    }

    /// Unit direction of the path's pull on the insertion (towards the departure point), in
    /// this body's frame; zero for a degenerate path.
    pub fn pull_direction(&self, origin: &Point3<f64>, insertion: &Point3<f64>) -> Vector3<f64> {
        let d = self.path(origin, insertion).departure - insertion;
        d.try_normalize(f64::MIN_POSITIVE)
            .unwrap_or_else(Vector3::zeros)
    }
}

/// Whether the segment `a`–`b` passes strictly inside the circle of radius `r` about the
/// origin (both end points outside it). Plane coordinates (m); shared with the ligament
/// bundles' wraps (`kneesim-ligament`).
pub fn segment_cuts_circle(a: &Vector2<f64>, b: &Vector2<f64>, r: f64) -> bool {
    let d = b - a;
    let len2 = d.norm_squared();
    if len2 == 0.0 {
        return false;
    }
    let t = (-a.dot(&d) / len2).clamp(0.0, 1.0);
    (a + d * t).norm() < r
}

/// The tangent point on the circle of radius `r` about the origin, seen from `q` outside it,
/// on the side `side` (+1: the circle's centre to the left of the line from `q` to the point).
fn tangent_point(q: &Vector2<f64>, r: f64, side: f64) -> Vector2<f64> {
    let d = q.norm();
    let u = q / d;
    let beta = (r / d).acos();
    let rot = |a: f64| Vector2::new(u.x * a.cos() - u.y * a.sin(), u.x * a.sin() + u.y * a.cos());
    let candidates = [rot(beta) * r, rot(-beta) * r];
    let on_side = |t: &Vector2<f64>| cross2(&(t - q), &(-t)).signum() == side;
    if on_side(&candidates[0]) {
        candidates[0]
    } else {
        candidates[1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn cyl() -> WrapCylinder {
        WrapCylinder::new(Point3::new(0.0, 0.0, 0.0), 0.02)
    }

    #[test]
    fn a_line_that_misses_the_cylinder_is_straight() {
        let o = Point3::new(0.0, 0.1, 0.03);
        let p = Point3::new(0.0, -0.1, 0.03);
        let path = cyl().path(&o, &p);
        assert_eq!(path.length_m, 0.2);
        assert_eq!(path.departure, o);
        assert_eq!(path.wrap_angle_rad, 0.0);
        assert!(!WrapCylinder::none().is_active());
        assert_eq!(WrapCylinder::none().path(&o, &p).length_m, 0.2);
    }

    /// Rope over a pulley: origin on the anterior tangent line 0.1 m above the axis, insertion
    /// 0.1 m below the axis on it (y −0.1, z 0). Hand values: the path touches at the
    /// anterior point (y 0, z R), leaves at angle π − β from the +y axis, β = acos(R/0.1), so
    /// φ = π/2 − β and L = 0.1 + R·φ + √(0.1² − R²).
    fn pulley() -> (Point3<f64>, Point3<f64>, f64, f64) {
        let r = 0.02;
        let beta = (r / 0.1f64).acos();
        (
            Point3::new(0.0, 0.1, r),
            Point3::new(0.0, -0.1, 0.0),
            PI / 2.0 - beta,
            beta,
        )
    }

    #[test]
    fn a_chord_above_the_cylinder_does_not_wrap_and_one_through_it_does() {
        let r = 0.02;
        let (o, p, _, _) = pulley();
        assert_eq!(
            cyl().path(&o, &Point3::new(0.0, 0.1, -r)).wrap_angle_rad,
            0.0
        );
        assert_eq!(
            cyl().path(&o, &Point3::new(0.0, -0.1, 0.05)).wrap_angle_rad,
            0.0
        );
        let w = cyl().path(&o, &p);
        assert!(w.wrap_angle_rad > 0.0);
        assert!(w.length_m > (p - o).norm());
    }

    #[test]
    fn rope_over_a_pulley_has_the_hand_length_and_departure() {
        let r = 0.02;
        let (o, p, phi, beta) = pulley();
        let w = cyl().path(&o, &p);
        assert!(
            (w.wrap_angle_rad - phi).abs() < 1e-12,
            "{} vs {phi}",
            w.wrap_angle_rad
        );
        let free = (0.1f64 * 0.1 - r * r).sqrt();
        assert!((w.length_m - (0.1 + r * phi + free)).abs() < 1e-12);
        assert!((w.wrapped_length_m - (0.1 + r * phi)).abs() < 1e-12);
        let t2 = Point3::new(0.0, r * (PI - beta).cos(), r * (PI - beta).sin());
        assert!((w.departure - t2).norm() < 1e-12);
        let u = cyl().pull_direction(&o, &p);
        assert!(
            (u - (t2 - p) / free).norm() < 1e-12,
            "pulls towards the departure point"
        );
        assert!(
            u.z > 0.0,
            "the pull on the insertion is tangent on the anterior side"
        );
    }

    #[test]
    fn medio_lateral_offset_follows_the_unrolled_helix() {
        let r = 0.02;
        let (o, mut p, phi, _) = pulley();
        p.x = 0.03;
        let w = cyl().path(&o, &p);
        let projected = 0.1 + r * phi + (0.1f64 * 0.1 - r * r).sqrt();
        assert!((w.length_m - (projected * projected + 0.03 * 0.03).sqrt()).abs() < 1e-12);
        let x = 0.03 * (0.1 + r * phi) / projected;
        assert!((w.departure.x - x).abs() < 1e-12);
        // The free segment is the rest of the length.
        assert!(((p - w.departure).norm() - (w.length_m - w.wrapped_length_m)).abs() < 1e-12);
    }

    #[test]
    fn the_path_is_never_longer_than_any_detour_and_changes_continuously() {
        // Sweep the insertion round the cylinder at 40 mm: the length grows smoothly, and at
        // the transition from straight to wrapped it does not jump.
        let o = Point3::new(0.0, 0.1, 0.02);
        let mut last: Option<f64> = None;
        for i in 0..=360 {
            let a = (i as f64).to_radians() * 0.5; // 0 → 180°, from anterior to posterior
            let p = Point3::new(0.0, -0.04 * a.sin(), 0.04 * a.cos());
            let w = cyl().path(&o, &p);
            assert!(w.length_m >= (p - o).norm() - 1e-15);
            if let Some(l) = last {
                assert!(
                    (w.length_m - l).abs() < 0.001,
                    "jump at {i}: {l} → {}",
                    w.length_m
                );
            }
            last = Some(w.length_m);
        }
    }

    #[test]
    fn length_rate_is_the_insertion_velocity_along_the_free_segment() {
        // dL/dt = v_P · (P − T₂)/|P − T₂| for a taut frictionless path.
        let o = Point3::new(0.005, 0.1, 0.02);
        let p = Point3::new(-0.01, -0.03, -0.03);
        let v = Vector3::new(0.2, -0.3, 0.5);
        let h = 1e-7;
        let c = cyl();
        let rate =
            (c.path(&o, &(p + v * h)).length_m - c.path(&o, &(p - v * h)).length_m) / (2.0 * h);
        let u = -c.pull_direction(&o, &p);
        assert!((rate - v.dot(&u)).abs() < 1e-6, "{rate} vs {}", v.dot(&u));
    }
}
