//! [`SlideRollError`]: why the post-processor could not produce a result.

use std::path::PathBuf;

/// Why the post-processor could not produce a result.
#[derive(Debug, thiserror::Error)]
pub enum SlideRollError {
    /// A post-processing setting is NaN, infinite or outside its valid range (the same shape
    /// as `kneesim_squat::SquatError::SettingOutOfRange`).
    #[error(
        "post-processing setting {name} = {value} is outside its valid range [{min}, {max}]{}; set it within the range",
        if value.is_finite() { "" } else { " (not a finite number)" }
    )]
    SettingOutOfRange {
        /// Setting name as in [`SlideRollSettings`](crate::SlideRollSettings), with its unit where it has one.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
    /// The landmarks do not define the joint coordinate system (coincident points).
    #[error("degenerate landmarks: {0}")]
    DegenerateLandmarks(String),
    /// A sample's time or femur/tibia state is not finite.
    #[error("sample {index}: non-finite {what}")]
    NonFinite {
        /// Sample index.
        index: usize,
        /// Which quantity.
        what: &'static str,
    },
    /// Sample times decrease.
    #[error("sample {index}: time {time} s is before the previous sample's")]
    TimeNotIncreasing {
        /// Sample index.
        index: usize,
        /// Its time (s).
        time: f64,
    },
    /// The body weight is not a positive finite force.
    #[error("body weight must be positive and finite (got {0} N)")]
    InvalidBodyWeight(f64),
    /// The flexion range and bin width would give an unreasonable number of bins.
    #[error("{bins} flexion bins of {width_deg}° is too many")]
    TooManyBins {
        /// Number of bins requested.
        bins: f64,
        /// Bin width (°).
        width_deg: f64,
    },
    /// Writing the CSV failed.
    #[error("{}: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        cause: std::io::Error,
    },
}
