//! Rust errors as Python exceptions: the message is the error's whole chain (each cause
//! once), the class what a Python user expects — `FileNotFoundError` for a missing file,
//! `ValueError` for bad input or settings, `FileExistsError` for an output directory that is
//! not the tool's, `KeyboardInterrupt` for a cancelled run, `RuntimeError` otherwise.

use std::error::Error;

use kneesim::job::JobError;
use kneesim::mesh::MeshError;
use kneesim::osim::OsimError;
use kneesim::prosthesis::ProsthesisError;
use kneesim::squat::SquatError;
use kneesim::trajectory::TrajectoryError;
use pyo3::PyErr;
use pyo3::exceptions::{
    PyFileExistsError, PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError,
    PyValueError,
};

/// The error's message followed by each cause the message does not already quote.
pub(crate) fn message_chain(e: &dyn Error) -> String {
    kneesim::io::error_chain(e)
}

/// Whether loading failed because a file is not there.
fn prosthesis_not_found(e: &ProsthesisError) -> bool {
    match e {
        ProsthesisError::Io { cause, .. } => cause.kind() == std::io::ErrorKind::NotFound,
        ProsthesisError::MissingFile { .. } => true,
        ProsthesisError::Mesh(MeshError::Io { cause, .. }) => {
            cause.kind() == std::io::ErrorKind::NotFound
        }
        _ => false,
    }
}

/// A prosthesis that cannot be loaded.
pub(crate) fn prosthesis_error(e: &ProsthesisError) -> PyErr {
    let text = message_chain(e);
    if prosthesis_not_found(e) {
        PyFileNotFoundError::new_err(text)
    } else {
        PyValueError::new_err(text)
    }
}

/// A job that could not be set up, run or written.
pub(crate) fn job_error(e: &JobError) -> PyErr {
    let text = message_chain(e);
    match e {
        JobError::Load { source, .. } => prosthesis_error(source),
        JobError::Settings { .. } | JobError::PostProcessing(_) => PyValueError::new_err(text),
        JobError::OutputDirectory { .. } => PyFileExistsError::new_err(text),
        JobError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(text)
        }
        JobError::Io { .. } => PyOSError::new_err(text),
        JobError::Trajectory(TrajectoryError::Io { cause, .. })
            if cause.kind() == std::io::ErrorKind::NotFound =>
        {
            PyFileNotFoundError::new_err(text)
        }
        JobError::Trajectory(_) => PyValueError::new_err(text),
        JobError::Squat(squat) => match squat.as_ref() {
            SquatError::Cancelled { .. } => PyKeyboardInterrupt::new_err(text),
            SquatError::Prosthesis(p) => prosthesis_error(p),
            SquatError::Settings(_)
            | SquatError::SettingOutOfRange { .. }
            | SquatError::SettingZero { .. } => PyValueError::new_err(text),
            _ => PyRuntimeError::new_err(text),
        },
        _ => PyRuntimeError::new_err(text),
    }
}

/// An OpenSim model that cannot be imported.
pub(crate) fn osim_error(e: &OsimError) -> PyErr {
    let text = message_chain(e);
    match e {
        OsimError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(text)
        }
        OsimError::Output { .. } => PyFileExistsError::new_err(text),
        _ => PyValueError::new_err(text),
    }
}
