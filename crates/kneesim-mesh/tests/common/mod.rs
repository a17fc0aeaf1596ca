//! Mesh builders shared by the integration tests.
#![allow(dead_code)]

use std::f64::consts::TAU;

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

/// Axis-aligned cube `[o, o + side]³`, indexed (8 vertices, 12 triangles), outward winding.
pub fn cube_at(origin: Point3<f64>, side: f64) -> SurfaceMesh {
    let corner = |i: u32| {
        origin
            + Vector3::new(
                f64::from(i & 1) * side,
                f64::from((i >> 1) & 1) * side,
                f64::from((i >> 2) & 1) * side,
            )
    };
    let vertices: Vec<Point3<f64>> = (0..8).map(corner).collect();
    // Faces as cyclic quads; winding fixed below against the outward direction.
    let quads: [([u32; 4], Vector3<f64>); 6] = [
        ([0, 1, 3, 2], -Vector3::z()),
        ([4, 5, 7, 6], Vector3::z()),
        ([0, 1, 5, 4], -Vector3::y()),
        ([2, 3, 7, 6], Vector3::y()),
        ([0, 2, 6, 4], -Vector3::x()),
        ([1, 3, 7, 5], Vector3::x()),
    ];
    let mut triangles = Vec::new();
    for (q, out) in quads {
        for mut t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            if (b - a).cross(&(c - a)).dot(&out) < 0.0 {
                t.swap(1, 2);
            }
            triangles.push(t);
        }
    }
    SurfaceMesh::new(vertices, triangles)
}

/// Unit cube at the origin.
pub fn cube() -> SurfaceMesh {
    cube_at(Point3::origin(), 1.0)
}

/// The same mesh as an unindexed soup: three fresh vertices per triangle.
pub fn soup(mesh: &SurfaceMesh) -> SurfaceMesh {
    let mut out = SurfaceMesh::default();
    for i in 0..mesh.triangle_count() {
        let base = out.vertices.len() as u32;
        out.vertices.extend(mesh.triangle(i));
        out.triangles.push([base, base + 1, base + 2]);
    }
    out
}

/// Closed torus (major radius `r_major`, minor `r_minor`) with `nu * nv * 2` triangles,
/// outward winding, seam vertices shared.
pub fn torus(nu: u32, nv: u32, r_major: f64, r_minor: f64) -> SurfaceMesh {
    let mut vertices = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        let u = TAU * f64::from(i) / f64::from(nu);
        for j in 0..nv {
            let v = TAU * f64::from(j) / f64::from(nv);
            let r = r_major + r_minor * v.cos();
            vertices.push(Point3::new(r * u.cos(), r * u.sin(), r_minor * v.sin()));
        }
    }
    let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
    let mut triangles = Vec::with_capacity((2 * nu * nv) as usize);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    let mut m = SurfaceMesh::new(vertices, triangles);
    if m.signed_volume() < 0.0 {
        m.flip();
    }
    m
}

/// Every directed edge occurs at most once: the winding is consistent.
pub fn consistently_oriented(mesh: &SurfaceMesh) -> bool {
    let mut directed: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    directed.sort_unstable();
    directed.windows(2).all(|w| w[0] != w[1])
}

/// Deterministic xorshift64* generator.
pub struct XorShift(pub u64);

impl XorShift {
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
