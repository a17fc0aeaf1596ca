//! [`Provenance`]: what produced a report — tool version, settings and the SHA-256 of every
//! input file — so a result can be traced to, and reproduced from, its inputs.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::ReportError;

/// One input file and the SHA-256 of its bytes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputFile {
    /// The path as given (lossy UTF-8).
    pub path: String,
    /// Length (bytes).
    pub bytes: u64,
    /// SHA-256 of the content, 64 lower-case hex digits.
    pub sha256: String,
}

/// The provenance block of `summary.json`. Holds no wall-clock time or host name: two runs on
/// the same inputs give the same provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// `kneesim` version (the workspace version).
    pub tool_version: String,
    /// The settings the outputs depend on, as the caller serialised them (the squat example:
    /// `{"squat": SquatSettings, "post_processing": slideroll Settings}`).
    pub settings: serde_json::Value,
    /// Every input file, in the caller's order.
    pub inputs: Vec<InputFile>,
}

impl Provenance {
    /// Hashes `inputs` (e.g. `Prosthesis::input_files`) and records them with `settings`.
    ///
    /// # Errors
    /// [`ReportError::Input`] if an input cannot be read.
    pub fn new(settings: serde_json::Value, inputs: &[PathBuf]) -> Result<Self, ReportError> {
        let inputs = inputs
            .iter()
            .map(|p| {
                let (bytes, sha256) = sha256_file(p)?;
                Ok(InputFile {
                    path: p.to_string_lossy().into_owned(),
                    bytes,
                    sha256,
                })
            })
            .collect::<Result<_, ReportError>>()?;
        Ok(Self {
            tool_version: env!("CARGO_PKG_VERSION").to_string(),
            settings,
            inputs,
        })
    }
}

/// Length and SHA-256 (hex) of a file, read in chunks.
///
/// # Errors
/// [`ReportError::Input`] if the file cannot be read.
pub fn sha256_file(path: &Path) -> Result<(u64, String), ReportError> {
    let err = |source| ReportError::Input {
        path: path.to_path_buf(),
        source,
    };
    let mut file = std::fs::File::open(path).map_err(err)?;
    let mut hasher = Sha256::new();
    let bytes = std::io::copy(&mut file, &mut hasher).map_err(err)?;
    let hex = hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    Ok((bytes, hex))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hashes_match_the_fips_180_2_examples() {
        let dir = tempfile::tempdir().unwrap();
        let abc = dir.path().join("abc.txt");
        std::fs::write(&abc, b"abc").unwrap();
        let empty = dir.path().join("empty.stl");
        std::fs::write(&empty, b"").unwrap();
        let p = Provenance::new(serde_json::json!({"dt_s": 2.5e-4}), &[abc, empty]).unwrap();
        assert_eq!(
            p.inputs[0].sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(p.inputs[0].bytes, 3);
        assert_eq!(
            p.inputs[1].sha256,
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        assert!(p.inputs[1].path.ends_with("empty.stl"));
        assert_eq!(p.tool_version, env!("CARGO_PKG_VERSION"));
    }

    #[test]
    fn a_missing_input_is_an_error_naming_it() {
        let e = Provenance::new(
            serde_json::Value::Null,
            &[PathBuf::from("/no/such/knee.stl")],
        )
        .unwrap_err();
        assert!(e.to_string().contains("/no/such/knee.stl"), "{e}");
    }
}
