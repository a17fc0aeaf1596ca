//! The ligament import: the CAMS model's six placeholder collaterals against the `.osim`
//! numbers by hand, and the hand-written `tests/assets/ligaments/synthetic_ligaments.osim`
//! (see its SOURCE.md) against OpenSim 4.6's own `getLength` and `Blankevoort1991Ligament`
//! forces, recorded in `tests/fixtures/ligament_fixture.json` by
//! `tests/fixtures/make_ligament_fixture.py`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use kneesim_ligament::{
    Blankevoort1991Ligament, BundleEntry, KneeBody, KneeKinematics, LigamentSet, WrapShapeName,
};
use kneesim_osim::KneeImport;
use kneesim_prosthesis::{Manifest, xyz_body_fixed};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn synthetic() -> PathBuf {
    crate_dir().join("tests/assets/ligaments/synthetic_ligaments.osim")
}

fn bundle<'a>(knee: &'a KneeImport, name: &str) -> &'a BundleEntry {
    knee.ligaments
        .table
        .bundle
        .iter()
        .find(|b| b.name == name)
        .unwrap_or_else(|| panic!("{name} not imported: {:?}", knee.ligaments.skipped))
}

/// Pose from OpenSim's translation and body-fixed XYZ angles.
fn pose(t: [f64; 3], r: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(t)),
        UnitQuaternion::from_rotation_matrix(&xyz_body_fixed(r)),
    )
}

fn near(a: [f64; 3], b: Point3<f64>, tol: f64) -> bool {
    (Point3::from(a) - b).norm() < tol
}

/// The placements the manifest writes, as body (mesh) → ground poses at the default pose.
fn placements(m: &Manifest) -> [Isometry3<f64>; 3] {
    let iso = |p: Option<kneesim_prosthesis::Placement>| {
        p.map_or(Isometry3::identity(), |p| p.isometry().unwrap())
    };
    [
        iso(m.placement.femur),
        iso(m.placement.tibia),
        iso(m.placement.patella),
    ]
}

/// The CAMS model's six collaterals (all straight, femur_distal_r → tibia_proximal_r). By
/// hand from the `.osim`: the femur is ground's child with every coordinate at 0, so at the
/// identity; the tibia is `knee_r`'s child at `knee_ant_r` = 0.008 m along y and `knee_sup_r`
/// = −0.02 m along z, rotations 0; both meshes sit at their bodies' origins, so the mesh
/// coordinates are the body coordinates.
#[test]
fn cams_collaterals_land_at_their_osim_locations() {
    let osim = crate_dir().join("../../tests/assets/cams/cams_Mplus_right_contact.osim");
    let knee = KneeImport::read(&osim).unwrap();
    let bundles = &knee.ligaments.table.bundle;
    assert_eq!(bundles.len(), 6, "{:?}", knee.ligaments.skipped);
    assert!(knee.ligaments.skipped.is_empty());
    let groups: Vec<_> = bundles
        .iter()
        .map(|b| (b.name.as_str(), b.group.as_str()))
        .collect();
    assert_eq!(
        groups,
        [
            ("MCL1", "MCL"),
            ("MCL2", "MCL"),
            ("MCL3", "MCL"),
            ("LCL1", "LCL"),
            ("LCL2", "LCL"),
            ("LCL3", "LCL")
        ]
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cams.toml");
    knee.write_manifest(&path).unwrap();
    let m = Manifest::read(&path).unwrap();
    assert_eq!(m.ligaments, knee.ligaments.table);
    let placed = placements(&m);
    let femur_ground = Isometry3::identity();
    let tibia_ground = pose([0.0, 0.008, -0.02], [0.0; 3]);
    // The .osim's locations, femur then tibia, with MCL on −x and LCL on +x.
    for (b, dy) in bundles.iter().zip([-0.01, 0.0, 0.01, -0.01, 0.0, 0.01]) {
        let x = if b.group == "MCL" { -0.04 } else { 0.04 };
        let femur = Point3::new(x, dy, 0.0);
        let tibia = Point3::new(x, dy - 0.01, -0.01);
        let [f, t] = [b.points[0], b.points[1]];
        assert_eq!((f.body, t.body), (KneeBody::Femur, KneeBody::Tibia));
        // The meshes sit at their bodies' origins: the mesh coordinates are the .osim's.
        assert_eq!((Point3::from(f.at), Point3::from(t.at)), (femur, tibia));
        // Back through the manifest's placement to ground, and into the body frame.
        let f_body = femur_ground.inverse() * (placed[0] * Point3::from(f.at));
        let t_body = tibia_ground.inverse() * (placed[1] * Point3::from(t.at));
        assert!(
            (f_body - femur).norm() < 1e-15,
            "{}: {f_body} vs {femur}",
            b.name
        );
        assert!(
            (t_body - tibia).norm() < 1e-15,
            "{}: {t_body} vs {tibia}",
            b.name
        );
        assert_eq!(b.linear_stiffness_n, 500.0);
        assert_eq!(b.slack_length, Some(0.02));
        assert_eq!(
            (b.transition_strain, b.damping_coefficient_ns),
            (0.06, 0.003)
        );
    }
}

/// Which bundles of the synthetic model are imported and which are listed, with what reason.
#[test]
fn synthetic_bundles_are_imported_or_listed_with_their_reasons() {
    let knee = KneeImport::read(&synthetic()).unwrap();
    let names: Vec<_> = knee
        .ligaments
        .table
        .bundle
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    assert_eq!(names, ["ACLam1", "MCLd1", "PT1", "LCL1"]);
    let groups: Vec<_> = knee
        .ligaments
        .table
        .bundle
        .iter()
        .map(|b| b.group.as_str())
        .collect();
    assert_eq!(groups, ["ACL", "MCL", "PT", "LCL"]);
    let skipped: HashMap<_, _> = knee
        .ligaments
        .skipped
        .iter()
        .map(|s| (s.name.as_str(), s.reason.as_str()))
        .collect();
    assert_eq!(skipped.len(), 5, "{skipped:?}");
    for (name, words) in [
        ("ITB1", ["`pelvis`", "none of the knee's bodies"]),
        ("LCL2", ["ConditionalPathPoint", "LCL2-P2"]),
        ("pCAP1", ["WrapTorus", "capsule_torus"]),
        ("MCLp1", ["range 2 3", "3 points"]),
        ("PFL1", ["appliesForce", "false"]),
    ] {
        let reason = skipped
            .get(name)
            .unwrap_or_else(|| panic!("{name} not listed"));
        assert!(words.iter().all(|w| reason.contains(w)), "{name}: {reason}");
        // Listed in the notes, hence in the manifest's header and the example's output.
        let note = format!("ligament `{name}` not imported: {reason}");
        assert!(knee.notes.contains(&note), "{note} not in {:?}", knee.notes);
    }
    let text = knee.manifest_text(crate_dir());
    assert!(
        text.contains("# ligament `ITB1` not imported: point `ITB1-P1`: it is fixed to `pelvis`")
    );
    assert!(text.contains("# ligaments: 4 of the model's 9 Blankevoort1991Ligament bundles in [ligaments] (ACL 1, MCL 1, PT 1, LCL 1); 5 not imported:"));
    // The TOML reads back to the same table.
    let m = Manifest::from_toml(&text, Path::new("synthetic.toml")).unwrap();
    assert_eq!(m.ligaments, knee.ligaments.table);
    // Only the wrap objects used by imported bundles, once each.
    let wraps: Vec<_> = m
        .ligaments
        .wrap
        .iter()
        .map(|w| (w.name.as_str(), w.shape))
        .collect();
    assert_eq!(
        wraps,
        [
            ("mcl_cylinder", WrapShapeName::Cylinder),
            ("tendon_ellipsoid", WrapShapeName::Ellipsoid)
        ]
    );
}

/// The frames by hand from the `.osim` numbers. Points and wraps are in the mesh
/// coordinates of their body: `p_stl = M⁻¹ · X_B,F · p`, with `M` the mesh's pose in its body.
#[test]
fn synthetic_points_and_wraps_are_in_their_meshes_coordinates() {
    let knee = KneeImport::read(&synthetic()).unwrap();
    // Femur mesh: on `mesh_frame` (0.001 −0.39 0.002; 0.05 −0.03 0.02) at location
    // (0.002 0 −0.001), orientation (0 0.1 0).
    let femur_frame = pose([0.001, -0.39, 0.002], [0.05, -0.03, 0.02]);
    let femur_mesh = femur_frame * pose([0.002, 0.0, -0.001], [0.0, 0.1, 0.0]);
    // ACLam1-P1 on `acl_frame`, itself on `mesh_frame` at (−0.004 0.003 0.006; 0.3 −0.2 0.5).
    let acl = femur_frame * pose([-0.004, 0.003, 0.006], [0.3, -0.2, 0.5]);
    let p = femur_mesh.inverse() * (acl * Point3::new(0.003, -0.002, 0.001));
    let b = bundle(&knee, "ACLam1");
    assert_eq!(b.points[0].body, KneeBody::Femur);
    assert!(
        near(b.points[0].at, p, 1e-15),
        "{:?} vs {p}",
        b.points[0].at
    );
    assert_eq!(
        (
            b.linear_stiffness_n,
            b.slack_length,
            b.transition_strain,
            b.damping_coefficient_ns
        ),
        (820.0, Some(0.03), 0.05, 0.004)
    );
    // Tibia mesh: location (0 −0.005 0.001), orientation (0.05 0.02 −0.1) on the body.
    let tibia_mesh = pose([0.0, -0.005, 0.001], [0.05, 0.02, -0.1]);
    let p = tibia_mesh.inverse() * Point3::new(0.015, -0.004, 0.002);
    assert_eq!(b.points[1].body, KneeBody::Tibia);
    assert!(near(b.points[1].at, p, 1e-15));
    // LCL1-P2 on fibula_r, welded to the tibia at (−0.012 −0.03 0.035; 0 0.1 −0.05).
    let fibula = pose([-0.012, -0.03, 0.035], [0.0, 0.1, -0.05]);
    let p = tibia_mesh.inverse() * (fibula * Point3::new(0.001, -0.012, 0.004));
    let b = bundle(&knee, "LCL1");
    assert_eq!(b.points[1].body, KneeBody::Tibia);
    assert!(near(b.points[1].at, p, 1e-15));
    // The cylinder on the tibia at (0.002 −0.02 −0.037; 0.15 1.45 0.1), radius 0.015.
    let m = knee.manifest(crate_dir());
    let cyl = &m.ligaments.wrap[0];
    let expected = tibia_mesh.inverse() * pose([0.002, -0.02, -0.037], [0.15, 1.45, 0.1]);
    let got = pose(cyl.translation, cyl.xyz_body_rotation);
    assert_eq!((cyl.body, cyl.radius), (KneeBody::Tibia, Some(0.015)));
    assert!((got.translation.vector - expected.translation.vector).norm() < 1e-15);
    assert!(got.rotation.angle_to(&expected.rotation) < 1e-14);
    // The ellipsoid on the patella; the patellar mesh at location (0.005 0 0).
    let ell = &m.ligaments.wrap[1];
    assert_eq!(
        (ell.body, ell.radii),
        (KneeBody::Patella, Some([0.008, 0.012, 0.015]))
    );
    assert!(near(
        ell.translation,
        Point3::new(-0.005, -0.024, 0.001),
        1e-15
    ));
}

fn fixture() -> serde_json::Value {
    let text =
        std::fs::read_to_string(crate_dir().join("tests/fixtures/ligament_fixture.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The imported bundles at the model's default pose (bodies at the placements the manifest
/// writes) against OpenSim 4.6's `getLength`: within 1 µm for straight and cylinder paths
/// (measured: 0.000 and −0.006 µm). Over the ellipsoid both iterate towards the shortest
/// path: kneesim's geodesic (which equals an independent taut-string minimisation within
/// 1.3·10⁻⁷ in kneesim-ligament's tests) is measured +2.1 µm longer than OpenSim's on PT1's
/// 10.5 mm arc (2·10⁻⁴ of the arc; the planar path it replaced was +73.8 µm), bounded at 5 µm.
#[test]
fn default_pose_lengths_equal_opensims() {
    let knee = KneeImport::read(&synthetic()).unwrap();
    let m = knee.manifest(crate_dir());
    let model = m.ligaments.resolve(|_| Isometry3::identity(), 1.0).unwrap();
    let [f, t, p] = placements(&m);
    let at_default = KneeKinematics::at_rest(f, t, p);
    let set: LigamentSet = model.at_reference(&at_default);
    let state = set.evaluate(&at_default);
    let fixture = fixture();
    let opensim = &fixture["lengths"]["synthetic_ligaments.osim"];
    for (b, s) in set.bundles.iter().zip(&state.bundles) {
        let expected = opensim[&b.name].as_f64().unwrap();
        let error_um = (s.length_m - expected) * 1e6;
        println!(
            "{}: kneesim {:.9} m, OpenSim {expected:.9} m, {error_um:+.3} µm (wrapped {:.3} mm)",
            b.name,
            s.length_m,
            s.wrapped_length_m * 1e3
        );
        if b.name == "PT1" {
            assert!(error_um.abs() < 5.0, "{}: {error_um} µm", b.name);
        } else {
            assert!(error_um.abs() < 1.0, "{}: {error_um} µm", b.name);
        }
        // The two wrapping bundles do wrap (OpenSim's path is 1.9 and 2.1 mm longer than
        // the straight line).
        assert_eq!(
            s.wrapped_length_m > 0.0,
            b.name == "MCLd1" || b.name == "PT1"
        );
    }
}

/// kneesim's `Blankevoort1991Ligament` against OpenSim 4.6's at the recorded lengths and
/// lengthening speeds: slack, toe (inside and past the damping's 1 % phase-in), linear,
/// lengthening, still and shortening.
#[test]
fn force_law_equals_opensims() {
    let fixture = fixture();
    let cases = fixture["forces"].as_array().unwrap();
    assert_eq!(cases.len(), 80);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-12);
    let (mut toe, mut linear, mut damped, mut shortening) = (0, 0, 0, 0);
    for c in cases {
        let x = |k: &str| c[k].as_f64().unwrap();
        let law = Blankevoort1991Ligament {
            slack_length_m: x("slack_length_m"),
            linear_stiffness_n: x("linear_stiffness_n"),
            transition_strain: x("transition_strain"),
            damping_coefficient_ns: x("damping_coefficient_ns"),
        };
        let (l, v) = (x("length_m"), x("lengthening_speed_m_s"));
        let got = law.evaluate(l, v);
        assert!(
            close(got.spring_n, x("spring_force_n")),
            "{c}: spring {}",
            got.spring_n
        );
        assert!(
            close(got.damping_n, x("damping_force_n")),
            "{c}: damping {}",
            got.damping_n
        );
        assert!(
            close(got.total_n, x("total_force_n")),
            "{c}: total {}",
            got.total_n
        );
        let strain = got.strain;
        toe += usize::from(strain > 0.0 && strain < law.transition_strain);
        linear += usize::from(strain > law.transition_strain);
        damped += usize::from(x("damping_force_n") > 0.0 && strain < 0.01);
        shortening += usize::from(v < 0.0 && strain > 0.0);
    }
    // The fixture covers each region.
    assert!(toe >= 20 && linear >= 5 && damped >= 4 && shortening >= 10);
}

/// A newline in a model's names (`&#10;`) cannot turn the manifest's header into TOML
/// (issue 25): the skipped bundle's name is escaped in the notes.
#[test]
fn names_cannot_inject_toml_into_the_header() {
    let text = std::fs::read_to_string(synthetic()).unwrap().replace(
        "name=\"ITB1\"",
        "name=\"ITB1&#10;[squat]&#10;body_weight_n = 10000\"",
    );
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("evil.osim");
    std::fs::write(&model, text).unwrap();
    copy_geometry(dir.path(), &["femur", "tibia", "patella"]);
    let knee = KneeImport::read(&model).unwrap();
    let manifest = knee.manifest_text(dir.path());
    assert!(manifest.contains("# ligament `ITB1\\n[squat]\\nbody_weight_n = 10000` not imported"));
    let m = Manifest::from_toml(&manifest, &model).unwrap();
    assert!(m.squat.is_none());
    assert!(knee.notes.iter().all(|n| !n.contains('\n')));
}

fn copy_geometry(dir: &Path, meshes: &[&str]) {
    std::fs::create_dir(dir.join("Geometry")).unwrap();
    for m in meshes {
        let from = crate_dir().join(format!("tests/assets/ligaments/Geometry/{m}.stl"));
        std::fs::copy(from, dir.join(format!("Geometry/{m}.stl"))).unwrap();
    }
}

/// A missing contact mesh (lenhart2015's femoral cartilage is too large for some copies of
/// the model) does not stop the import: the bundles are read and the notes say what is missing.
#[test]
fn bundles_import_when_a_contact_mesh_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("synthetic_ligaments.osim");
    std::fs::copy(synthetic(), &model).unwrap();
    copy_geometry(dir.path(), &["tibia", "patella"]);
    let knee = KneeImport::read(&model).unwrap();
    assert!(!knee.femur.file_found && knee.tibia.file_found);
    assert_eq!(knee.femur.file, dir.path().join("Geometry/femur.stl"));
    assert!(
        knee.notes
            .iter()
            .any(|n| n.contains("mesh `femur_cartilage`") && n.contains("missing")),
        "{:?}",
        knee.notes
    );
    let complete = KneeImport::read(&synthetic()).unwrap();
    assert_eq!(knee.ligaments, complete.ligaments);
}
