//! [`MeshCast`]: where one triangle mesh, translated along a direction, first touches another —
//! the seating's shape cast, by a simultaneous traversal of both meshes' bounding-volume trees.

use std::cell::{Cell, RefCell};

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::partitioning::{Bvh, BvhNode};
use parry3d_f64::query::{DefaultQueryDispatcher, QueryDispatcher, ShapeCastHit, ShapeCastOptions};
use parry3d_f64::shape::TriMesh;

use crate::parry_bridge::{to_glam_vector, to_point, to_pose, to_vector};

/// Where a cast touched: travelled distance (in units of the cast direction's length), and the
/// touching point and outward normal of the fixed mesh (in its frame).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Touch {
    pub distance: f64,
    pub point: Point3<f64>,
    pub normal: Vector3<f64>,
}

/// Slack on every lower bound of a triangle pair's travel (cast time): a pair is skipped only
/// if it cannot touch before the best touch found plus this, so rounding in the bounds cannot
/// drop the first touch. The bounds are geometric: a pair that parry's GJK would report
/// touching earlier than its geometry allows (by more than this) is skipped, not reported —
/// not seen in the seating's casts (poses bit-identical to parry's mesh–mesh casts on the
/// stand-ins and CAMS), but seen in distances (see `MeshDistance`).
const BOUND_SLACK: f64 = 1e-9;

/// Casts of `moving` onto `fixed` (held at identity), each the first touch of any pair of
/// their triangles — the same as one parry shape cast of the two meshes
/// (`query::cast_shapes`), and the same parry call for every pair it tries, so the same
/// touch, only far fewer pairs tried.
///
/// Parry's mesh–mesh cast, and a cast of each moving triangle against the fixed mesh, bound a
/// triangle only by the other mesh's boxes, so on two conforming surfaces (a condyle in its
/// plateau, a dome in its groove) thousands of triangles each reach many fixed triangles. Here
/// both trees are traversed together — the moving tree refitted at each cast to exact boxes
/// in the fixed frame (same topology, O(n)) — a pair of boxes kept only while, swept along the
/// cast, it can touch before the best touch found so far; each pair of triangles is then bounded by
/// its planes (a triangle's points must come within the gap of the other triangle's plane)
/// before parry's triangle–triangle cast is called. The pairs that touched at the last
/// [`WARM_PAIRS`] casts are tried first: the seating's searches return to nearby poses (golden
/// section between two points, root brackets on either side), so the bound is tight from the
/// start and almost every pair is pruned (on the patella's tilt search, eight pairs rather than
/// one cut the triangle–triangle casts by 27 % on the stand-in and 39 % on CAMS).
pub(crate) struct MeshCast<'a> {
    moving: &'a TriMesh,
    fixed: &'a TriMesh,
    /// Gap left between the touching surfaces (m).
    gap: f64,
    /// Unit normals of the moving triangles (its frame).
    moving_normals: Vec<Vector>,
    /// Unit normals of the fixed triangles and their planes' offsets `n·x` (m).
    fixed_normals: Vec<Vector>,
    fixed_offsets: Vec<f64>,
    /// The moving mesh's tree, refitted to its triangles in the fixed frame at each cast.
    moved_tree: RefCell<Bvh>,
    /// The (moving, fixed) triangles of the last touches, latest first.
    warm: Cell<[Option<(u32, u32)>; WARM_PAIRS]>,
}

/// How many of the last touching pairs [`MeshCast::touch`] tries first.
const WARM_PAIRS: usize = 8;

/// Parry's frame of a triangle–triangle cast: the moving mesh's pose in the fixed mesh's frame
/// and the cast velocity, computed as parry's `cast_shapes` of a triangle against a mesh
/// computes them (two inversions), so each pair's cast gives parry's numbers bit for bit.
struct PairFrame {
    pose: Pose,
    velocity: Vector,
}

impl PairFrame {
    fn new(pose: &Isometry3<f64>, dir: &Vector3<f64>) -> Self {
        let (pos1, vel1) = (to_pose(pose), to_glam_vector(dir));
        let pos2 = to_pose(&Isometry3::identity());
        let pos12 = pos1.inv_mul(&pos2);
        let vel12 = pos1.rotation.inverse() * (Vector::ZERO - vel1);
        Self {
            pose: pos12.inverse(),
            velocity: -(pos12.rotation.inverse() * vel12),
        }
    }
}

/// A cast direction with its componentwise inverse, for sweeping boxes along it.
#[derive(Clone, Copy)]
struct Sweep {
    dir: Vector,
    inv: Vector,
    gap: f64,
}

impl Sweep {
    fn new(dir: Vector, gap: f64) -> Self {
        Self {
            dir,
            inv: Vector::ONE / dir,
            gap,
        }
    }

    /// Earliest cast time at which box `a` (moving along the direction) comes within the gap
    /// of box `b` (per axis, so a lower bound of the touch of anything inside them); infinite
    /// if never.
    fn entry(&self, a: &Aabb, b: &Aabb) -> f64 {
        let lo = b.mins - a.maxs - Vector::splat(self.gap);
        let hi = b.maxs - a.mins + Vector::splat(self.gap);
        let (mut enter, mut exit) = (0.0f64, f64::INFINITY);
        for k in 0..3 {
            let (l, h, d) = (lo[k], hi[k], self.dir[k]);
            if d == 0.0 {
                if l > 0.0 || h < 0.0 {
                    return f64::INFINITY;
                }
            } else {
                let (t0, t1) = (l * self.inv[k], h * self.inv[k]);
                enter = enter.max(t0.min(t1));
                exit = exit.min(t0.max(t1));
            }
        }
        if enter <= exit { enter } else { f64::INFINITY }
    }

    /// Earliest cast time at which any of the points `p` (moving along `dir`) comes within
    /// the gap of the plane `n·x = offset` (`n` a unit normal), or 0 if one already is;
    /// infinite if none ever does.
    fn plane_entry(&self, p: &[Vector; 3], n: Vector, offset: f64, dir: Vector) -> f64 {
        let h = p.map(|q| n.dot(q) - offset);
        let (h_min, h_max) = (h[0].min(h[1]).min(h[2]), h[0].max(h[1]).max(h[2]));
        let rate = n.dot(dir);
        if h_min > self.gap {
            if rate < 0.0 {
                (h_min - self.gap) / -rate
            } else {
                f64::INFINITY
            }
        } else if h_max < -self.gap {
            if rate > 0.0 {
                (-h_max - self.gap) / rate
            } else {
                f64::INFINITY
            }
        } else {
            0.0
        }
    }
}

/// Unit normals of a mesh's triangles (0 for a degenerate one, which bounds nothing).
fn unit_normals(mesh: &TriMesh) -> Vec<Vector> {
    let v = mesh.vertices();
    mesh.indices()
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| v[i as usize]);
            (b - a).cross(c - a).normalize_or_zero()
        })
        .collect()
}

/// Refits `tree` (a copy of `mesh`'s) to the triangles of `mesh` with the vertices `moved`:
/// the same tree, with exact boxes in the moved frame.
pub(crate) fn refit(tree: &mut Bvh, mesh: &TriMesh, moved: &[Vector]) {
    for (i, t) in mesh.indices().iter().enumerate() {
        let b = triangle_box(&t.map(|k| moved[k as usize]));
        tree.update_partially_if_present(b, i as u32, 0.0);
    }
    tree.refit_without_opt();
}

/// The box of three points.
fn triangle_box(p: &[Vector; 3]) -> Aabb {
    Aabb::new(p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]))
}

impl<'a> MeshCast<'a> {
    /// Casts of `moving` onto `fixed`, stopping `gap` (m) short of touching.
    pub fn new(moving: &'a TriMesh, fixed: &'a TriMesh, gap: f64) -> Self {
        let fixed_normals = unit_normals(fixed);
        let fixed_offsets = fixed
            .indices()
            .iter()
            .zip(&fixed_normals)
            .map(|(t, n)| n.dot(fixed.vertices()[t[0] as usize]))
            .collect();
        Self {
            moving,
            fixed,
            gap,
            moving_normals: unit_normals(moving),
            fixed_normals,
            fixed_offsets,
            moved_tree: RefCell::new(moving.bvh().clone()),
            warm: Cell::new([None; WARM_PAIRS]),
        }
    }

    /// Where `moving` (at `pose` in the fixed mesh's frame), travelling along `dir`, first
    /// touches `fixed`, stopping the gap short; `None` if it never touches within cast time
    /// `max` (travel `max·|dir|`).
    pub fn touch(&self, pose: &Isometry3<f64>, dir: Vector3<f64>, max: f64) -> Option<Touch> {
        if !(dir.norm() > 0.0) {
            return None;
        }
        let frame = PairFrame::new(pose, &dir);
        let cast = Cast {
            mesh: self,
            moved: self
                .moving
                .vertices()
                .iter()
                .map(|&v| frame.pose * v)
                .collect(),
            frame,
            sweep: Sweep::new(to_glam_vector(&dir), self.gap),
            options: ShapeCastOptions {
                max_time_of_impact: max,
                target_distance: self.gap,
                stop_at_penetration: true,
                compute_impact_geometry_on_penetration: false,
            },
            best: Cell::new((max, None)),
        };
        let warm = self.warm.get();
        for &(i, j) in warm.iter().flatten() {
            cast.try_pair(i, j);
        }
        let mut tree = self.moved_tree.borrow_mut();
        refit(&mut tree, self.moving, &cast.moved);
        let reachable = |m: &BvhNode, f: &BvhNode| {
            cast.sweep.entry(&m.aabb(), &f.aabb()) <= cast.bound() + BOUND_SLACK
        };
        for (i, j) in tree.leaf_pairs(self.fixed.bvh(), reachable) {
            if !warm.contains(&Some((i, j))) && cast.plane_bound(i, j) <= cast.bound() + BOUND_SLACK
            {
                cast.try_pair(i, j);
            }
        }
        let (i, j, hit) = cast.best.get().1?;
        let mut latest = [None; WARM_PAIRS];
        latest[0] = Some((i, j));
        let older = warm.iter().filter(|&&w| w != Some((i, j)));
        for (slot, &w) in latest[1..].iter_mut().zip(older) {
            *slot = w;
        }
        self.warm.set(latest);
        Some(Touch {
            distance: hit.time_of_impact,
            point: to_point(hit.witness1),
            normal: to_vector(hit.normal1),
        })
    }
}

/// The first touch found: cast time, and the (moving, fixed) pair with parry's hit.
type FirstTouch = (f64, Option<(u32, u32, ShapeCastHit)>);

/// One cast under way: parry's frame, the moving vertices in the fixed frame, and the first
/// touch found so far (cast time, and the pair with parry's hit).
struct Cast<'c, 'a> {
    mesh: &'c MeshCast<'a>,
    frame: PairFrame,
    sweep: Sweep,
    options: ShapeCastOptions,
    moved: Vec<Vector>,
    best: Cell<FirstTouch>,
}

impl Cast<'_, '_> {
    /// The cast time of the first touch found so far (the cast's `max` before any).
    fn bound(&self) -> f64 {
        self.best.get().0
    }

    /// Lower bound of moving triangle `i`'s touch of fixed triangle `j` by their planes: each
    /// one's points against the other's plane (the fixed plane moving by −dir relative to
    /// them).
    fn plane_bound(&self, i: u32, j: u32) -> f64 {
        let (mesh, sweep) = (self.mesh, &self.sweep);
        let m = mesh.moving.indices()[i as usize].map(|k| self.moved[k as usize]);
        let f = mesh.fixed.indices()[j as usize].map(|k| mesh.fixed.vertices()[k as usize]);
        let (j, i) = (j as usize, i as usize);
        let fixed_plane =
            sweep.plane_entry(&m, mesh.fixed_normals[j], mesh.fixed_offsets[j], sweep.dir);
        let n = self.frame.pose.rotation * mesh.moving_normals[i];
        let moving_plane = sweep.plane_entry(&f, n, n.dot(m[0]), -sweep.dir);
        fixed_plane.max(moving_plane)
    }

    /// Parry's cast of moving triangle `i` onto fixed triangle `j`, kept if it touches first.
    fn try_pair(&self, i: u32, j: u32) {
        let bound = self.bound();
        let hit = DefaultQueryDispatcher.cast_shapes(
            &self.frame.pose,
            self.frame.velocity,
            &self.mesh.fixed.triangle(j),
            &self.mesh.moving.triangle(i),
            ShapeCastOptions {
                max_time_of_impact: bound,
                ..self.options
            },
        );
        if let Ok(Some(hit)) = hit
            && hit.time_of_impact < bound
        {
            self.best.set((hit.time_of_impact, Some((i, j, hit))));
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use parry3d_f64::query;

    /// A grid of `n`×`n` squares (two triangles each) over `[-half, half]²` in x–z, at height
    /// `y(x, z)`, triangles wound so their normals point up.
    /// A spherical cap (radius 25 mm, 24 mm across) and a bowl (radius 30 mm, 30 mm across),
    /// both opening upwards (+y), as n × n height fields.
    pub(crate) fn cap_and_bowl() -> (TriMesh, TriMesh) {
        let cap = height_field(24, 0.012, |x, z| {
            0.025 - (0.025f64.powi(2) - x * x - z * z).sqrt()
        });
        let bowl = height_field(24, 0.015, |x, z| {
            0.03 - (0.03f64.powi(2) - x * x - z * z).sqrt()
        });
        (cap, bowl)
    }

    pub(crate) fn height_field(n: usize, half: f64, y: impl Fn(f64, f64) -> f64) -> TriMesh {
        let at = |k: usize| -half + 2.0 * half * k as f64 / n as f64;
        let mut vertices = Vec::new();
        for i in 0..=n {
            for k in 0..=n {
                vertices.push(Vector::new(at(i), y(at(i), at(k)), at(k)));
            }
        }
        let id = |i: usize, k: usize| (i * (n + 1) + k) as u32;
        let mut triangles = Vec::new();
        for i in 0..n {
            for k in 0..n {
                triangles.push([id(i, k), id(i, k + 1), id(i + 1, k)]);
                triangles.push([id(i + 1, k), id(i, k + 1), id(i + 1, k + 1)]);
            }
        }
        TriMesh::new(vertices, triangles).expect("a valid grid")
    }

    /// Parry's own cast of the whole moving mesh against the whole fixed mesh.
    fn parry_cast(
        moving: &TriMesh,
        pose: &Isometry3<f64>,
        dir: Vector3<f64>,
        fixed: &TriMesh,
        gap: f64,
        max: f64,
    ) -> Option<f64> {
        let options = ShapeCastOptions {
            max_time_of_impact: max,
            target_distance: gap,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: false,
        };
        let identity = to_pose(&Isometry3::identity());
        query::cast_shapes(
            &to_pose(pose),
            to_glam_vector(&dir),
            moving,
            &identity,
            Vector::ZERO,
            fixed,
            options,
        )
        .expect("mesh–mesh casts are supported")
        .map(|h| h.time_of_impact)
    }

    #[test]
    fn a_plate_dropped_on_a_plate_stops_the_gap_short() {
        // Two flat 2 cm plates, the upper 5 mm up, dropped along −y: it travels 5 mm − gap
        // and touches the lower plate's top face, normal +y.
        let plate = height_field(4, 0.01, |_, _| 0.0);
        let cast = MeshCast::new(&plate, &plate, 1e-6);
        let lifted = Isometry3::translation(0.001, 0.005, -0.002);
        let t = cast.touch(&lifted, -Vector3::y(), 0.2).expect("it lands");
        assert!((t.distance - (0.005 - 1e-6)).abs() < 1e-12, "{t:?}");
        assert!(t.point.y.abs() < 1e-12, "{t:?}");
        assert!((t.normal - Vector3::y()).norm() < 1e-9, "{t:?}");
        // Moving away, or sideways past the plate, it never touches.
        assert!(cast.touch(&lifted, Vector3::y(), 0.2).is_none());
        assert!(cast.touch(&lifted, Vector3::x(), 0.2).is_none());
        // Not within the travel allowed.
        assert!(cast.touch(&lifted, -Vector3::y(), 0.004).is_none());
    }

    #[test]
    fn a_cap_in_a_bowl_touches_where_parrys_whole_mesh_cast_does() {
        // A spherical cap (radius 25 mm) tilted and shifted over a bowl (radius 30 mm), cast
        // along a sequence of nearby directions (as the seating's searches do, so the warm
        // start is exercised): the same first touch as parry's cast of mesh against mesh.
        let (cap, bowl) = cap_and_bowl();
        let cast = MeshCast::new(&cap, &bowl, 1e-6);
        for k in 0..12 {
            let a = k as f64 * 0.05;
            let pose = Isometry3::new(
                Vector3::new(0.002 * a.cos(), 0.01, -0.003 * a),
                Vector3::new(0.1 * a, 0.3, -0.05),
            );
            let dir = Vector3::new(0.2 * a.sin(), -1.0, 0.1).normalize();
            let ours = cast.touch(&pose, dir, 0.1).map(|t| t.distance);
            let parry = parry_cast(&cap, &pose, dir, &bowl, 1e-6, 0.1);
            assert!(ours.is_some(), "case {k}: the cap lands in the bowl");
            assert_eq!(ours, parry, "case {k}");
        }
    }
}
