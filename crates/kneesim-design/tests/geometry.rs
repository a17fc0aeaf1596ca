//! Generated solids are closed and outward-oriented, and the intended radii fit back.

use kneesim_design::{Family, ProsthesisDesign, Resolution};
use kneesim_mesh::SurfaceMesh;
use kneesim_prosthesis::CircleFit;
use nalgebra::{
    DMatrix, DVector, Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3,
};

/// Least-squares sphere (centre, radius) through points.
fn sphere_fit(points: &[Point3<f64>]) -> (Point3<f64>, f64) {
    let a = DMatrix::from_fn(points.len(), 4, |i, j| {
        let p = points[i];
        [2.0 * p.x, 2.0 * p.y, 2.0 * p.z, 1.0][j]
    });
    let b = DVector::from_fn(points.len(), |i, _| points[i].coords.norm_squared());
    let x = a.svd(true, true).solve(&b, 1e-15).unwrap();
    let c = Point3::new(x[0], x[1], x[2]);
    (c, (x[3] + c.coords.norm_squared()).sqrt())
}

#[test]
fn every_shell_is_closed_and_outward() {
    for d in ProsthesisDesign::shipped() {
        let g = d.generate(Resolution::Coarse).unwrap();
        for (i, m) in g.femur.iter().chain(&g.tibia).chain(&g.patella).enumerate() {
            assert!(m.is_closed(), "{} shell {i} is open", d.name);
            assert!(
                m.signed_volume() > 0.0,
                "{} shell {i} is inside out",
                d.name
            );
            let (_, report) = kneesim_mesh::repair(m, &Default::default());
            assert_eq!(
                report.flipped_triangles, 0,
                "{} shell {i} has inconsistent winding",
                d.name
            );
            assert_eq!(report.non_manifold_edges, 0, "{} shell {i}", d.name);
        }
    }
}

#[test]
fn scan_resolution_has_at_least_50k_femoral_triangles() {
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Scan)
        .unwrap();
    let n: usize = g.femur.iter().map(SurfaceMesh::triangle_count).sum();
    assert!(n >= 50_000, "{n}");
}

#[test]
fn single_radius_crest_fits_back_to_38_mm() {
    let d = ProsthesisDesign::single_radius_prototype();
    let g = d.generate(Resolution::Shipped).unwrap();
    let f = d.femur_offset();
    let x = f.x + d.femur.condyle_offset;
    // Crest vertices: on the condyle's crest line (x = condyle offset lies on the x grid:
    // 68 mm wide / 34 steps), distal–posterior part.
    let pts: Vec<Vector2<f64>> = g.femur[0]
        .vertices
        .iter()
        .filter(|p| (p.x - x).abs() < 1e-9 && p.y < f.y + 0.01 && p.z < f.z + 0.01)
        .map(|p| Vector2::new(p.y, p.z))
        .filter(|q| ((q - Vector2::new(f.y, f.z)).norm() - 0.038).abs() < 1e-3)
        .collect();
    assert!(pts.len() > 20, "{}", pts.len());
    let fit = CircleFit::fit(&pts).unwrap();
    assert!((fit.radius - 0.038).abs() < 1e-9, "{}", fit.radius);
    assert!((fit.centre - Vector2::new(f.y, f.z)).norm() < 1e-9);
}

#[test]
fn spherical_condyle_and_patellar_dome_fit_back() {
    let d = ProsthesisDesign::spherical_unicondylar();
    let g = d.generate(Resolution::Shipped).unwrap();
    let f = d.femur_offset();
    let centre = Point3::new(d.femur.condyle_offset, f.y, f.z);
    let outer: Vec<_> = g.femur[0]
        .vertices
        .iter()
        .copied()
        .filter(|p| ((p - centre).norm() - 0.023).abs() < 1e-4)
        .collect();
    assert!(outer.len() > 100);
    let (c, r) = sphere_fit(&outer);
    assert!(
        (r - 0.023).abs() < 1e-9 && (c - centre).norm() < 1e-9,
        "{r} {c:?}"
    );
    // Dome: vertices with t above the cone hand-over are on a sphere of radius 19 mm.
    let apex = g
        .manifest
        .landmarks
        .patella
        .dome_apex
        .map(|a| Point3::new(a[0], a[1], a[2]) * 1e-3)
        .unwrap();
    let dome: Vec<_> = g.patella[0]
        .vertices
        .iter()
        .copied()
        .filter(|p| (p - apex).norm() < 0.006)
        .collect();
    let (_, r) = sphere_fit(&dome);
    assert!((r - 0.019).abs() < 1e-6, "dome radius {r}");
    assert_eq!(d.family, Family::SphericalUnicondylar);
}

#[test]
fn tibial_dish_sagittal_radius_fits_back() {
    let d = ProsthesisDesign::multi_radius_primary();
    let g = d.generate(Resolution::Shipped).unwrap();
    let x = d.tibia.condyle_offset; // +x = medial on this right knee; 74 mm / 37 steps puts x = 25 mm on the grid? check below
    let top: Vec<_> = g.tibia[0]
        .vertices
        .iter()
        .copied()
        .filter(|p| p.y > 0.0 - 1e-12 && p.y < 0.0119)
        .collect();
    let nearest = top
        .iter()
        .map(|p| (p.x - x).abs())
        .fold(f64::INFINITY, f64::min);
    let pts: Vec<Vector2<f64>> = top
        .iter()
        .filter(|p| ((p.x - x).abs() - nearest).abs() < 1e-12 && p.x > 0.0)
        .map(|p| Vector2::new(p.y - d.tibia.dish_plus_x.rise(p.x - x, 0.0), p.z))
        .collect();
    assert!(pts.len() > 10, "{}", pts.len());
    let fit = CircleFit::fit(&pts).unwrap();
    assert!(
        (fit.radius - d.tibia.dish_plus_x.sagittal_radius).abs() < 1e-6,
        "{}",
        fit.radius
    );
    assert!((fit.centre.y - d.tibia.dwell_z).abs() < 1e-6);
}

/// The femur of `d` turned by `alpha` (rad of flexion) about its knee centre (the distal arc's
/// centre, a fixed axis: no rollback), in the assembled model frame.
fn flexed(d: &ProsthesisDesign, alpha: f64) -> Isometry3<f64> {
    let knee = Point3::from(d.femur_offset());
    let r = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -alpha);
    Translation3::from(knee.coords) * r * Translation3::from(-knee.coords)
}

fn mesh_distance(
    a: &parry3d_f64::shape::TriMesh,
    pose: &Isometry3<f64>,
    b: &parry3d_f64::shape::TriMesh,
) -> f64 {
    let identity = kneesim_prosthesis::parry_bridge::to_pose(&Isometry3::identity());
    parry3d_f64::query::distance(
        &kneesim_prosthesis::parry_bridge::to_pose(pose),
        a,
        &identity,
        b,
    )
    .unwrap()
    .distance
}

/// The posterior-stabilised stand-in's tall post stands in the open intercondylar box with
/// side clearance to the condyles, no femoral part touches it from extension to 50°, and the
/// cam (turned about the fixed knee axis) first meets the post's posterior face, below its
/// top, between 55° and 80°.
#[test]
fn posterior_stabilised_post_stands_in_the_box_and_the_cam_meets_its_posterior_face() {
    let d = ProsthesisDesign::posterior_stabilised();
    assert_eq!(d.family, Family::PosteriorStabilised);
    let g = d.generate(Resolution::Shipped).unwrap();
    let post_design = d.tibia.post.unwrap();
    let post_mesh = g.tibia.last().unwrap();
    let post_box = post_mesh.aabb().unwrap();
    // Side clearance: the condyle shells' inner walls are at least 2.5 mm from the post's sides.
    for condyle in &g.femur[..2] {
        let b = condyle.aabb().unwrap();
        let gap = if b.min.x > 0.0 {
            b.min.x - post_box.max.x
        } else {
            post_box.min.x - b.max.x
        };
        assert!(
            gap >= 2.5e-3,
            "post {:.1} mm from a condyle wall",
            gap * 1e3
        );
    }
    // A real post: at least 12 mm above the dwell level.
    assert!(
        post_box.max.y >= 12e-3,
        "post top {:.1} mm",
        post_box.max.y * 1e3
    );
    let post = to_parry(post_mesh);
    let femur: Vec<_> = g.femur.iter().map(to_parry).collect();
    for step in 0..=10 {
        let alpha = (5.0 * step as f64).to_radians();
        for (i, shell) in femur.iter().enumerate() {
            let dist = mesh_distance(shell, &flexed(&d, alpha), &post);
            assert!(
                dist > 1e-3,
                "femoral shell {i} {:.2} mm from the post at {:.0}°",
                dist * 1e3,
                alpha.to_degrees()
            );
        }
    }
    let cam = femur.last().unwrap();
    let first = (50..=120)
        .map(|a| a as f64)
        .find(|a| mesh_distance(cam, &flexed(&d, a.to_radians()), &post) < 0.2e-3)
        .expect("the cam never reaches the post");
    println!("the cam meets the post at {first}° about the fixed knee axis");
    assert!(
        (55.0..=80.0).contains(&first),
        "cam meets the post at {first}°"
    );
    // Where: on the posterior face (z = post z_min), below the top.
    let identity = kneesim_prosthesis::parry_bridge::to_pose(&Isometry3::identity());
    let pose = kneesim_prosthesis::parry_bridge::to_pose(&flexed(&d, (first - 1.0).to_radians()));
    let p = match parry3d_f64::query::closest_points(&pose, cam, &identity, &post, 5e-3).unwrap() {
        parry3d_f64::query::ClosestPoints::WithinMargin(_, p) => {
            kneesim_prosthesis::parry_bridge::to_point(p)
        }
        other => panic!("no closest points a degree before contact: {other:?}"),
    };
    assert!(
        (p.z - post_design.z_range[0]).abs() < 0.1e-3,
        "on the post at z {:.2} mm",
        p.z * 1e3
    );
    assert!(
        p.y < post_design.height - 2e-3,
        "{:.1} mm high on a {:.1} mm post",
        p.y * 1e3,
        post_design.height * 1e3
    );
}

fn to_parry(m: &SurfaceMesh) -> parry3d_f64::shape::TriMesh {
    kneesim_prosthesis::parry_bridge::to_trimesh(m).unwrap()
}

#[test]
fn total_inserts_clear_the_femur_away_from_the_condyle_crests() {
    for d in ProsthesisDesign::shipped() {
        let Some(_) = d.tibia.femoral_clearance else {
            continue;
        };
        let p = d.femur.condyles().profile;
        let hw = d.femur.half_width().min(d.tibia.half_width);
        for i in 0..=200 {
            let x = -hw + 2.0 * hw * i as f64 / 200.0;
            let recess = -p.offset(x);
            let rise = d.tibia.top_height(x, d.tibia.dwell_z);
            let dx = (x.abs() - p.condyle_offset).abs() - p.flat_half_width;
            if dx > 1e-3 {
                assert!(
                    recess - rise > 0.0,
                    "{}: femur meets the insert at x = {:.1} mm",
                    d.name,
                    x * 1e3
                );
            }
        }
    }
}
