//! [`Annotation`]: a text label at a data point of a [`crate::PlanChart`].

/// A text label anchored at `(x, y)` in data units, its top-left corner `offset_px` pixels
/// from the point (default 6 px right, 20 px up: above and right of it).
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// Anchor x (data units).
    pub x: f64,
    /// Anchor y (data units).
    pub y: f64,
    /// The text.
    pub text: String,
    /// Offset of the text's top-left corner from the anchor (px, x right, y down).
    pub offset_px: (i32, i32),
}

impl Annotation {
    /// A label above and right of `(x, y)`.
    #[must_use]
    pub fn new(x: f64, y: f64, text: impl Into<String>) -> Self {
        Self {
            x,
            y,
            text: text.into(),
            offset_px: (6, -20),
        }
    }

    /// The same label below and right of its point.
    #[must_use]
    pub fn below(mut self) -> Self {
        self.offset_px = (10, 8);
        self
    }
}
