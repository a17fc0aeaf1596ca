//! [`SurfaceElements`]: the query points of the rigid (femoral) surface, one or more per
//! triangle, each with its area and normal.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

/// Largest subdivision of one triangle (into n² elements).
const MAX_SUBDIVISION: usize = 8;

/// One surface element: a point of the surface standing for an area around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceElement {
    /// Centroid (m, body frame).
    pub position: Point3<f64>,
    /// Outward unit normal (body frame).
    pub normal: Vector3<f64>,
    /// Area (m²).
    pub area_m2: f64,
}

/// The elements of a surface: each triangle split into `n²` congruent sub-triangles, `n` the
/// smallest integer (at most 8) that makes each at most `max_area_m2`; each element is the
/// centroid of its sub-triangle (midpoint quadrature of the pressure integral).
#[derive(Debug, Clone, Default)]
pub struct SurfaceElements {
    /// The elements (body frame).
    pub elements: Vec<SurfaceElement>,
    /// Centre of the elements' bounding sphere (body frame, m).
    pub centre: Point3<f64>,
    /// Radius of that sphere (m).
    pub radius_m: f64,
}

impl SurfaceElements {
    /// Elements of `mesh` (body frame, m) no larger than `max_area_m2` where the subdivision
    /// limit allows.
    pub fn new(mesh: &SurfaceMesh, max_area_m2: f64) -> Self {
        let mut elements = Vec::with_capacity(mesh.triangle_count());
        for i in 0..mesh.triangle_count() {
            let an = mesh.triangle_area_normal(i);
            let area = 0.5 * an.norm();
            let Some(normal) = an.try_normalize(0.0) else {
                continue;
            };
            let n = if max_area_m2 > 0.0 {
                ((area / max_area_m2).sqrt().ceil() as usize).clamp(1, MAX_SUBDIVISION)
            } else {
                1
            };
            let [a, b, c] = mesh.triangle(i);
            let (e1, e2) = (b - a, c - a);
            let sub_area = area / (n * n) as f64;
            let nf = n as f64;
            let mut push = |s: f64, t: f64| {
                elements.push(SurfaceElement {
                    position: a + e1 * s + e2 * t,
                    normal,
                    area_m2: sub_area,
                });
            };
            for i in 0..n {
                for j in 0..n - i {
                    let (fi, fj) = (i as f64, j as f64);
                    push((3.0 * fi + 1.0) / (3.0 * nf), (3.0 * fj + 1.0) / (3.0 * nf));
                    if i + j + 2 <= n {
                        push((3.0 * fi + 2.0) / (3.0 * nf), (3.0 * fj + 2.0) / (3.0 * nf));
                    }
                }
            }
        }
        let centre = if elements.is_empty() {
            Point3::origin()
        } else {
            let (lo, hi) = elements.iter().fold(
                (
                    Vector3::repeat(f64::INFINITY),
                    Vector3::repeat(f64::NEG_INFINITY),
                ),
                |(lo, hi), e| (lo.inf(&e.position.coords), hi.sup(&e.position.coords)),
            );
            Point3::from((lo + hi) / 2.0)
        };
        let radius_m = elements
            .iter()
            .map(|e| (e.position - centre).norm())
            .fold(0.0, f64::max);
        Self {
            elements,
            centre,
            radius_m,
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
        for (max_area, count) in [(1.0, 1), (1e-6, 4), (0.34e-6, 9), (1e-9, 64)] {
            let e = SurfaceElements::new(&mesh, max_area);
            assert_eq!(e.len(), count);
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
        }
    }
}
