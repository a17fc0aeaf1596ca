//! Seating the generated stand-ins: both condyles touch without penetration, the patellar
//! tendon has its length, the hip is above the ankle, and `verify` counts 13 DoF.

use kneesim_design::{ProsthesisDesign, Resolution};
use kneesim_prosthesis::{
    ContactSurfaces, CropSettings, ModelCheck, MultibodyLayout, Prosthesis, SeatedPose,
    SeatingSettings,
};

fn load(design: &ProsthesisDesign, resolution: Resolution) -> (Prosthesis, tempfile::TempDir) {
    let g = design.generate(resolution).unwrap();
    let dir = tempfile::tempdir().unwrap();
    g.write(dir.path()).unwrap();
    let p = Prosthesis::load(&dir.path().join(format!("{}.stl", g.name))).unwrap();
    (p, dir)
}

#[test]
fn every_family_seats_at_20_degrees_and_verifies() {
    for design in ProsthesisDesign::shipped() {
        let (p, _dir) = load(&design, Resolution::Shipped);
        let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
        let settings = SeatingSettings::default();
        let t0 = std::time::Instant::now();
        let seated = SeatedPose::seat(&p, &surfaces, &settings)
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
        let secs = t0.elapsed().as_secs_f64();
        let [gm, gl] = seated.compartment_gaps;
        println!(
            "{}: gaps {:.4}/{:.4} mm, patella gap {:.4} mm, tendon {:.2} mm, AP shift {:.2} mm, roll {:.3}°, tilt {:.2}° ({secs:.2} s)",
            p.name,
            gm * 1e3,
            gl * 1e3,
            seated.patella_gap * 1e3,
            seated.tendon_length * 1e3,
            seated.femur_ap_shift * 1e3,
            seated.femur_roll.to_degrees(),
            seated.tibia_tilt.to_degrees()
        );
        // Touching: within 10 µm in both compartments and at the patella.
        assert!(
            gm < 1e-5 && gl < 1e-5,
            "{}: compartment gaps {gm} {gl}",
            p.name
        );
        assert!(
            seated.patella_gap < 1e-5,
            "{}: patella gap {}",
            p.name,
            seated.patella_gap
        );
        assert!((seated.tendon_length - p.anthropometry.patellar_tendon_length).abs() < 1e-6);
        // The patella starts in equilibrium: quadriceps, tendon and contact force lines meet
        // (moment per unit quadriceps force below 1 µm), the tendon pulls, the contact pushes.
        let b = seated.patella_balance;
        assert!(
            b.is_physical() && b.moment_arm.abs() < 1e-6,
            "{}: patella not balanced at tilt {:.2}°: {b:?}",
            p.name,
            seated.patella_tilt.to_degrees()
        );
        // Each compartment touches at the bottom of its dish (within 1 mm of the dwell height and
        // on the condyle's crest band, ≤ 9 mm from the dwell point), not on the eminence or a rim.
        for (c, contact) in seated.compartment_contacts.iter().enumerate() {
            let local = seated.tibia.inverse_transform_point(contact);
            let dwell = if c == 0 {
                p.landmarks.tibia.medial_dwell
            } else {
                p.landmarks.tibia.lateral_dwell
            };
            assert!(
                (local.x - dwell.x).abs() < 9e-3,
                "{}: compartment {c} touches at {local:?}, dwell {dwell:?}",
                p.name
            );
            assert!(
                local.y - dwell.y < 1e-3,
                "{}: compartment {c} touches high at {local:?}",
                p.name
            );
        }
        // Relative flexion of the femur to the tibia is the requested 20°.
        let rel = seated.tibia.inverse() * seated.femur;
        let angle = rel.rotation.scaled_axis();
        assert!(
            (angle.x + 20f64.to_radians()).abs() < 0.5f64.to_radians(),
            "{}: {angle:?}",
            p.name
        );
        // Hip above ankle.
        let hip = seated.femur * p.landmarks.femur.hip;
        let ankle = seated.tibia * p.landmarks.tibia.ankle;
        assert!(
            (hip.x - ankle.x).abs() < 1e-6 && (hip.z - ankle.z).abs() < 1e-9,
            "{}",
            p.name
        );
        assert!(
            (ankle - p.landmarks.tibia.ankle).norm() < 1e-12,
            "the ankle stays put"
        );
        let layout = MultibodyLayout::thesis(&p.anthropometry, false, false);
        let check = ModelCheck::verify(&p, &layout, &surfaces, &seated, 1e-5).unwrap();
        print!("{check}");
        assert_eq!(check.degrees_of_freedom, 13);
        assert!(check.is_ok(), "{}: {check}", p.name);
    }
}

/// Area (m²) of the triangles of `m` whose unit normal satisfies `facing`.
fn area_facing(
    m: &kneesim_mesh::SurfaceMesh,
    facing: impl Fn(nalgebra::Vector3<f64>) -> bool,
) -> f64 {
    (0..m.triangle_count())
        .map(|i| m.triangle_area_normal(i))
        .filter(|an| an.try_normalize(0.0).is_some_and(&facing))
        .map(|an| 0.5 * an.norm())
        .sum()
}

/// The cam's and post's working faces are contact surfaces: the post keeps its posterior face
/// (the crop keeps only upward tibial faces elsewhere) and no downward face; the cam keeps its
/// distal face, which meets the post near 90°. A narrow intercondylar shell in front of the knee
/// centre (the unicondylar pair's trochlea) is cropped as before: no face towards the axis.
#[test]
fn cam_and_post_working_faces_are_contact_surfaces() {
    let ps = ProsthesisDesign::posterior_stabilised();
    let (p, _dir) = load(&ps, Resolution::Coarse);
    let s = ContactSurfaces::new(&p, &CropSettings::default());
    let post = ps.tibia.post.unwrap();
    let wall = area_facing(&s.tibia_intercondylar, |n| n.z < -0.99);
    let width = 2.0 * post.half_width;
    // The whole posterior wall, from the post's base half an insert thickness below the dwell level.
    let expected = width * (post.height + 0.5 * ps.tibia.thickness);
    assert!(
        (wall - expected).abs() < 1e-3 * expected,
        "posterior face {:.1} mm², expected {:.1}",
        wall * 1e6,
        expected * 1e6
    );
    assert_eq!(area_facing(&s.tibia_intercondylar, |n| n.y < -0.5), 0.0);
    let cam = ps.femur.cam.unwrap();
    let distal = area_facing(&s.femur_intercondylar, |n| n.y < -0.9);
    assert!(
        distal > 0.5 * 2.0 * cam.contact_half_length * cam.radius * 0.9,
        "cam's distal face {:.2} mm²",
        distal * 1e6
    );
    let uni = ProsthesisDesign::spherical_unicondylar();
    let (p, _dir) = load(&uni, Resolution::Coarse);
    let s = ContactSurfaces::new(&p, &CropSettings::default());
    assert!(!s.femur_intercondylar.is_empty());
    let centre = p.landmarks.femur.knee_centre();
    let m = &s.femur_intercondylar;
    let inward = (0..m.triangle_count()).any(|i| {
        let mut radial = m.triangle_centroid(i) - centre;
        radial.x = 0.0;
        m.triangle_area_normal(i)
            .normalize()
            .dot(&radial.normalize())
            < 0.0
    });
    assert!(
        !inward,
        "the trochlear shell's bone side is a contact surface"
    );
}
