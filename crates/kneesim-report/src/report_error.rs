//! [`ReportError`]: writing a report failed.

/// Writing a report failed.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The sliding-rolling analysis failed.
    #[error(transparent)]
    SlideRoll(#[from] kneesim_slideroll::SlideRollError),
    /// A figure or table could not be written.
    #[error(transparent)]
    Plot(#[from] kneesim_plot::PlotError),
    /// The summary could not be serialised.
    #[error("cannot serialise the summary: {0}")]
    Json(#[from] serde_json::Error),
}
