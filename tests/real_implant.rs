//! A real scanned implant as users have it: the CAMS femoral component and insert of
//! OpenSim-JAM (`tests/assets/cams/`, see its SOURCE.md) — open contact surfaces in metres, each
//! in its implant frame, placed by the `.osim` model, with no patellar button.

use std::path::{Path, PathBuf};

use kneesim::osim::KneeImport;
use kneesim::prosthesis::{
    ContactSurfaces, CropSettings, ModelCheck, MultibodyLayout, Prosthesis, SeatedPose,
    SeatingSettings,
};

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
    println!(
        "{} triangles; landmarks {:?}",
        p.triangle_count(),
        p.landmarks
    );
    let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
    println!(
        "surfaces: femur {} {} {} tibia {} {} {} patella {}",
        surfaces.femur_medial.triangle_count(),
        surfaces.femur_lateral.triangle_count(),
        surfaces.femur_intercondylar.triangle_count(),
        surfaces.tibia_medial.triangle_count(),
        surfaces.tibia_lateral.triangle_count(),
        surfaces.tibia_intercondylar.triangle_count(),
        surfaces.patella.triangle_count()
    );
    let t0 = std::time::Instant::now();
    let seated = SeatedPose::seat(&p, &surfaces, &SeatingSettings::default())
        .unwrap_or_else(|e| panic!("{e}"));
    println!("seated in {:.2} s: {seated:#?}", t0.elapsed().as_secs_f64());
    let layout = MultibodyLayout::thesis(&p.anthropometry, false, false);
    let check = ModelCheck::verify(&p, &layout, &surfaces, &seated, 1e-5).unwrap();
    print!("{check}");
    assert_eq!(check.degrees_of_freedom, 13);
    assert!(check.is_ok(), "{check}");
}
