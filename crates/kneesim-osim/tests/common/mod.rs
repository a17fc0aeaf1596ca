//! Helpers shared by the crate's integration tests: box meshes for hand-written models, and
//! a directory's files to show that a refused import wrote nothing.

#![allow(dead_code)]

use kneesim_mesh::SurfaceMesh;
use nalgebra::Point3;

/// An axis-aligned box mesh centred at `c` with half-extents `h` (m).
pub fn cube(c: [f64; 3], h: f64) -> SurfaceMesh {
    let mut m = SurfaceMesh::default();
    for i in 0..8 {
        let s = |b: usize| if i >> b & 1 == 1 { h } else { -h };
        m.vertices
            .push(Point3::new(c[0] + s(0), c[1] + s(1), c[2] + s(2)));
    }
    for q in [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ] {
        m.triangles.push([q[0], q[1], q[2]]);
        m.triangles.push([q[0], q[2], q[3]]);
    }
    m
}

/// The bytes of every file below `dir` (relative path → bytes).
pub fn files_below(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}
