//! [`ColorBar`]: the key of a colour-coded quantity, drawn beside a [`crate::PlanChart`].

use crate::ColorScale;

/// A vertical colour bar right of the plot: `scale` from `lo` (bottom) to `hi` (top), with the
/// two end values and `label` written beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorBar {
    /// What the colours mean, with the unit (e.g. `"flexion (°)"`).
    pub label: String,
    /// Value at the bottom.
    pub lo: f64,
    /// Value at the top.
    pub hi: f64,
    /// The colour map.
    pub scale: ColorScale,
}
