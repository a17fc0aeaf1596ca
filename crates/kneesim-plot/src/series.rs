//! One named curve of a chart.

use crate::{PlotError, SeriesStyle};

/// A named polyline of `(x, y)` points in data units, with its style.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Colour, pattern, width, band.
    pub style: SeriesStyle,
}

impl Series {
    /// A series with the default (solid, palette colour) style.
    #[must_use]
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            style: SeriesStyle::default(),
        }
    }

    /// The same series with another style.
    #[must_use]
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }

    pub(crate) fn validate(&self) -> Result<(), PlotError> {
        if let Some(index) = self
            .points
            .iter()
            .position(|&(x, y)| !(x.is_finite() && y.is_finite()))
        {
            return Err(PlotError::NonFinite {
                series: self.name.clone(),
                index,
            });
        }
        if let Some(band) = &self.style.band {
            band.validate(&self.name)?;
        }
        Ok(())
    }
}
