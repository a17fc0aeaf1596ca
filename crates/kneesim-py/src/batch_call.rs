//! `kneesim._kneesim.batch`: the batch example's job from Python — a study (a file, or the
//! default over the five shipped designs, or a list of prostheses) run into an output
//! directory, its report written; the GIL released, Ctrl-C cancelling the running squats.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};

use kneesim::batch::{
    BatchError, BatchReport, BatchRunner, RunObserver, RunRecord, RunSpec, Study, collect_records,
};
use pyo3::exceptions::{PyFileExistsError, PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;

use crate::error_mapping::message_chain;
use crate::interruptible::Message;
use crate::{interruptible, prosthesis_choice, settings_overrides};

/// What a batch tells its Python caller: a run's id and `"started"` when it starts, its
/// status when it ends.
type RunFinished = (String, String);

/// Sends each run's start and end to the waiting thread, and carries the caller's cancel
/// flag.
struct Cancellable {
    cancel: Arc<AtomicBool>,
    finished: Mutex<Sender<Message<BatchDone, RunFinished>>>,
}

impl RunObserver for Cancellable {
    fn started(&self, spec: &RunSpec, _settings: &kneesim::squat::SquatSettings) {
        if let Ok(tx) = self.finished.lock() {
            let _ = tx.send(Message::Progress((spec.id.clone(), "started".to_string())));
        }
    }

    fn finished(&self, spec: &RunSpec, record: &RunRecord) {
        if let Ok(tx) = self.finished.lock() {
            let _ = tx.send(Message::Progress((
                spec.id.clone(),
                record.status.label().to_string(),
            )));
        }
    }

    fn cancel_flag(&self) -> Option<Arc<AtomicBool>> {
        Some(self.cancel.clone())
    }
}

/// The batch's outcome: the counts of complete, partial and failed runs and the records as
/// JSON.
type BatchDone = Result<(usize, usize, usize, Vec<String>), BatchError>;

/// Where the shipped designs are written for a batch (the files `assets/` holds at
/// `resolution`, a [`prosthesis_choice::resolution`] name): `$XDG_CACHE_HOME/kneesim/designs-<version>-<resolution>` or `~/.cache/…`,
/// else the temporary directory. Written once; kept.
fn designs_dir(resolution: &str) -> PyResult<PathBuf> {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    let dir = base.join("kneesim").join(format!(
        "designs-{}-{resolution}",
        env!("CARGO_PKG_VERSION")
    ));
    for name in prosthesis_choice::designs() {
        let complete = ["stl", "toml"]
            .iter()
            .all(|ext| dir.join(format!("{name}.{ext}")).is_file());
        if !complete {
            prosthesis_choice::write_design(&name, dir.clone(), Some(resolution))?;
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
/// counts of complete, partial and failed runs, and each run's record as JSON. `progress`, if
/// given, is called with `(run_id, "started")` as each run starts and `(run_id, status)` as
/// it ends; an exception it raises cancels the batch.
#[pyfunction]
#[pyo3(signature = (out, prostheses=None, study=None, threads=0, write_trajectory=false, settings_json="{}", progress=None, resolution=None, post_processing_json="{}"))]
// The arguments are the Python call's keyword arguments, one each.
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
pub(crate) fn batch(
    py: Python<'_>,
    out: PathBuf,
    prostheses: Option<Vec<String>>,
    study: Option<PathBuf>,
    threads: usize,
    write_trajectory: bool,
    settings_json: &str,
    progress: Option<Py<PyAny>>,
    resolution: Option<&str>,
    post_processing_json: &str,
) -> PyResult<(PathBuf, usize, usize, usize, Vec<String>)> {
    let resolution = resolution.unwrap_or("shipped");
    prosthesis_choice::resolution(Some(resolution))?;
    let (mut study, origin) = read_study(study.as_deref())?;
    if let Some(list) = prostheses {
        study.prostheses = inputs(&list, resolution)?;
    }
    study.write_trajectory = write_trajectory;
    apply_overrides(&mut study, settings_json, post_processing_json)?;
    // The shipped designs are written only when the plan needs them (no list given).
    let defaults = if study.prostheses.is_empty() {
        vec![designs_dir(resolution)?]
    } else {
        Vec::new()
    };
    let plan = study
        .plan(&origin, &defaults)
        .map_err(|e| batch_error(&e))?;
    let cancel = Arc::new(AtomicBool::new(false));
    let worker_cancel = cancel.clone();
    let worker_out = out.clone();
    let work = move |tx: Sender<Message<BatchDone, RunFinished>>| -> BatchDone {
        let observer = Cancellable {
            cancel: worker_cancel,
            finished: Mutex::new(tx),
        };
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
    };
    let ran = interruptible::run(py, cancel, work, |py, finished| match &progress {
        Some(callback) => callback.call1(py, finished).map(|_| ()),
        None => Ok(()),
    })?;
    let (complete, partial, failed, records) = ran.map_err(|e| batch_error(&e))?;
    Ok((out, complete, partial, failed, records))
}

/// The study file at `path` (`FileNotFoundError` if there is none), or the default study;
/// and the name its errors give it.
fn read_study(path: Option<&Path>) -> PyResult<(Study, PathBuf)> {
    match path {
        Some(path) if !path.exists() => Err(PyFileNotFoundError::new_err(format!(
            "study {}: no such file",
            path.display()
        ))),
        Some(path) => Ok((
            Study::read(path).map_err(|e| batch_error(&e))?,
            path.to_path_buf(),
        )),
        None => Ok((Study::default(), PathBuf::from("<kneesim.batch>"))),
    }
}

/// The study's prostheses from the caller's list: files (which must exist) or shipped
/// design names (written once at `resolution`, [`designs_dir`]).
fn inputs(list: &[String], resolution: &str) -> PyResult<Vec<PathBuf>> {
    if list.is_empty() {
        return Err(PyValueError::new_err(
            "batch: `prostheses` is empty; leave it out for the five shipped designs",
        ));
    }
    list.iter()
        .map(|p| {
            if prosthesis_choice::is_file_name(p) {
                match Path::new(p).exists() {
                    true => Ok(PathBuf::from(p)),
                    false => Err(PyFileNotFoundError::new_err(format!(
                        "{p}: no such file; give the path of an STL, a TOML manifest or a directory of them, or one of the shipped designs: {}",
                        prosthesis_choice::designs().join(", ")
                    ))),
                }
            } else if prosthesis_choice::design(p).is_some() {
                designs_dir(resolution).map(|d| d.join(format!("{p}.stl")))
            } else {
                Err(prosthesis_choice::unknown(p))
            }
        })
        .collect()
}

/// Lays the keyword `[squat]` settings over the study's and replaces its χ analysis with
/// `post_processing_json`, if that is not empty.
fn apply_overrides(
    study: &mut Study,
    settings_json: &str,
    post_processing_json: &str,
) -> PyResult<()> {
    let json = |text: &str, what: &str| -> PyResult<serde_json::Value> {
        serde_json::from_str(text).map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
    };
    if let toml::Value::Table(t) =
        settings_overrides::toml_of(&json(settings_json, "squat settings")?, "")?
    {
        settings_overrides::merge(&mut study.squat, t)?;
    }
    let post = json(post_processing_json, "post_processing")?;
    if post.as_object().is_some_and(|o| !o.is_empty()) {
        study.analysis = settings_overrides::post_processing(&post)?;
    }
    Ok(())
}
