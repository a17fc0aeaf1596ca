//! A real scanned implant as users have it: the CAMS femoral component and insert of
//! OpenSim-JAM (`tests/assets/cams/`, see its SOURCE.md) — open contact surfaces in metres, each
//! in its implant frame, placed by the `.osim` model, with no patellar button.

use std::path::{Path, PathBuf};

use kneesim::osim::KneeImport;
use kneesim::prosthesis::{
    ContactSurfaces, CropSettings, Frame, GeneratedPatella, Manifest, ModelCheck, MultibodyLayout,
    PatellaSource, Placements, Prosthesis, ProsthesisError, SeatedPose, SeatingSettings, Side,
    Units,
};
use kneesim::squat::{SquatSettings, SquatSimulation};

fn cams() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets/cams/cams_Mplus_right_contact.osim")
}

/// Imports the CAMS model into a manifest in a temporary directory and loads it.
fn load_cams() -> (Prosthesis, tempfile::TempDir) {
    let knee = KneeImport::read(&cams()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let manifest = dir.path().join("cams.toml");
    knee.write_manifest(&manifest).unwrap();
    let p = Prosthesis::load(&manifest).unwrap_or_else(|e| panic!("{e}"));
    (p, dir)
}

#[test]
fn cams_loads_seats_and_verifies_with_a_generated_patella() {
    let (p, _dir) = load_cams();
    println!("{} triangles", p.triangle_count());
    assert!(
        p.patella.generated.is_some(),
        "the CAMS set has no button: it is generated"
    );
    assert!(p.patella.origin().starts_with("generated dome 35 × 9 mm"));
    // Detected on the open surfaces: the dwell points at the bottom of each dish, under the
    // condyles (the insert is symmetric: ±23.8 mm), medial on +x for a right knee.
    let (lm, f) = (&p.landmarks.tibia, &p.landmarks.femur);
    for (dwell, condyle) in [
        (lm.medial_dwell, f.medial_condyle),
        (lm.lateral_dwell, f.lateral_condyle),
    ] {
        assert!(
            (dwell.x - condyle.x).abs() < 2e-3,
            "dwell {dwell:?} vs condyle {condyle:?}"
        );
        assert!(
            (dwell.z - condyle.z).abs() < 2e-3,
            "dwell {dwell:?} vs condyle {condyle:?}"
        );
    }
    assert!(lm.medial_dwell.x > 0.015 && lm.lateral_dwell.x < -0.015);
    let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
    let t0 = std::time::Instant::now();
    let seated = SeatedPose::seat(&p, &surfaces, &SeatingSettings::default())
        .unwrap_or_else(|e| panic!("{e}"));
    println!("seated in {:.2} s: {seated:?}", t0.elapsed().as_secs_f64());
    // Dropped until it touches, leaving the contact gap: no compartment nearer than the gap
    // (by more than rounding) and the nearer one at it — measured, not reported as touching
    // by GJK on nearly parallel triangles (which had both at 0).
    let [gm, gl] = seated.compartment_gaps;
    let gap = SeatingSettings::default().contact_gap;
    assert!(
        gm.min(gl) > 0.99 * gap && gm.min(gl) < 1.01 * gap,
        "gaps {gm} {gl}"
    );
    assert!(gm.max(gl) < 1e-5, "gaps {gm} {gl}");
    let layout = MultibodyLayout::thesis(&p.anthropometry, false, false);
    let check = ModelCheck::verify(&p, &layout, &surfaces, &seated, 1e-5).unwrap();
    print!("{check}");
    assert_eq!(check.degrees_of_freedom, 13);
    assert!(check.is_ok(), "{check}");
}

/// The placement the import writes for the CAMS model, against the hand computation from its
/// `.osim` values: the femur body is ground's child through `gnd_femur` with every coordinate
/// at 0 (no `default_value`), so the femoral mesh stays put; the tibia is the child of
/// `knee_r` at `knee_ant_r` = 0.008 m along the femur's y (`translation2`, axis 0 1 0,
/// LinearFunction 1 0) and `knee_sup_r` = −0.02 m along z (`translation3`), with the three
/// rotations at 0; both contact meshes have `location` and `orientation` 0. The model's ground
/// has x to the right, y anterior, z superior (the knee's flexion axis is x, with coefficient
/// −1, and the tibia lies below the femur along z), so project x = −x, y = z, z = y.
#[test]
fn cams_placement_equals_the_hand_computation() {
    let knee = KneeImport::read(&cams()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cams.toml");
    knee.write_manifest(&path).unwrap();
    let m = Manifest::read(&path).unwrap();
    let femur = m.placement.femur.unwrap();
    let tibia = m.placement.tibia.unwrap();
    assert_eq!(femur.translation, [0.0, 0.0, 0.0]);
    assert_eq!(femur.xyz_body_rotation, Some([0.0, 0.0, 0.0]));
    assert!((tibia.translation[0]).abs() < 1e-15);
    assert!((tibia.translation[1] - 0.008).abs() < 1e-15);
    assert!((tibia.translation[2] + 0.02).abs() < 1e-15);
    assert_eq!(tibia.xyz_body_rotation, Some([0.0, 0.0, 0.0]));
    assert!(m.placement.patella.is_none());
    assert_eq!(
        m.frame,
        Frame::Rotation {
            rotation: [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]
        }
    );
    assert_eq!((m.units, m.side), (Units::M, Side::Right));
    // The insert's material, as the .osim gives it.
    assert_eq!(m.contact.elastic_modulus_pa, 463e6);
    assert_eq!(m.contact.poissons_ratio, 0.45);
    assert_eq!(m.contact.thickness_m, 0.003);
    let c = m.components.unwrap();
    assert!(matches!(c.patella, PatellaSource::Generated(g) if g == GeneratedPatella::default()));
    assert!(dir.path().join(&c.tibia).is_file(), "{:?}", c.tibia);
}

/// Without the placements the same meshes are each in their own implant frame: the loader
/// says they look unassembled and names `placement` (not `frame`) as the fix.
#[test]
fn unplaced_cams_components_are_reported_unassembled() {
    let knee = KneeImport::read(&cams()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut m = knee.manifest(dir.path());
    m.placement = Placements::default();
    let path = dir.path().join("unplaced.toml");
    std::fs::write(&path, m.to_toml()).unwrap();
    let e = Prosthesis::load(&path).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, ProsthesisError::Unassembled { .. }), "{text}");
    assert!(
        text.contains("[placement.femur]") && text.contains("import_osim"),
        "{text}"
    );
}

/// A coarse squat on CAMS with the default contact model: 0.1 s of the load ramp, past
/// t = 0.035 s, where rapier's rigid trimesh contact once blew up on these open surfaces
/// (with hand-assembled meshes and hand-given patellar landmarks); no health check stops it.
#[test]
fn cams_squats_through_the_load_ramp() {
    let (p, _dir) = load_cams();
    let s = SquatSettings {
        max_time_s: 0.1,
        ..SquatSettings::default()
    };
    let run = SquatSimulation::run(&p, &s, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let last = run.trajectory.samples.last().unwrap();
    assert!(last.time_s >= 0.1 - 1e-9, "stopped at {} s", last.time_s);
}
