//! Every way of giving a prosthesis loads, and every bad input gives its own typed error that
//! names the file and the fix.

use std::path::{Path, PathBuf};

use kneesim_design::{GeneratedProsthesis, ProsthesisDesign, Resolution};
use kneesim_mesh::{SurfaceMesh, write_stl_ascii, write_stl_binary};
use kneesim_prosthesis::{Frame, NamedFrame, Prosthesis, ProsthesisError};

fn generated() -> GeneratedProsthesis {
    ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .unwrap()
}

fn merged_mm(meshes: &[SurfaceMesh]) -> SurfaceMesh {
    let mut all = SurfaceMesh::default();
    for m in meshes {
        all.append(m);
    }
    all.scale(1e3);
    all
}

fn write_binary(path: &Path, mesh: &SurfaceMesh) {
    let mut f = std::fs::File::create(path).unwrap();
    write_stl_binary(&mut f, mesh, "test").unwrap();
}

fn load_err(path: &Path) -> ProsthesisError {
    match Prosthesis::load(path) {
        Ok(_) => panic!("{} loaded but should not", path.display()),
        Err(e) => e,
    }
}

#[test]
fn combined_named_and_per_component_inputs_load_alike() {
    let g = generated();
    let dir = tempfile::tempdir().unwrap();
    // Binary, shells classified by position, no sidecar.
    let bin = dir.path().join("bin.stl");
    std::fs::write(&bin, g.stl_bytes()).unwrap();
    let a = Prosthesis::load(&bin).unwrap();
    // ASCII with named solids, in a different order.
    let ascii = dir.path().join("named.stl");
    let (f, t, p) = (
        merged_mm(&g.femur),
        merged_mm(&g.tibia),
        merged_mm(&g.patella),
    );
    let mut w = std::fs::File::create(&ascii).unwrap();
    write_stl_ascii(
        &mut w,
        &[
            ("patella", &p),
            ("femoral component", &f),
            ("tibial insert", &t),
        ],
    )
    .unwrap();
    let b = Prosthesis::load(&ascii).unwrap();
    // One file per component through a manifest.
    for (name, m) in [("f.stl", &f), ("t.stl", &t), ("p.stl", &p)] {
        write_binary(&dir.path().join(name), m);
    }
    let manifest = dir.path().join("knee.toml");
    std::fs::write(&manifest, "name = \"knee\"\n[components]\nfemur = \"f.stl\"\ntibia = \"t.stl\"\npatella = \"p.stl\"\n").unwrap();
    let c = Prosthesis::load(&manifest).unwrap();
    assert_eq!(c.name, "knee");
    for q in [&b, &c] {
        assert_eq!(q.triangle_count(), a.triangle_count());
        assert!((q.landmarks.tibia.medial_dwell - a.landmarks.tibia.medial_dwell).norm() < 1e-6);
        assert!((q.landmarks.femur.knee_centre() - a.landmarks.femur.knee_centre()).norm() < 1e-6);
    }
}

#[test]
fn metres_declared_as_millimetres_name_the_unit() {
    let g = generated();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("metres.stl");
    let mut m = g.combined_mesh_mm();
    m.scale(1e-3);
    write_binary(&path, &m);
    let e = load_err(&path);
    assert!(
        matches!(e, ProsthesisError::Units { suggested: "m", .. }),
        "{e}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("metres.stl") && msg.contains("units = \"m\""),
        "{msg}"
    );
    // Declared correctly, it loads.
    std::fs::write(dir.path().join("metres.toml"), "units = \"m\"\n").unwrap();
    assert!(Prosthesis::load(&path).is_ok());
}

#[test]
fn a_file_in_the_opensim_frame_is_caught_and_loads_when_declared() {
    let g = generated();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("opensim.stl");
    // Project → OpenSim: file = Rᵀ · project, R the opensim frame rotation.
    let r = Frame::Named(NamedFrame::Opensim).rotation().unwrap();
    let mut m = g.combined_mesh_mm();
    m.rotate(&r.inverse());
    write_binary(&path, &m);
    let e = load_err(&path);
    assert!(matches!(e, ProsthesisError::Implausible { .. }), "{e}");
    assert!(e.to_string().contains("frame"), "{e}");
    std::fs::write(dir.path().join("opensim.toml"), "frame = \"opensim\"\n").unwrap();
    let p = Prosthesis::load(&path).unwrap();
    assert!(p.landmarks.tibia.medial_dwell.x > 0.0);
    // An explicit rotation that is a reflection is refused.
    std::fs::write(
        dir.path().join("opensim.toml"),
        "frame = { rotation = [[-1,0,0],[0,1,0],[0,0,1]] }\n",
    )
    .unwrap();
    assert!(matches!(load_err(&path), ProsthesisError::Frame { .. }));
}

#[test]
fn wrong_component_counts_and_bad_manifests_give_their_own_errors() {
    let g = generated();
    let dir = tempfile::tempdir().unwrap();
    let one = dir.path().join("one.stl");
    write_binary(&one, &merged_mm(&g.femur));
    let e = load_err(&one);
    assert!(matches!(e, ProsthesisError::Components { .. }), "{e}");
    assert!(e.to_string().contains("one.stl"));

    let bad = |name: &str, text: &str| -> ProsthesisError {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        load_err(&p)
    };
    assert!(matches!(
        bad("unknown.toml", "stl = \"x.stl\"\nsidez = \"left\"\n"),
        ProsthesisError::Manifest { .. }
    ));
    assert!(matches!(
        bad("type.toml", "stl = 3\n"),
        ProsthesisError::Manifest { .. }
    ));
    assert!(matches!(
        bad("none.toml", "name = \"x\"\n"),
        ProsthesisError::ManifestFiles { .. }
    ));
    let both = bad(
        "both.toml",
        "stl = \"a.stl\"\n[components]\nfemur = \"a\"\ntibia = \"b\"\npatella = \"c\"\n",
    );
    assert!(matches!(both, ProsthesisError::ManifestFiles { .. }));
    let missing = bad("missing.toml", "stl = \"nowhere.stl\"\n");
    assert!(missing.to_string().contains("nowhere.stl"), "{missing}");
    std::fs::write(dir.path().join("full.stl"), g.stl_bytes()).unwrap();
    let weight = bad(
        "weight.toml",
        "stl = \"full.stl\"\n[segments]\nbody_weight_n = -5.0\n",
    );
    assert!(
        matches!(
            weight,
            ProsthesisError::Parameter {
                name: "segments.body_weight_n",
                ..
            }
        ),
        "{weight}"
    );
    assert!(matches!(
        load_err(dir.path()),
        ProsthesisError::IsDirectory { .. }
    ));
    assert!(matches!(
        load_err(&PathBuf::from("/no/such/file.stl")),
        ProsthesisError::Io { .. }
    ));
    assert!(matches!(
        load_err(&dir.path().join("x.obj")),
        ProsthesisError::UnknownInputType { .. }
    ));
}
