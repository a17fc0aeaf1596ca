//! `kneesim._kneesim.import_osim`: an OpenSim(-JAM) knee model to a kneesim manifest, as the
//! `import_osim` example does.

use std::path::PathBuf;

use kneesim::osim::KneeImport;
use pyo3::prelude::*;

use crate::error_mapping::osim_error;

/// Reads the model at `path` and writes its manifest to `out` (default:
/// `prosthesis.toml` beside the model; never over the model, its meshes or a hand-written
/// manifest). Returns the manifest's path, the model's name, the import's notes and the
/// ligament bundles left out, each with its reason.
#[pyfunction]
#[pyo3(signature = (path, out=None))]
#[allow(clippy::type_complexity)]
pub(crate) fn import_osim(
    path: PathBuf,
    out: Option<PathBuf>,
) -> PyResult<(PathBuf, String, Vec<String>, Vec<String>, usize)> {
    let knee = KneeImport::read(&path).map_err(|e| osim_error(&e))?;
    let out = out.unwrap_or_else(|| {
        path.parent()
            .unwrap_or(std::path::Path::new("."))
            .join("prosthesis.toml")
    });
    knee.write_manifest(&out).map_err(|e| osim_error(&e))?;
    let left_out = knee
        .ligaments
        .skipped
        .iter()
        .map(|b| format!("{}: {}", b.name, b.reason))
        .collect();
    Ok((
        out,
        knee.model.clone(),
        knee.notes.clone(),
        left_out,
        knee.ligaments.table.bundle.len(),
    ))
}
