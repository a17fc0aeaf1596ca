//! The generated stand-ins load through the real loader, and landmark detection on the bare
//! STL (no sidecar) finds the design's landmarks.

use kneesim_design::{ProsthesisDesign, Resolution};
use kneesim_prosthesis::{Compartment, Prosthesis};
use nalgebra::Point3;

fn mm(p: Option<[f64; 3]>) -> Point3<f64> {
    let p = p.expect("design gives the landmark");
    Point3::new(p[0], p[1], p[2]) * 1e-3
}

#[test]
fn every_family_loads_and_detected_landmarks_match_the_design() {
    for design in ProsthesisDesign::shipped() {
        let g = design.generate(Resolution::Shipped).unwrap();
        let with_sidecar = tempfile::tempdir().unwrap();
        g.write(with_sidecar.path()).unwrap();
        let stl = with_sidecar.path().join(format!("{}.stl", g.name));
        let p = Prosthesis::load(&stl).unwrap_or_else(|e| panic!("{}: {e}", g.name));
        assert_eq!(p.name, g.name);
        assert_eq!(
            p.femur.shells.len(),
            g.femur.len(),
            "{}: femur shells",
            g.name
        );
        assert_eq!(
            p.tibia.shells.len(),
            g.tibia.len(),
            "{}: tibia shells",
            g.name
        );
        assert_eq!(p.patella.shells.len(), 1);
        let lm = &g.manifest.landmarks;
        // With the sidecar the landmarks are the design's, to the rounding of the file (1 nm).
        assert!((p.landmarks.tibia.medial_dwell - mm(lm.tibia.medial_dwell)).norm() < 1e-8);

        // Bare STL: everything detected.
        let bare = tempfile::tempdir().unwrap();
        let bare_stl = bare.path().join("bare.stl");
        std::fs::copy(&stl, &bare_stl).unwrap();
        let d = Prosthesis::load(&bare_stl).unwrap_or_else(|e| panic!("{} bare: {e}", g.name));
        let close = |what: &str, got: Point3<f64>, want: Point3<f64>, tol: f64| {
            let err = (got - want).norm();
            assert!(
                err < tol,
                "{}: {what} detected {got:?}, design {want:?}, error {:.2} mm",
                g.name,
                err * 1e3
            );
        };
        close(
            "medial dwell",
            d.landmarks.tibia.medial_dwell,
            mm(lm.tibia.medial_dwell),
            1e-3,
        );
        close(
            "lateral dwell",
            d.landmarks.tibia.lateral_dwell,
            mm(lm.tibia.lateral_dwell),
            1e-3,
        );
        close(
            "medial condyle",
            d.landmarks.femur.medial_condyle,
            mm(lm.femur.medial_condyle),
            1e-3,
        );
        close(
            "lateral condyle",
            d.landmarks.femur.lateral_condyle,
            mm(lm.femur.lateral_condyle),
            1e-3,
        );
        close(
            "medial condyle centre",
            d.landmarks.femur.medial_condyle_centre,
            mm(lm.femur.medial_condyle_centre),
            1.5e-3,
        );
        close(
            "trochlear groove",
            d.landmarks.femur.trochlear_groove,
            mm(lm.femur.trochlear_groove),
            3e-3,
        );
        close(
            "dome apex",
            d.landmarks.patella.dome_apex,
            mm(lm.patella.dome_apex),
            0.5e-3,
        );
        close(
            "inferior pole",
            d.landmarks.patella.inferior_pole,
            mm(lm.patella.inferior_pole),
            1e-3,
        );
        close(
            "tuberosity",
            d.landmarks.tibia.tuberosity,
            mm(lm.tibia.tuberosity),
            1e-3,
        );
        // Medial is +x on a right knee.
        assert!(d.landmarks.tibia.medial_dwell.x > 0.0);
        assert_eq!(Compartment::Medial.x_sign(d.side), 1.0);
    }
}
