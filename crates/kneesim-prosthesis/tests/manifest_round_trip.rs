//! The property the `manifest` fuzz target checks, on every manifest in the repository (the
//! shipped sidecars and the bad-input corpus): a manifest that parses serialises and parses
//! back to the same manifest and the same text, and one that does not parse gives a
//! `Manifest` error whose kind names the problem — never a panic.

use std::path::{Path, PathBuf};

use kneesim_prosthesis::{Manifest, ManifestProblem, ProsthesisError};

fn manifests() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut out = Vec::new();
    for dir in [root.join("assets"), root.join("tests/corpus")] {
        for e in std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()) {
            if e.path().extension().is_some_and(|x| x == "toml") {
                out.push(e.path());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_repository_manifest_round_trips_or_names_its_problem() {
    let all = manifests();
    assert!(all.len() >= 25, "{} manifests", all.len());
    let (mut parsed, mut refused) = (0, 0);
    for path in &all {
        match Manifest::read(path) {
            Ok(m) => {
                parsed += 1;
                let once = toml::to_string_pretty(&m).unwrap();
                let back = Manifest::from_toml(&once, path).unwrap();
                assert_eq!(back, m, "{}", path.display());
                assert_eq!(toml::to_string_pretty(&back).unwrap(), once);
            }
            Err(ProsthesisError::Manifest {
                path: p,
                problem,
                message,
            }) => {
                refused += 1;
                assert_eq!(&p, path);
                assert!(!message.is_empty());
                let expected = match path.file_name().unwrap().to_str().unwrap() {
                    "unknown-key.toml" => ManifestProblem::UnknownKey,
                    "wrong-type.toml" | "unknown-unit.toml" | "landmark-four-coordinates.toml" => {
                        ManifestProblem::WrongType
                    }
                    "syntax-error.toml" => ManifestProblem::Syntax,
                    "not-utf8.toml" => ManifestProblem::NotUtf8,
                    "missing-component-key.toml" => ManifestProblem::MissingKey,
                    other => panic!("{other}: unexpected refusal ({problem}): {message}"),
                };
                assert_eq!(problem, expected, "{}", path.display());
            }
            Err(ProsthesisError::NonFiniteValue { key, .. }) => {
                refused += 1;
                assert_eq!(key, "landmarks.tibia.tuberosity");
            }
            Err(e) => panic!("{}: {e}", path.display()),
        }
    }
    assert!(
        parsed >= 5 && refused == 8,
        "{parsed} parsed, {refused} refused"
    );
}
