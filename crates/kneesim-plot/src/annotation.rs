//! [`Annotation`]: a text label at a data point of a [`crate::PlanChart`].

/// A text label anchored at `(x, y)` in data units, drawn a few pixels to the right of and
/// above the point.
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// Anchor x (data units).
    pub x: f64,
    /// Anchor y (data units).
    pub y: f64,
    /// The text.
    pub text: String,
}

impl Annotation {
    /// A label at `(x, y)`.
    #[must_use]
    pub fn new(x: f64, y: f64, text: impl Into<String>) -> Self {
        Self {
            x,
            y,
            text: text.into(),
        }
    }
}
