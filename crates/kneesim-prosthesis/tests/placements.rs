//! Placements that load but are wrong, or cannot be simulated (issue 25): an insert turned
//! upside down by radians meant as degrees is loaded with a warning naming its placement; a
//! part moved far away is refused naming that part, its placement and the manifest's unit; an
//! assembly far from the origin is refused before anything is seated or simulated.

use std::path::{Path, PathBuf};

use kneesim_prosthesis::{
    ComponentKind, LoadWarning, MAX_ASSEMBLY_DISTANCE_M, Prosthesis, UPSIDE_DOWN_TILT_RAD,
};

/// The shipped default (`assets/multi-radius-primary.{stl,toml}`, mm) copied into `dir` with
/// `tables` inserted before its `[segments]`; returns the manifest's path.
fn default_with(dir: &Path, tables: &str) -> PathBuf {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    std::fs::copy(
        assets.join("multi-radius-primary.stl"),
        dir.join("multi-radius-primary.stl"),
    )
    .unwrap();
    let manifest = std::fs::read_to_string(assets.join("multi-radius-primary.toml")).unwrap();
    assert!(manifest.contains("\n[segments]\n"));
    let manifest = manifest.replacen("\n[segments]\n", &format!("\n{tables}\n[segments]\n"), 1);
    let path = dir.join("placed.toml");
    std::fs::write(&path, manifest).unwrap();
    path
}

#[test]
fn radians_meant_as_degrees_turn_the_insert_upside_down_with_a_warning_naming_the_placement() {
    let dir = tempfile::tempdir().unwrap();
    for (angles, axis) in [("[0, 0, 3]", 2), ("[3, 0, 0]", 0)] {
        let path = default_with(
            dir.path(),
            &format!("[placement.tibia]\nxyz_body_rotation = {angles}\n"),
        );
        let p = Prosthesis::load(&path).unwrap();
        assert_eq!(p.warnings.len(), 1, "{angles}: {:?}", p.warnings);
        let LoadWarning::UpsideDown {
            component,
            tilt_rad,
            xyz_body_rotation,
        } = &p.warnings[0];
        assert_eq!(*component, ComponentKind::Tibia);
        // A 3 rad turn about a horizontal axis tilts the superior axis by exactly 3 rad.
        assert!((tilt_rad - 3.0).abs() < 1e-9 && *tilt_rad > UPSIDE_DOWN_TILT_RAD);
        assert_eq!(xyz_body_rotation.unwrap()[axis], 3.0);
        let text = p.warnings[0].to_string();
        assert!(
            text.contains("[placement.tibia]") && text.contains("0.052360"),
            "{text}"
        );
    }
}

#[test]
fn the_shipped_default_and_a_sloped_insert_load_without_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets");
    let p = Prosthesis::load(&assets.join("multi-radius-primary.stl")).unwrap();
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    // 3° of posterior slope, in radians as meant.
    let path = default_with(
        dir.path(),
        "[placement.tibia]\nxyz_body_rotation = [0.05236, 0, 0]\n",
    );
    assert!(Prosthesis::load(&path).unwrap().warnings.is_empty());
}

#[test]
fn a_part_moved_far_away_is_refused_naming_it_its_placement_and_the_unit() {
    let dir = tempfile::tempdir().unwrap();
    // 20 m meant as 20 mm: the patella, not the femur, is named.
    let path = default_with(
        dir.path(),
        "[placement.patella]\ntranslation = [0, 0, 20000]\n",
    );
    let text = Prosthesis::load(&path).unwrap_err().to_string();
    assert!(
        text.contains("the patella is")
            && text.contains("[placement.patella] translates it by [0, 0, 20000] mm"),
        "{text}"
    );
    assert!(!text.contains("the femur is"), "{text}");
}

#[test]
fn an_assembly_a_million_metres_from_the_origin_is_refused_before_seating() {
    let dir = tempfile::tempdir().unwrap();
    let far = "[1e9, 1e9, 1e9]";
    let path = default_with(
        dir.path(),
        &format!(
            "[placement.femur]\ntranslation = {far}\n[placement.tibia]\ntranslation = {far}\n[placement.patella]\ntranslation = {far}\n"
        ),
    );
    let text = Prosthesis::load(&path).unwrap_err().to_string();
    assert!(
        text.contains("1.7321e6 m from the origin")
            && text.contains(&format!("{MAX_ASSEMBLY_DISTANCE_M} m"))
            && text.contains("translates it by [1000000000, 1000000000, 1000000000] mm")
            && text.contains("`units`"),
        "{text}"
    );
    // 10 m out (within the limit, moved together) still loads.
    let near = "[10000, 0, 0]";
    let path = default_with(
        dir.path(),
        &format!(
            "[placement.femur]\ntranslation = {near}\n[placement.tibia]\ntranslation = {near}\n[placement.patella]\ntranslation = {near}\n"
        ),
    );
    Prosthesis::load(&path).unwrap();
}

/// Each message of an error's chain, outermost first.
fn chain(e: &dyn std::error::Error) -> Vec<String> {
    let mut out = vec![e.to_string()];
    let mut next = e.source();
    while let Some(s) = next {
        out.push(s.to_string());
        next = s.source();
    }
    out
}

#[test]
fn a_refused_placement_or_a_missing_file_is_said_once_in_the_error_chain() {
    // `{:#}` / anyhow's "Caused by" print the chain: a cause the message already quotes
    // appeared twice ("… holds 90 … / 1: `xyz_body_rotation` holds 90 …").
    let dir = tempfile::tempdir().unwrap();
    let path = default_with(
        dir.path(),
        "[placement.tibia]\nxyz_body_rotation = [0, 0, 90]\n",
    );
    let placement = Prosthesis::load(&path).unwrap_err();
    let missing = Prosthesis::load(&dir.path().join("absent.toml")).unwrap_err();
    for e in [placement, missing] {
        let messages = chain(&e);
        assert!(messages[0].contains("90") || messages[0].contains("absent.toml"));
        for (i, later) in messages.iter().enumerate().skip(1) {
            assert!(
                !messages[..i].iter().any(|m| m.contains(later.as_str())),
                "said twice: {messages:?}"
            );
        }
    }
}
