//! [`split_shells`]: cut a mesh into its connected components.

use crate::fast_hash::fast_map_with_capacity;
use crate::surface_mesh::SurfaceMesh;
use crate::union_find::UnionFind;
use crate::vertex_welder::VertexWelder;

const UNMAPPED: u32 = u32::MAX;

/// Splits `mesh` into connected shells: components of triangles linked by shared vertices.
///
/// Bit-identical vertex positions are welded first, so an unindexed triangle soup splits
/// correctly too (no tolerance is applied; run [`crate::repair`] first for that). Shells are
/// ordered by their smallest triangle index; within a shell triangles keep their order and
/// vertices are numbered by first use. Triangles that index a missing vertex are dropped.
/// Degenerate triangles are kept (they belong to the shell of their vertices).
pub fn split_shells(mesh: &SurfaceMesh) -> Vec<SurfaceMesh> {
    let nv = mesh.vertices.len();
    let mut welder = VertexWelder::new(0.0, nv);
    let map: Vec<u32> = mesh
        .vertices
        .iter()
        .map(|p| welder.insert(*p).unwrap_or(UNMAPPED))
        .collect();
    let points = welder.into_points();
    let welded = |t: &[u32; 3]| -> Option<[u32; 3]> {
        let mut out = [0; 3];
        for (o, &v) in out.iter_mut().zip(t) {
            *o = *map.get(v as usize).filter(|&&w| w != UNMAPPED)?;
        }
        Some(out)
    };

    let mut uf = UnionFind::new(points.len());
    for t in mesh.triangles.iter().filter_map(welded) {
        uf.union(t[0], t[1]);
        uf.union(t[1], t[2]);
    }

    let mut shell_of_root = fast_map_with_capacity::<u32, usize>(16);
    let mut shells: Vec<SurfaceMesh> = Vec::new();
    // Each vertex belongs to one shell, so one renumbering table serves all shells.
    let mut local = vec![UNMAPPED; points.len()];
    let mut owner = vec![usize::MAX; points.len()];
    for t in mesh.triangles.iter().filter_map(welded) {
        let root = uf.find(t[0]);
        let s = *shell_of_root.entry(root).or_insert_with(|| {
            shells.push(SurfaceMesh::default());
            shells.len() - 1
        });
        let shell = &mut shells[s];
        let mut nt = [0; 3];
        for (o, &v) in nt.iter_mut().zip(&t) {
            let v = v as usize;
            if owner[v] != s {
                owner[v] = s;
                local[v] = shell.vertices.len() as u32;
                shell.vertices.push(points[v]);
            }
            *o = local[v];
        }
        shell.triangles.push(nt);
    }
    shells
}
