//! `kneesim._kneesim.reanalyse`: the squat example's `--reanalyse` — an earlier output
//! directory's trajectory analysed again with other post-processing settings, its report
//! rewritten in place, nothing simulated.

use std::path::PathBuf;

use kneesim::job::Reanalysis;
use pyo3::prelude::*;

use crate::error_mapping::job_error;
use crate::{prosthesis_choice, settings_overrides};

/// Re-analyses the trajectory in `directory` (an earlier squat's output) with
/// `post_processing_json` (a JSON object: `bin_width_deg`, `smoothing_half_window_s`, …) and
/// rewrites its report; `prosthesis`, if given, is drawn under the contact paths. Returns the
/// new `summary.json` as JSON text.
#[pyfunction]
#[pyo3(signature = (directory, prosthesis=None, post_processing_json="{}"))]
pub(crate) fn reanalyse(
    py: Python<'_>,
    directory: PathBuf,
    prosthesis: Option<&str>,
    post_processing_json: &str,
) -> PyResult<String> {
    let post: serde_json::Value = serde_json::from_str(post_processing_json)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("post_processing: {e}")))?;
    let post_processing = settings_overrides::post_processing(&post)?;
    let loaded = prosthesis
        .map(|p| prosthesis_choice::load(p, None))
        .transpose()?;
    let job = Reanalysis {
        dir: &directory,
        post_processing,
        tibia_mesh: loaded.as_ref().map(|p| &p.tibia.mesh),
    };
    let summary = py.detach(|| job.run()).map_err(|e| job_error(&e))?;
    serde_json::to_string(&summary)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}
