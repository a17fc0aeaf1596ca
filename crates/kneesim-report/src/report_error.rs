//! [`ReportError`]: writing a report failed.

/// Writing a report failed.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The sliding-rolling analysis failed.
    #[error(transparent)]
    SlideRoll(#[from] kneesim_slideroll::SlideRollError),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] kneesim_plot::PlotError),
    /// A table, `summary.json` or a `.vtp` file could not be written.
    #[error(transparent)]
    Write(#[from] kneesim_io::WriteError),
    /// An input file could not be read for its hash.
    #[error("{}: cannot read input for its SHA-256: {source}", path.display())]
    Input {
        /// The file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The summary could not be serialised.
    #[error("cannot serialise the summary: {0}")]
    Json(#[from] serde_json::Error),
}
