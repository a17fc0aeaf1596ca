//! The manifest's `[ligaments]`: units, frames and placements applied like landmarks; slack
//! lengths from a reference strain at the seated pose; bad entries refused by name.

use kneesim_ligament::*;
use nalgebra::{Isometry3, Point3, Vector3};

fn table(text: &str) -> LigamentsTable {
    #[derive(serde::Deserialize)]
    struct M {
        ligaments: LigamentsTable,
    }
    toml::from_str::<M>(text).unwrap().ligaments
}

const PCL: &str = r#"
[[ligaments.bundle]]
name = "PCLpm"
group = "PCL"
points = [ { body = "femur", at = [-8.0, 2.0, -6.0] }, { body = "tibia", at = [-4.0, -30.0, -22.0] } ]
linear_stiffness_n = 4000.0
reference_strain = 0.05
wrap = ["w"]

[[ligaments.wrap]]
name = "w"
body = "tibia"
shape = "cylinder"
radius = 12.0
translation = [0.0, -5.0, -20.0]
xyz_body_rotation = [0.0, 1.5707963267948966, 0.0]
"#;

#[test]
fn millimetres_and_placements_become_metres_in_the_model_frame() {
    // Tibia file coordinates shifted by 10 mm in z (a placement), femur untouched.
    let shift = Isometry3::translation(0.0, 0.0, 0.010);
    let to_model = |b: KneeBody| {
        if b == KneeBody::Tibia {
            shift
        } else {
            Isometry3::identity()
        }
    };
    let model = table(PCL).resolve(to_model, 1e-3).unwrap();
    let b = &model.bundles[0];
    assert_eq!(b.slack, SlackLength::ReferenceStrain(0.05));
    assert!((b.bundle.path[0].location_m - Point3::new(-0.008, 0.002, -0.006)).norm() < 1e-15);
    assert!((b.bundle.path[1].location_m - Point3::new(-0.004, -0.030, -0.012)).norm() < 1e-15);
    let w = &model.wrap_surfaces[0];
    assert_eq!(w.shape, WrapShape::Cylinder { radius_m: 0.012 });
    assert!((w.frame.translation.vector - Vector3::new(0.0, -0.005, -0.010)).norm() < 1e-15);
    // Rotated +90° about y: its z axis lies along the body's x (medio-lateral).
    assert!((w.frame.rotation * Vector3::z() - Vector3::x()).norm() < 1e-12);
    assert_eq!(b.bundle.wraps, vec![0]);
}

#[test]
fn a_reference_strain_sets_the_slack_length_at_the_reference_pose() {
    let mut t = table(PCL);
    t.bundle[0].wrap.clear();
    let model = t.resolve(|_| Isometry3::identity(), 1e-3).unwrap();
    let knee = KneeKinematics::at_rest(
        Isometry3::identity(),
        Isometry3::identity(),
        Isometry3::identity(),
    );
    let set = model.at_reference(&knee);
    let l_ref: f64 =
        (Vector3::new(-0.008, 0.002, -0.006) - Vector3::new(-0.004, -0.030, -0.022)).norm();
    assert!((set.bundles[0].law.slack_length_m - l_ref / 1.05).abs() < 1e-15);
    let state = set.evaluate(&knee);
    assert!((state.bundles[0].tension.strain - 0.05).abs() < 1e-12);
}

#[test]
fn bad_entries_are_refused_with_their_name() {
    let cases: [(String, &str); 6] = [
        (
            PCL.replace(
                "reference_strain = 0.05",
                "reference_strain = 0.05\nslack_length = 30.0",
            ),
            "exactly one of",
        ),
        (PCL.replace("reference_strain = 0.05", ""), "exactly one of"),
        (
            PCL.replace("wrap = [\"w\"]", "wrap = [\"v\"]"),
            "which no [[ligaments.wrap]] defines (defined: w)",
        ),
        (
            PCL.replace("linear_stiffness_n = 4000.0", "linear_stiffness_n = -1.0"),
            "`linear_stiffness_n` = -1",
        ),
        (
            PCL.replace("radius = 12.0", "radius = nan"),
            "`radius` = NaN",
        ),
        (
            PCL.replace(", { body = \"tibia\", at = [-4.0, -30.0, -22.0] }", ""),
            "1 path point(s)",
        ),
    ];
    for (text, expected) in cases {
        let err = table(&text)
            .resolve(|_| Isometry3::identity(), 1e-3)
            .unwrap_err()
            .to_string();
        assert!(err.contains(expected), "{err}");
        assert!(err.contains("`PCLpm`") || err.contains("`w`"), "{err}");
    }
    let twice = format!("{PCL}\n{}", PCL.split("[[ligaments.wrap]]").next().unwrap());
    let err = table(&twice)
        .resolve(|_| Isometry3::identity(), 1e-3)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("two ligament bundles are named `PCLpm`"),
        "{err}"
    );
}
