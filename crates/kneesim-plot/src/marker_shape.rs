//! [`MarkerShape`]: how a point of a [`crate::MarkerSeries`] is drawn.

/// Shape of a point marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MarkerShape {
    /// Filled circle.
    #[default]
    Circle,
    /// Filled square.
    Square,
    /// Filled upward triangle.
    Triangle,
}
