//! [`SurfaceElements`]: the query points of the rigid (femoral) surface, one or more per
//! triangle, each with its area and normal.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

/// Largest subdivision of one triangle (into n² elements).
const MAX_SUBDIVISION: usize = 8;

/// Elements per [`ElementCluster`].
const CLUSTER_SIZE: usize = 64;

/// A run of elements that lie close together, with a sphere holding them: culled as one.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementCluster {
    /// Its elements' index range in [`SurfaceElements::elements`].
    pub range: std::ops::Range<usize>,
    /// Centre of a sphere holding the elements' centroids (m, body frame).
    pub centre: Point3<f64>,
    /// Its radius (m).
    pub radius_m: f64,
}

/// The centre of the points' bounding box and the largest distance of a point from it (m).
fn bounding_sphere<'a>(
    points: impl Iterator<Item = &'a Point3<f64>> + Clone,
) -> (Point3<f64>, f64) {
    let (lo, hi) = points.clone().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
    );
    if !(lo.x <= hi.x) {
        return (Point3::origin(), 0.0);
    }
    let centre = Point3::from((lo + hi) / 2.0);
    let radius = points.map(|p| (p - centre).norm()).fold(0.0, f64::max);
    (centre, radius)
}

/// Interleaves the low 21 bits of three integers (a Morton code): nearby points get nearby
/// codes, so sorting by it keeps neighbours together.
fn morton(x: u64, y: u64, z: u64) -> u64 {
    let spread = |mut v: u64| {
        v &= 0x1f_ffff;
        v = (v | v << 32) & 0x1f00000000ffff;
        v = (v | v << 16) & 0x1f0000ff0000ff;
        v = (v | v << 8) & 0x100f00f00f00f00f;
        v = (v | v << 4) & 0x10c30c30c30c30c3;
        (v | v << 2) & 0x1249249249249249
    };
    spread(x) | spread(y) << 1 | spread(z) << 2
}

/// One surface element: a point of the surface standing for an area around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceElement {
    /// Centroid (m, body frame).
    pub position: Point3<f64>,
    /// Outward unit normal (body frame).
    pub normal: Vector3<f64>,
    /// Area (m²).
    pub area_m2: f64,
    /// The sub-triangle's vertices relative to the centroid (m, body frame).
    pub corners: [Vector3<f64>; 3],
    /// The largest distance of a vertex from the centroid (m).
    pub radius_m: f64,
}

/// The elements of a surface: each triangle up to twice `max_area_m2` one element, a larger
/// one split into `n²` congruent sub-triangles or into `n²` halved at their longest edge,
/// whichever is fewer pieces of at most `max_area_m2` (each within ½–1 of it, `n` at most 8);
/// each element is the centroid of its piece (midpoint quadrature of the pressure integral).
#[derive(Debug, Clone, Default)]
pub struct SurfaceElements {
    /// The elements (body frame).
    pub elements: Vec<SurfaceElement>,
    /// Centre of the elements' bounding sphere (body frame, m).
    pub centre: Point3<f64>,
    /// Radius of that sphere (m).
    pub radius_m: f64,
    /// The elements in runs of nearby ones (`CLUSTER_SIZE` each; the elements are sorted
    /// along a space-filling curve so that each run is compact).
    pub clusters: Vec<ElementCluster>,
}

/// How a triangle of area `area` is split into elements: whole up to twice `max_area_m2`;
/// beyond, into `n²` congruent sub-triangles or into `n²` halved at their longest edge,
/// whichever makes fewer pieces of at most `max_area_m2` (ties: the `n²`), so that every
/// piece lies within ½–1 of the cap, where `n²` alone can give a quarter of it. `n` at most
/// [`MAX_SUBDIVISION`] (beyond it the pieces are larger than the cap).
///
/// Why a facet up to twice the cap stays whole: what sets the element size is the ripple of
/// the load as a *regular lattice* of elements slides through the patch (the generated
/// stand-ins' 2 mm facets cut into 4 × 4), not the element size as such. A scanned implant's
/// facets are irregular and already small: CAMS's are 0.25 mm² (median; 95 % above the
/// 0.15 mm² cap), and kept whole (those above 0.3 mm² halved) its squat reads χ_path within
/// 0.004 (27.5°–112.5°) and Ftf within 0.0014 BW per 5° bin of the same squat at 0.02–0.04 mm²
/// elements, as closely as with every facet halved, for 109–120 instead of 140 µs a step
/// (`docs/notes/compliant-contact.md`, session 13).
fn split_of(area: f64, max_area_m2: f64) -> (usize, bool) {
    if !(max_area_m2 > 0.0) {
        return (1, false);
    }
    if area <= 2.0 * max_area_m2 {
        return (1, false);
    }
    let n_for = |a: f64| ((area / a).sqrt().ceil() as usize).max(1);
    let whole = n_for(max_area_m2);
    if whole >= MAX_SUBDIVISION {
        return (MAX_SUBDIVISION, false);
    }
    let halved = n_for(2.0 * max_area_m2);
    if 2 * halved * halved < whole * whole {
        (halved, true)
    } else {
        (whole, false)
    }
}

/// Splits triangle `i` of `mesh` as [`split_of`] says and appends the pieces; nothing for a
/// degenerate triangle.
fn subdivide(mesh: &SurfaceMesh, i: usize, max_area_m2: f64, elements: &mut Vec<SurfaceElement>) {
    let an = mesh.triangle_area_normal(i);
    let area = 0.5 * an.norm();
    let Some(normal) = an.try_normalize(0.0) else {
        return;
    };
    let (n, halve) = split_of(area, max_area_m2);
    let [a, b, c] = mesh.triangle(i);
    let (e1, e2) = (b - a, c - a);
    let sub_area = area / (n * n) as f64;
    let nf = n as f64;
    let mut push_piece = |vertices: [Point3<f64>; 3], area_m2: f64| {
        let position =
            Point3::from((vertices[0].coords + vertices[1].coords + vertices[2].coords) / 3.0);
        let corners = vertices.map(|v| v - position);
        let radius_m = corners.iter().map(|c| c.norm()).fold(0.0, f64::max);
        elements.push(SurfaceElement {
            position,
            normal,
            area_m2,
            corners,
            radius_m,
        });
    };
    // A sub-triangle by its vertices in lattice coordinates (multiples of e1/n, e2/n), whole
    // or as its two halves either side of its longest edge's midpoint.
    let mut push = |lattice: [(f64, f64); 3]| {
        let v = lattice.map(|(s, t)| a + e1 * (s / nf) + e2 * (t / nf));
        if !halve {
            push_piece(v, sub_area);
            return;
        }
        let longest = (0..3)
            .max_by(|&k, &l| {
                let edge = |k: usize| (v[(k + 1) % 3] - v[k]).norm_squared();
                edge(k).total_cmp(&edge(l))
            })
            .unwrap_or(0);
        let (p, q, r) = (v[longest], v[(longest + 1) % 3], v[(longest + 2) % 3]);
        let m = nalgebra::center(&p, &q);
        push_piece([p, m, r], 0.5 * sub_area);
        push_piece([m, q, r], 0.5 * sub_area);
    };
    for i in 0..n {
        for j in 0..n - i {
            let (fi, fj) = (i as f64, j as f64);
            push([(fi, fj), (fi + 1.0, fj), (fi, fj + 1.0)]);
            if i + j + 2 <= n {
                push([(fi + 1.0, fj), (fi + 1.0, fj + 1.0), (fi, fj + 1.0)]);
            }
        }
    }
}

impl SurfaceElements {
    /// Elements of `mesh` (body frame, m) no larger than `max_area_m2` where the subdivision
    /// limit allows.
    pub fn new(mesh: &SurfaceMesh, max_area_m2: f64) -> Self {
        let mut elements = Vec::with_capacity(mesh.triangle_count());
        for i in 0..mesh.triangle_count() {
            subdivide(mesh, i, max_area_m2, &mut elements);
        }
        // Along a Morton curve of 0.5 mm cells, so that runs of elements are compact.
        let lo = elements
            .iter()
            .fold(Vector3::repeat(f64::INFINITY), |m, e| {
                m.inf(&e.position.coords)
            });
        let cell = 5e-4;
        let key = |e: &SurfaceElement| {
            let q = (e.position.coords - lo) / cell;
            morton(q.x as u64, q.y as u64, q.z as u64)
        };
        elements.sort_by_cached_key(key);
        let clusters = (0..elements.len())
            .step_by(CLUSTER_SIZE)
            .map(|start| {
                let range = start..(start + CLUSTER_SIZE).min(elements.len());
                let (centre, radius_m) =
                    bounding_sphere(elements[range.clone()].iter().map(|e| &e.position));
                ElementCluster {
                    range,
                    centre,
                    radius_m,
                }
            })
            .collect();
        let (centre, radius_m) = bounding_sphere(elements.iter().map(|e| &e.position));
        Self {
            elements,
            centre,
            radius_m,
            clusters,
        }
    }

    /// Total area (m²).
    pub fn area_m2(&self) -> f64 {
        self.elements.iter().map(|e| e.area_m2).sum()
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subdivision_keeps_area_and_centroid() {
        let mesh = SurfaceMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(0.003, 0.0, 0.0),
                Point3::new(0.0, 0.0, -0.002),
            ],
            vec![[0, 1, 2]],
        );
        // 3 mm² under caps of 2 mm² (whole: within twice the cap), 1 mm² (2²: 4; halved 2²
        // would be 8), 0.34 mm² (3²: 9; halved 3² 18), 0.7 mm² (2² halved: 8, where 3² would
        // be 9); beyond 8²: 64.
        for (max_area, count) in [
            (1.0, 1),
            (2e-6, 1),
            (1e-6, 4),
            (0.7e-6, 8),
            (0.34e-6, 9),
            (1e-9, 64),
        ] {
            let e = SurfaceElements::new(&mesh, max_area);
            assert_eq!(e.len(), count, "cap {max_area}");
            assert!(
                count <= 1
                    || count == 64
                    || e.elements
                        .iter()
                        .all(|x| x.area_m2 <= max_area && x.area_m2 > 0.5 * max_area.min(3e-6)),
                "pieces within half the cap and the cap"
            );
            assert!((e.area_m2() - 3e-6).abs() < 1e-18);
            let c: Vector3<f64> = e
                .elements
                .iter()
                .map(|x| x.position.coords)
                .sum::<Vector3<f64>>()
                / count as f64;
            assert!((c - Vector3::new(0.001, 0.0, -0.002 / 3.0)).norm() < 1e-15);
            assert!(
                e.elements
                    .iter()
                    .all(|x| (x.normal - Vector3::y()).norm() < 1e-15)
            );
            // The corners are the sub-triangle's: they sum to nil about the centroid and
            // span its area.
            for x in &e.elements {
                let sum: Vector3<f64> = x.corners.iter().sum();
                assert!(sum.norm() < 1e-15);
                let area = 0.5
                    * (x.corners[1] - x.corners[0])
                        .cross(&(x.corners[2] - x.corners[0]))
                        .norm();
                assert!((area - x.area_m2).abs() < 1e-15);
            }
        }
    }
}
