//! Bad input never panics and never produces output: every case of `tests/corpus/` gives its
//! own typed error from the library, with a message that names the file and the fix, and the
//! `squat` CLI exits non-zero on it without a panic, naming the file, leaving its `--out`
//! directory empty. Cases too big to commit (a million triangles) or that a repository cannot
//! hold (a non-UTF-8 file name) are made at test time; repairable inputs (inside-out winding,
//! non-UTF-8 solid names) are checked to load correctly. What each case is: SOURCE.md there.
//!
//! The CLI checks run the `squat` example from `target/<profile>/examples/` (built by `cargo
//! test`; see `tests/analytic_cli.rs`); if it has not been built they are skipped with a note.

mod common;
mod example_binaries;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::corpus;
use kneesim::design::{ProsthesisDesign, Resolution};
use kneesim::mesh::{MeshError, SurfaceMesh, write_stl_ascii, write_stl_binary};
use kneesim::prosthesis::{ManifestProblem, Prosthesis, ProsthesisError};
use kneesim::squat::{SquatError, SquatSettings};

/// What a case must give.
enum Expect {
    /// `Prosthesis::load` fails with this error.
    Load(fn(&ProsthesisError) -> bool),
    /// The prosthesis loads; its `[squat]` settings are refused with this error.
    Settings(fn(&SquatError) -> bool),
}

/// One corpus case: the file given to the loader and CLI, the error, and a piece of the fix
/// that the message must contain (besides the file's name).
struct Case {
    file: &'static str,
    expect: Expect,
    fix: &'static str,
}

macro_rules! load {
    ($p:pat) => {
        Expect::Load(|e| matches!(e, $p))
    };
}
macro_rules! settings {
    ($p:pat) => {
        Expect::Settings(|e| matches!(e, $p))
    };
}

use ProsthesisError as P;

fn cases() -> Vec<Case> {
    let c = |file, expect, fix| Case { file, expect, fix };
    vec![
        c(
            "empty.stl",
            load!(P::Mesh(MeshError::EmptyFile { .. })),
            "re-export",
        ),
        c(
            "whitespace-only.stl",
            load!(P::Mesh(MeshError::EmptyFile { .. })),
            "re-export",
        ),
        c(
            "truncated-header.stl",
            load!(P::Mesh(MeshError::TooShort {
                actual_bytes: 60,
                ..
            })),
            "truncated",
        ),
        c(
            "truncated-records.stl",
            load!(P::Mesh(MeshError::BinaryTruncated {
                declared_triangles: 36,
                complete_triangles: 29,
                ..
            })),
            "re-copy or re-export",
        ),
        c(
            "count-larger-than-file.stl",
            load!(P::Mesh(MeshError::BinaryCountTooLarge {
                declared_triangles: 1_000_000,
                complete_triangles: 36,
                ..
            })),
            "header count is corrupt",
        ),
        c(
            "zero-triangles.stl",
            load!(P::Mesh(MeshError::NoTriangles {
                format: "binary",
                ..
            })),
            "re-export",
        ),
        c(
            "nan-coordinate.stl",
            load!(P::Mesh(MeshError::NonFiniteCoordinate {
                triangle: 7,
                line: None,
                ..
            })),
            "re-export",
        ),
        c(
            "infinite-coordinate-ascii.stl",
            load!(P::Mesh(MeshError::NonFiniteCoordinate {
                triangle: 0,
                line: Some(_),
                ..
            })),
            "re-export",
        ),
        c(
            "all-zero-triangles.stl",
            load!(P::DegenerateMesh { triangles: 36, .. }),
            "re-export",
        ),
        c(
            "ascii-garbage-lines.stl",
            load!(P::Mesh(MeshError::AsciiSyntax { .. })),
            "delete that line",
        ),
        c(
            "ascii-truncated.stl",
            load!(P::Mesh(MeshError::AsciiUnexpectedEnd { .. })),
            "truncated",
        ),
        c(
            "ascii-no-facets.stl",
            load!(P::Mesh(MeshError::NoTriangles {
                format: "ASCII",
                ..
            })),
            "re-export",
        ),
        c(
            "boxes-not-a-knee.stl",
            load!(P::Landmark {
                component: "femur",
                landmark: "medial_condyle_centre",
                ..
            }),
            "[landmarks.femur]",
        ),
        c("one-shell.stl", load!(P::Components { .. }), "[components]"),
        c(
            "four-shells.stl",
            load!(P::StrayShell {
                shell: 3,
                shells: 4,
                ..
            }),
            "delete it",
        ),
        c(
            "metres-declared-as-mm.stl",
            load!(P::Units {
                declared: "mm",
                suggested: "m",
                ..
            }),
            "units = \"m\"",
        ),
        c(
            "not-a-prosthesis.obj",
            load!(P::UnknownInputType { .. }),
            ".toml manifest",
        ),
        c(
            "mm-declared-as-metres.toml",
            load!(P::Units {
                declared: "m",
                suggested: "mm",
                ..
            }),
            "units = \"mm\"",
        ),
        c(
            "wrong-frame.toml",
            load!(P::Implausible { .. }),
            "set `frame`",
        ),
        c("mirror-frame.toml", load!(P::Frame { .. }), "rotation"),
        c(
            "components-swapped.toml",
            load!(P::ComponentsSwapped {
                first: "femur",
                second: "tibia",
                ..
            }),
            "swap the `femur` and `tibia`",
        ),
        c(
            "unknown-key.toml",
            load!(P::Manifest {
                problem: ManifestProblem::UnknownKey,
                ..
            }),
            "sides",
        ),
        c(
            "wrong-type.toml",
            load!(P::Manifest {
                problem: ManifestProblem::WrongType,
                ..
            }),
            "quoted",
        ),
        c(
            "unknown-unit.toml",
            load!(P::Manifest {
                problem: ManifestProblem::WrongType,
                ..
            }),
            "\"mm\" or \"m\"",
        ),
        c(
            "syntax-error.toml",
            load!(P::Manifest {
                problem: ManifestProblem::Syntax,
                ..
            }),
            "syntax",
        ),
        c(
            "not-utf8.toml",
            load!(P::Manifest {
                problem: ManifestProblem::NotUtf8,
                ..
            }),
            "save the manifest as UTF-8",
        ),
        c(
            "missing-file.toml",
            load!(P::MissingFile { key: "stl", .. }),
            "no-such-file.stl",
        ),
        c(
            "directory-path.toml",
            load!(P::ManifestPathIsDirectory { key: "stl", .. }),
            "directory",
        ),
        c(
            "missing-component-key.toml",
            load!(P::Manifest {
                problem: ManifestProblem::MissingKey,
                ..
            }),
            "patella",
        ),
        c(
            "both-mesh-forms.toml",
            load!(P::ManifestFiles { .. }),
            "keep one",
        ),
        c(
            "no-mesh.toml",
            load!(P::ManifestFiles { .. }),
            "[components]",
        ),
        c(
            "nan-landmark.toml",
            load!(P::NonFiniteValue { .. }),
            "landmarks.tibia.tuberosity",
        ),
        c(
            "zero-body-weight.toml",
            load!(P::Parameter {
                name: "segments.body_weight_n",
                ..
            }),
            "segments.body_weight_n",
        ),
        c(
            "negative-stiffness.toml",
            settings!(SquatError::SettingOutOfRange {
                name: "quadriceps_stiffness_n_per_mm",
                ..
            }),
            "quadriceps_stiffness_n_per_mm",
        ),
        c(
            "zero-squat-body-weight.toml",
            settings!(SquatError::SettingOutOfRange {
                name: "body_weight_n",
                ..
            }),
            "body_weight_n",
        ),
        c(
            "flexion-below-0.toml",
            settings!(SquatError::SettingOutOfRange {
                name: "initial_flexion_deg",
                min: 0.0,
                max: 160.0,
                ..
            }),
            "initial_flexion_deg",
        ),
        c(
            "flexion-above-160.toml",
            settings!(SquatError::SettingOutOfRange {
                name: "drive.final_flexion_deg",
                max: 160.0,
                ..
            }),
            "drive.final_flexion_deg",
        ),
        c(
            "infinite-duration.toml",
            settings!(SquatError::SettingOutOfRange {
                name: "max_time_s",
                ..
            }),
            "not a finite number",
        ),
        c(
            "zero-record-interval.toml",
            settings!(SquatError::SettingZero {
                name: "record_every"
            }),
            "at least 1",
        ),
        c(
            "zero-solver-sweeps.toml",
            settings!(SquatError::SettingZero {
                name: "solver.pgs_iterations"
            }),
            "at least 1",
        ),
        c(
            "unknown-squat-key.toml",
            settings!(SquatError::Settings(_)),
            "quad_stiffness",
        ),
        // Round two (issue 16).
        c(
            "squat-solver-dt.toml",
            settings!(SquatError::Settings(_)),
            "did you mean `dt_s`?",
        ),
        c(
            "squat-health-typo.toml",
            settings!(SquatError::Settings(_)),
            "did you mean `max_penetration_m`?",
        ),
        c(
            "squat-drive-typo.toml",
            settings!(SquatError::Settings(_)),
            "did you mean `final_flexion_deg`?",
        ),
        c(
            "squat-drive-mode-typo.toml",
            settings!(SquatError::Settings(_)),
            "did you mean `controlled`?",
        ),
        c(
            "landmark-four-coordinates.toml",
            load!(P::Manifest {
                problem: ManifestProblem::WrongType,
                ..
            }),
            "invalid length 4",
        ),
        c(
            "manifest-as-stl.stl",
            load!(P::Mesh(MeshError::NotAnStl {
                kind: "a TOML file",
                ..
            })),
            "give it as the prosthesis",
        ),
        c(
            "text-file.stl",
            load!(P::Mesh(MeshError::NotAnStl {
                kind: "a text file",
                ..
            })),
            "not an STL file",
        ),
        c(
            "utf16.stl",
            load!(P::Mesh(MeshError::NotAnStl {
                kind: "UTF-16 text",
                ..
            })),
            "re-save it as ASCII/UTF-8",
        ),
        c(
            "stray-vertex.stl",
            load!(P::DegenerateMesh {
                stray_vertex: Some(_),
                ..
            }),
            "a stray vertex at (1.000e20, 5.000, -25.000)",
        ),
        c(
            "names-itself.toml",
            load!(P::Mesh(MeshError::NotAnStl {
                kind: "a TOML file",
                ..
            })),
            "not an STL file",
        ),
    ]
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("corpus")
}

/// The library's verdict on a case: `Ok(message)` if it failed as expected.
fn library_error(path: &Path, expect: &Expect) -> Result<String, String> {
    let loaded = Prosthesis::load(path);
    match (expect, loaded) {
        (Expect::Load(ok), Err(e)) if ok(&e) => Ok(e.to_string()),
        (Expect::Load(_), Err(e)) => Err(format!("wrong error: {e:?}")),
        (Expect::Load(_), Ok(_)) => Err("loaded".into()),
        (Expect::Settings(_), Err(e)) => Err(format!("did not load: {e}")),
        (Expect::Settings(ok), Ok(p)) => {
            let table = p.squat_settings.clone().unwrap_or_default().into_table();
            match SquatSettings::from_toml_table(&table).and_then(|s| s.validate()) {
                Err(e) if ok(&e) => Ok(e.to_string()),
                Err(e) => Err(format!("wrong error: {e:?}")),
                Ok(()) => Err("settings accepted".into()),
            }
        }
    }
}

#[test]
fn corpus_files_are_made_by_the_generator() {
    let dir = corpus_dir();
    let write = std::env::var_os("KNEESIM_WRITE_CORPUS").is_some();
    for (name, bytes) in corpus::files() {
        let path = dir.join(&name);
        if write {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &bytes).unwrap();
        }
        let committed = std::fs::read(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (regenerate: KNEESIM_WRITE_CORPUS=1)",
                path.display()
            )
        });
        assert!(
            committed == bytes,
            "{name} differs from its generator (regenerate: KNEESIM_WRITE_CORPUS=1)"
        );
    }
}

#[test]
fn every_corpus_case_gives_its_typed_error_naming_file_and_fix() {
    let cases = cases();
    assert!(cases.len() >= 25, "{} cases", cases.len());
    // The walk: every top-level file has a case and every case a file.
    let mut on_disk: Vec<String> = std::fs::read_dir(corpus_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "SOURCE.md")
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = cases.iter().map(|c| c.file.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "corpus files and cases differ");
    let mut failures = Vec::new();
    for c in &cases {
        let path = corpus_dir().join(c.file);
        match library_error(&path, &c.expect) {
            Ok(msg) => {
                // Settings errors are about a value, not a file: the CLI adds the file.
                let names_file = matches!(c.expect, Expect::Settings(_)) || msg.contains(c.file);
                if !names_file || !msg.contains(c.fix) {
                    failures.push(format!(
                        "{}: message lacks the file or `{}`: {msg}",
                        c.file, c.fix
                    ));
                }
            }
            Err(why) => failures.push(format!("{}: {why}", c.file)),
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The `squat` example beside this test binary, if `cargo test` built it.
fn squat_binary() -> Option<PathBuf> {
    example_binaries::example_binary("squat")
}

/// Runs the CLI on `input` with a fresh `--out`; errors describe what it did wrong.
fn cli_refuses(bin: &Path, input: &Path, name_in_message: &str) -> Result<(), String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let out = tmp.path().join("out");
    let o = Command::new(bin)
        .arg(input)
        .arg("--out")
        .arg(&out)
        .output()
        .map_err(|e| e.to_string())?;
    let stderr = String::from_utf8_lossy(&o.stderr);
    if o.status.success() {
        return Err("exited 0".into());
    }
    if stderr.contains("panicked") {
        return Err(format!("panicked: {stderr}"));
    }
    if !stderr.contains(name_in_message) {
        return Err(format!("stderr does not name {name_in_message}: {stderr}"));
    }
    let left: Vec<_> = std::fs::read_dir(&out)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    if !left.is_empty() {
        return Err(format!("left output files {left:?}"));
    }
    Ok(())
}

#[test]
fn the_cli_refuses_every_corpus_case_without_panic_or_output() {
    let Some(bin) = squat_binary() else {
        eprintln!(
            "squat example not built (run `cargo test` for the workspace): CLI checks skipped"
        );
        return;
    };
    let failures: Vec<String> = cases()
        .iter()
        .filter_map(|c| {
            cli_refuses(&bin, &corpus_dir().join(c.file), c.file)
                .err()
                .map(|e| format!("{}: {e}", c.file))
        })
        .collect();
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn a_million_triangles_in_one_shell_is_refused() {
    // A finely tessellated torus: one closed shell of exactly 1 000 000 triangles (50 MB),
    // made here rather than committed.
    let (nu, nv) = (1000usize, 500usize);
    let (r_major, r_minor) = (40.0, 12.0);
    let mut vertices = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = std::f64::consts::TAU * j as f64 / nv as f64;
            let r = r_major + r_minor * v.cos();
            vertices.push(nalgebra::Point3::new(
                r * u.cos(),
                r_minor * v.sin(),
                r * u.sin(),
            ));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
    let mut triangles = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let mesh = SurfaceMesh::new(vertices, triangles);
    assert_eq!(mesh.triangle_count(), 1_000_000);
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("million-triangles.stl");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    write_stl_binary(&mut f, &mesh, "one million triangles").unwrap();
    drop(f);
    let e = Prosthesis::load(&path).unwrap_err();
    assert!(matches!(e, P::Components { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("million-triangles.stl") && msg.contains("1 connected shell"),
        "{msg}"
    );
    if let Some(bin) = squat_binary() {
        cli_refuses(&bin, &path, "million-triangles.stl").unwrap();
    }
}

#[cfg(unix)]
#[test]
fn non_utf8_file_names_and_bad_paths_are_named_in_errors() {
    use std::os::unix::ffi::OsStrExt;
    let tmp = tempfile::tempdir().unwrap();
    let name = std::ffi::OsStr::from_bytes(b"kn\xe9e-empty.stl");
    let path = tmp.path().join(name);
    std::fs::write(&path, b"").unwrap();
    let e = Prosthesis::load(&path).unwrap_err();
    assert!(matches!(e, P::Mesh(MeshError::EmptyFile { .. })), "{e}");
    // The name is shown lossily (invalid bytes as U+FFFD).
    let shown = "kn\u{fffd}e-empty.stl";
    assert!(e.to_string().contains(shown), "{e}");
    let missing = tmp.path().join("no-such-knee.stl");
    assert!(matches!(Prosthesis::load(&missing), Err(P::Io { .. })));
    assert!(matches!(
        Prosthesis::load(tmp.path()),
        Err(P::IsDirectory { .. })
    ));
    if let Some(bin) = squat_binary() {
        cli_refuses(&bin, &path, shown).unwrap();
        cli_refuses(&bin, &missing, "no-such-knee.stl").unwrap();
        cli_refuses(&bin, tmp.path(), "is a directory").unwrap();
    }
}

fn coarse_default_mm() -> [SurfaceMesh; 3] {
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .unwrap();
    let merged = |ms: &[SurfaceMesh]| {
        let mut all = SurfaceMesh::default();
        for m in ms {
            all.append(m);
        }
        all.scale(1e3);
        all
    };
    [merged(&g.femur), merged(&g.tibia), merged(&g.patella)]
}

#[test]
fn inside_out_winding_is_repaired_not_refused() {
    // Repairable, so a warning in the repair report, not an error: every triangle of every
    // component reversed (normals pointing in, negative volume) loads like the original.
    let [f, t, p] = coarse_default_mm();
    let tmp = tempfile::tempdir().unwrap();
    let write = |name: &str, meshes: &[&SurfaceMesh]| {
        let mut all = SurfaceMesh::default();
        for m in meshes {
            all.append(m);
        }
        let path = tmp.path().join(name);
        let mut file = std::fs::File::create(&path).unwrap();
        write_stl_binary(&mut file, &all, "knee").unwrap();
        path
    };
    let good = Prosthesis::load(&write("good.stl", &[&f, &t, &p])).unwrap();
    let (mut fi, mut ti, mut pi) = (f.clone(), t.clone(), p.clone());
    for m in [&mut fi, &mut ti, &mut pi] {
        m.flip();
        assert!(m.signed_volume() < 0.0);
    }
    let inv = Prosthesis::load(&write("inside-out.stl", &[&fi, &ti, &pi])).unwrap();
    for (_, r) in inv.repairs() {
        assert!(r.inverted_shells_flipped >= 1, "{r}");
    }
    for c in [&inv.femur, &inv.tibia, &inv.patella] {
        assert!(
            c.mesh.signed_volume() > 0.0,
            "{:?} still inside out",
            c.kind
        );
    }
    assert_eq!(inv.triangle_count(), good.triangle_count());
    assert!((inv.landmarks.femur.knee_centre() - good.landmarks.femur.knee_centre()).norm() < 1e-9);
    assert!((inv.landmarks.tibia.medial_dwell - good.landmarks.tibia.medial_dwell).norm() < 1e-9);
    assert!((inv.landmarks.patella.dome_apex - good.landmarks.patella.dome_apex).norm() < 1e-9);
}

#[test]
fn non_utf8_solid_names_are_read_lossily() {
    // Solid names in Latin-1 (`fémur`, `tibia·`) are not UTF-8; they are read with U+FFFD and
    // still classify the solids by their names: a warning-free repair, not an error.
    let [f, t, p] = coarse_default_mm();
    let mut bytes = Vec::new();
    write_stl_ascii(
        &mut bytes,
        &[("femur@", &f), ("tibia@", &t), ("patella@", &p)],
    )
    .unwrap();
    for b in bytes.iter_mut() {
        if *b == b'@' {
            *b = 0xe9;
        }
    }
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("latin1-names.stl");
    std::fs::write(&path, &bytes).unwrap();
    let doc = kneesim::mesh::read_stl_file(&path).unwrap();
    let names: Vec<_> = doc.solids.iter().map(|s| s.name.clone().unwrap()).collect();
    assert_eq!(names, ["femur\u{fffd}", "tibia\u{fffd}", "patella\u{fffd}"]);
    let loaded = Prosthesis::load(&path).unwrap();
    assert_eq!(loaded.femur.mesh.triangle_count(), f.triangle_count());
    assert_eq!(loaded.tibia.mesh.triangle_count(), t.triangle_count());
    assert_eq!(loaded.patella.mesh.triangle_count(), p.triangle_count());
}
