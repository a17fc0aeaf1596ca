//! [`MarkerSeries`]: named points drawn as markers, each with its own colour.

use crate::{MarkerShape, PlotError, Rgb};

/// A named set of points in data units drawn as filled markers, each point with its own colour
/// (e.g. coloured by a third quantity through a [`crate::ColorScale`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerSeries {
    /// Legend text (empty: no legend entry).
    pub name: String,
    /// Marker shape.
    pub shape: MarkerShape,
    /// Marker size (px; the radius of a circle, half the side of a square).
    pub size: u32,
    /// Points `(x, y, colour)` in drawing order.
    pub points: Vec<(f64, f64, Rgb)>,
    /// Colour of the legend entry.
    pub legend_color: Rgb,
}

impl MarkerSeries {
    /// Circles of 3 px, legend in black.
    #[must_use]
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64, Rgb)>) -> Self {
        Self {
            name: name.into(),
            shape: MarkerShape::Circle,
            size: 3,
            points,
            legend_color: Rgb(0, 0, 0),
        }
    }

    /// The same series with another shape and size (px).
    #[must_use]
    pub fn with_shape(mut self, shape: MarkerShape, size: u32) -> Self {
        self.shape = shape;
        self.size = size;
        self
    }

    pub(crate) fn validate(&self) -> Result<(), PlotError> {
        match self
            .points
            .iter()
            .position(|&(x, y, _)| !(x.is_finite() && y.is_finite()))
        {
            Some(index) => Err(PlotError::NonFinite {
                series: self.name.clone(),
                index,
            }),
            None => Ok(()),
        }
    }
}
