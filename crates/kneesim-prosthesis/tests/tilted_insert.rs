//! Dwell points on real, open inserts tilted in their files: the CAMS insert (OpenSim-JAM,
//! `tests/assets/cams/`) turned by ±10° about the medio-lateral and the antero-posterior axes,
//! and a shallow dish whose rim is its lowest point. Where the lowest point along the tibia's
//! axis is the rim of the open surface, the dwell point is the bottom of the dish in the plane
//! fitted to the insert's rim.

use std::path::Path;

use kneesim_mesh::{RepairSettings, SurfaceMesh, read_stl_file, repair};
use kneesim_prosthesis::{
    Anthropometry, ComponentKind, LandmarkInputs, LandmarkOverrides, Side, TibiaLandmarks,
};
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The CAMS insert's contact surface in the project frame (its file: x right, y anterior, z
/// superior, metres → x left, y superior, z anterior), welded.
fn cams_insert() -> SurfaceMesh {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/assets/cams/Geometry/tibia_inlay_JWI_contact.stl");
    let doc = read_stl_file(&path).unwrap();
    let (mut mesh, _) = repair(&doc.merged_mesh(), &RepairSettings::default());
    let to_project = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::new(
        -1.0, 0.0, 0.0, //
        0.0, 0.0, 1.0, //
        0.0, 1.0, 0.0,
    ));
    mesh.transform(&Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_rotation_matrix(&to_project),
    ));
    mesh
}

fn dwell_points(mesh: &SurfaceMesh) -> Result<TibiaLandmarks, kneesim_prosthesis::ProsthesisError> {
    let anthropometry = Anthropometry::default();
    let overrides = LandmarkOverrides::default();
    let to_model = |_: ComponentKind, p: [f64; 3]| Point3::from(p);
    let inputs = LandmarkInputs {
        side: Side::Right,
        anthropometry: &anthropometry,
        overrides: &overrides,
        to_model: &to_model,
        path: Path::new("tilted.stl"),
        tibia_up: Vector3::y(),
    };
    inputs.tibia(mesh)
}

#[test]
fn the_cams_insert_tilted_ten_degrees_either_way_has_dwell_points_inside_its_dishes() {
    let insert = cams_insert();
    let level = dwell_points(&insert).unwrap();
    assert!(level.medial_dwell.x > 0.015 && level.lateral_dwell.x < -0.015);
    for axis in [Vector3::x_axis(), Vector3::z_axis()] {
        for degrees in [-10.0f64, 10.0] {
            let turn = UnitQuaternion::from_axis_angle(&axis, degrees.to_radians());
            let mut tilted = insert.clone();
            tilted.transform(&Isometry3::from_parts(Translation3::identity(), turn));
            let found =
                dwell_points(&tilted).unwrap_or_else(|e| panic!("{degrees}° about {axis:?}: {e}"));
            let rim = rim_distance(&tilted, &found);
            // Medial on +x (right knee), lateral on −x, each at least 3 mm inside the rim.
            assert!(found.medial_dwell.x > 0.005 && found.lateral_dwell.x < -0.005);
            assert!(
                rim.iter().all(|d| *d > 0.003),
                "{degrees}° about {axis:?}: {rim:?}"
            );
        }
    }
}

/// Distances (m) from the medial and lateral dwell points to the nearest rim vertex.
fn rim_distance(mesh: &SurfaceMesh, lm: &TibiaLandmarks) -> [f64; 2] {
    let rim = rim_vertices(mesh);
    [lm.medial_dwell, lm.lateral_dwell].map(|p| {
        rim.iter()
            .map(|v| (v - p).norm())
            .fold(f64::INFINITY, f64::min)
    })
}

/// The vertices on one triangle edge only.
fn rim_vertices(mesh: &SurfaceMesh) -> Vec<Point3<f64>> {
    let mut count = std::collections::HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut ids: Vec<u32> = count
        .into_iter()
        .filter(|(_, n)| *n == 1)
        .flat_map(|((a, b), _)| [a, b])
        .collect();
    ids.sort_unstable();
    ids.dedup();
    ids.into_iter().map(|i| mesh.vertices[i as usize]).collect()
}

/// A shallow open dish, 60 mm across and 80 mm deep front to back, whose bottom is 0.5 mm
/// below a rim that tilts 3° down towards the front: the lowest point along y is the front
/// rim, not the dish.
fn shallow_tilted_dish() -> SurfaceMesh {
    let (nx, nz) = (60, 80);
    let mut vertices = Vec::new();
    for i in 0..=nx {
        for j in 0..=nz {
            let x = -0.03 + 0.06 * i as f64 / nx as f64;
            let z = -0.04 + 0.08 * j as f64 / nz as f64;
            // Two dishes (x = ±0.015), each a paraboloid 0.5 mm deep at its centre, on a rim
            // plane y = −tan 3° · z.
            let cx = if x >= 0.0 { 0.015 } else { -0.015 };
            let r2 = ((x - cx) / 0.015).powi(2) + (z / 0.04).powi(2);
            let y = -0.0005 * (1.0 - r2).max(0.0) - (3.0f64).to_radians().tan() * z;
            vertices.push(Point3::new(x, y, z));
        }
    }
    let id = |i: usize, j: usize| (i * (nz + 1) + j) as u32;
    let mut triangles = Vec::new();
    for i in 0..nx {
        for j in 0..nz {
            triangles.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            triangles.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    SurfaceMesh::new(vertices, triangles)
}

#[test]
fn a_shallow_dish_whose_rim_is_lowest_is_found_at_its_bottom() {
    let dish = shallow_tilted_dish();
    let lm = dwell_points(&dish).unwrap();
    // The dishes' centres (±15, ·, 0) mm within a grid cell (1 mm); the height is the
    // centroid of the facets within 0.3 mm of the bottom, so between the bottom (−0.5 mm) and
    // 0.3 mm above it — below the rim (0 at z = 0), where the file-frame lowest point lies
    // 2.1 mm below it at the front.
    for (got, x) in [(lm.medial_dwell, 0.015), (lm.lateral_dwell, -0.015)] {
        assert!((got.x - x).abs() < 1e-3 && got.z.abs() < 1e-3, "{got}");
        assert!(got.y < -0.0002 && got.y > -0.0005, "{got}");
    }
}
