//! Where a chart's legend goes.

use plotters::prelude::*;

use crate::PlotError;
use crate::chart_style::{Chart2d, LABEL_SIZE, draw_error};
use crate::embedded_font::FONT_FAMILY;

/// Corner of the plotting area that holds the legend, or no legend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LegendPosition {
    /// Upper left corner (default).
    #[default]
    UpperLeft,
    /// Upper right corner.
    UpperRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
    /// No legend.
    Hidden,
}

impl LegendPosition {
    /// Draws the legend box of `chart`'s labelled series in this corner (nothing if hidden).
    pub(crate) fn draw<'a, DB: DrawingBackend + 'a>(
        self,
        chart: &mut Chart2d<'a, DB>,
    ) -> Result<(), PlotError> {
        let position = match self {
            LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
            LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
            LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
            LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
            LegendPosition::Hidden => return Ok(()),
        };
        chart
            .configure_series_labels()
            .position(position)
            .margin(12)
            .label_font((FONT_FAMILY, LABEL_SIZE))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .draw()
            .map_err(draw_error)
    }
}
