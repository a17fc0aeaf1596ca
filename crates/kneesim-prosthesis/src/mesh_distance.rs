//! [`MeshDistance`]: the distance and the closest points between two triangle meshes, by a
//! simultaneous traversal of both meshes' bounding-volume trees.

use std::cell::{Cell, RefCell};

use nalgebra::{Isometry3, Point3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::partitioning::{Bvh, BvhNode};
use parry3d_f64::query::{self, ClosestPoints, DefaultQueryDispatcher, QueryDispatcher};
use parry3d_f64::shape::TriMesh;

use crate::mesh_cast::refit;
use crate::parry_bridge::{to_point, to_pose};

/// Slack on the box lower bounds (m): a pair of boxes is skipped only if it is farther apart
/// than the nearest pair of triangles found plus this, so rounding cannot drop the nearest.
const BOUND_SLACK: f64 = 1e-9;

/// Distance queries of `moving` (at a pose) against `fixed` (at identity), each the nearest
/// pair of their triangles — parry's `query::distance` and `query::closest_points` of the two
/// meshes, by the same parry call for every pair tried.
///
/// Parry's mesh–mesh queries bound each triangle of the first mesh only by the second mesh's
/// box, so on two conforming surfaces thousands of triangles each search the other tree. Here
/// both trees are traversed together, a pair of boxes kept only while it is nearer than the
/// nearest pair of triangles found so far, and a pair of triangles skipped if one lies farther
/// than that on one side of the other's plane; the pair that was nearest last time is tried
/// first. The plane bound also drops pairs parry's GJK misreports as intersecting: on the CAMS
/// implant seated 1 µm apart, parry's mesh–mesh distance is 0 for two nearly parallel
/// triangles one of which lies 3–6 µm to one side of the other's plane; here it is 1.000 µm.
pub(crate) struct MeshDistance<'a> {
    moving: &'a TriMesh,
    fixed: &'a TriMesh,
    /// The moving mesh's tree, refitted to its triangles in the fixed frame at each query.
    moved_tree: RefCell<Bvh>,
    /// The (moving, fixed) triangles nearest at the last query.
    warm: Cell<Option<(u32, u32)>>,
}

/// What [`MeshDistance::closest_points`] found (world, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Closest {
    /// The closest points, on the moving mesh and on the fixed one.
    Within(Point3<f64>, Point3<f64>),
    /// The meshes intersect (as parry's GJK sees it).
    Intersecting,
    /// Farther apart than the margin.
    Beyond,
}

/// Euclidean distance between two boxes (0 if they overlap).
fn box_distance(a: &Aabb, b: &Aabb) -> f64 {
    let d = (b.mins - a.maxs).max(a.mins - b.maxs).max(Vector::ZERO);
    d.length()
}

/// Lower bound of the distance between two triangles: how far one lies on one side of the
/// other's plane (0 where it straddles it), the larger of the two ways round.
fn plane_separation(a: &[Vector; 3], b: &[Vector; 3]) -> f64 {
    let side = |p: &[Vector; 3], t: &[Vector; 3]| {
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        let len = n.length();
        if !(len > 0.0) {
            return 0.0;
        }
        let h = p.map(|q| (n / len).dot(q - t[0]));
        let (lo, hi) = (h[0].min(h[1]).min(h[2]), h[0].max(h[1]).max(h[2]));
        lo.max(-hi).max(0.0)
    };
    side(a, b).max(side(b, a))
}

/// The nearest pair of triangles found so far, with its distance.
#[derive(Clone, Copy)]
struct Nearest<T> {
    distance: f64,
    pair: Option<(u32, u32)>,
    found: Option<T>,
}

impl<'a> MeshDistance<'a> {
    /// Distance queries of `moving` against `fixed`.
    pub fn new(moving: &'a TriMesh, fixed: &'a TriMesh) -> Self {
        Self {
            moving,
            fixed,
            moved_tree: RefCell::new(moving.bvh().clone()),
            warm: Cell::new(None),
        }
    }

    /// The pose of `moving` in the fixed frame as parry's mesh–mesh queries hand it to each
    /// pair of triangles (two inversions), and its inverse, parry's `pos12`.
    fn frames(pose: &Isometry3<f64>) -> (Pose, Pose) {
        let pos12 = to_pose(pose).inv_mul(&to_pose(&Isometry3::identity()));
        (pos12.inverse(), pos12)
    }

    /// Visits the pairs of triangles whose boxes and planes are within `bound()` (+ slack) of
    /// each other, the last nearest pair first; `visit` tightens the bound.
    fn nearest_pairs(&self, pose: &Pose, bound: &dyn Fn() -> f64, visit: &mut dyn FnMut(u32, u32)) {
        let moved: Vec<Vector> = self.moving.vertices().iter().map(|&v| pose * v).collect();
        let moving_triangle = |i: u32| self.moving.indices()[i as usize].map(|k| moved[k as usize]);
        let fixed_triangle =
            |j: u32| self.fixed.indices()[j as usize].map(|k| self.fixed.vertices()[k as usize]);
        let mut tree = self.moved_tree.borrow_mut();
        refit(&mut tree, self.moving, &moved);
        let warm = self.warm.get();
        if let Some((i, j)) = warm {
            visit(i, j);
        }
        let near =
            |m: &BvhNode, f: &BvhNode| box_distance(&m.aabb(), &f.aabb()) <= bound() + BOUND_SLACK;
        for (i, j) in tree.leaf_pairs(self.fixed.bvh(), near) {
            if warm != Some((i, j))
                && plane_separation(&moving_triangle(i), &fixed_triangle(j))
                    <= bound() + BOUND_SLACK
            {
                visit(i, j);
            }
        }
    }

    /// Distance between `moving` at `pose` and `fixed` (m; 0 if they intersect), as parry's
    /// `query::distance` gives it; NaN if the meshes are empty.
    pub fn distance(&self, pose: &Isometry3<f64>) -> f64 {
        let (pose12_inv, _) = Self::frames(pose);
        let nearest = Cell::new(Nearest::<()> {
            distance: f64::INFINITY,
            pair: None,
            found: None,
        });
        self.nearest_pairs(&pose12_inv, &|| nearest.get().distance, &mut |i, j| {
            let d = DefaultQueryDispatcher.distance(
                &pose12_inv,
                &self.fixed.triangle(j),
                &self.moving.triangle(i),
            );
            let best = nearest.get();
            if let Ok(d) = d
                && d.distance < best.distance
            {
                nearest.set(Nearest {
                    distance: d.distance,
                    pair: Some((i, j)),
                    found: Some(()),
                });
            }
        });
        let best = nearest.get();
        if best.pair.is_some() {
            self.warm.set(best.pair);
        }
        best.found.map_or(f64::NAN, |()| best.distance)
    }

    /// The closest points of `moving` at `pose` and `fixed` (world), if within `margin` (m) —
    /// as parry's `query::closest_points` of the two meshes.
    pub fn closest_points(&self, pose: &Isometry3<f64>, margin: f64) -> Closest {
        let (pose12_inv, pose12) = Self::frames(pose);
        // Per pair, parry's points: on the moving triangle (its frame) and on the fixed one,
        // and its distance measured as parry's outer search measures it.
        let nearest = Cell::new(Nearest::<Option<(Vector, Vector)>> {
            distance: margin,
            pair: None,
            found: None,
        });
        self.nearest_pairs(&pose12_inv, &|| nearest.get().distance, &mut |i, j| {
            let best = nearest.get();
            if best.found == Some(None) {
                return;
            }
            let points = DefaultQueryDispatcher.closest_points(
                &pose12_inv,
                &self.fixed.triangle(j),
                &self.moving.triangle(i),
                margin,
            );
            let (distance, found) = match points {
                Ok(ClosestPoints::WithinMargin(on_fixed, on_moving)) => (
                    (on_moving - pose12 * on_fixed).length(),
                    Some((on_moving, on_fixed)),
                ),
                Ok(ClosestPoints::Intersecting) => (-f64::MAX, None),
                _ => return,
            };
            if distance < best.distance {
                nearest.set(Nearest {
                    distance,
                    pair: Some((i, j)),
                    found: Some(found),
                });
            }
        });
        let best = nearest.get();
        if best.pair.is_some() {
            self.warm.set(best.pair);
        }
        match best.found {
            None => Closest::Beyond,
            Some(None) => Closest::Intersecting,
            Some(Some((on_moving, on_fixed))) => {
                Closest::Within(to_point(to_pose(pose) * on_moving), to_point(on_fixed))
            }
        }
    }

    /// Parry's contact of the two meshes (`query::contact`, within `margin`, m): the deepest
    /// points where they intersect, world.
    pub fn contact(&self, pose: &Isometry3<f64>, margin: f64) -> Option<query::Contact> {
        let identity = to_pose(&Isometry3::identity());
        query::contact(&to_pose(pose), self.moving, &identity, self.fixed, margin)
            .ok()
            .flatten()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_cast::tests::{cap_and_bowl, height_field};
    use nalgebra::Vector3;

    #[test]
    fn plates_a_millimetre_apart_are_a_millimetre_apart() {
        let plate = height_field(4, 0.01, |_, _| 0.0);
        let d = MeshDistance::new(&plate, &plate);
        let up = Isometry3::translation(0.003, 0.001, 0.0);
        assert!((d.distance(&up) - 0.001).abs() < 1e-12);
        let Closest::Within(on_moving, on_fixed) = d.closest_points(&up, 0.01) else {
            panic!("within 1 cm")
        };
        assert!((on_moving.y - 0.001).abs() < 1e-12 && on_fixed.y.abs() < 1e-12);
        assert!((on_moving - on_fixed).norm() - 0.001 < 1e-12);
        // Beyond the margin there are no closest points; crossing plates intersect.
        assert_eq!(d.closest_points(&up, 5e-4), Closest::Beyond);
        let crossed = Isometry3::new(Vector3::zeros(), Vector3::new(0.3, 0.0, 0.0));
        assert_eq!(d.distance(&crossed), 0.0);
        assert_eq!(d.closest_points(&crossed, 0.01), Closest::Intersecting);
    }

    #[test]
    fn a_cap_over_a_bowl_is_as_far_as_parry_says() {
        // A spherical cap (radius 25 mm) held at a sequence of nearby poses over a bowl
        // (radius 30 mm), tilted so the nearest points are off-centre: parry's mesh–mesh
        // distance and closest points, to the bit.
        let (cap, bowl) = cap_and_bowl();
        let d = MeshDistance::new(&cap, &bowl);
        let identity = to_pose(&Isometry3::identity());
        for k in 0..12 {
            let a = k as f64 * 0.05;
            let pose = Isometry3::new(
                Vector3::new(0.002 * a.cos(), 0.002 + 0.0002 * a, -0.003 * a),
                Vector3::new(0.1 * a, 0.3, -0.05),
            );
            let parry = query::distance(&to_pose(&pose), &cap, &identity, &bowl).unwrap();
            assert_eq!(d.distance(&pose), parry.distance, "case {k}");
            assert!(parry.distance > 1e-5, "case {k}: apart: {}", parry.distance);
            let (p1, p2) =
                match query::closest_points(&to_pose(&pose), &cap, &identity, &bowl, 0.01) {
                    Ok(ClosestPoints::WithinMargin(p1, p2)) => (to_point(p1), to_point(p2)),
                    other => panic!("case {k}: {other:?}"),
                };
            // The same points, up to the last bit where the nearest point is a vertex or an
            // edge two triangles share (the tie broken in another order).
            let Closest::Within(q1, q2) = d.closest_points(&pose, 0.01) else {
                panic!("case {k}: within 1 cm")
            };
            assert!(
                (q1 - p1).norm() < 1e-17 && (q2 - p2).norm() < 1e-17,
                "case {k}: {q1:?} {q2:?} vs parry's {p1:?} {p2:?}"
            );
        }
    }
}
