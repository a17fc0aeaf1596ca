//! [`RevolutionSolid`]: a closed solid of revolution (patellar buttons).

use crate::SurfaceMesh;
use nalgebra::{Point3, Vector3};

/// A closed solid of revolution about an axis: the profile `(r, t)` runs from the apex
/// (`r = 0`, largest `t`) to the rim (`t = 0`), `t` measured from the base plane along `axis`.
/// The base is a flat disc. Used for patellar buttons, with `axis` pointing to the femur.
pub struct RevolutionSolid {
    /// Centre of the base disc (m).
    pub base_centre: Point3<f64>,
    /// Unit axis from the base towards the apex.
    pub axis: Vector3<f64>,
    /// Profile points `(r, t)` in metres, `r` increasing from 0, last `t` = 0.
    pub profile: Vec<(f64, f64)>,
}

impl RevolutionSolid {
    /// Triangulates with about `segments` points around the axis.
    pub fn mesh(&self, segments: usize) -> Result<SurfaceMesh, String> {
        let segments = segments.max(8);
        let p = &self.profile;
        if p.len() < 2
            || p[0].0 != 0.0
            || p.windows(2).any(|w| w[1].0 <= w[0].0 && w[1].1 >= w[0].1)
        {
            return Err("profile must start on the axis and move outwards or down".into());
        }
        let axis = self.axis.normalize();
        let u = axis
            .cross(&Vector3::x())
            .try_normalize(1e-9)
            .unwrap_or_else(|| axis.cross(&Vector3::y()).normalize());
        let v = axis.cross(&u);
        let mut mesh = SurfaceMesh::default();
        mesh.vertices.push(self.base_centre + axis * p[0].1);
        for &(r, t) in &p[1..] {
            for s in 0..segments {
                let phi = std::f64::consts::TAU * s as f64 / segments as f64;
                mesh.vertices
                    .push(self.base_centre + axis * t + (u * phi.cos() + v * phi.sin()) * r);
            }
        }
        let ring = |j: usize, s: usize| (1 + j * segments + s % segments) as u32;
        for s in 0..segments {
            mesh.triangles.push([0, ring(0, s), ring(0, s + 1)]);
        }
        for j in 0..p.len() - 2 {
            for s in 0..segments {
                mesh.triangles
                    .push([ring(j, s), ring(j + 1, s), ring(j + 1, s + 1)]);
                mesh.triangles
                    .push([ring(j, s), ring(j + 1, s + 1), ring(j, s + 1)]);
            }
        }
        let centre = mesh.vertices.len() as u32;
        mesh.vertices.push(self.base_centre);
        let last = p.len() - 2;
        for s in 0..segments {
            mesh.triangles
                .push([centre, ring(last, s + 1), ring(last, s)]);
        }
        if mesh.signed_volume() < 0.0 {
            mesh.flip();
        }
        Ok(mesh)
    }
}
