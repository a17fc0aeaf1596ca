//! What `prosthesis` names: a file (STL, with an optional sidecar manifest, or a TOML
//! manifest) or one of the five shipped designs, generated in memory (the shipped assets are
//! these designs written at [`Resolution::Shipped`]).

use std::path::{Path, PathBuf};

use kneesim::design::{ProsthesisDesign, Resolution};
use kneesim::prosthesis::Prosthesis;
use pyo3::exceptions::{PyFileExistsError, PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;

use crate::error_mapping::{message_chain, prosthesis_error};

/// The names of the shipped designs, the default (`multi-radius-primary`) first.
#[pyfunction]
pub(crate) fn designs() -> Vec<String> {
    let mut names: Vec<String> = ProsthesisDesign::shipped()
        .into_iter()
        .map(|d| d.name)
        .collect();
    let default = ProsthesisDesign::default_name();
    names.sort_by_key(|n| n != default);
    names
}

/// The mesh resolution of a generated design: `"shipped"` (2 mm edges, the assets'),
/// `"coarse"` (4 mm, for quick looks and tests) or `"scan"` (0.5 mm).
pub(crate) fn resolution(name: Option<&str>) -> PyResult<Resolution> {
    match name.unwrap_or("shipped") {
        "shipped" => Ok(Resolution::Shipped),
        "coarse" => Ok(Resolution::Coarse),
        "scan" => Ok(Resolution::Scan),
        other => Err(PyValueError::new_err(format!(
            "resolution {other:?}: give \"shipped\" (2 mm edges, the shipped assets), \"coarse\" (4 mm) or \"scan\" (0.5 mm)"
        ))),
    }
}

/// The shipped design called `name`, if there is one.
pub(crate) fn design(name: &str) -> Option<ProsthesisDesign> {
    ProsthesisDesign::shipped()
        .into_iter()
        .find(|d| d.name == name)
}

/// Whether `prosthesis` names a file rather than a shipped design: an existing regular file,
/// an `.stl`/`.toml` extension, or a path separator. A directory of a design's name (an
/// earlier `write(name)`) does not hide the design.
pub(crate) fn is_file_name(prosthesis: &str) -> bool {
    let path = Path::new(prosthesis);
    let has_extension = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("stl") || e.eq_ignore_ascii_case("toml"));
    path.is_file()
        || has_extension
        || prosthesis.contains(std::path::MAIN_SEPARATOR)
        || (path.exists() && design(prosthesis).is_none())
}

/// A name that is neither a file nor a shipped design (`ValueError`, listing the designs).
pub(crate) fn unknown(prosthesis: &str) -> PyErr {
    PyValueError::new_err(format!(
        "{prosthesis:?} is neither a file nor a shipped design; the shipped designs are {}",
        designs().join(", ")
    ))
}

/// Loads `prosthesis`: a file ([`is_file_name`]), else a shipped design's name, generated at
/// `resolution`.
pub(crate) fn load(prosthesis: &str, resolution_name: Option<&str>) -> PyResult<Prosthesis> {
    if is_file_name(prosthesis) {
        if resolution_name.is_some() {
            return Err(PyValueError::new_err(format!(
                "{prosthesis}: `resolution` is for a shipped design's name, not for a file"
            )));
        }
        if !Path::new(prosthesis).exists() {
            return Err(PyFileNotFoundError::new_err(format!(
                "{prosthesis}: no such file; give the path of an STL or TOML manifest, or one of the shipped designs: {}",
                designs().join(", ")
            )));
        }
        return Prosthesis::load(Path::new(prosthesis)).map_err(|e| prosthesis_error(&e));
    }
    let Some(d) = design(prosthesis) else {
        return Err(unknown(prosthesis));
    };
    let generated = d
        .generate(resolution(resolution_name)?)
        .map_err(|e| PyValueError::new_err(message_chain(&e)))?;
    generated.prosthesis().map_err(|e| prosthesis_error(&e))
}

/// Writes the shipped design `name` as `<directory>/<name>.stl` and `.toml` (the files
/// `assets/` holds, at `resolution`); returns the STL's path. Files already there are
/// replaced only if they are exactly what would be written (so nothing edited is lost).
#[pyfunction]
#[pyo3(signature = (name, directory, resolution=None))]
pub(crate) fn write_design(
    name: &str,
    directory: PathBuf,
    resolution: Option<&str>,
) -> PyResult<PathBuf> {
    let Some(d) = design(name) else {
        return Err(PyValueError::new_err(format!(
            "{name:?} is not a shipped design; the shipped designs are {}",
            designs().join(", ")
        )));
    };
    let generated = d
        .generate(self::resolution(resolution)?)
        .map_err(|e| PyValueError::new_err(message_chain(&e)))?;
    let (stl, toml) = (
        directory.join(format!("{name}.stl")),
        directory.join(format!("{name}.toml")),
    );
    for (path, bytes) in [
        (&stl, generated.stl_bytes()),
        (&toml, generated.sidecar_toml().into_bytes()),
    ] {
        if path.exists() && std::fs::read(path).ok().as_deref() != Some(bytes.as_slice()) {
            return Err(PyFileExistsError::new_err(format!(
                "{}: exists and is not this design as write_design writes it (edited, or another resolution): nothing written; remove it or choose another directory",
                path.display()
            )));
        }
    }
    std::fs::create_dir_all(&directory).map_err(|e| {
        pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", directory.display()))
    })?;
    generated
        .write(&directory)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(message_chain(&e)))?;
    Ok(stl)
}
