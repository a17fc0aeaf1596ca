//! [`DesignError`]: failures while generating a parametric prosthesis.

use std::path::PathBuf;

/// A parametric design that cannot be built, or a file that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// The parameters of a part do not describe a valid solid.
    #[error("{part}: {message}")]
    Geometry {
        /// Which part.
        part: String,
        /// What is wrong.
        message: String,
    },
    /// The resolution is out of range.
    #[error("edge length {edge_m} m out of range: use 0.1 mm to 20 mm")]
    Resolution {
        /// The requested edge length (m).
        edge_m: f64,
    },
    /// A file could not be written.
    #[error("{}: cannot write: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}
