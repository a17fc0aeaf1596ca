//! An x–y line chart written as SVG or PNG.

use std::path::Path;

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::embedded_font::{FONT_FAMILY, ensure_fonts_registered};
use crate::polyline_clip::clip_polyline;
use crate::{LegendPosition, LinePattern, PlotError, Rgb, Series};
use kneesim_io::write_atomically;

/// Opacity of band fills.
const BAND_ALPHA: f64 = 0.18;

use crate::chart_style::{
    AXIS_DESC_SIZE, Chart2d, LABEL_SIZE, MARGIN, TITLE_SIZE, X_LABEL_AREA, Y_LABEL_AREA, draw_error,
};

/// An x–y line chart: title, axis labels, series (solid or dashed lines, optional shaded
/// bands), written as SVG or PNG with [`LineChart::write_svg`] / [`LineChart::write_png`]
/// (atomically: temporary file in the same directory, then rename).
///
/// Text in PNGs is rasterised from DejaVu Sans embedded in the binary, so output does not
/// depend on the machine's fonts. Axis ranges default to the data (y from 0 when all data are
/// non-negative and the minimum is close to 0; 5 % headroom).
///
/// ```
/// use kneesim_plot::{LineChart, Series, SeriesStyle};
/// let chart = LineChart::new("Squares", "x (-)", "y (-)")
///     .with_series(Series::new("x²", (0..=10).map(|i| (i as f64, (i * i) as f64)).collect()))
///     .with_series(Series::new("2x", vec![(0.0, 0.0), (10.0, 20.0)]).with_style(SeriesStyle::dashed()));
/// let svg = chart.render_svg().unwrap();
/// assert!(svg.contains("Squares"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Caption above the plot.
    pub title: String,
    /// Label of the x axis (include the unit, e.g. `"Flexion angle (°)"`).
    pub x_label: String,
    /// Label of the y axis (include the unit).
    pub y_label: String,
    /// The curves, drawn in order (bands first, then lines).
    pub series: Vec<Series>,
    /// Image width (px) (100–10000; default 960).
    pub width: u32,
    /// Image height (px) (100–10000; default 640).
    pub height: u32,
    /// Explicit x range `(lo, hi)` in data units; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Explicit y range `(lo, hi)` in data units; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// Legend placement.
    pub legend: LegendPosition,
}

impl LineChart {
    /// An empty chart with the default size (960 × 640 px) and legend in the upper left.
    #[must_use]
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            width: 960,
            height: 640,
            x_range: None,
            y_range: None,
            legend: LegendPosition::UpperLeft,
        }
    }

    /// The chart with one more series.
    #[must_use]
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The chart with explicit axis ranges (`None` keeps fitting that axis to the data).
    #[must_use]
    pub fn with_ranges(mut self, x: Option<(f64, f64)>, y: Option<(f64, f64)>) -> Self {
        self.x_range = x;
        self.y_range = y;
        self
    }

    /// The SVG document as a string.
    ///
    /// # Errors
    /// Validation errors ([`PlotError::Empty`], [`PlotError::NonFinite`],
    /// [`PlotError::InvalidRange`], [`PlotError::InvalidSize`]), [`PlotError::Font`],
    /// [`PlotError::Draw`].
    pub fn render_svg(&self) -> Result<String, PlotError> {
        let ranges = self.prepare()?;
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (self.width, self.height)).into_drawing_area();
            self.draw(&root, ranges)?;
        }
        Ok(svg)
    }

    /// The image as packed 8-bit RGB, row-major, `width·height·3` bytes.
    ///
    /// # Errors
    /// As [`LineChart::render_svg`].
    pub fn render_rgb(&self) -> Result<Vec<u8>, PlotError> {
        let ranges = self.prepare()?;
        let mut buf = vec![0u8; self.width as usize * self.height as usize * 3];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (self.width, self.height)).into_drawing_area();
            self.draw(&root, ranges)?;
        }
        Ok(buf)
    }

    /// The image as PNG file bytes.
    ///
    /// # Errors
    /// As [`LineChart::render_svg`], and [`PlotError::Encode`].
    pub fn render_png(&self) -> Result<Vec<u8>, PlotError> {
        let rgb = self.render_rgb()?;
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(&rgb, self.width, self.height, image::ColorType::Rgb8)
            .map_err(|e| PlotError::Encode(e.to_string()))?;
        Ok(out)
    }

    /// Writes the chart as SVG to `path`, atomically.
    ///
    /// # Errors
    /// As [`LineChart::render_svg`], and [`PlotError::Write`].
    pub fn write_svg(&self, path: impl AsRef<Path>) -> Result<(), PlotError> {
        Ok(write_atomically(
            path.as_ref(),
            self.render_svg()?.as_bytes(),
        )?)
    }

    /// Writes the chart as PNG to `path`, atomically.
    ///
    /// # Errors
    /// As [`LineChart::render_png`], and [`PlotError::Write`].
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), PlotError> {
        Ok(write_atomically(path.as_ref(), &self.render_png()?)?)
    }

    /// Writes `<dir>/<stem>.svg` and `<dir>/<stem>.png`, atomically.
    ///
    /// # Errors
    /// As [`LineChart::write_svg`] and [`LineChart::write_png`].
    pub fn write_both(&self, dir: impl AsRef<Path>, stem: &str) -> Result<(), PlotError> {
        let dir = dir.as_ref();
        self.write_svg(dir.join(format!("{stem}.svg")))?;
        self.write_png(dir.join(format!("{stem}.png")))
    }

    /// Validates the chart, registers the font and returns the axis ranges.
    fn prepare(&self) -> Result<Ranges, PlotError> {
        if !((100..=10_000).contains(&self.width) && (100..=10_000).contains(&self.height)) {
            return Err(PlotError::InvalidSize {
                width: self.width,
                height: self.height,
            });
        }
        for s in &self.series {
            s.validate()?;
        }
        ensure_fonts_registered()?;
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for s in &self.series {
            for &(x, y) in &s.points {
                xs.push(x);
                ys.push(y);
            }
            if let Some(b) = &s.style.band {
                for &(x, lo, hi) in &b.points {
                    xs.push(x);
                    ys.extend([lo, hi]);
                }
            }
        }
        let x = match self.x_range {
            Some(r) => checked_range("x", r)?,
            None => fit_range(&xs, false).ok_or_else(|| self.empty())?,
        };
        let y = match self.y_range {
            Some(r) => checked_range("y", r)?,
            None => fit_range(&ys, true).ok_or_else(|| self.empty())?,
        };
        Ok(Ranges { x, y })
    }

    fn empty(&self) -> PlotError {
        PlotError::Empty {
            title: self.title.clone(),
        }
    }

    /// The shaded bands of the series (clamped to the axis ranges), with their legend entries.
    fn draw_bands<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut Chart2d<'a, DB>,
        ranges: Ranges,
    ) -> Result<(), PlotError> {
        for (i, s) in self.series.iter().enumerate() {
            let Some(band) = &s.style.band else { continue };
            if band.points.is_empty() {
                continue;
            }
            let color = s
                .style
                .color
                .unwrap_or_else(|| Rgb::palette(i))
                .to_plotters();
            let fill = color.mix(BAND_ALPHA).filled();
            let clamp = |(x, y): (f64, f64)| {
                (
                    x.clamp(ranges.x.0, ranges.x.1),
                    y.clamp(ranges.y.0, ranges.y.1),
                )
            };
            let outline: Vec<(f64, f64)> = band.outline().into_iter().map(clamp).collect();
            let drawn = chart
                .draw_series(std::iter::once(Polygon::new(outline, fill)))
                .map_err(draw_error)?;
            if let Some(label) = &band.label {
                drawn
                    .label(label.as_str())
                    .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 24, y + 6)], fill));
            }
        }
        Ok(())
    }

    /// The series' polylines, clipped to the axis ranges, with their legend entries.
    fn draw_lines<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut Chart2d<'a, DB>,
        ranges: Ranges,
    ) -> Result<(), PlotError> {
        for (i, s) in self.series.iter().enumerate() {
            if s.points.is_empty() {
                continue;
            }
            let color = s
                .style
                .color
                .unwrap_or_else(|| Rgb::palette(i))
                .to_plotters();
            let style = color.stroke_width(s.style.width.max(1));
            let runs = clip_polyline(&s.points, ranges.x, ranges.y);
            let drawn = match s.style.pattern {
                LinePattern::Solid => {
                    chart.draw_series(runs.into_iter().map(|run| PathElement::new(run, style)))
                }
                LinePattern::Dashed => chart.draw_series(
                    runs.into_iter()
                        .map(|run| plotters::element::DashedPathElement::new(run, 8, 5, style)),
                ),
            }
            .map_err(draw_error)?;
            let pattern = s.style.pattern;
            drawn.label(s.name.as_str()).legend(
                move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                    match pattern {
                        LinePattern::Solid => {
                            PathElement::new(vec![(x, y), (x + 24, y)], style).into_dyn()
                        }
                        LinePattern::Dashed => plotters::element::DashedPathElement::new(
                            vec![(x, y), (x + 24, y)],
                            6,
                            3,
                            style,
                        )
                        .into_dyn(),
                    }
                },
            );
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ranges: Ranges,
    ) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(draw_error)?;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT_FAMILY, TITLE_SIZE))
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(ranges.x.0..ranges.x.1, ranges.y.0..ranges.y.1)
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .label_style((FONT_FAMILY, LABEL_SIZE))
            .axis_desc_style((FONT_FAMILY, AXIS_DESC_SIZE))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(draw_error)?;

        self.draw_bands(&mut chart, ranges)?;
        self.draw_lines(&mut chart, ranges)?;
        self.legend.draw(&mut chart)?;
        root.present().map_err(draw_error)?;
        Ok(())
    }
}

/// Axis ranges in data units.
#[derive(Debug, Clone, Copy)]
struct Ranges {
    x: (f64, f64),
    y: (f64, f64),
}

/// A tick label without trailing zeros (`20`, `2.5`, `0.125`).
fn tick_label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

fn checked_range(axis: &'static str, (lo, hi): (f64, f64)) -> Result<(f64, f64), PlotError> {
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok((lo, hi))
    } else {
        Err(PlotError::InvalidRange { axis, lo, hi })
    }
}

/// Range of `values`: exact for x; for y, 5 % headroom and from 0 when the data are
/// non-negative with a minimum below a quarter of the maximum. `None` if `values` is empty.
fn fit_range(values: &[f64], headroom: bool) -> Option<(f64, f64)> {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        return Some((lo - 0.5, hi + 0.5));
    }
    if !headroom {
        return Some((lo, hi));
    }
    let pad = 0.05 * (hi - lo);
    let lo = if lo >= 0.0 && lo <= 0.25 * hi {
        0.0
    } else {
        lo - pad
    };
    Some((lo, hi + pad))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Band, SeriesStyle};

    fn sample() -> LineChart {
        let xs: Vec<f64> = (0..=120).map(f64::from).collect();
        LineChart::new("Quadriceps tendon force", "Flexion angle [°]", "Fq/BW [-]")
            .with_series(
                Series::new("non-standard", xs.iter().map(|&x| (x, x / 30.0)).collect())
                    .with_style(
                        SeriesStyle::solid().with_band(
                            Band::new(xs.iter().map(|&x| (x, x / 40.0, x / 25.0)).collect())
                                .with_label("5–95 %"),
                        ),
                    ),
            )
            .with_series(
                Series::new("standard", xs.iter().map(|&x| (x, x / 20.0)).collect())
                    .with_style(SeriesStyle::dashed()),
            )
    }

    #[test]
    fn svg_contains_text_and_paths() {
        let svg = sample().render_svg().unwrap();
        assert!(svg.starts_with("<svg"));
        for needle in [
            "Quadriceps tendon force",
            "Flexion angle",
            "non-standard",
            "5–95 %",
        ] {
            assert!(svg.contains(needle), "{needle}");
        }
        assert!(svg.contains("<polyline") || svg.contains("<path"));
    }

    /// Text really is rasterised: the title band of the PNG (above the plot area, where no
    /// line is drawn) must contain dark pixels, which only glyphs can produce.
    #[test]
    fn png_text_is_rendered_with_embedded_font() {
        let chart = sample();
        let rgb = chart.render_rgb().unwrap();
        let w = chart.width as usize;
        let dark_in_title = (4..36)
            .flat_map(|y| (0..w).map(move |x| (y * w + x) * 3))
            .filter(|&i| rgb[i] < 100 && rgb[i + 1] < 100 && rgb[i + 2] < 100)
            .count();
        assert!(
            dark_in_title > 200,
            "only {dark_in_title} dark pixels in the title band"
        );
        let png = chart.render_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn writes_files_atomically() {
        let dir = std::env::temp_dir().join(format!("kneesim-plot-lc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let chart = sample();
        chart.write_svg(dir.join("a.svg")).unwrap();
        chart.write_png(dir.join("a.png")).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["a.png", "a.svg"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn invalid_input_is_an_error() {
        assert!(matches!(
            LineChart::new("t", "x", "y").render_svg(),
            Err(PlotError::Empty { .. })
        ));
        let bad =
            LineChart::new("t", "x", "y").with_series(Series::new("s", vec![(0.0, f64::NAN)]));
        assert!(matches!(
            bad.render_svg(),
            Err(PlotError::NonFinite { index: 0, .. })
        ));
        let bad = sample().with_ranges(Some((1.0, 1.0)), None);
        assert!(matches!(
            bad.render_png(),
            Err(PlotError::InvalidRange { .. })
        ));
        let mut bad = sample();
        bad.width = 10;
        assert!(matches!(
            bad.render_png(),
            Err(PlotError::InvalidSize { .. })
        ));
        assert!(matches!(sample().write_svg(""), Err(PlotError::Write(_))));
    }

    #[test]
    fn degenerate_data_does_not_panic() {
        let one = LineChart::new("one point", "x", "y").with_series(
            Series::new("p", vec![(1.0, 1.0)])
                .with_style(SeriesStyle::dashed().with_band(Band::new(vec![(1.0, 0.5, 1.5)]))),
        );
        one.render_png().unwrap();
        one.render_svg().unwrap();
        let empty_series = LineChart::new("e", "x", "y")
            .with_series(Series::new("empty", vec![]))
            .with_series(Series::new("v", vec![(0.0, 0.0), (0.0, 5.0)]));
        empty_series.render_png().unwrap();
        // A curve far outside an explicit range is clipped away, not drawn over the margins.
        let out = sample().with_ranges(Some((0.0, 120.0)), Some((100.0, 200.0)));
        out.render_png().unwrap();
        assert!(matches!(
            LineChart::new("e", "x", "y")
                .with_series(Series::new("empty", vec![]))
                .render_svg(),
            Err(PlotError::Empty { .. })
        ));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(20.0), "20");
        assert_eq!(tick_label(2.5), "2.5");
        assert_eq!(tick_label(-0.0001), "0");
        assert_eq!(tick_label(0.125), "0.125");
    }

    #[test]
    fn range_fitting() {
        assert_eq!(fit_range(&[0.5, 10.0], true), Some((0.0, 10.475)));
        assert_eq!(fit_range(&[0.0, 120.0], false), Some((0.0, 120.0)));
        assert_eq!(fit_range(&[3.0, 3.0], true), Some((2.5, 3.5)));
        assert_eq!(fit_range(&[], true), None);
    }
}
