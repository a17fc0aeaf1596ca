//! Small reusable line-chart plotting for kneesim reports, on `plotters`.
//!
//! A [`LineChart`] holds a title, axis labels and [`Series`] (solid or dashed lines, optional
//! translucent [`Band`]s for uncertainty) and writes itself as SVG or PNG. Writes are atomic
//! (temporary file in the same directory, then rename). PNG text is rasterised with
//! `ab_glyph` from DejaVu Sans embedded at compile time (from the `dejavu` crate), so output
//! needs no system fonts. Errors are typed ([`PlotError`]).

#![warn(missing_docs)]

mod atomic_write;
mod band;
mod embedded_font;
mod legend_position;
mod line_chart;
mod line_pattern;
mod plot_error;
mod polyline_clip;
mod rgb;
mod series;
mod series_style;

pub use atomic_write::write_atomically;
pub use band::Band;
pub use embedded_font::{FONT_FAMILY, ensure_fonts_registered};
pub use legend_position::LegendPosition;
pub use line_chart::LineChart;
pub use line_pattern::LinePattern;
pub use plot_error::PlotError;
pub use rgb::Rgb;
pub use series::Series;
pub use series_style::SeriesStyle;
