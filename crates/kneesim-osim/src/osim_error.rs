//! [`OsimError`]: every way reading an OpenSim model for kneesim can fail.

use std::path::PathBuf;

/// A failure while importing an OpenSim model. Each message names the file and says what to
/// change.
#[derive(Debug, thiserror::Error)]
pub enum OsimError {
    /// The file could not be read or written.
    #[error("{}: {action}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// `cannot read`, `cannot write`.
        action: &'static str,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The manifest would replace a file that is not an earlier import's manifest (an input
    /// of the import, a hand-written manifest): nothing is written.
    #[error("{}: {message}", path.display())]
    Output {
        /// The manifest path given.
        path: PathBuf,
        /// Why, and what to do.
        message: String,
    },
    /// The file is not well-formed XML.
    #[error("{}: not a well-formed XML file: {source}", path.display())]
    Xml {
        /// The file.
        path: PathBuf,
        /// The parser's message (with line and column).
        source: roxmltree::Error,
    },
    /// The XML is not an OpenSim model, or lacks something the import needs.
    #[error("{}: {message}", path.display())]
    Model {
        /// The model file.
        path: PathBuf,
        /// What is missing or wrong, and how to fix it.
        message: String,
    },
}
