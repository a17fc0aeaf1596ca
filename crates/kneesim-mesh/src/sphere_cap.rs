//! [`SphereCap`]: the lower cap of a sphere as a triangle mesh (test and proof geometry).

use nalgebra::Point3;

use crate::SurfaceMesh;

/// The lower cap of a sphere of radius `radius_m` (m) about the origin: the points whose
/// polar angle from −y is at most `polar_angle_max` (rad; π/2 for a hemisphere), in `rings`
/// latitude rings of `4·rings` segments each, a fan at the pole, outward normals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereCap {
    /// Sphere radius (m).
    pub radius_m: f64,
    /// Largest polar angle from the lowest point (rad).
    pub polar_angle_max: f64,
    /// Latitude rings (≥ 1).
    pub rings: usize,
}

impl SphereCap {
    /// The cap's mesh.
    pub fn mesh(&self) -> SurfaceMesh {
        let (r, rings) = (self.radius_m, self.rings.max(1));
        let segments = 4 * rings;
        let mut vertices = vec![Point3::new(0.0, -r, 0.0)];
        for k in 1..=rings {
            let theta = self.polar_angle_max * k as f64 / rings as f64;
            for j in 0..segments {
                let phi = std::f64::consts::TAU * j as f64 / segments as f64;
                vertices.push(Point3::new(
                    r * theta.sin() * phi.cos(),
                    -r * theta.cos(),
                    r * theta.sin() * phi.sin(),
                ));
            }
        }
        let ring = |k: usize, j: usize| (1 + (k - 1) * segments + j % segments) as u32;
        let mut triangles = Vec::new();
        for j in 0..segments {
            triangles.push([0, ring(1, j), ring(1, j + 1)]);
        }
        for k in 1..rings {
            for j in 0..segments {
                triangles.push([ring(k, j), ring(k + 1, j), ring(k + 1, j + 1)]);
                triangles.push([ring(k, j), ring(k + 1, j + 1), ring(k, j + 1)]);
            }
        }
        let mut mesh = SurfaceMesh::new(vertices, triangles);
        // Orient outward (away from the centre).
        for t in &mut mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            if (b - a)
                .cross(&(c - a))
                .dot(&(a.coords + b.coords + c.coords))
                < 0.0
            {
                t.swap(1, 2);
            }
        }
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cap_vertices_lie_on_the_sphere_and_normals_point_out() {
        let m = SphereCap {
            radius_m: 0.02,
            polar_angle_max: 0.5,
            rings: 6,
        }
        .mesh();
        assert_eq!(m.triangle_count(), 24 + 2 * 5 * 24);
        assert!(
            m.vertices
                .iter()
                .all(|p| (p.coords.norm() - 0.02).abs() < 1e-15)
        );
        for i in 0..m.triangle_count() {
            assert!(
                m.triangle_area_normal(i)
                    .dot(&m.triangle_centroid(i).coords)
                    > 0.0
            );
        }
    }
}
