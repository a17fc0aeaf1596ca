//! Hostile and careless OpenSim models (issue 25): each is refused with a typed error that
//! names the file, the element and the fix — never a panic, a hang or memory exhausted — in
//! well under a second, and no manifest is written. Every input is generated here from one
//! small right knee ([`BASE`]) that imports cleanly.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

mod common;

use common::cube;
use kneesim_mesh::write_stl_binary;
use kneesim_osim::{KneeImport, MAX_OFFSET_CHAIN, MAX_OSIM_BYTES, MAX_XML_DEPTH, OsimError};
use kneesim_prosthesis::Manifest;

/// A right knee: the femur welded to ground, the tibia 4 cm below it on a `CustomJoint`
/// flexing about z, a contact mesh on each (no patella: a dome is generated).
const BASE: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="knee_r">
    <Ground name="ground"/>
    <BodySet name="bodyset"><objects>
      <Body name="femur_r"><mass>5</mass></Body>
      <Body name="tibia_r"><mass>5</mass></Body>
    </objects></BodySet>
    <JointSet name="jointset"><objects>
      <WeldJoint name="hip_r">
        <socket_parent_frame>/ground</socket_parent_frame>
        <socket_child_frame>/bodyset/femur_r</socket_child_frame>
      </WeldJoint>
      <CustomJoint name="knee_r">
        <socket_parent_frame>/bodyset/femur_r</socket_parent_frame>
        <socket_child_frame>/bodyset/tibia_r</socket_child_frame>
        <coordinates>
          <Coordinate name="knee_flex_r"><default_value>0.1</default_value></Coordinate>
          <Coordinate name="knee_sup_r"><default_value>0</default_value></Coordinate>
        </coordinates>
        <SpatialTransform>
          <TransformAxis name="rotation1">
            <coordinates>knee_flex_r</coordinates><axis>0 0 1</axis>
            <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>
          </TransformAxis>
          <TransformAxis name="translation2">
            <coordinates>knee_sup_r</coordinates><axis>0 1 0</axis>
            <LinearFunction name="function"><coefficients>1 -0.04</coefficients></LinearFunction>
          </TransformAxis>
        </SpatialTransform>
      </CustomJoint>
    </objects></JointSet>
    <ContactGeometrySet name="contactgeometryset"><objects>
      <Smith2018ContactMesh name="femur_cart">
        <socket_frame>/bodyset/femur_r</socket_frame>
        <mesh_file>femur.stl</mesh_file>
      </Smith2018ContactMesh>
      <Smith2018ContactMesh name="tibia_insert">
        <socket_frame>/bodyset/tibia_r</socket_frame>
        <mesh_file>tibia.stl</mesh_file>
        <elastic_modulus>5e8</elastic_modulus><poissons_ratio>0.46</poissons_ratio><thickness>0.006</thickness>
      </Smith2018ContactMesh>
    </objects></ContactGeometrySet>
  </Model>
</OpenSimDocument>
"#;

/// A directory holding `knee.osim` (the text given) and `Geometry/{femur,tibia}.stl`.
fn model_dir(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("knee.osim");
    std::fs::write(&model, text).unwrap();
    std::fs::create_dir(dir.path().join("Geometry")).unwrap();
    for (name, h) in [("femur", 0.02), ("tibia", 0.015)] {
        let path = dir.path().join(format!("Geometry/{name}.stl"));
        let mut f = std::fs::File::create(path).unwrap();
        write_stl_binary(&mut f, &cube([0.0; 3], h), name).unwrap();
    }
    (dir, model)
}

/// What `import_osim` does (read, then write `prosthesis.toml` beside the model), on a
/// thread that must answer within two seconds (a hang fails the test instead of blocking it).
fn import(model: &Path) -> Result<KneeImport, OsimError> {
    let path = model.to_path_buf();
    let (tx, rx) = std::sync::mpsc::channel();
    let start = Instant::now();
    std::thread::spawn(move || {
        let out = path
            .parent()
            .unwrap_or(Path::new("."))
            .join("prosthesis.toml");
        let result = KneeImport::read(&path).and_then(|k| k.write_manifest(&out).map(|()| k));
        let _ = tx.send(result);
    });
    let result = rx
        .recv_timeout(Duration::from_secs(2))
        .expect("the import blocked or took more than 2 s");
    assert!(start.elapsed() < Duration::from_secs(2));
    result
}

/// The import of `model` refused: its error, after checking that no manifest was written
/// and that the message names the model file.
fn refused(model: &Path) -> OsimError {
    let e = match import(model) {
        Ok(_) => panic!("{} was imported", model.display()),
        Err(e) => e,
    };
    let dir = model.parent().unwrap();
    assert!(
        !dir.join("prosthesis.toml").exists(),
        "a manifest was written"
    );
    let message = e.to_string();
    assert!(message.contains(&model.display().to_string()), "{message}");
    e
}

/// The line (1-based) of the first `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    1 + text[..text.find(needle).unwrap()].matches('\n').count()
}

fn mkfifo(path: &Path) -> bool {
    std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success())
}

/// [`BASE`] with `bodies` added to its body set and `joints` to its joint set (XML).
fn with_bodies_and_joints(bodies: &str, joints: &str) -> String {
    BASE.replace(
        "<BodySet name=\"bodyset\"><objects>",
        &format!("<BodySet name=\"bodyset\"><objects>{bodies}"),
    )
    .replace(
        "<JointSet name=\"jointset\"><objects>",
        &format!("<JointSet name=\"jointset\"><objects>{joints}"),
    )
}

#[test]
fn the_base_model_imports_and_its_manifest_loads() {
    let (dir, model) = model_dir(BASE);
    let knee = import(&model).unwrap();
    assert_eq!(knee.contact.poissons_ratio, 0.46);
    let text = std::fs::read_to_string(dir.path().join("prosthesis.toml")).unwrap();
    Manifest::from_toml(&text, &model).unwrap();
}

#[test]
fn piecewise_linear_or_spline_x_and_y_of_different_lengths_are_refused_naming_the_element() {
    for tag in [
        "PiecewiseLinearFunction",
        "SimmSpline",
        "NaturalCubicSpline",
    ] {
        let (_dir, model) = model_dir(&BASE.replace(
            r#"<LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>"#,
            &format!(r#"<{tag} name="function"><x>0 1 2</x><y>0 1</y></{tag}>"#),
        ));
        let e = refused(&model);
        let OsimError::PointCountMismatch { element, x, y, .. } = &e else {
            panic!("{e}");
        };
        assert_eq!((*x, *y), (3, 2));
        assert!(
            element.contains("/jointset/knee_r TransformAxis rotation1")
                && element.contains(tag)
                && element.contains(&format!("line {}", line_of(BASE, "<LinearFunction"))),
            "{element}"
        );
        assert!(e.to_string().contains("give one y for each x"), "{e}");
    }
}

#[test]
fn spline_abscissae_that_do_not_increase_are_refused_naming_the_element() {
    let (_dir, model) = model_dir(&BASE.replace(
        r#"<LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>"#,
        r#"<SimmSpline name="function"><x>0 1 1 2</x><y>0 1 2 3</y></SimmSpline>"#,
    ));
    let e = refused(&model);
    assert!(
        matches!(e, OsimError::AbscissaeNotIncreasing { index: 2, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("SimmSpline"), "{e}");
}

/// `depth` `MultiplierFunction`s around the knee's flexion function.
fn nested_multipliers(depth: usize) -> String {
    let open = r#"<MultiplierFunction name="function"><scale>1</scale><function>"#.repeat(depth);
    let close = "</function></MultiplierFunction>".repeat(depth);
    BASE.replace(
        r#"<LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>"#,
        &format!(
            r#"{open}<LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>{close}"#
        ),
    )
}

#[test]
fn twenty_thousand_nested_multiplier_functions_are_refused_not_a_stack_overflow() {
    let (_dir, model) = model_dir(&nested_multipliers(20_000));
    let e = refused(&model);
    let OsimError::TooDeep {
        element,
        depth,
        limit,
        ..
    } = &e
    else {
        panic!("{e}");
    };
    assert_eq!((*depth, *limit), (MAX_XML_DEPTH + 1, MAX_XML_DEPTH));
    assert!(
        ["MultiplierFunction", "function", "scale"].contains(&element.as_str()),
        "{e}"
    );
    // A few nested multipliers are a model: they import (scale 2 each: flexion 0.1 · 2⁵).
    let few = nested_multipliers(5).replace("<scale>1</scale>", "<scale>2</scale>");
    let (_dir, model) = model_dir(&few);
    let knee = import(&model).unwrap();
    let angle = knee.tibia.placement.rotation.angle();
    assert!(
        (angle - (std::f64::consts::TAU - 3.2)).abs() < 1e-9,
        "{angle}"
    );
}

#[test]
fn a_hundred_thousand_nested_elements_are_refused_in_linear_time() {
    let depth = 100_000;
    let text = BASE.replace(
        "<Ground name=\"ground\"/>",
        &format!(
            "<Ground name=\"ground\"/>{}{}",
            "<a name=\"x\">".repeat(depth),
            "</a>".repeat(depth)
        ),
    );
    let (_dir, model) = model_dir(&text);
    let start = Instant::now();
    let e = refused(&model);
    assert!(matches!(e, OsimError::TooDeep { .. }), "{e}");
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
    );
    // The message says where and what the limit is.
    assert!(
        e.to_string().contains("line 4") && e.to_string().contains("<a>"),
        "{e}"
    );
}

#[test]
fn a_model_above_the_size_limit_is_refused_before_it_is_read() {
    let (_dir, model) = model_dir(BASE);
    // A sparse file one byte over the limit: refused from its size, nothing allocated.
    std::fs::OpenOptions::new()
        .write(true)
        .open(&model)
        .unwrap()
        .set_len(MAX_OSIM_BYTES + 1)
        .unwrap();
    let e = refused(&model);
    assert!(
        matches!(e, OsimError::TooLarge { bytes, limit, .. } if bytes == MAX_OSIM_BYTES + 1 && limit == MAX_OSIM_BYTES),
        "{e}"
    );
    // With a lower limit, the base model itself.
    let (_dir, small) = model_dir(BASE);
    let e = kneesim_osim::OsimModel::read_with_limit(&small, 100).unwrap_err();
    assert!(matches!(e, OsimError::TooLarge { limit: 100, .. }), "{e}");
}

#[cfg(unix)]
#[test]
fn a_model_that_is_a_link_to_dev_zero_is_refused_as_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("knee.osim");
    std::os::unix::fs::symlink("/dev/zero", &model).unwrap();
    let e = refused(&model);
    assert!(
        matches!(
            e,
            OsimError::NotARegularFile {
                kind: "character device",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_fifo_as_the_model_is_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("knee.osim");
    if !mkfifo(&model) {
        eprintln!("mkfifo unavailable: FIFO case skipped");
        return;
    }
    let e = refused(&model);
    assert!(
        matches!(e, OsimError::NotARegularFile { kind, .. } if kind.contains("FIFO")),
        "{e}"
    );
}

#[test]
fn a_fifo_device_or_directory_as_a_mesh_is_named_for_what_it_is_not_missing() {
    type Make = fn(&Path) -> bool;
    let cases: [(&str, Make); 3] = [
        ("FIFO", mkfifo),
        ("character device", |p| {
            std::os::unix::fs::symlink("/dev/zero", p).is_ok()
        }),
        ("directory", |p| std::fs::create_dir(p).is_ok()),
    ];
    for (kind, make) in cases {
        let (dir, model) = model_dir(BASE);
        let tibia = dir.path().join("Geometry/tibia.stl");
        std::fs::remove_file(&tibia).unwrap();
        if !make(&tibia) {
            eprintln!("cannot make a {kind}: case skipped");
            continue;
        }
        let e = refused(&model);
        let message = e.to_string();
        assert!(
            matches!(e, OsimError::Mesh { ref mesh, .. } if mesh == "/contactgeometryset/tibia_insert"),
            "{message}"
        );
        assert!(
            message.contains(kind) && message.contains("tibia.stl") && !message.contains("missing"),
            "{message}"
        );
    }
}

#[test]
fn nan_inf_or_huge_numbers_in_a_transform_are_refused_naming_element_and_value() {
    for value in ["NaN", "inf", "-inf", "1e308", "1e400"] {
        let (_dir, model) = model_dir(&BASE.replace(
            "<coefficients>1 0</coefficients>",
            &format!("<coefficients>{value} 0</coefficients>"),
        ));
        let e = refused(&model);
        let message = e.to_string();
        let OsimError::InvalidNumber {
            element, value: v, ..
        } = &e
        else {
            panic!("{message}");
        };
        assert_eq!(v, value);
        assert!(
            element.contains("/jointset/knee_r TransformAxis rotation1")
                && element.contains("<coefficients>"),
            "{message}"
        );
        assert!(!message.contains("superior"), "{message}");
    }
}

#[test]
fn a_huge_coordinate_default_is_refused_not_written() {
    // 1e308 as written; 1e11 (a valid number) drives the tibia 1e11 m away.
    for (default, named) in [("1e308", "<default_value>"), ("1e11", "tibia_insert")] {
        let (_dir, model) = model_dir(&BASE.replace(
            "<Coordinate name=\"knee_sup_r\"><default_value>0</default_value>",
            &format!("<Coordinate name=\"knee_sup_r\"><default_value>{default}</default_value>"),
        ));
        let e = refused(&model);
        assert!(matches!(e, OsimError::InvalidNumber { .. }), "{e}");
        assert!(e.to_string().contains(named), "{e}");
    }
}

#[test]
fn an_invalid_insert_material_is_refused_not_written() {
    for (from, to) in [
        ("<poissons_ratio>0.46", "<poissons_ratio>0.7"),
        ("<elastic_modulus>5e8", "<elastic_modulus>-5e8"),
        ("<thickness>0.006", "<thickness>0"),
    ] {
        let (_dir, model) = model_dir(&BASE.replace(from, to));
        let e = refused(&model);
        let message = e.to_string();
        assert!(
            matches!(e, OsimError::InvalidMaterial { ref mesh, .. } if mesh.ends_with("tibia_insert")),
            "{message}"
        );
        assert!(message.contains("[contact]"), "{message}");
    }
}

#[test]
fn the_femurs_stl_given_as_the_tibia_is_refused() {
    let (_dir, model) = model_dir(&BASE.replace(
        "<mesh_file>tibia.stl</mesh_file>",
        "<mesh_file>femur.stl</mesh_file>",
    ));
    let e = refused(&model);
    assert!(matches!(e, OsimError::SameMeshFile { .. }), "{e}");
    assert!(
        e.to_string().contains("femur_cart") && e.to_string().contains("tibia_insert"),
        "{e}"
    );
    // A link to the femur's file is the same file.
    #[cfg(unix)]
    {
        let (dir, model) = model_dir(BASE);
        let tibia = dir.path().join("Geometry/tibia.stl");
        std::fs::remove_file(&tibia).unwrap();
        std::os::unix::fs::symlink(dir.path().join("Geometry/femur.stl"), &tibia).unwrap();
        assert!(matches!(refused(&model), OsimError::SameMeshFile { .. }));
    }
}

#[test]
fn duplicate_body_names_are_refused() {
    let (_dir, model) = model_dir(&BASE.replace(
        "<Body name=\"tibia_r\"><mass>5</mass></Body>",
        "<Body name=\"tibia_r\"><mass>5</mass></Body>\n      <Body name=\"tibia_r\"><mass>1</mass></Body>",
    ));
    let e = refused(&model);
    assert!(
        matches!(e, OsimError::DuplicateComponent { ref component, line: 8, .. } if component == "/bodyset/tibia_r"),
        "{e}"
    );
}

/// The femur's mesh on the last of `n` offset frames chained to the femur body; the first's
/// parent is `first_parent`.
fn offset_chain(n: usize, first_parent: &str) -> String {
    let mut frames = String::new();
    for i in 1..=n {
        let parent = if i == 1 {
            first_parent.to_string()
        } else {
            format!("f{}", i - 1)
        };
        frames += &format!(
            "<PhysicalOffsetFrame name=\"f{i}\"><socket_parent>/bodyset/femur_r/{parent}</socket_parent></PhysicalOffsetFrame>"
        );
    }
    BASE.replace(
        "<Body name=\"femur_r\"><mass>5</mass></Body>",
        &format!("<Body name=\"femur_r\"><mass>5</mass>{frames}</Body>"),
    )
    .replace(
        "<socket_frame>/bodyset/femur_r</socket_frame>",
        &format!("<socket_frame>/bodyset/femur_r/f{n}</socket_frame>"),
    )
}

#[test]
fn a_seventy_frame_offset_chain_is_not_called_a_cycle() {
    // 70 offset frames in a row: too deep, not a cycle.
    let (_dir, model) = model_dir(&offset_chain(70, ""));
    let e = refused(&model);
    assert!(
        matches!(e, OsimError::FrameChainTooDeep { depth: 70, limit, .. } if limit == MAX_OFFSET_CHAIN),
        "{e}"
    );
    assert!(!e.to_string().contains("cycle"), "{e}");
    // A chain within the limit imports.
    let (_dir, model) = model_dir(&offset_chain(3, ""));
    import(&model).unwrap();
    // A real cycle (f1's parent is f3, the last of the chain) is called one, with its frames.
    let (_dir, model) = model_dir(&offset_chain(3, "f3"));
    let e = refused(&model);
    let OsimError::FrameCycle { frames, .. } = &e else {
        panic!("{e}");
    };
    assert_eq!(frames.len(), 4, "{e}");
    assert!(e.to_string().contains("/bodyset/femur_r/f3 → "), "{e}");
}

#[test]
fn a_non_utf8_model_gives_the_position_once() {
    let mut bytes = BASE.as_bytes().to_vec();
    // Latin-1 é in the model's name (line 3).
    let at = BASE.find("knee_r\">").unwrap() + 2;
    let column = at - BASE[..at].rfind('\n').unwrap();
    bytes.insert(at, 0xE9);
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("knee.osim");
    std::fs::write(&model, bytes).unwrap();
    let e = refused(&model);
    assert!(
        matches!(e, OsimError::NotUtf8 { line: 3, column: c, byte, .. } if c == column && byte == at),
        "{e:?}"
    );
    let message = e.to_string();
    assert_eq!(
        message.matches("is not valid UTF-8").count(),
        1,
        "{message}"
    );
    assert_eq!(message.matches("line 3").count(), 1, "{message}");
    // No source: a chain printer (`anyhow`'s `{:#}`) adds nothing, so nothing is said twice.
    assert!(std::error::Error::source(&e).is_none());
}

#[test]
fn strings_from_the_model_are_escaped_in_the_manifest() {
    let evil = "x&#10;[squat]&#10;body_weight_n = 10000&#10;# &quot; \\ &#13;&#9;&#127;";
    let (dir, model) = model_dir(
        &BASE
            .replace(
                "<Model name=\"knee_r\">",
                &format!("<Model name=\"knee_r{evil}\">"),
            )
            .replace(
                "name=\"tibia_insert\"",
                &format!("name=\"tibia_insert{evil}\""),
            )
            .replace(
                "<mesh_file>femur.stl</mesh_file>",
                &format!("<mesh_file>femur.stl{evil}</mesh_file>"),
            ),
    );
    let knee = import(&model).unwrap();
    let text = std::fs::read_to_string(dir.path().join("prosthesis.toml")).unwrap();
    let m = Manifest::from_toml(&text, &model).unwrap();
    // Nothing injected: no [squat] table, no segments; the strings come back whole.
    assert!(
        m.squat.is_none() && m.segments.body_weight_n.is_none(),
        "{text}"
    );
    assert_eq!(m.name.as_deref(), Some(knee.model.as_str()));
    assert!(knee.model.contains("\n[squat]\n"));
    let femur = m.components.unwrap().femur;
    assert!(
        femur
            .to_string_lossy()
            .ends_with("femur.stlx\n[squat]\nbody_weight_n = 10000\n# \" \\ \r\t\u{7f}"),
        "{femur:?}"
    );
    // Comments carry no raw control character; every string is a one-line basic string.
    for line in text.lines() {
        assert!(
            !line.chars().any(|c| c.is_control() && c != '\t'),
            "{line:?}"
        );
        assert!(
            !line.starts_with("[squat") && !line.starts_with("body_weight_n"),
            "{text}"
        );
        assert!(!line.contains("'''") && !line.contains("\"\"\""), "{text}");
    }
}

#[test]
fn two_thousand_weld_joints_in_reverse_order_import_in_linear_time() {
    // A chain of bodies welded to the femur, written child-first: the walk that finds the
    // bodies fixed to the femur was cubic in this order (1 000 took 4.6 s).
    let n = 2_000;
    let bodies: String = (0..n).map(|i| format!("<Body name=\"b{i}\"/>")).collect();
    let welds: String = (0..n)
        .rev()
        .map(|i| {
            let parent = if i == 0 {
                "femur_r".to_string()
            } else {
                format!("b{}", i - 1)
            };
            format!(
                "<WeldJoint name=\"w{i}\"><socket_parent_frame>/bodyset/{parent}</socket_parent_frame><socket_child_frame>/bodyset/b{i}</socket_child_frame></WeldJoint>"
            )
        })
        .collect();
    let text = with_bodies_and_joints(&bodies, &welds);
    let (_dir, model) = model_dir(&text);
    let start = Instant::now();
    import(&model).unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn five_thousand_welded_bodies_with_a_ligament_each_import_in_linear_time() {
    // Each body welded to the femur carries one ligament's origin: every point is posed up
    // the joint tree, which scanned every joint at each step (quadratic in the joints).
    let n = 5_000;
    let bodies: String = (0..n).map(|i| format!("<Body name=\"b{i}\"/>")).collect();
    let welds: String = (0..n)
        .map(|i| {
            format!(
                "<WeldJoint name=\"w{i}\"><socket_parent_frame>/bodyset/femur_r</socket_parent_frame><socket_child_frame>/bodyset/b{i}</socket_child_frame></WeldJoint>"
            )
        })
        .collect();
    let ligaments: String = (0..n)
        .map(|i| {
            format!(
                "<Blankevoort1991Ligament name=\"L{i}\"><GeometryPath><PathPointSet><objects>\
                 <PathPoint name=\"p1\"><socket_parent_frame>/bodyset/b{i}</socket_parent_frame><location>0 0.01 0</location></PathPoint>\
                 <PathPoint name=\"p2\"><socket_parent_frame>/bodyset/tibia_r</socket_parent_frame><location>0 -0.01 0</location></PathPoint>\
                 </objects></PathPointSet></GeometryPath><linear_stiffness>800</linear_stiffness><slack_length>0.03</slack_length></Blankevoort1991Ligament>"
            )
        })
        .collect();
    let text = with_bodies_and_joints(&bodies, &welds).replace(
            "</ContactGeometrySet>",
            &format!("</ContactGeometrySet><ForceSet name=\"forceset\"><objects>{ligaments}</objects></ForceSet>"),
        );
    let (_dir, model) = model_dir(&text);
    let start = Instant::now();
    let knee = import(&model).unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
    );
    assert_eq!(
        knee.ligaments.table.bundle.len(),
        n,
        "{:?}",
        knee.ligaments.skipped.first()
    );
}
