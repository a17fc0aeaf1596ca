//! The import on a small hand-written OpenSim 4 model unlike the CAMS one: a left knee in
//! OpenSim's axis convention, bodies reached through `PhysicalOffsetFrame`s (in a joint and
//! relative socket paths), a flexed default pose, a patella, and mesh files in `Geometry/`.
//! The placements must equal the hand composition of the frames.

mod common;

use common::{cube, files_below};
use kneesim_mesh::write_stl_binary;
use kneesim_osim::KneeImport;
use kneesim_prosthesis::{Frame, NamedFrame, PatellaSource, Side, xyz_body_fixed};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

const MODEL: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="synthetic_knee">
    <Ground name="ground"/>
    <BodySet name="bodyset"><objects>
      <Body name="femur_l"><mass>5</mass></Body>
      <Body name="tibia_l"><mass>5</mass></Body>
      <Body name="patella_l"><mass>0.1</mass></Body>
    </objects></BodySet>
    <JointSet name="jointset"><objects>
      <WeldJoint name="hip_l">
        <socket_parent_frame>ground_offset</socket_parent_frame>
        <socket_child_frame>/bodyset/femur_l</socket_child_frame>
        <frames>
          <PhysicalOffsetFrame name="ground_offset">
            <socket_parent>/ground</socket_parent>
            <translation>0 0.5 0</translation>
            <orientation>0 0 0</orientation>
          </PhysicalOffsetFrame>
        </frames>
      </WeldJoint>
      <CustomJoint name="knee_l">
        <socket_parent_frame>femur_offset</socket_parent_frame>
        <socket_child_frame>/bodyset/tibia_l</socket_child_frame>
        <coordinates>
          <Coordinate name="knee_flex_l"><default_value>0.2</default_value></Coordinate>
          <Coordinate name="knee_sup_l"><default_value>-0.01</default_value></Coordinate>
        </coordinates>
        <frames>
          <PhysicalOffsetFrame name="femur_offset">
            <socket_parent>/bodyset/femur_l</socket_parent>
            <translation>0 -0.4 0</translation>
          </PhysicalOffsetFrame>
        </frames>
        <SpatialTransform>
          <TransformAxis name="rotation1">
            <coordinates>knee_flex_l</coordinates><axis>0 0 1</axis>
            <LinearFunction name="function"><coefficients>-1 0</coefficients></LinearFunction>
          </TransformAxis>
          <TransformAxis name="rotation2"><coordinates></coordinates><axis>1 0 0</axis>
            <Constant name="function"><value>0</value></Constant></TransformAxis>
          <TransformAxis name="rotation3"><coordinates></coordinates><axis>0 1 0</axis>
            <Constant name="function"><value>0</value></Constant></TransformAxis>
          <TransformAxis name="translation1"><coordinates></coordinates><axis>1 0 0</axis>
            <Constant name="function"><value>0</value></Constant></TransformAxis>
          <TransformAxis name="translation2">
            <coordinates>knee_sup_l</coordinates><axis>0 1 0</axis>
            <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>
          </TransformAxis>
          <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis>
            <Constant name="function"><value>0</value></Constant></TransformAxis>
        </SpatialTransform>
      </CustomJoint>
      <CustomJoint name="pf_l">
        <socket_parent_frame>/bodyset/femur_l</socket_parent_frame>
        <socket_child_frame>/bodyset/patella_l</socket_child_frame>
        <SpatialTransform>
          <TransformAxis name="translation1"><coordinates></coordinates><axis>1 0 0</axis>
            <Constant name="function"><value>0.03</value></Constant></TransformAxis>
        </SpatialTransform>
      </CustomJoint>
    </objects></JointSet>
    <ContactGeometrySet name="contactgeometryset"><objects>
      <Smith2018ContactMesh name="femur_cart">
        <socket_frame>/bodyset/femur_l</socket_frame>
        <location>0 -0.4 0</location><orientation>0 0 0</orientation>
        <mesh_file>femur.stl</mesh_file>
        <elastic_modulus>1e7</elastic_modulus><poissons_ratio>0.4</poissons_ratio><thickness>0.004</thickness>
      </Smith2018ContactMesh>
      <Smith2018ContactMesh name="tibia_insert">
        <socket_frame>/bodyset/tibia_l</socket_frame>
        <location>0 0 0</location><orientation>0 0.1 0</orientation>
        <mesh_file>tibia.stl</mesh_file>
        <elastic_modulus>5e8</elastic_modulus><poissons_ratio>0.46</poissons_ratio><thickness>0.006</thickness>
      </Smith2018ContactMesh>
      <Smith2018ContactMesh name="patella_button">
        <socket_frame>/bodyset/patella_l</socket_frame>
        <location>0 -0.39 0</location>
        <mesh_file>patella.stl</mesh_file>
      </Smith2018ContactMesh>
    </objects></ContactGeometrySet>
  </Model>
</OpenSimDocument>
"#;

fn close(a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
    (a.translation.vector - b.translation.vector).norm() < 1e-12
        && a.rotation.angle_to(&b.rotation) < 1e-12
}

/// The model and its three meshes in a temporary directory.
fn model_dir(text: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("knee.osim"), text).unwrap();
    std::fs::create_dir(dir.path().join("Geometry")).unwrap();
    for (name, mesh) in [
        ("femur", cube([0.0, 0.0, 0.0], 0.02)),
        ("tibia", cube([0.0, -0.02, 0.0], 0.02)),
        ("patella", cube([0.0, 0.0, 0.0], 0.01)),
    ] {
        let mut f = std::fs::File::create(dir.path().join(format!("Geometry/{name}.stl"))).unwrap();
        write_stl_binary(&mut f, &mesh, name).unwrap();
    }
    dir
}

#[test]
fn a_left_knee_in_opensim_axes_is_placed_by_its_frames() {
    let dir = model_dir(MODEL);
    let knee = KneeImport::read(&dir.path().join("knee.osim")).unwrap();
    assert_eq!(knee.side, Side::Left);
    // Hand composition. Femur: ground offset (0, 0.5, 0), then the mesh location (0, −0.4, 0).
    let t = |x: f64, y: f64, z: f64| {
        Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    };
    assert!(
        close(&knee.femur.placement, &t(0.0, 0.1, 0.0)),
        "{:?}",
        knee.femur.placement
    );
    // Tibia: femur (0, 0.5, 0) · femur_offset (0, −0.4, 0) · [translation (0, −0.01, 0),
    // rotation Rz(−0.2)] · mesh orientation Ry(0.1).
    let rot = |r: [f64; 3]| {
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_rotation_matrix(&xyz_body_fixed(r)),
        )
    };
    let tibia = t(0.0, 0.5, 0.0)
        * t(0.0, -0.4, 0.0)
        * t(0.0, -0.01, 0.0)
        * rot([0.0, 0.0, -0.2])
        * rot([0.0, 0.1, 0.0]);
    assert!(
        close(&knee.tibia.placement, &tibia),
        "{:?} vs {tibia:?}",
        knee.tibia.placement
    );
    // Patella: femur (0, 0.5, 0) · pf translation (0.03, 0, 0) · mesh location (0, −0.39, 0).
    let patella = knee.patella.as_ref().unwrap();
    assert!(
        close(&patella.placement, &t(0.03, 0.11, 0.0)),
        "{:?}",
        patella.placement
    );
    // OpenSim axes: femur above tibia along y, flexion about z, patella in front along x.
    assert_eq!(knee.frame, Frame::Named(NamedFrame::Opensim));
    // The insert's material.
    assert_eq!(
        (
            knee.contact.elastic_modulus_pa,
            knee.contact.poissons_ratio,
            knee.contact.thickness_m
        ),
        (5e8, 0.46, 0.006)
    );
    // The manifest names the three files relative to its directory, and places each.
    let m = knee.manifest(dir.path());
    let c = m.components.unwrap();
    assert_eq!(c.femur, std::path::PathBuf::from("Geometry/femur.stl"));
    assert!(matches!(c.patella, PatellaSource::File(ref p) if p.ends_with("patella.stl")));
    let tp = m.placement.tibia.unwrap();
    let back = tp.isometry().unwrap();
    assert!(close(&back, &tibia), "{back:?}");
}

#[test]
fn a_model_without_a_tibia_mesh_says_what_is_missing() {
    let dir = model_dir(&MODEL.replace(
        "<socket_frame>/bodyset/tibia_l</socket_frame>",
        "<socket_frame>/bodyset/femur_l</socket_frame>",
    ));
    let e = KneeImport::read(&dir.path().join("knee.osim"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("knee.osim") && e.contains("`tibia`") && e.contains("Smith2018ContactMesh"),
        "{e}"
    );
}

fn assert_output_refusal(e: kneesim_osim::OsimError, path: &std::path::Path, says: &str) {
    assert!(matches!(e, kneesim_osim::OsimError::Output { .. }), "{e}");
    let message = e.to_string();
    assert!(
        message.starts_with(&path.display().to_string())
            && message.contains(says)
            && message.contains("--out"),
        "{message}"
    );
}

#[test]
fn import_osim_out_naming_the_model_or_a_mesh_is_refused() {
    let dir = model_dir(MODEL);
    let model = dir.path().join("knee.osim");
    let knee = KneeImport::read(&model).unwrap();
    let before = files_below(dir.path());
    for (out, what) in [
        (model.clone(), "the OpenSim model"),
        (dir.path().join("Geometry/tibia.stl"), "the tibial mesh"),
        (dir.path().join("Geometry/femur.stl"), "the femoral mesh"),
        (dir.path().join("Geometry/patella.stl"), "the patellar mesh"),
        // The same file by another path.
        (
            dir.path().join("Geometry/../knee.osim"),
            "the OpenSim model",
        ),
    ] {
        let e = knee.write_manifest(&out).unwrap_err();
        assert_output_refusal(e, &out, what);
    }
    #[cfg(unix)]
    {
        // A link to the model.
        let link = dir.path().join("link.toml");
        std::os::unix::fs::symlink(&model, &link).unwrap();
        let e = knee.write_manifest(&link).unwrap_err();
        assert_output_refusal(e, &link, "the OpenSim model");
        std::fs::remove_file(&link).unwrap();
    }
    assert_eq!(files_below(dir.path()), before, "an input changed");
}

#[test]
fn import_osim_without_out_does_not_replace_a_hand_written_prosthesis_toml() {
    let dir = model_dir(MODEL);
    let model = dir.path().join("knee.osim");
    let knee = KneeImport::read(&model).unwrap();
    // The example's default: prosthesis.toml beside the model.
    let manifest = dir.path().join("prosthesis.toml");
    let mine = b"# my own settings\nname = \"mine\"\nstl = \"Geometry/tibia.stl\"\n";
    std::fs::write(&manifest, mine).unwrap();
    let e = knee.write_manifest(&manifest).unwrap_err();
    assert_output_refusal(e, &manifest, "not written by import_osim");
    assert_eq!(std::fs::read(&manifest).unwrap(), mine);
    // An earlier import's manifest is replaced.
    let imported = dir.path().join("imported.toml");
    knee.write_manifest(&imported).unwrap();
    let text = std::fs::read_to_string(&imported).unwrap();
    assert!(text.starts_with(kneesim_osim::MANIFEST_HEADER), "{text}");
    std::fs::write(&imported, text.replace("synthetic_knee", "older")).unwrap();
    knee.write_manifest(&imported).unwrap();
    assert_eq!(std::fs::read_to_string(&imported).unwrap(), text);
    // A directory in the way is refused too.
    let sub = dir.path().join("Geometry");
    let e = knee.write_manifest(&sub).unwrap_err();
    assert_output_refusal(e, &sub, "not a regular file");
}
