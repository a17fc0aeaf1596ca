//! [`TrajectoryError`]: reading or writing a trajectory file failed.

use std::path::PathBuf;

/// Reading or writing a trajectory file failed.
#[derive(Debug, thiserror::Error)]
pub enum TrajectoryError {
    /// I/O failure.
    #[error("{}: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        cause: std::io::Error,
    },
    /// Not a trajectory of this tool's format.
    #[error("{}: not a kneesim trajectory: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}
