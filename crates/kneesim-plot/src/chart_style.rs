//! Layout shared by [`LineChart`](crate::LineChart) and [`PlanChart`](crate::PlanChart), so
//! every figure of the project has the same fonts and margins.

// Font sizes (px). Keep them even: plotters 0.3.7's ab_glyph backend places each glyph at
// `(size/2 + glyph_top) as i32`, which truncates toward zero, so with odd sizes short glyphs
// (`.`, `,`) land one pixel higher than tall ones.
/// Title font size (px).
pub(crate) const TITLE_SIZE: u32 = 24;
/// Tick label and legend font size (px).
pub(crate) const LABEL_SIZE: u32 = 16;
/// Axis description font size (px).
pub(crate) const AXIS_DESC_SIZE: u32 = 18;
/// Margin around the plot area (px).
pub(crate) const MARGIN: u32 = 16;
/// Height of the x-axis label area (px).
pub(crate) const X_LABEL_AREA: u32 = 52;
/// Width of the y-axis label area (px).
pub(crate) const Y_LABEL_AREA: u32 = 68;

/// The chart context of every figure: two linear f64 axes.
pub(crate) type Chart2d<'a, DB> = plotters::chart::ChartContext<
    'a,
    DB,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >,
>;

/// A plotters drawing error as the crate's.
pub(crate) fn draw_error<E: std::error::Error + Send + Sync>(
    e: plotters::drawing::DrawingAreaErrorKind<E>,
) -> crate::PlotError {
    crate::PlotError::Draw(e.to_string())
}
