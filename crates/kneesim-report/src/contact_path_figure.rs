//! [`ContactPathFigure`]: the tibial insert seen from above with the contact paths over it.

use std::path::Path;

use kneesim_mesh::SurfaceMesh;
use kneesim_plot::{
    Annotation, ColorBar, ColorScale, MarkerSeries, MarkerShape, PlanChart, Rgb, Series,
    SeriesStyle, ShadedPolygon,
};
use kneesim_slideroll::{ContactTrack, SlideRollAnalysis};

use crate::ReportError;

/// Most markers drawn per compartment (the path line goes through every point).
const MAX_MARKERS: usize = 300;
/// Smallest upward component of a triangle's unit normal for it to be drawn as part of the
/// insert's top (the articular surfaces, eminence and rim; not the sides or the base).
const MIN_UP: f64 = 0.2;

/// Top view of the tibial component in the tibia's own (model) frame — x medio-lateral
/// horizontal, z anterior up, millimetres, equal scales — shaded by height (darker = higher),
/// with the medial and lateral contact paths on it: the tibia-frame contact points
/// ([`kneesim_slideroll::TrackPoint::on_tibia`]) of the monotonic descent (the samples χ is
/// computed on), coloured by flexion, medial circles and lateral triangles, start and end
/// labelled with their flexion. Without a mesh only the paths are drawn.
pub struct ContactPathFigure<'a> {
    /// The post-processed squat.
    pub analysis: &'a SlideRollAnalysis,
    /// The tibial component in the tibia's model frame (m), as loaded
    /// (`Prosthesis::tibia.mesh`); `None` draws the paths alone.
    pub tibia_mesh: Option<&'a SurfaceMesh>,
    /// Caption.
    pub title: String,
}

/// The tibial component's upward-facing triangles seen from above (x, z in mm), shaded by
/// height (darker = higher) and painted lowest first.
pub(crate) fn insert_top(mesh: &SurfaceMesh) -> Vec<ShadedPolygon> {
    let mut top: Vec<(f64, [(f64, f64); 3])> = (0..mesh.triangle_count())
        .filter(|&i| mesh.triangle_unit_normal(i).y > MIN_UP)
        .map(|i| {
            let t = mesh.triangle(i);
            let h = (t[0].y + t[1].y + t[2].y) / 3.0;
            (h, t.map(|p| (p.x * 1e3, p.z * 1e3)))
        })
        .filter(|(h, t)| h.is_finite() && t.iter().all(|p| p.0.is_finite() && p.1.is_finite()))
        .collect();
    // Painter's order: higher triangles are nearer the viewer above.
    top.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (lo, hi) = top
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), t| {
            (l.min(t.0), h.max(t.0))
        });
    top.into_iter()
        .map(|(h, t)| ShadedPolygon {
            points: t.to_vec(),
            color: ColorScale::Greys.at_value(h, lo, hi),
        })
        .collect()
}

/// Flexion (°) and tibia-frame (x, z) in mm of each descent sample with contact.
pub(crate) fn path(a: &SlideRollAnalysis, t: &ContactTrack) -> Vec<(f64, f64, f64)> {
    let alpha = a.flexion.measure(a.settings.flexion_measure);
    a.descent
        .indices
        .iter()
        .filter_map(|&i| {
            t.points[i].map(|p| {
                (
                    alpha[i].to_degrees(),
                    p.on_tibia.x * 1e3,
                    p.on_tibia.z * 1e3,
                )
            })
        })
        .collect()
}

impl ContactPathFigure<'_> {
    /// The chart; `None` when there is neither a contact nor a mesh triangle to draw.
    pub fn chart(&self) -> Option<PlanChart> {
        let a = self.analysis;
        let medial_right = a.side.medial_sign() > 0.0;
        let mut chart = PlanChart::new(
            self.title.clone(),
            if medial_right {
                "x medio-lateral (mm), medial →"
            } else {
                "x medio-lateral (mm), ← medial"
            },
            "z (mm), anterior ↑",
        );
        if let Some(mesh) = self.tibia_mesh {
            chart.polygons = insert_top(mesh);
        }
        let paths = [
            ("medial", path(a, &a.medial), MarkerShape::Circle),
            ("lateral", path(a, &a.lateral), MarkerShape::Triangle),
        ];
        let all = paths.iter().flat_map(|p| p.1.iter().map(|q| q.0));
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), f| {
            (l.min(f), h.max(f))
        });
        for (name, pts, shape) in paths {
            let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
                continue;
            };
            let mut line = SeriesStyle::solid().with_color(Rgb(40, 40, 40));
            line.width = 1;
            chart
                .series
                .push(Series::new("", pts.iter().map(|p| (p.1, p.2)).collect()).with_style(line));
            let step = pts.len().div_ceil(MAX_MARKERS).max(1);
            let mut marks: Vec<_> = pts
                .iter()
                .step_by(step)
                .map(|p| (p.1, p.2, ColorScale::Viridis.at_value(p.0, lo, hi)))
                .collect();
            marks.push((last.1, last.2, ColorScale::Viridis.at_value(last.0, lo, hi)));
            chart
                .markers
                .push(MarkerSeries::new(format!("{name} contact"), marks).with_shape(shape, 4));
            chart.annotations.push(Annotation::new(
                first.1,
                first.2,
                format!("{name} start {:.0}°", first.0),
            ));
            chart.annotations.push(
                Annotation::new(last.1, last.2, format!("{name} end {:.0}°", last.0)).below(),
            );
        }
        if lo.is_finite() && hi.is_finite() {
            chart.color_bar = Some(ColorBar {
                label: "flexion (°)".into(),
                lo,
                hi,
                scale: ColorScale::Viridis,
            });
        }
        (!chart.polygons.is_empty() || !chart.markers.is_empty()).then_some(chart)
    }

    /// Writes `<dir>/<stem>.svg` and `.png`; returns `false` (and writes nothing) when there is
    /// nothing to draw.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<bool, ReportError> {
        match self.chart() {
            Some(c) => {
                c.write_both(dir, stem)?;
                Ok(true)
            }
            None => Ok(false),
        }
    }
}
