//! Tibial landmarks of [`LandmarkInputs`]: dwell points (refused on an open surface's edge),
//! tuberosity, ligament insertions and ankle; the tibial mid-plane.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

use crate::landmark_detection::{boundary_vertices, extreme_patch, facets};
use crate::{
    ComponentKind, LandmarkInputs, ProsthesisError, TUBEROSITY_ANTERIOR, TUBEROSITY_DEPTH,
    TibiaLandmarks,
};

impl LandmarkInputs<'_> {
    /// The tibial sagittal mid-plane (x of the tibia's bounding-box centre, m) and the
    /// bounding box.
    pub(crate) fn tibia_box(
        &self,
        tibia: &SurfaceMesh,
    ) -> Result<kneesim_mesh::Aabb, ProsthesisError> {
        tibia
            .aabb()
            .ok_or_else(|| self.err("tibia", "medial_dwell", "empty mesh"))
    }

    /// Tibia landmarks (m, model frame).
    pub fn tibia(&self, tibia: &SurfaceMesh) -> Result<TibiaLandmarks, ProsthesisError> {
        let tbox = self.tibia_box(tibia)?;
        let mid = tbox.center().x;
        let ms = self.side.medial_sign();
        let o = &self.overrides.tibia;
        let pick = |v| self.pick(ComponentKind::Tibia, v);
        let up = self.tibia_up;
        let boundary = boundary_vertices(tibia);
        let dwell = |s: f64, given: Option<[f64; 3]>, name: &'static str| {
            if let Some(p) = pick(given) {
                return Ok(p);
            }
            let on_side =
                |c: &Point3<f64>, n: &Vector3<f64>| n.dot(&up) > 0.9 && (c.x - mid) * s > 0.0;
            let Some(lowest) = lowest_patch(tibia, &on_side, &up, 3e-4) else {
                return Err(self.err(
                    "tibia",
                    name,
                    "no upward-facing facet on that side of the mid-plane",
                ));
            };
            if !boundary.is_empty() && patch_on_boundary(tibia, &on_side, &up, 3e-4, &boundary) {
                return Err(self.err(
                    "tibia",
                    name,
                    "the lowest upward-facing point on that side lies on the edge of the open surface, so it is not the bottom of a dish (the insert may be cut off there, or tilted in the file)",
                ));
            }
            Ok(lowest)
        };
        let medial_dwell = dwell(ms, o.medial_dwell, "medial_dwell")?;
        let lateral_dwell = dwell(-ms, o.lateral_dwell, "lateral_dwell")?;
        let plateau = nalgebra::center(&medial_dwell, &lateral_dwell);
        let half_width = 0.5 * tbox.extent().x;
        Ok(TibiaLandmarks {
            medial_dwell,
            lateral_dwell,
            tuberosity: pick(o.tuberosity).unwrap_or(Point3::new(
                mid,
                plateau.y - TUBEROSITY_DEPTH,
                tbox.max.z + TUBEROSITY_ANTERIOR,
            )),
            mcl_insertion: pick(o.mcl_insertion).unwrap_or(Point3::new(
                mid + ms * (half_width - 0.004),
                plateau.y - 0.055,
                tbox.center().z + 0.005,
            )),
            lcl_insertion: pick(o.lcl_insertion).unwrap_or(Point3::new(
                mid - ms * (half_width + 0.002),
                plateau.y - 0.025,
                tbox.center().z - 0.012,
            )),
            ankle: pick(o.ankle)
                .unwrap_or(plateau - Vector3::y() * self.anthropometry.tibia_length),
        })
    }

    /// The tibial mid-plane's x (m): the centre of the tibia's bounding box.
    pub fn mid_plane(&self, tibia: &SurfaceMesh) -> Result<f64, ProsthesisError> {
        Ok(self.tibia_box(tibia)?.center().x)
    }
}

/// The area-weighted centroid of the facets selected by `keep` within `band` of the lowest
/// one along `up` ([`extreme_patch`] with key `c·up`).
fn lowest_patch(
    mesh: &SurfaceMesh,
    keep: &dyn Fn(&Point3<f64>, &Vector3<f64>) -> bool,
    up: &Vector3<f64>,
    band: f64,
) -> Option<Point3<f64>> {
    let f = facets(mesh);
    extreme_patch(&f, |c, n| keep(c, n), |c| c.coords.dot(up), band)
}

/// Whether a facet of the lowest patch (as [`lowest_patch`]) has a vertex on the mesh
/// boundary.
fn patch_on_boundary(
    mesh: &SurfaceMesh,
    keep: &dyn Fn(&Point3<f64>, &Vector3<f64>) -> bool,
    up: &Vector3<f64>,
    band: f64,
    boundary: &std::collections::HashSet<u32>,
) -> bool {
    let sel: Vec<(usize, f64)> = (0..mesh.triangle_count())
        .filter_map(|i| {
            let an = mesh.triangle_area_normal(i);
            let n = an.try_normalize(0.0)?;
            let c = mesh.triangle_centroid(i);
            keep(&c, &n).then(|| (i, c.coords.dot(up)))
        })
        .collect();
    let min = sel.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    sel.iter()
        .filter(|s| s.1 <= min + band)
        .any(|(i, _)| mesh.triangles[*i].iter().any(|v| boundary.contains(v)))
}
