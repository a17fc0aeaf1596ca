//! Patellar landmarks of [`LandmarkInputs`]: base, dome apex, centre, poles and the tendon
//! attachments, on closed buttons and open domes.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

use crate::landmark_detection::{boundary_vertices, extreme_patch, facets};
use crate::{
    ComponentKind, LandmarkInputs, PATELLA_CENTRE_DEPTH, PATELLA_POLE_DISTANCE, PatellaLandmarks,
    ProsthesisError,
};

impl LandmarkInputs<'_> {
    /// Patella landmarks (m, model frame).
    pub fn patella(&self, patella: &SurfaceMesh) -> Result<PatellaLandmarks, ProsthesisError> {
        let o = &self.overrides.patella;
        let pick = |v| self.pick(ComponentKind::Patella, v);
        let pf = facets(patella);
        let mut base = extreme_patch(&pf, |_, n| n.z > 0.5, |c| -c.z, 1e-3);
        let mut base_normal = {
            let (mut acc, mut w) = (Vector3::zeros(), 0.0);
            for (_, n, a) in pf.iter().filter(|(_, n, _)| n.z > 0.5) {
                acc += n * *a;
                w += a;
            }
            (w > 0.0).then(|| acc.normalize())
        };
        if base.is_none() {
            // An open dome (the articular surface only): the base plane is the rim's,
            // perpendicular to the dome's axis.
            if let Some((b, n)) = open_dome_base(patella, &pf) {
                (base, base_normal) = (Some(b), Some(n));
            }
        }
        // The apex is the point farthest along the dome axis (opposite the base normal).
        let axis = base_normal.map_or(-Vector3::z(), |n| -n);
        let dome_apex = match pick(o.dome_apex) {
            Some(p) => p,
            None => patella
                .vertices
                .iter()
                .copied()
                .max_by(|a, b| a.coords.dot(&axis).total_cmp(&b.coords.dot(&axis)))
                .ok_or_else(|| self.err("patella", "dome_apex", "empty mesh"))?,
        };
        let axes = base.zip(base_normal).map(|(b, n)| {
            let sup = (Vector3::y() - n * n.y).normalize();
            (b + n * PATELLA_CENTRE_DEPTH, sup)
        });
        let pole = |given: Option<[f64; 3]>, sign: f64, name: &'static str| {
            pick(given)
                .or_else(|| axes.map(|(c, sup)| c + sup * (sign * PATELLA_POLE_DISTANCE)))
                .ok_or_else(|| {
                    self.err(
                        "patella",
                        name,
                        "the patellar mesh has no anterior-facing base and is not an open dome facing posteriorly (its mean normal must point at the femur, its rim bound it)",
                    )
                })
        };
        let superior_pole = pole(o.superior_pole, 1.0, "superior_pole")?;
        let inferior_pole = pole(o.inferior_pole, -1.0, "inferior_pole")?;
        Ok(PatellaLandmarks {
            superior_pole,
            inferior_pole,
            quadriceps_attachment: pick(o.quadriceps_attachment).unwrap_or(superior_pole),
            tendon_attachment: pick(o.tendon_attachment).unwrap_or(inferior_pole),
            dome_apex,
        })
    }
}

/// Base of an open patellar dome (no base facets): the dome axis is the area-weighted mean
/// of the outward normals (towards the femur); the base plane is perpendicular to it through
/// the rim (boundary vertices), its centre the rim's centroid projected onto the axis through
/// the apex. Returns the base centre and the base normal (minus the axis, facing anterior);
/// `None` for a closed mesh, a dome not facing posteriorly, or no rim.
fn open_dome_base(
    patella: &SurfaceMesh,
    pf: &[(Point3<f64>, Vector3<f64>, f64)],
) -> Option<(Point3<f64>, Vector3<f64>)> {
    let mean: Vector3<f64> = pf.iter().map(|(_, n, a)| n * *a).sum();
    let axis = mean.try_normalize(1e-12)?;
    if !(axis.z < -0.5) {
        return None;
    }
    let rim = boundary_vertices(patella);
    if rim.is_empty() {
        return None;
    }
    let rim_centre = rim
        .iter()
        .map(|&v| patella.vertices[v as usize].coords)
        .sum::<Vector3<f64>>()
        / rim.len() as f64;
    let apex = patella
        .vertices
        .iter()
        .max_by(|a, b| a.coords.dot(&axis).total_cmp(&b.coords.dot(&axis)))?;
    let depth = (apex.coords - rim_centre).dot(&axis);
    Some((apex - axis * depth, -axis))
}
