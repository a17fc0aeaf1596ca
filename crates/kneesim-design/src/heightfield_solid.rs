//! [`HeightfieldSolid`]: a closed block whose top is a height function (tibial inserts).

use kneesim_mesh::SurfaceMesh;
use nalgebra::Point3;

/// A closed solid over the rectangle `x_range × z_range` (m) between a flat bottom at
/// `bottom_y` and a top surface `y = height(x, z)` (m). Used for tibial inserts and bearings,
/// whose articular surface is a height function of the transverse-plane position.
pub struct HeightfieldSolid<'a> {
    /// Medio-lateral range (m).
    pub x_range: [f64; 2],
    /// Antero-posterior range (m).
    pub z_range: [f64; 2],
    /// Level of the flat underside (m).
    pub bottom_y: f64,
    /// Top surface height (m) at (x, z).
    pub height: &'a dyn Fn(f64, f64) -> f64,
}

impl HeightfieldSolid<'_> {
    /// Triangulates with top-surface edges of about `edge` metres.
    pub fn mesh(&self, edge: f64) -> Result<SurfaceMesh, String> {
        let [x0, x1] = self.x_range;
        let [z0, z1] = self.z_range;
        if !(x1 > x0 && z1 > z0) {
            return Err("empty heightfield rectangle".into());
        }
        let nx = ((x1 - x0) / edge).ceil().max(2.0) as usize;
        let nz = ((z1 - z0) / edge).ceil().max(2.0) as usize;
        let gx = |i: usize| x0 + (x1 - x0) * i as f64 / nx as f64;
        let gz = |k: usize| z0 + (z1 - z0) * k as f64 / nz as f64;
        let mut mesh = SurfaceMesh::default();
        for k in 0..=nz {
            for i in 0..=nx {
                let (x, z) = (gx(i), gz(k));
                let y = (self.height)(x, z);
                if !(y.is_finite() && y > self.bottom_y) {
                    return Err(format!(
                        "top surface at ({x:.4}, {z:.4}) m is not above the bottom"
                    ));
                }
                mesh.vertices.push(Point3::new(x, y, z));
            }
        }
        let top = |i: usize, k: usize| (k * (nx + 1) + i) as u32;
        for k in 0..nz {
            for i in 0..nx {
                let (a, b, c, d) = (top(i, k), top(i + 1, k), top(i + 1, k + 1), top(i, k + 1));
                mesh.triangles.push([a, c, b]);
                mesh.triangles.push([a, d, c]);
            }
        }
        // Perimeter of the top grid, walked once around.
        let mut ring: Vec<(usize, usize)> = Vec::new();
        ring.extend((0..nx).map(|i| (i, 0)));
        ring.extend((0..nz).map(|k| (nx, k)));
        ring.extend((1..=nx).rev().map(|i| (i, nz)));
        ring.extend((1..=nz).rev().map(|k| (0, k)));
        let base = mesh.vertices.len() as u32;
        for &(i, k) in &ring {
            mesh.vertices.push(Point3::new(gx(i), self.bottom_y, gz(k)));
        }
        let centre = mesh.vertices.len() as u32;
        mesh.vertices
            .push(Point3::new(0.5 * (x0 + x1), self.bottom_y, 0.5 * (z0 + z1)));
        let n = ring.len();
        for r in 0..n {
            let r1 = (r + 1) % n;
            let (t0, t1) = (top(ring[r].0, ring[r].1), top(ring[r1].0, ring[r1].1));
            let (b0, b1) = (base + r as u32, base + r1 as u32);
            // The ring runs clockwise seen from above: walls face out, the bottom down.
            mesh.triangles.push([t0, b1, b0]);
            mesh.triangles.push([t0, t1, b1]);
            mesh.triangles.push([centre, b0, b1]);
        }
        if mesh.signed_volume() < 0.0 {
            mesh.flip();
        }
        Ok(mesh)
    }
}
