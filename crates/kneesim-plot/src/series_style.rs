//! The look of one series.

use crate::{Band, LinePattern, Rgb};

/// How a [`crate::Series`] is drawn: colour (palette by default), line pattern, width, and an
/// optional shaded band.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesStyle {
    /// Line colour; `None` takes [`Rgb::palette`] of the series index.
    pub color: Option<Rgb>,
    /// Solid or dashed.
    pub pattern: LinePattern,
    /// Stroke width (px).
    pub width: u32,
    /// Optional band drawn behind the line in the same colour, translucent.
    pub band: Option<Band>,
}

impl Default for SeriesStyle {
    fn default() -> Self {
        Self {
            color: None,
            pattern: LinePattern::Solid,
            width: 2,
            band: None,
        }
    }
}

impl SeriesStyle {
    /// A solid line in the palette colour.
    #[must_use]
    pub fn solid() -> Self {
        Self::default()
    }

    /// A dashed line in the palette colour.
    #[must_use]
    pub fn dashed() -> Self {
        Self {
            pattern: LinePattern::Dashed,
            ..Self::default()
        }
    }

    /// The same style with an explicit colour.
    #[must_use]
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }

    /// The same style with a band.
    #[must_use]
    pub fn with_band(mut self, band: Band) -> Self {
        self.band = Some(band);
        self
    }
}
