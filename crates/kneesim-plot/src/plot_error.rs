//! The crate's error type.

/// Everything that can go wrong when building or writing a chart.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The chart has no series, or no finite point at all.
    #[error("chart {title:?} has no data to plot")]
    Empty {
        /// Chart title.
        title: String,
    },
    /// A point of a series (or of its band) is NaN or infinite.
    #[error("series {series:?}: point {index} is not finite")]
    NonFinite {
        /// Series name.
        series: String,
        /// Index of the offending point.
        index: usize,
    },
    /// An explicit axis range is empty, reversed or not finite.
    #[error("invalid {axis} range {lo}..{hi}")]
    InvalidRange {
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// The image size is outside 100–10000 pixels per side.
    #[error("invalid image size {width}×{height} px (each side must be 100–10000)")]
    InvalidSize {
        /// Width (px).
        width: u32,
        /// Height (px).
        height: u32,
    },
    /// The embedded font could not be registered with plotters.
    #[error("the embedded DejaVu Sans font could not be registered")]
    Font,
    /// plotters failed while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// Writing the file (temporary file, sync or rename) failed.
    #[error(transparent)]
    Write(#[from] kneesim_io::WriteError),
}
