//! `kneesim._kneesim.batch`: the batch example's job from Python — a study (a file, or the
//! default over the five shipped designs, or a list of prostheses) run into an output
//! directory, its report written; the GIL released, Ctrl-C cancelling the running squats.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use kneesim::batch::{BatchError, BatchReport, BatchRunner, RunObserver, Study, collect_records};
use pyo3::exceptions::{PyFileExistsError, PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;

use crate::error_mapping::message_chain;
use crate::{interruptible, prosthesis_choice, settings_overrides};

/// Silent, with the caller's cancel flag.
struct Cancellable(Arc<AtomicBool>);

impl RunObserver for Cancellable {
    fn cancel_flag(&self) -> Option<Arc<AtomicBool>> {
        Some(self.0.clone())
    }
}

/// Where the shipped designs are written for a batch (the files `assets/` holds):
/// `$XDG_CACHE_HOME/kneesim/designs-<version>` or `~/.cache/…`, else the temporary directory.
fn designs_dir() -> PyResult<PathBuf> {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    let dir = base
        .join("kneesim")
        .join(format!("designs-{}", env!("CARGO_PKG_VERSION")));
    for name in prosthesis_choice::designs() {
        let complete = ["stl", "toml"]
            .iter()
            .all(|ext| dir.join(format!("{name}.{ext}")).is_file());
        if !complete {
            prosthesis_choice::write_design(&name, dir.clone(), None)?;
        }
    }
    Ok(dir)
}

/// A batch error as a Python exception.
fn batch_error(e: &BatchError) -> PyErr {
    let text = message_chain(e);
    match e {
        BatchError::Output(_) => PyFileExistsError::new_err(text),
        BatchError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(text)
        }
        _ => PyValueError::new_err(text),
    }
}

/// Runs a batch into `out` and writes its report (`summary.csv`, `average.json`, `report.md`,
/// figures). `study` is a study file; `prostheses` (files or shipped design names) replaces
/// its list; with neither, the five shipped designs. `settings_json` (a JSON object of
/// `[squat]` names) is laid over the study's `[squat]`. Returns the output directory, the
/// counts of complete, partial and failed runs, and each run's record as JSON.
#[pyfunction]
#[pyo3(signature = (out, prostheses=None, study=None, threads=0, write_trajectory=false, settings_json="{}"))]
#[allow(clippy::type_complexity)]
pub(crate) fn batch(
    py: Python<'_>,
    out: PathBuf,
    prostheses: Option<Vec<String>>,
    study: Option<PathBuf>,
    threads: usize,
    write_trajectory: bool,
    settings_json: &str,
) -> PyResult<(PathBuf, usize, usize, usize, Vec<String>)> {
    let (mut study, origin) = match &study {
        Some(path) => (
            Study::read(path).map_err(|e| batch_error(&e))?,
            path.clone(),
        ),
        None => (Study::default(), PathBuf::from("<kneesim.batch>")),
    };
    if let Some(list) = prostheses {
        study.prostheses = list
            .iter()
            .map(|p| match prosthesis_choice::design(p) {
                Some(_) if !Path::new(p).exists() => {
                    designs_dir().map(|d| d.join(format!("{p}.stl")))
                }
                _ => Ok(PathBuf::from(p)),
            })
            .collect::<PyResult<_>>()?;
    }
    study.write_trajectory = write_trajectory;
    let overrides: serde_json::Value = serde_json::from_str(settings_json)
        .map_err(|e| PyValueError::new_err(format!("squat settings: {e}")))?;
    if let toml::Value::Table(t) = settings_overrides::toml_of(&overrides, "")? {
        settings_overrides::merge(&mut study.squat, t);
    }
    let plan = study
        .plan(&origin, &[designs_dir()?])
        .map_err(|e| batch_error(&e))?;
    let cancel = Arc::new(AtomicBool::new(false));
    let observer = Cancellable(cancel.clone());
    let worker_out = out.clone();
    let ran = interruptible::run(py, cancel, move || -> Result<_, BatchError> {
        BatchRunner {
            threads,
            ..BatchRunner::default()
        }
        .run(&plan, &worker_out, &observer)?;
        let (plan, records) = collect_records(&worker_out, &[])?;
        let outcome = BatchReport {
            plan: &plan,
            records: &records,
        }
        .write(&worker_out)?;
        let json = records
            .iter()
            .map(|r| serde_json::to_string(r).unwrap_or_default())
            .collect::<Vec<_>>();
        Ok((outcome.complete, outcome.partial, outcome.failed, json))
    })?;
    let (complete, partial, failed, records) = ran.map_err(|e| batch_error(&e))?;
    Ok((out, complete, partial, failed, records))
}
