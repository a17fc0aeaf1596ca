//! Small reusable line-chart plotting for kneesim reports, on `plotters`; and [`PlanChart`],
//! an equal-scale plan view (shaded polygons, lines, colour-coded markers, labels, colour bar).
//!
//! A [`LineChart`] holds a title, axis labels and [`Series`] (solid or dashed lines, optional
//! translucent [`Band`]s for uncertainty) and writes itself as SVG or PNG. Writes are atomic
//! (`kneesim_io::write_atomically`). PNG text is rasterised with
//! `ab_glyph` from DejaVu Sans embedded at compile time (from the `dejavu` crate), so output
//! needs no system fonts. Errors are typed ([`PlotError`]).

//!
//! ```
//! use kneesim_plot::{LineChart, Series};
//! let chart = LineChart::new("Ftf", "flexion (°)", "force (BW)")
//!     .with_series(Series::new("multibody", vec![(20.0, 3.0), (60.0, 4.9), (120.0, 8.8)]));
//! let svg = chart.render_svg()?;
//! assert!(svg.starts_with("<svg") && svg.contains("multibody"));
//! # Ok::<(), kneesim_plot::PlotError>(())
//! ```
#![warn(missing_docs)]

mod annotation;
mod band;
mod chart_style;
mod color_bar;
mod color_scale;
mod embedded_font;
mod legend_position;
mod line_chart;
mod line_pattern;
mod marker_series;
mod marker_shape;
mod plan_chart;
mod plot_error;
mod polyline_clip;
mod rgb;
mod series;
mod series_style;
mod shaded_polygon;

pub use annotation::Annotation;
pub use band::Band;
pub use color_bar::ColorBar;
pub use color_scale::ColorScale;
pub use embedded_font::{FONT_FAMILY, ensure_fonts_registered};
pub use legend_position::LegendPosition;
pub use line_chart::LineChart;
pub use line_pattern::LinePattern;
pub use marker_series::MarkerSeries;
pub use marker_shape::MarkerShape;
pub use plan_chart::PlanChart;
pub use plot_error::PlotError;
pub use rgb::Rgb;
pub use series::Series;
pub use series_style::SeriesStyle;
pub use shaded_polygon::ShadedPolygon;
