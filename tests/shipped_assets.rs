//! The committed prostheses in `assets/` are exactly what the generator produces, and they
//! load through the real loader.

use std::path::PathBuf;

use kneesim::design::{ProsthesisDesign, Resolution};
use kneesim::prosthesis::Prosthesis;

fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets")
}

#[test]
fn committed_assets_equal_the_generator_output() {
    let mut total = 0u64;
    for d in ProsthesisDesign::shipped() {
        let g = d.generate(Resolution::Shipped).unwrap();
        let stl = std::fs::read(assets().join(format!("{}.stl", g.name))).unwrap();
        let toml = std::fs::read_to_string(assets().join(format!("{}.toml", g.name))).unwrap();
        assert!(
            stl == g.stl_bytes(),
            "assets/{}.stl differs from the generator: run `cargo run --release --example generate_assets`",
            g.name
        );
        assert_eq!(
            toml,
            g.sidecar_toml(),
            "assets/{}.toml differs from the generator",
            g.name
        );
        total += stl.len() as u64;
    }
    assert!(
        total < 4_000_000,
        "shipped assets are {total} bytes: keep them small"
    );
}

#[test]
fn shipped_assets_load_with_their_sidecars() {
    for d in ProsthesisDesign::shipped() {
        let p = Prosthesis::load(&assets().join(format!("{}.stl", d.name))).unwrap();
        assert_eq!(p.name, d.name);
        assert!(p.description.is_some());
        for (kind, r) in p.repairs() {
            assert_eq!(
                r.degenerate_triangles_removed,
                0,
                "{} {}",
                d.name,
                kind.name()
            );
            assert_eq!(r.open_shells, 0, "{} {}", d.name, kind.name());
        }
    }
    assert!(
        assets()
            .join(format!("{}.stl", ProsthesisDesign::default_name()))
            .is_file()
    );
}

/// The quadriceps wrap cylinder fitted to each stand-in's trochlea carries the detected
/// trochlear groove half a tendon thickness inside its surface (within 3 mm) and lies behind
/// it, near the knee centre.
#[test]
fn the_quadriceps_wraps_over_a_cylinder_fitted_to_the_trochlea() {
    for d in ProsthesisDesign::shipped() {
        let p = Prosthesis::load(&assets().join(format!("{}.stl", d.name))).unwrap();
        let f = &p.landmarks.femur;
        let w = f.quadriceps_wrap;
        assert!(w.is_active(), "{}", d.name);
        let g = f.trochlear_groove;
        let off_axis = ((g.y - w.centre.y).powi(2) + (g.z - w.centre.z).powi(2)).sqrt();
        eprintln!(
            "{}: wrap centre {:?} mm, R {:.1} mm, groove off-axis {:.1} mm, knee {:?}",
            d.name,
            w.centre.coords * 1e3,
            w.radius_m * 1e3,
            off_axis * 1e3,
            f.knee_centre().coords * 1e3
        );
        let tendon = kneesim_prosthesis::QUADRICEPS_TENDON_HALF_THICKNESS;
        assert!((off_axis + tendon - w.radius_m).abs() < 3e-3, "{}", d.name);
        assert!(
            g.z > w.centre.z,
            "{}: the groove is in front of the axis",
            d.name
        );
        assert!((w.centre - f.knee_centre()).norm() < 0.02, "{}", d.name);
    }
}
