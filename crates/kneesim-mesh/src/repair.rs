//! [`repair`]: weld, clean and orient a triangle soup into a usable surface.

use std::collections::VecDeque;

use nalgebra::Point3;

use crate::edge_adjacency::{EdgeAdjacency, FLAG_BOUNDARY, NO_NEIGHBOUR};
use crate::repair_report::RepairReport;
use crate::repair_settings::RepairSettings;
use crate::surface_mesh::SurfaceMesh;
use crate::union_find::UnionFind;
use crate::vertex_welder::VertexWelder;

/// A triangle is degenerate if twice its area is at most this times the square of the mesh's
/// largest bounding-box extent.
pub const DEGENERATE_AREA_RELATIVE: f64 = 1e-14;

const UNMAPPED: u32 = u32::MAX;

/// Repairs `mesh` and reports what was done (see [`RepairReport`] for every count).
///
/// Steps, each O(n) or O(n log n) (a million triangles take well under a second in release):
/// 1. drop triangles that index a missing vertex or one with a NaN/infinite coordinate;
/// 2. weld vertices within `settings.weld_tolerance` (hash grid; exact if the tolerance is 0);
/// 3. drop degenerate triangles (two corners welded together, or zero area relative to the
///    mesh size, see [`DEGENERATE_AREA_RELATIVE`]);
/// 4. drop duplicate triangles (same vertex set, any order or winding; the first is kept);
/// 5. if `settings.orient`: breadth-first over edges shared by exactly two triangles, make
///    the winding of each edge-connected patch consistent, flipping the minority; then
///    reverse every closed patch whose signed volume is negative so that it faces outward.
///    (A closed inner cavity surface is therefore also made positive; this crate does not
///    detect nesting.)
///
/// Triangle order is preserved (minus the removed ones); vertices keep their relative order,
/// unreferenced ones are dropped. Never panics, whatever the input indices or coordinates.
pub fn repair(mesh: &SurfaceMesh, settings: &RepairSettings) -> (SurfaceMesh, RepairReport) {
    let mut report = RepairReport {
        input_triangles: mesh.triangles.len(),
        input_vertices: mesh.vertices.len(),
        ..RepairReport::default()
    };
    let (tris, used) = valid_triangles(mesh, &mut report);
    let (points, map) = weld(mesh, &used, settings, &mut report);
    let kept = drop_degenerate(&tris, &map, &points, &mut report);
    let mut tris = drop_duplicates(kept, &mut report);

    // 5. Adjacency, orientation, outward closed patches.
    let adj = EdgeAdjacency::build(&tris);
    report.boundary_edges = adj.boundary_edges;
    report.non_manifold_edges = adj.non_manifold_edges;
    let flip = if settings.orient {
        orient(&tris, &points, &adj, &mut report)
    } else {
        vec![]
    };
    for (t, f) in tris.iter_mut().zip(&flip) {
        if *f {
            t.swap(1, 2);
        }
    }
    count_shells(&tris, &adj, points.len(), &mut report);
    let vertices = compact_vertices(&mut tris, &points);
    report.output_triangles = tris.len();
    report.output_vertices = vertices.len();
    (SurfaceMesh::new(vertices, tris), report)
}

/// Step 1: the triangles whose three vertices exist and are finite, and which vertices they
/// use.
fn valid_triangles(mesh: &SurfaceMesh, report: &mut RepairReport) -> (Vec<[u32; 3]>, Vec<bool>) {
    let finite: Vec<bool> = mesh
        .vertices
        .iter()
        .map(|p| p.coords.iter().all(|c| c.is_finite()))
        .collect();
    let valid = |v: u32| finite.get(v as usize).copied().unwrap_or(false);
    let mut used = vec![false; mesh.vertices.len()];
    let mut tris: Vec<[u32; 3]> = Vec::with_capacity(mesh.triangles.len());
    for t in &mesh.triangles {
        if t.iter().all(|&v| valid(v)) {
            for &v in t {
                used[v as usize] = true;
            }
            tris.push(*t);
        } else {
            report.invalid_triangles_removed += 1;
        }
    }
    (tris, used)
}

/// Step 2: welds the referenced vertices, in index order; returns the welded points and the
/// map from input vertex to welded point ([`UNMAPPED`] if unused or rejected).
fn weld(
    mesh: &SurfaceMesh,
    used: &[bool],
    settings: &RepairSettings,
    report: &mut RepairReport,
) -> (Vec<Point3<f64>>, Vec<u32>) {
    let used_count = used.iter().filter(|&&u| u).count();
    report.unused_vertices_removed = mesh.vertices.len() - used_count;
    let mut welder = VertexWelder::new(settings.weld_tolerance, used_count);
    let mut map = vec![UNMAPPED; mesh.vertices.len()];
    for (v, p) in mesh.vertices.iter().enumerate() {
        if used[v] {
            map[v] = welder.insert(*p).unwrap_or(UNMAPPED);
        }
    }
    report.welded_vertices = used_count - welder.len();
    (welder.into_points(), map)
}

/// Step 3: remaps the triangles onto the welded points and drops the degenerate ones.
fn drop_degenerate(
    tris: &[[u32; 3]],
    map: &[u32],
    points: &[Point3<f64>],
    report: &mut RepairReport,
) -> Vec<[u32; 3]> {
    let scale = bbox_max_extent(points);
    let area_threshold = DEGENERATE_AREA_RELATIVE * scale * scale;
    let mut kept: Vec<[u32; 3]> = Vec::with_capacity(tris.len());
    for t in tris {
        let r = t.map(|v| map[v as usize]);
        if r.contains(&UNMAPPED) {
            report.invalid_triangles_removed += 1;
        } else if r[0] == r[1] || r[1] == r[2] || r[0] == r[2] {
            report.degenerate_triangles_removed += 1;
        } else {
            let [a, b, c] = r.map(|v| points[v as usize]);
            if (b - a).cross(&(c - a)).norm() <= area_threshold {
                report.degenerate_triangles_removed += 1;
            } else {
                kept.push(r);
            }
        }
    }
    kept
}

/// Step 4: drops duplicate triangles (same vertex set), keeping the first.
fn drop_duplicates(kept: Vec<[u32; 3]>, report: &mut RepairReport) -> Vec<[u32; 3]> {
    let mut keys: Vec<([u32; 3], u32)> = kept
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut s = *t;
            s.sort_unstable();
            (s, i as u32)
        })
        .collect();
    keys.sort_unstable();
    let mut keep = vec![true; kept.len()];
    for w in keys.windows(2) {
        if w[0].0 == w[1].0 {
            keep[w[1].1 as usize] = false;
            report.duplicate_triangles_removed += 1;
        }
    }
    kept.into_iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|(t, _)| t)
        .collect()
}

/// Counts the shells (triangles connected over shared vertices), closed and open.
fn count_shells(tris: &[[u32; 3]], adj: &EdgeAdjacency, points: usize, report: &mut RepairReport) {
    let mut uf = UnionFind::new(points);
    for t in tris {
        uf.union(t[0], t[1]);
        uf.union(t[1], t[2]);
    }
    let mut shell_flags: Vec<Option<u8>> = vec![None; points];
    for (i, t) in tris.iter().enumerate() {
        let root = uf.find(t[0]) as usize;
        let f = shell_flags[root].get_or_insert(0);
        *f |= adj.flags[i];
    }
    for f in shell_flags.iter().flatten() {
        report.shells += 1;
        if *f == 0 {
            report.closed_shells += 1;
        }
        if f & FLAG_BOUNDARY != 0 {
            report.open_shells += 1;
        }
    }
}

/// Drops the vertices no triangle uses, keeping the others' order, and renumbers `tris`.
fn compact_vertices(tris: &mut [[u32; 3]], points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    let mut new_index = vec![UNMAPPED; points.len()];
    for t in tris.iter() {
        for &v in t {
            new_index[v as usize] = 0;
        }
    }
    let mut vertices = Vec::new();
    for (v, slot) in new_index.iter_mut().enumerate() {
        if *slot == 0 {
            *slot = vertices.len() as u32;
            vertices.push(points[v]);
        }
    }
    for t in tris.iter_mut() {
        *t = t.map(|v| new_index[v as usize]);
    }
    vertices
}

/// Largest bounding-box extent of `points` (0 if empty).
fn bbox_max_extent(points: &[Point3<f64>]) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    let (lo, hi) = points
        .iter()
        .fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    (hi - lo).max()
}

/// Decides which triangles to reverse: consistent winding per edge-connected patch (minority
/// flipped), then closed patches with negative volume reversed. Updates the flip and
/// orientation counts of `report`.
fn orient(
    tris: &[[u32; 3]],
    points: &[Point3<f64>],
    adj: &EdgeAdjacency,
    report: &mut RepairReport,
) -> Vec<bool> {
    let n = tris.len();
    let mut flip = vec![false; n];
    let mut seen = vec![false; n];
    let mut queue = VecDeque::new();
    let mut members: Vec<usize> = Vec::new();
    for seed in 0..n {
        if seen[seed] {
            continue;
        }
        seen[seed] = true;
        queue.push_back(seed);
        members.clear();
        while let Some(cur) = queue.pop_front() {
            members.push(cur);
            for k in 0..3 {
                let nb = adj.neighbours[cur][k];
                if nb == NO_NEIGHBOUR || seen[nb as usize] {
                    continue;
                }
                let nb = nb as usize;
                seen[nb] = true;
                flip[nb] = flip[cur] ^ adj.same(cur, k);
                queue.push_back(nb);
            }
        }
        let mut flips = members.iter().filter(|&&m| flip[m]).count();
        if 2 * flips > members.len() {
            for &m in &members {
                flip[m] = !flip[m];
            }
            flips = members.len() - flips;
        }
        report.flipped_triangles += flips;

        let closed = members.iter().all(|&m| adj.flags[m] == 0);
        if closed && signed_volume(tris, points, &flip, &members) < 0.0 {
            for &m in &members {
                flip[m] = !flip[m];
            }
            report.inverted_shells_flipped += 1;
        }
    }

    for (t, nbs) in adj.neighbours.iter().enumerate() {
        for (k, &nb) in nbs.iter().enumerate() {
            if nb != NO_NEIGHBOUR
                && t < nb as usize
                && (flip[t] ^ flip[nb as usize]) != adj.same(t, k)
            {
                report.orientation_conflicts += 1;
            }
        }
    }
    flip
}

/// Signed volume enclosed by the triangles `members` (with `flip` applied), computed about
/// the first member's first vertex for precision.
fn signed_volume(
    tris: &[[u32; 3]],
    points: &[Point3<f64>],
    flip: &[bool],
    members: &[usize],
) -> f64 {
    let Some(&first) = members.first() else {
        return 0.0;
    };
    let origin = points[tris[first][0] as usize];
    members
        .iter()
        .map(|&m| {
            let [a, b, c] = tris[m].map(|v| points[v as usize] - origin);
            let v = a.dot(&b.cross(&c));
            if flip[m] { -v } else { v }
        })
        .sum::<f64>()
        / 6.0
}
