//! [`SweptSolid`]: a closed solid swept along a J-curve with a coronal profile.

use kneesim_mesh::SurfaceMesh;
use nalgebra::Point3;

use crate::{CoronalProfile, JCurve};

/// A closed solid whose outer (articular) surface is the [`CoronalProfile`] swept along the
/// [`JCurve`] over a medio-lateral range and a range of normal angles, and whose inner (bone)
/// side is the J-curve offset inwards by `inner_depth`. Both ends are capped, so the mesh is
/// closed and outward-oriented.
#[derive(Debug, Clone, PartialEq)]
pub struct SweptSolid<'a> {
    /// Sagittal profile.
    pub curve: &'a JCurve,
    /// Coronal profile.
    pub profile: &'a CoronalProfile,
    /// Medio-lateral range `[x_min, x_max]` (m).
    pub x_range: [f64; 2],
    /// Depth of the inner surface below the crests (m); must exceed the deepest profile point
    /// and stay below the smallest J-curve radius.
    pub inner_depth: f64,
}

impl SweptSolid<'_> {
    /// Triangulates with edges of about `edge` metres on the articular surface.
    pub fn mesh(&self, edge: f64) -> Result<SurfaceMesh, String> {
        self.curve.validate()?;
        let [x0, x1] = self.x_range;
        if !(x1 > x0) {
            return Err("empty medio-lateral range".into());
        }
        let nx = ((x1 - x0) / edge).ceil().max(2.0) as usize;
        let xs: Vec<f64> = (0..=nx)
            .map(|i| x0 + (x1 - x0) * i as f64 / nx as f64)
            .collect();
        let deepest = xs
            .iter()
            .map(|&x| self.profile.offset(x))
            .fold(0.0, f64::min);
        if self.inner_depth <= -deepest {
            return Err(format!(
                "inner depth {:.1} mm does not clear the profile ({:.1} mm deep)",
                self.inner_depth * 1e3,
                -deepest * 1e3
            ));
        }
        if self.inner_depth >= self.curve.min_radius() {
            return Err(format!(
                "inner depth {:.1} mm exceeds the smallest J-curve radius {:.1} mm",
                self.inner_depth * 1e3,
                self.curve.min_radius() * 1e3
            ));
        }
        let nt = (self.curve.length() / edge).ceil().max(2.0) as usize;
        let thetas = self.curve.samples(nt);
        let centres = self.curve.centres();
        // Cross-section loop: outer points, then inner right, inner middle, inner left.
        let mut section: Vec<(f64, f64)> =
            xs.iter().map(|&x| (x, self.profile.offset(x))).collect();
        section.push((x1, -self.inner_depth));
        section.push((0.5 * (x0 + x1), -self.inner_depth));
        section.push((x0, -self.inner_depth));
        let l = section.len();
        let mut mesh = SurfaceMesh::default();
        for &theta in &thetas {
            for &(x, v) in &section {
                let p = self.curve.point(&centres, theta, v);
                mesh.vertices.push(Point3::new(x, p.x, p.y));
            }
        }
        let idx = |j: usize, k: usize| (j * l + k % l) as u32;
        for j in 0..thetas.len() - 1 {
            for k in 0..l {
                let (a, b, c, d) = (idx(j, k), idx(j, k + 1), idx(j + 1, k + 1), idx(j + 1, k));
                mesh.triangles.push([a, b, c]);
                mesh.triangles.push([a, c, d]);
            }
        }
        // Caps: fan from the inner middle vertex over every edge not touching it.
        let mid = l - 2;
        let last = thetas.len() - 1;
        for k in 0..l {
            let k1 = (k + 1) % l;
            if k == mid || k1 == mid {
                continue;
            }
            mesh.triangles.push([idx(0, mid), idx(0, k1), idx(0, k)]);
            mesh.triangles
                .push([idx(last, mid), idx(last, k), idx(last, k1)]);
        }
        if mesh.signed_volume() < 0.0 {
            mesh.flip();
        }
        Ok(mesh)
    }
}
