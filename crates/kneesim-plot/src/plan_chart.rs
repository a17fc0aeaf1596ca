//! [`PlanChart`]: a map-like chart with equal scales on both axes.

use std::path::Path;

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::embedded_font::{FONT_FAMILY, ensure_fonts_registered};
use crate::{
    Annotation, ColorBar, LegendPosition, LinePattern, MarkerSeries, MarkerShape, PlotError, Rgb,
    Series, ShadedPolygon,
};
use kneesim_io::write_atomically;

use crate::chart_style::{
    AXIS_DESC_SIZE, Chart2d, LABEL_SIZE, MARGIN, TITLE_SIZE, X_LABEL_AREA, Y_LABEL_AREA, draw_error,
};

/// Smallest data extent (data units) a plan view is scaled to, so that a single point or an
/// empty chart still gets a finite scale.
const MIN_DATA_SPAN: f64 = 1e-12;

/// Width of the strip right of the plot that holds the colour bar (px).
const COLOR_BAR_STRIP: u32 = 130;

/// A chart whose x and y axes have the same scale (a plan or map view, e.g. a tibial insert
/// seen from above in millimetres): shaded polygons beneath, then lines ([`Series`]), markers
/// ([`MarkerSeries`], each point its own colour), text [`Annotation`]s and an optional
/// [`ColorBar`] on the right. Axis ranges fit all of these with 5 % margins, widened on one
/// axis so that one data unit spans the same number of pixels on both. Written as SVG or PNG
/// (atomically; PNG text from the embedded font) like [`crate::LineChart`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlanChart {
    /// Caption above the plot.
    pub title: String,
    /// Label of the x axis (with unit).
    pub x_label: String,
    /// Label of the y axis (with unit).
    pub y_label: String,
    /// Filled polygons, drawn first.
    pub polygons: Vec<ShadedPolygon>,
    /// Lines, drawn over the polygons.
    pub series: Vec<Series>,
    /// Markers, drawn over the lines.
    pub markers: Vec<MarkerSeries>,
    /// Text labels, drawn last.
    pub annotations: Vec<Annotation>,
    /// Colour key right of the plot.
    pub color_bar: Option<ColorBar>,
    /// Legend placement (lines and marker series with a name).
    pub legend: LegendPosition,
    /// Image width (px, 100–10000; default 960).
    pub width: u32,
    /// Image height (px, 100–10000; default 800).
    pub height: u32,
}

impl PlanChart {
    /// An empty chart, 960 × 800 px, legend upper right.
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
            polygons: Vec::new(),
            series: Vec::new(),
            markers: Vec::new(),
            annotations: Vec::new(),
            color_bar: None,
            legend: LegendPosition::UpperRight,
            width: 960,
            height: 800,
        }
    }

    /// The SVG document as a string.
    ///
    /// # Errors
    /// [`PlotError::Empty`] without any point, [`PlotError::NonFinite`],
    /// [`PlotError::InvalidSize`], [`PlotError::Font`], [`PlotError::Draw`].
    pub fn render_svg(&self) -> Result<String, PlotError> {
        self.prepare()?;
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (self.width, self.height)).into_drawing_area();
            self.draw(&root)?;
        }
        Ok(svg)
    }

    /// The image as PNG file bytes.
    ///
    /// # Errors
    /// As [`PlanChart::render_svg`], and [`PlotError::Encode`].
    pub fn render_png(&self) -> Result<Vec<u8>, PlotError> {
        self.prepare()?;
        let mut buf = vec![0u8; self.width as usize * self.height as usize * 3];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (self.width, self.height)).into_drawing_area();
            self.draw(&root)?;
        }
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(&buf, self.width, self.height, image::ColorType::Rgb8)
            .map_err(|e| PlotError::Encode(e.to_string()))?;
        Ok(out)
    }

    /// Writes `<dir>/<stem>.svg` and `<dir>/<stem>.png`, atomically.
    ///
    /// # Errors
    /// As [`PlanChart::render_png`], and [`PlotError::Write`].
    pub fn write_both(&self, dir: impl AsRef<Path>, stem: &str) -> Result<(), PlotError> {
        let dir = dir.as_ref();
        write_atomically(
            &dir.join(format!("{stem}.svg")),
            self.render_svg()?.as_bytes(),
        )?;
        Ok(write_atomically(
            &dir.join(format!("{stem}.png")),
            &self.render_png()?,
        )?)
    }

    fn prepare(&self) -> Result<(), PlotError> {
        if !((100..=10_000).contains(&self.width)
            && (100..=10_000).contains(&self.height)
            && self.width > COLOR_BAR_STRIP + 2 * MARGIN + Y_LABEL_AREA + 10)
        {
            return Err(PlotError::InvalidSize {
                width: self.width,
                height: self.height,
            });
        }
        for (i, p) in self.polygons.iter().enumerate() {
            p.validate(i)?;
        }
        for s in &self.series {
            if let Some(index) = s
                .points
                .iter()
                .position(|&(x, y)| !(x.is_finite() && y.is_finite()))
            {
                return Err(PlotError::NonFinite {
                    series: s.name.clone(),
                    index,
                });
            }
        }
        for m in &self.markers {
            m.validate()?;
        }
        if let Some(index) = self
            .annotations
            .iter()
            .position(|a| !(a.x.is_finite() && a.y.is_finite()))
        {
            return Err(PlotError::NonFinite {
                series: "annotations".into(),
                index,
            });
        }
        if let Some(b) = &self.color_bar
            && !(b.lo.is_finite() && b.hi.is_finite())
        {
            return Err(PlotError::InvalidRange {
                axis: "colour bar",
                lo: b.lo,
                hi: b.hi,
            });
        }
        ensure_fonts_registered()?;
        self.bounds().map(|_| ()).ok_or_else(|| PlotError::Empty {
            title: self.title.clone(),
        })
    }

    /// Bounding box `(x0, x1, y0, y1)` of everything drawn, `None` if nothing is.
    fn bounds(&self) -> Option<(f64, f64, f64, f64)> {
        let pts = self
            .polygons
            .iter()
            .flat_map(|p| p.points.iter().copied())
            .chain(self.series.iter().flat_map(|s| s.points.iter().copied()))
            .chain(
                self.markers
                    .iter()
                    .flat_map(|m| m.points.iter().map(|&(x, y, _)| (x, y))),
            )
            .chain(self.annotations.iter().map(|a| (a.x, a.y)));
        pts.fold(None, |b, (x, y)| {
            Some(match b {
                None => (x, x, y, y),
                Some((x0, x1, y0, y1)) => (x0.min(x), x1.max(x), y0.min(y), y1.max(y)),
            })
        })
    }

    /// Equal-scale ranges for a plotting area of `pw × ph` px.
    fn ranges(&self, pw: f64, ph: f64) -> ((f64, f64), (f64, f64)) {
        let (x0, x1, y0, y1) = self.bounds().unwrap_or((0.0, 1.0, 0.0, 1.0));
        let span = (x1 - x0).max(y1 - y0).max(MIN_DATA_SPAN);
        let (w, h) = ((x1 - x0).max(1e-3 * span), (y1 - y0).max(1e-3 * span));
        let (w, h) = (w * 1.1, h * 1.1);
        let scale = (w / pw.max(1.0)).max(h / ph.max(1.0));
        let (w, h) = (scale * pw, scale * ph);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        ((cx - 0.5 * w, cx + 0.5 * w), (cy - 0.5 * h, cy + 0.5 * h))
    }

    /// The polyline series; whether any carries a legend entry.
    fn draw_lines<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut Chart2d<'a, DB>,
    ) -> Result<bool, PlotError> {
        let mut legend_entries = false;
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
            let pts = s.points.clone();
            let drawn = match s.style.pattern {
                LinePattern::Solid => {
                    chart.draw_series(std::iter::once(PathElement::new(pts, style)))
                }
                LinePattern::Dashed => chart.draw_series(std::iter::once(
                    plotters::element::DashedPathElement::new(pts, 8, 5, style),
                )),
            }
            .map_err(draw_error)?;
            if !s.name.is_empty() {
                legend_entries = true;
                drawn
                    .label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
        }
        Ok(legend_entries)
    }

    /// The marker series; whether any carries a legend entry.
    fn draw_markers<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut Chart2d<'a, DB>,
    ) -> Result<bool, PlotError> {
        let mut legend_entries = false;
        for m in &self.markers {
            let size = m.size.max(1) as i32;
            let pts = m
                .points
                .iter()
                .map(|&(x, y, c)| ((x, y), c.to_plotters().filled()));
            let lc = m.legend_color.to_plotters().filled();
            let ls = size.max(4);
            let named = !m.name.is_empty();
            legend_entries |= named;
            match m.shape {
                MarkerShape::Circle => {
                    let drawn = chart
                        .draw_series(pts.map(|(p, st)| Circle::new(p, size, st)))
                        .map_err(draw_error)?;
                    if named {
                        drawn
                            .label(m.name.as_str())
                            .legend(move |(x, y)| Circle::new((x + 12, y), ls, lc));
                    }
                }
                MarkerShape::Square => {
                    let drawn = chart
                        .draw_series(pts.map(|(p, st)| {
                            EmptyElement::at(p) + Rectangle::new([(-size, -size), (size, size)], st)
                        }))
                        .map_err(draw_error)?;
                    if named {
                        drawn.label(m.name.as_str()).legend(move |(x, y)| {
                            Rectangle::new([(x + 12 - ls, y - ls), (x + 12 + ls, y + ls)], lc)
                        });
                    }
                }
                MarkerShape::Triangle => {
                    let drawn = chart
                        .draw_series(pts.map(|(p, st)| TriangleMarker::new(p, size + 1, st)))
                        .map_err(draw_error)?;
                    if named {
                        drawn
                            .label(m.name.as_str())
                            .legend(move |(x, y)| TriangleMarker::new((x + 12, y), ls + 1, lc));
                    }
                }
            }
        }
        Ok(legend_entries)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(draw_error)?;
        let (left, strip) = if self.color_bar.is_some() {
            let (l, r) = root.split_horizontally(self.width - COLOR_BAR_STRIP);
            (l, Some(r))
        } else {
            (root.clone(), None)
        };
        let area = left
            .titled(&self.title, (FONT_FAMILY, TITLE_SIZE))
            .map_err(draw_error)?;
        let (aw, ah) = area.dim_in_pixel();
        let pw = f64::from(aw) - f64::from(2 * MARGIN + Y_LABEL_AREA);
        let ph = f64::from(ah) - f64::from(2 * MARGIN + X_LABEL_AREA);
        let (xr, yr) = self.ranges(pw, ph);
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((FONT_FAMILY, LABEL_SIZE))
            .axis_desc_style((FONT_FAMILY, AXIS_DESC_SIZE))
            .light_line_style(RGBColor(245, 245, 245))
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(draw_error)?;

        chart
            .draw_series(self.polygons.iter().map(|p| {
                let c = p.color.to_plotters();
                Polygon::new(p.points.clone(), c.filled())
            }))
            .map_err(draw_error)?;

        let mut legend_entries = self.draw_lines(&mut chart)?;
        legend_entries |= self.draw_markers(&mut chart)?;
        let font = (FONT_FAMILY, LABEL_SIZE).into_font().color(&BLACK);
        chart
            .draw_series(self.annotations.iter().map(|a| {
                EmptyElement::at((a.x, a.y)) + Text::new(a.text.clone(), a.offset_px, font.clone())
            }))
            .map_err(draw_error)?;

        if legend_entries {
            self.legend.draw(&mut chart)?;
        }
        if let (Some(bar), Some(strip)) = (&self.color_bar, strip) {
            draw_color_bar(&strip, bar)?;
        }
        root.present().map_err(draw_error)?;
        Ok(())
    }
}

fn draw_color_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bar: &ColorBar,
) -> Result<(), PlotError> {
    let (_, h) = area.dim_in_pixel();
    let h = h as i32;
    let (x0, x1) = (20, 44);
    let (top, bottom) = (90, h - 110);
    let steps = 64;
    for k in 0..steps {
        let y0 = bottom - (bottom - top) * k / steps;
        let y1 = bottom - (bottom - top) * (k + 1) / steps;
        let c = bar.scale.at((f64::from(k) + 0.5) / f64::from(steps));
        area.draw(&Rectangle::new(
            [(x0, y1), (x1, y0)],
            c.to_plotters().filled(),
        ))
        .map_err(draw_error)?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        RGBColor(100, 100, 100).stroke_width(1),
    ))
    .map_err(draw_error)?;
    let font = (FONT_FAMILY, LABEL_SIZE).into_font().color(&BLACK);
    let value = |v: f64| format!("{v:.0}");
    area.draw(&Text::new(value(bar.hi), (x1 + 6, top - 8), font.clone()))
        .map_err(draw_error)?;
    area.draw(&Text::new(
        value(bar.lo),
        (x1 + 6, bottom - 8),
        font.clone(),
    ))
    .map_err(draw_error)?;
    area.draw(&Text::new(bar.label.clone(), (4, top - 40), font))
        .map_err(draw_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ColorScale, SeriesStyle};

    fn square_with_path() -> PlanChart {
        let mut c = PlanChart::new("plan", "x (mm)", "z (mm)");
        c.polygons.push(ShadedPolygon {
            points: vec![(-40.0, -25.0), (40.0, -25.0), (40.0, 25.0), (-40.0, 25.0)],
            color: ColorScale::Greys.at(0.3),
        });
        c.series.push(
            Series::new("path", vec![(20.0, 5.0), (20.0, -10.0)])
                .with_style(SeriesStyle::solid().with_color(Rgb(0, 0, 0))),
        );
        c.markers.push(MarkerSeries::new(
            "medial",
            (0..10)
                .map(|i| (20.0, 5.0 - i as f64, ColorScale::Viridis.at(i as f64 / 9.0)))
                .collect(),
        ));
        c.annotations.push(Annotation::new(20.0, 5.0, "start 20°"));
        c.color_bar = Some(ColorBar {
            label: "flexion (°)".into(),
            lo: 20.0,
            hi: 120.0,
            scale: ColorScale::Viridis,
        });
        c
    }

    #[test]
    fn svg_and_png_hold_the_layers() {
        let c = square_with_path();
        let svg = c.render_svg().unwrap();
        for needle in ["plan", "start 20°", "flexion (°)", "medial", "<polygon"] {
            assert!(svg.contains(needle), "{needle} missing");
        }
        assert!(svg.contains("<circle"));
        let png = c.render_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn both_axes_have_the_same_scale() {
        let c = square_with_path();
        let (xr, yr) = c.ranges(600.0, 300.0);
        let sx = (xr.1 - xr.0) / 600.0;
        let sy = (yr.1 - yr.0) / 300.0;
        assert!((sx - sy).abs() < 1e-12 * sx, "{sx} vs {sy}");
        // Everything fits: 80 × 50 mm with margins.
        assert!(xr.0 < -40.0 && xr.1 > 40.0 && yr.0 < -25.0 && yr.1 > 25.0);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            PlanChart::new("t", "x", "y").render_svg(),
            Err(PlotError::Empty { .. })
        ));
        let mut c = square_with_path();
        c.markers[0].points[3].0 = f64::NAN;
        assert!(matches!(c.render_svg(), Err(PlotError::NonFinite { .. })));
        let mut c = square_with_path();
        c.width = 150;
        assert!(matches!(c.render_png(), Err(PlotError::InvalidSize { .. })));
    }
}
