//! [`FemoralDesign`]: the femoral component of a parametric prosthesis.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{CoronalProfile, DesignError, JCurve, RevolutionSolid, SweptSolid};

/// One swept shell of a femoral component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FemoralShell {
    /// Sagittal crest profile.
    pub curve: JCurve,
    /// Coronal profile.
    pub profile: CoronalProfile,
    /// Medio-lateral extent `[x_min, x_max]` (m).
    pub x_range: [f64; 2],
    /// Inner (bone-side) depth below the crests (m).
    pub inner_depth: f64,
}

/// Femoral cam of a posterior-stabilised design: a cylinder along x spanning the
/// intercondylar box between the posterior condyles. In flexion its anterior-distal face meets
/// the posterior face of the tibial post ([`PostDesign`](crate::PostDesign)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CamDesign {
    /// Normal angle on the condyles' J-curve where the cam sits (rad).
    pub angle: f64,
    /// Cylinder radius (m).
    pub radius: f64,
    /// Depth of the cylinder's axis below the condyles' crest line, along the J-curve's
    /// normal at [`angle`](Self::angle) (m).
    pub axis_depth: f64,
    /// Half-length of the cam along x (m): it spans the box between the condyles.
    pub half_length: f64,
    /// Half-length of the middle part of full [`radius`](Self::radius), the part that meets
    /// the post (m); outside it the cam narrows over 45° shoulders to
    /// [`bar_radius`](Self::bar_radius), so the post's vertical edges never meet it.
    pub contact_half_length: f64,
    /// Radius of the cam's ends, which join it to the condyles (m).
    pub bar_radius: f64,
}

/// A femoral component: one or more swept shells (a total-knee component is one shell across
/// both condyles; a unicondylar pair is two condyle shells plus a trochlear shell) and an
/// optional cam. Frame: origin at the centre of the distal arc of the condyles (the knee
/// centre), x medio-lateral, y superior along the femoral axis, z anterior, in extension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FemoralDesign {
    /// Swept shells; the first is the one whose crest line is the condyles' J-curve.
    pub shells: Vec<FemoralShell>,
    /// Medio-lateral position of the condyle crests, medial and lateral (m, ±).
    pub condyle_offset: f64,
    /// Posterior-stabilising cam.
    pub cam: Option<CamDesign>,
}

impl FemoralDesign {
    /// The shell carrying the condyles.
    pub fn condyles(&self) -> &FemoralShell {
        &self.shells[0]
    }

    /// The shell carrying the trochlear groove (the last one: the same as the condyles' on a
    /// total-knee component).
    pub fn trochlea(&self) -> &FemoralShell {
        &self.shells[self.shells.len() - 1]
    }

    /// Point on the condylar crest of the condyle at `x` (±[`condyle_offset`](Self::condyle_offset))
    /// at normal angle θ (rad), femoral frame (m).
    pub fn crest_point(&self, x: f64, theta: f64) -> Point3<f64> {
        let s = self.condyles();
        let p = s.curve.point(&s.curve.centres(), theta, 0.0);
        Point3::new(x, p.x, p.y)
    }

    /// Centre of curvature of the condylar crest at θ, at medio-lateral position `x` (m).
    pub fn crest_centre(&self, x: f64, theta: f64) -> Point3<f64> {
        let s = self.condyles();
        let c = s.curve.centres()[s.curve.arc_index(theta)];
        Point3::new(x, c.x, c.y)
    }

    /// Bottom of the trochlear groove (x = 0) at normal angle θ (rad), femoral frame (m).
    pub fn groove_point(&self, theta: f64) -> Point3<f64> {
        let s = self.trochlea();
        let p = s
            .curve
            .point(&s.curve.centres(), theta, s.profile.offset(0.0));
        Point3::new(0.0, p.x, p.y)
    }

    /// A point of the cam's axis (x = 0), femoral frame (m).
    pub fn cam_axis_point(&self, cam: &CamDesign) -> Point3<f64> {
        let s = self.condyles();
        let p = s
            .curve
            .point(&s.curve.centres(), cam.angle, -cam.axis_depth);
        Point3::new(0.0, p.x, p.y)
    }

    /// Outward unit normal of the sagittal profile at θ, femoral frame.
    pub fn normal(theta: f64) -> Vector3<f64> {
        let n = JCurve::normal(theta);
        Vector3::new(0.0, n.x, n.y)
    }

    /// Half of the medio-lateral width (m).
    pub fn half_width(&self) -> f64 {
        self.shells
            .iter()
            .map(|s| s.x_range[0].abs().max(s.x_range[1].abs()))
            .fold(0.0, f64::max)
    }

    /// Shells as meshes (femoral frame, m), edges of about `edge` m; the cam last.
    pub fn meshes(&self, edge: f64) -> Result<Vec<SurfaceMesh>, DesignError> {
        let mut out = Vec::new();
        for (i, s) in self.shells.iter().enumerate() {
            let solid = SweptSolid {
                curve: &s.curve,
                profile: &s.profile,
                x_range: s.x_range,
                inner_depth: s.inner_depth,
            };
            out.push(solid.mesh(edge).map_err(|m| DesignError::Geometry {
                part: format!("femoral shell {i}"),
                message: m,
            })?);
        }
        if let Some(cam) = &self.cam {
            let axis_point = self.cam_axis_point(cam);
            // The middle narrows to the bar over conical shoulders as long as the step.
            let middle = cam.contact_half_length;
            let taper = cam.radius - cam.bar_radius;
            let solid = RevolutionSolid {
                base_centre: axis_point - Vector3::x() * cam.half_length,
                axis: Vector3::x(),
                profile: vec![
                    (0.0, 2.0 * cam.half_length),
                    (cam.bar_radius, 2.0 * cam.half_length),
                    (cam.bar_radius, cam.half_length + middle + taper),
                    (cam.radius, cam.half_length + middle),
                    (cam.radius, cam.half_length - middle),
                    (cam.bar_radius, cam.half_length - middle - taper),
                    (cam.bar_radius, 0.0),
                ],
            };
            let segments = ((std::f64::consts::TAU * cam.radius / edge).ceil() as usize).max(12);
            out.push(solid.mesh(segments).map_err(|m| DesignError::Geometry {
                part: "femoral cam".into(),
                message: m,
            })?);
        }
        Ok(out)
    }
}
