//! Repair, orientation and shell splitting, checked by invariants (volume sign, directed-edge
//! uniqueness, closedness) rather than snapshots.

mod common;

use std::f64::consts::TAU;

use approx::assert_relative_eq;
use common::{consistently_oriented, cube, cube_at, soup, torus};
use kneesim_mesh::{RepairSettings, SurfaceMesh, repair, split_shells};
use nalgebra::{Point3, Vector3};

fn fix(mesh: &SurfaceMesh) -> (SurfaceMesh, kneesim_mesh::RepairReport) {
    repair(mesh, &RepairSettings::default())
}

#[test]
fn clean_cube_is_untouched() {
    let (m, r) = fix(&cube());
    assert_eq!(m, cube());
    assert_eq!(r.flipped_triangles, 0);
    assert_eq!(r.inverted_shells_flipped, 0);
    assert_eq!((r.shells, r.closed_shells, r.open_shells), (1, 1, 0));
    assert_eq!(
        (
            r.boundary_edges,
            r.non_manifold_edges,
            r.orientation_conflicts
        ),
        (0, 0, 0)
    );
    assert_eq!((r.output_triangles, r.output_vertices), (12, 8));
}

#[test]
fn partly_flipped_cube_is_reoriented_outward() {
    let mut bad = cube();
    for i in [1, 4, 7] {
        bad.triangles[i].swap(0, 1);
    }
    assert!(!consistently_oriented(&bad));
    let (m, r) = fix(&bad);
    assert_eq!(r.flipped_triangles, 3);
    assert_eq!(r.inverted_shells_flipped, 0);
    assert!(consistently_oriented(&m));
    assert!(m.is_closed());
    assert_relative_eq!(m.signed_volume(), 1.0, epsilon = 1e-12);
}

#[test]
fn mostly_flipped_cube_flips_the_minority_then_the_shell() {
    let mut bad = cube();
    for i in 0..9 {
        bad.triangles[i].swap(1, 2);
    }
    let (m, r) = fix(&bad);
    assert_eq!(
        r.flipped_triangles, 3,
        "the 3 untouched ones are the minority"
    );
    assert_eq!(r.inverted_shells_flipped, 1);
    assert!(consistently_oriented(&m));
    assert_relative_eq!(m.signed_volume(), 1.0, epsilon = 1e-12);
    // Every output normal points away from the cube centre.
    let c = Point3::new(0.5, 0.5, 0.5);
    for i in 0..m.triangle_count() {
        assert!(m.triangle_area_normal(i).dot(&(m.triangle_centroid(i) - c)) > 0.0);
    }
}

#[test]
fn inside_out_cube_is_flipped() {
    let mut inv = cube();
    inv.flip();
    assert!(inv.signed_volume() < 0.0);
    let (m, r) = fix(&inv);
    assert_eq!(r.inverted_shells_flipped, 1);
    assert_eq!(r.flipped_triangles, 0);
    assert_relative_eq!(m.signed_volume(), 1.0, epsilon = 1e-12);

    // orient = false leaves it alone.
    let (m, r) = repair(
        &inv,
        &RepairSettings {
            orient: false,
            ..Default::default()
        },
    );
    assert_eq!(r.inverted_shells_flipped, 0);
    assert_relative_eq!(m.signed_volume(), -1.0, epsilon = 1e-12);
}

#[test]
fn duplicates_and_degenerates_are_counted_and_removed() {
    let mut m = cube();
    let t0 = m.triangles[0];
    let t1 = m.triangles[1];
    m.triangles.push(t0); // exact duplicate
    m.triangles.push([t1[2], t1[1], t1[0]]); // same vertex set, opposite winding
    m.triangles.push([t1[1], t1[2], t1[0]]); // same, rotated
    m.triangles.push([0, 0, 5]); // repeated index
    m.vertices.push(Point3::new(0.5, 0.0, 0.0)); // on edge 0-1
    m.triangles.push([0, 1, 8]); // collinear: zero area
    m.vertices.push(Point3::new(9.0, 9.0, 9.0)); // unused
    let (out, r) = fix(&m);
    assert_eq!(r.input_triangles, 17);
    assert_eq!(r.duplicate_triangles_removed, 3);
    assert_eq!(r.degenerate_triangles_removed, 2);
    assert_eq!(r.unused_vertices_removed, 1);
    assert_eq!((r.output_triangles, r.output_vertices), (12, 8));
    assert!(out.is_closed());
    assert_eq!(r.non_manifold_edges, 0);
    assert_relative_eq!(out.signed_volume(), 1.0, epsilon = 1e-12);
    let line = r.to_string();
    assert!(
        line.contains("3 duplicate") && line.contains("2 degenerate"),
        "{line}"
    );
    assert!(!line.contains('\n'));
}

#[test]
fn soup_is_welded_and_closed() {
    let s = soup(&cube());
    assert!(!s.is_closed(), "unwelded soup is not closed by index");
    let (m, r) = fix(&s);
    assert_eq!(r.welded_vertices, 36 - 8);
    assert!(m.is_closed());
    assert_eq!(r.closed_shells, 1);
}

#[test]
fn weld_tolerance_merges_near_vertices_only_when_asked() {
    let mut s = soup(&cube());
    let mut k = 0.0;
    for v in &mut s.vertices {
        k += 1.0;
        v.x += 1e-7 * (k % 3.0 - 1.0);
    }
    let (_, exact) = fix(&s);
    assert!(exact.open_shells > 0 || exact.shells > 1);
    let (m, r) = repair(
        &s,
        &RepairSettings {
            weld_tolerance: 1e-6,
            orient: true,
        },
    );
    assert_eq!(r.output_vertices, 8);
    assert!(m.is_closed());
    assert_relative_eq!(m.signed_volume(), 1.0, epsilon = 1e-5);
}

#[test]
fn split_two_disjoint_cubes() {
    let a = cube();
    let b = cube_at(Point3::new(3.0, 0.0, 0.0), 2.0);
    // b first, then a: order must follow the smallest triangle index.
    let mut both = b.clone();
    both.append(&a);
    let shells = split_shells(&both);
    assert_eq!(shells.len(), 2);
    assert_relative_eq!(shells[0].signed_volume(), 8.0, epsilon = 1e-12);
    assert_relative_eq!(shells[1].signed_volume(), 1.0, epsilon = 1e-12);
    for s in &shells {
        assert_eq!((s.triangle_count(), s.vertices.len()), (12, 8));
        assert!(s.is_closed());
    }
    // Works on an unwelded soup too, and repair counts the shells.
    assert_eq!(split_shells(&soup(&both)).len(), 2);
    let (_, r) = fix(&soup(&both));
    assert_eq!((r.shells, r.closed_shells), (2, 2));
}

#[test]
fn split_interleaved_triangles_keeps_order() {
    let a = cube();
    let b = cube_at(Point3::new(3.0, 0.0, 0.0), 1.0);
    let mut mixed = a.clone();
    mixed.append(&b);
    // Interleave: a0, b0, a1, b1, …
    let n = a.triangle_count();
    let order: Vec<usize> = (0..n).flat_map(|i| [i, i + n]).collect();
    mixed.triangles = order.iter().map(|&i| mixed.triangles[i]).collect();
    let shells = split_shells(&mixed);
    assert_eq!(shells.len(), 2);
    assert!(shells[0].aabb().unwrap().max.x <= 1.0);
    assert!(shells[1].aabb().unwrap().min.x >= 3.0);
}

#[test]
fn open_square_is_open_and_consistently_oriented() {
    let vertices = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(1.0, 1.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    let sq = SurfaceMesh::new(vertices, vec![[0, 1, 2], [0, 3, 2]]);
    let (m, r) = fix(&sq);
    assert!(!m.is_closed());
    assert_eq!((r.shells, r.open_shells, r.closed_shells), (1, 1, 0));
    assert_eq!(r.boundary_edges, 4);
    assert_eq!(r.flipped_triangles, 1);
    assert_eq!(r.inverted_shells_flipped, 0, "open shells have no inside");
    assert!(consistently_oriented(&m));
    let n0 = m.triangle_area_normal(0);
    let n1 = m.triangle_area_normal(1);
    assert!(n0.dot(&n1) > 0.0);
}

#[test]
fn non_manifold_edge_is_counted() {
    // Three fins on the edge 0-1.
    let vertices = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.5, 1.0, 0.0),
        Point3::new(0.5, 0.0, 1.0),
        Point3::new(0.5, -1.0, 0.0),
    ];
    let m = SurfaceMesh::new(vertices, vec![[0, 1, 2], [0, 1, 3], [1, 0, 4]]);
    let (_, r) = fix(&m);
    assert_eq!(r.non_manifold_edges, 1);
    assert_eq!(r.boundary_edges, 6);
    assert_eq!((r.shells, r.open_shells, r.closed_shells), (1, 1, 0));
}

#[test]
fn two_cubes_sharing_a_corner_are_one_shell_and_both_outward() {
    let a = cube();
    let mut b = cube_at(Point3::new(1.0, 1.0, 1.0), 1.0);
    b.flip();
    let mut both = a.clone();
    both.append(&b);
    let (m, r) = fix(&both);
    assert_eq!(r.welded_vertices, 1);
    assert_eq!((r.shells, r.closed_shells), (1, 1));
    assert_eq!(r.inverted_shells_flipped, 1);
    assert_relative_eq!(m.signed_volume(), 2.0, epsilon = 1e-12);
}

#[test]
fn torus_with_random_flips_is_repaired() {
    let t = torus(40, 20, 10.0, 3.0);
    let mut bad = t.clone();
    let mut rng = common::XorShift(0x9e37_79b9_7f4a_7c15);
    let mut flipped = 0;
    for tri in &mut bad.triangles {
        if rng.below(10) == 0 {
            tri.swap(0, 2);
            flipped += 1;
        }
    }
    let (m, r) = fix(&bad);
    assert_eq!(r.flipped_triangles, flipped);
    assert!(consistently_oriented(&m));
    assert!(m.is_closed());
    assert_relative_eq!(m.signed_volume(), t.signed_volume(), max_relative = 1e-12);
    assert_eq!(r.orientation_conflicts, 0);
}

#[test]
fn mobius_strip_reports_orientation_conflict() {
    let n = 24;
    let mut vertices = Vec::new();
    for i in 0..n {
        let th = TAU * f64::from(i) / f64::from(n);
        let radial = Vector3::new(th.cos(), th.sin(), 0.0);
        let d = radial * (th / 2.0).cos() + Vector3::z() * (th / 2.0).sin();
        let c = Point3::from(radial * 3.0);
        vertices.push(c + d * 0.5); // top 2i
        vertices.push(c - d * 0.5); // bottom 2i+1
    }
    let mut triangles = Vec::new();
    for i in 0..n {
        let (t0, b0) = (2 * i, 2 * i + 1);
        // After the last segment the rails swap: top(n) = bottom(0).
        let (t1, b1) = if i + 1 == n {
            (1, 0)
        } else {
            (2 * i + 2, 2 * i + 3)
        };
        triangles.push([t0, b0, b1]);
        triangles.push([t0, b1, t1]);
    }
    let (_, r) = fix(&SurfaceMesh::new(vertices, triangles));
    assert_eq!(r.orientation_conflicts, 1);
    assert_eq!((r.shells, r.open_shells), (1, 1));
}

#[test]
fn garbage_indices_and_nan_vertices_do_not_panic() {
    let mut m = cube();
    m.triangles.push([0, 1, 1000]);
    m.triangles.push([u32::MAX, 0, 1]);
    m.vertices.push(Point3::new(f64::NAN, 0.0, 0.0));
    m.triangles.push([0, 1, 8]);
    m.vertices.push(Point3::new(f64::INFINITY, 0.0, 0.0));
    m.triangles.push([9, 1, 2]);
    let (out, r) = fix(&m);
    assert_eq!(r.invalid_triangles_removed, 4);
    assert_eq!(out.triangle_count(), 12);
    assert!(out.is_closed());
    let shells = split_shells(&m);
    assert_eq!(
        shells
            .iter()
            .map(SurfaceMesh::triangle_count)
            .sum::<usize>(),
        14
    );
    assert_eq!(m.first_invalid_triangle(), Some(12));
}

#[test]
fn empty_and_tiny_meshes() {
    let (m, r) = fix(&SurfaceMesh::default());
    assert!(m.is_empty());
    assert_eq!(r.shells, 0);
    assert!(!SurfaceMesh::default().is_closed());
    assert!(split_shells(&SurfaceMesh::default()).is_empty());
    // All corners coincide.
    let p = Point3::new(1.0, 2.0, 3.0);
    let (m, r) = fix(&SurfaceMesh::new(vec![p, p, p], vec![[0, 1, 2]]));
    assert!(m.is_empty());
    assert_eq!(r.degenerate_triangles_removed, 1);
}

#[test]
fn settings_deserialize_with_defaults() {
    let s: RepairSettings = from_empty_map();
    assert_eq!(s, RepairSettings::default());
    assert_eq!(s.weld_tolerance, 1e-9);
    assert!(s.orient);
}

/// Deserialises through the serde data model without a JSON crate: an empty map.
fn from_empty_map() -> RepairSettings {
    use serde::de::value::{Error, MapDeserializer};
    let empty: Vec<(String, String)> = Vec::new();
    serde::Deserialize::deserialize(MapDeserializer::<_, Error>::new(empty.into_iter())).unwrap()
}
