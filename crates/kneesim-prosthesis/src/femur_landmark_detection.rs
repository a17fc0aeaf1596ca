//! Femoral landmarks of [`LandmarkInputs`]: condyles, condyle centres, trochlear groove,
//! quadriceps wrap cylinder, epicondyles, quadriceps origin and hip.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector2, Vector3};

use crate::landmark_detection::{extreme_patch, facets};
use crate::{
    CircleFit, ComponentKind, FemurLandmarks, LandmarkInputs, ProsthesisError,
    QUADRICEPS_ORIGIN_ANTERIOR, QUADRICEPS_ORIGIN_HEIGHT, QUADRICEPS_TENDON_HALF_THICKNESS,
    WrapCylinder,
};

impl LandmarkInputs<'_> {
    /// Femur landmarks (m, model frame); `mid` is the tibial mid-plane's x.
    pub fn femur(&self, femur: &SurfaceMesh, mid: f64) -> Result<FemurLandmarks, ProsthesisError> {
        let ff = facets(femur);
        let fbox = femur
            .aabb()
            .ok_or_else(|| self.err("femur", "medial_condyle", "empty mesh"))?;
        let ms = self.side.medial_sign();
        let o = &self.overrides.femur;
        let pick = |v| self.pick(ComponentKind::Femur, v);
        let medial_condyle =
            self.femoral_condyle(&ff, mid, ms, o.medial_condyle, "medial_condyle")?;
        let lateral_condyle =
            self.femoral_condyle(&ff, mid, -ms, o.lateral_condyle, "lateral_condyle")?;
        let medial_condyle_centre = self.condyle_centre_of(
            &ff,
            medial_condyle,
            o.medial_condyle_centre,
            "medial_condyle_centre",
        )?;
        let lateral_condyle_centre = self.condyle_centre_of(
            &ff,
            lateral_condyle,
            o.lateral_condyle_centre,
            "lateral_condyle_centre",
        )?;
        let knee = nalgebra::center(&medial_condyle_centre, &lateral_condyle_centre);
        let trochlear_groove = self.trochlear_groove(&ff, mid, o.trochlear_groove)?;
        let epicondyle = |s: f64, c: Point3<f64>| {
            Point3::new(if s > 0.0 { fbox.max.x } else { fbox.min.x }, c.y, c.z)
        };
        let quadriceps_wrap = self.quadriceps_wrap(&ff, mid, knee)?;
        Ok(FemurLandmarks {
            medial_condyle,
            lateral_condyle,
            medial_condyle_centre,
            lateral_condyle_centre,
            trochlear_groove,
            quadriceps_origin: pick(o.quadriceps_origin).unwrap_or(
                knee + Vector3::new(0.0, QUADRICEPS_ORIGIN_HEIGHT, QUADRICEPS_ORIGIN_ANTERIOR),
            ),
            quadriceps_wrap,
            medial_epicondyle: pick(o.medial_epicondyle)
                .unwrap_or(epicondyle(ms, medial_condyle_centre)),
            lateral_epicondyle: pick(o.lateral_epicondyle)
                .unwrap_or(epicondyle(-ms, lateral_condyle_centre)),
            hip: pick(o.hip).unwrap_or(knee + Vector3::y() * self.anthropometry.femur_length),
        })
    }

    /// The distal point of the femoral condyle on side `s` of the tibial mid-plane `x = mid`
    /// (`s` > 0 towards +x; m, model frame): the manifest's point, or the lowest patch of
    /// downward-facing facets there.
    fn femoral_condyle(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        mid: f64,
        s: f64,
        given: Option<[f64; 3]>,
        name: &'static str,
    ) -> Result<Point3<f64>, ProsthesisError> {
        self.pick(ComponentKind::Femur, given)
            .or_else(|| {
                extreme_patch(
                    ff,
                    |c, n| n.y < -0.9 && (c.x - mid) * s > 0.0,
                    |c| c.y,
                    3e-4,
                )
            })
            .ok_or_else(|| {
                self.err(
                    "femur",
                    name,
                    "no downward-facing facet on that side of the tibial mid-plane",
                )
            })
    }

    /// The centre of the sagittal circle of the condyle through its distal point `p` (m,
    /// model frame): the manifest's point, or [`condyle_centre`] fitted to the distal facets.
    fn condyle_centre_of(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        p: Point3<f64>,
        given: Option<[f64; 3]>,
        name: &'static str,
    ) -> Result<Point3<f64>, ProsthesisError> {
        match self.pick(ComponentKind::Femur, given) {
            Some(c) => Ok(c),
            None => condyle_centre(ff, p).ok_or_else(|| {
                self.err(
                    "femur",
                    name,
                    "too few distal facets to fit the sagittal condyle circle",
                )
            }),
        }
    }

    /// The deepest point of the trochlear groove (m, model frame): the manifest's point, or
    /// the most anterior-facing facet within 2 mm of the mid-plane `x = mid`.
    fn trochlear_groove(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        mid: f64,
        given: Option<[f64; 3]>,
    ) -> Result<Point3<f64>, ProsthesisError> {
        match self.pick(ComponentKind::Femur, given) {
            Some(p) => Ok(p),
            None => ff
                .iter()
                .filter(|(c, n, _)| (c.x - mid).abs() < 2e-3 && n.z > 0.9)
                .max_by(|a, b| a.1.z.total_cmp(&b.1.z))
                .map(|(c, _, _)| *c)
                .ok_or_else(|| {
                    self.err(
                        "femur",
                        "trochlear_groove",
                        "no anterior-facing facet near the mid-plane",
                    )
                }),
        }
    }

    /// The quadriceps wrap cylinder (m, model frame): the manifest's
    /// `quadriceps_wrap_centre`/`quadriceps_wrap_radius` (both or neither), or
    /// [`trochlear_cylinder`] fitted to the femur.
    fn quadriceps_wrap(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        mid: f64,
        knee: Point3<f64>,
    ) -> Result<WrapCylinder, ProsthesisError> {
        let o = &self.overrides.femur;
        match (o.quadriceps_wrap_centre, o.quadriceps_wrap_radius) {
            (Some(c), Some(r)) if r.is_finite() && r >= 0.0 => {
                let centre = (self.to_model)(ComponentKind::Femur, c);
                // The model frame differs from the file's by a rigid motion and a scale.
                let rim = (self.to_model)(ComponentKind::Femur, [c[0] + r, c[1], c[2]]);
                Ok(WrapCylinder::new(centre, (rim - centre).norm()))
            }
            (None, None) => trochlear_cylinder(ff, mid, knee).ok_or_else(|| {
                self.err(
                    "femur",
                    "quadriceps_wrap_centre",
                    "too few anterior-distal facets near the mid-plane to fit the trochlear \
                     groove; give quadriceps_wrap_centre and quadriceps_wrap_radius (radius 0 \
                     for a straight quadriceps)",
                )
            }),
            _ => Err(self.err(
                "femur",
                "quadriceps_wrap_radius",
                "give quadriceps_wrap_centre and quadriceps_wrap_radius together (the radius \
                 finite and ≥ 0)",
            )),
        }
    }
}

/// Centre of the least-squares sagittal circle ([`CircleFit`]) through the femoral facets
/// within 1.5 mm of the condyle's x whose normals are within ±20° of distal.
fn condyle_centre(ff: &[(Point3<f64>, Vector3<f64>, f64)], p: Point3<f64>) -> Option<Point3<f64>> {
    let pts: Vec<Vector2<f64>> = ff
        .iter()
        .filter(|(c, n, _)| {
            let theta = (-n.z).atan2(-n.y);
            (c.x - p.x).abs() < 1.5e-3 && n.x.abs() < 0.3 && theta.abs() < 20f64.to_radians()
        })
        .map(|(c, _, _)| Vector2::new(c.y, c.z))
        .collect();
    let fit = CircleFit::fit(&pts)?;
    Some(Point3::new(p.x, fit.centre.x, fit.centre.y))
}

/// The cylinder the quadriceps wraps over (axis along x): a least-squares circle
/// ([`CircleFit`]) in the sagittal plane through the outward-facing femoral facets within
/// 3 mm of the mid-plane `mid` whose normals lie between anterior and distal (the trochlear
/// groove from the flange to the distal femur, the patella's track from extension to deep
/// flexion), its radius enlarged by [`QUADRICEPS_TENDON_HALF_THICKNESS`] so that the cylinder
/// carries the tendon's line of action. `knee` tells outward from inward (bone-side) facets. `None` with fewer than eight
/// such facets or a fit whose centre is more than 30 mm from the knee centre.
fn trochlear_cylinder(
    ff: &[(Point3<f64>, Vector3<f64>, f64)],
    mid: f64,
    knee: Point3<f64>,
) -> Option<WrapCylinder> {
    let pts: Vec<Vector2<f64>> = ff
        .iter()
        .filter(|(c, n, _)| {
            (c.x - mid).abs() < 3e-3
                && n.z > -0.1
                && n.y < 0.1
                && n.x.abs() < 0.5
                && (c - knee).dot(n) > 0.0
        })
        .map(|(c, _, _)| Vector2::new(c.y, c.z))
        .collect();
    if pts.len() < 8 {
        return None;
    }
    let fit = CircleFit::fit(&pts)?;
    let centre = Point3::new(mid, fit.centre.x, fit.centre.y);
    ((centre - knee).norm() < 0.03)
        .then(|| WrapCylinder::new(centre, fit.radius + QUADRICEPS_TENDON_HALF_THICKNESS))
}
