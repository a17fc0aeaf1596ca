//! `kneesim._kneesim.squat`: one squat in memory, with the GIL released and Ctrl-C honoured.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use kneesim::job::SquatJob;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::error_mapping::job_error;
use crate::squat_result::SquatResult;
use crate::{interruptible, prosthesis_choice, settings_overrides};

/// Loads `prosthesis` (a file, or a shipped design's name at `resolution`), lays
/// `settings_json` (a JSON object of the manifest's `[squat]` names) over its settings and
/// `post_processing_json` over the default post-processing, and simulates the squat. A health
/// stop is a result whose status is `"stopped"`, not an exception.
#[pyfunction]
#[pyo3(signature = (prosthesis, settings_json="{}", post_processing_json="{}", resolution=None))]
pub(crate) fn squat(
    py: Python<'_>,
    prosthesis: &str,
    settings_json: &str,
    post_processing_json: &str,
    resolution: Option<&str>,
) -> PyResult<SquatResult> {
    let json = |text: &str, what: &str| -> PyResult<serde_json::Value> {
        serde_json::from_str(text).map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
    };
    let overrides = json(settings_json, "squat settings")?;
    let post = json(post_processing_json, "post_processing")?;
    let loaded = prosthesis_choice::load(prosthesis, resolution)?;
    let settings = settings_overrides::squat_settings(&loaded, &overrides)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let mut job = SquatJob::new(loaded, settings)
        .with_post_processing(settings_overrides::post_processing(&post)?);
    job.cancel = Some(cancel.clone());
    let worker_job = job.clone();
    let outcome = interruptible::run(py, cancel, move || worker_job.simulate(&mut |_| {}))?
        .map_err(|e| job_error(&e))?;
    Ok(SquatResult { job, outcome })
}
