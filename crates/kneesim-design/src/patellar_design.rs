//! [`PatellarDesign`]: the patellar button of a parametric prosthesis.

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{DesignError, RevolutionSolid};

/// A dome-shaped patellar button: a spherical central dome blending tangentially into a
/// conical rim, on a short cylindrical edge. The tendon attachments on the bone behind it
/// follow `kneesim_prosthesis::PATELLA_POLE_DISTANCE` and `PATELLA_CENTRE_DEPTH`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PatellarDesign {
    /// Button radius (m); `docs/model.md` §3: diameter ≈ 38 mm.
    pub radius: f64,
    /// Total height from base to dome apex (m); ≈ 9.4 mm.
    pub height: f64,
    /// Radius of the central spherical dome (m); ≈ 19 mm.
    pub dome_radius: f64,
    /// Height of the cylindrical edge (m).
    pub edge_height: f64,
}

impl PatellarDesign {
    /// Radius where the sphere hands over to the tangent cone (m).
    fn dome_edge(&self) -> f64 {
        let (rd, h, a, te) = (self.dome_radius, self.height, self.radius, self.edge_height);
        let rim_t = |r1: f64| {
            let t1 = h - rd + (rd * rd - r1 * r1).sqrt();
            let slope = -r1 / (rd * rd - r1 * r1).sqrt();
            t1 + slope * (a - r1)
        };
        // rim_t decreases with r1; bisect for rim_t = edge height.
        let (mut lo, mut hi) = (0.0, a.min(rd) * 0.999);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if rim_t(mid) > te { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    }

    /// Height profile `(r, t)` from the apex to the base rim (m).
    pub fn profile(&self, rings: usize) -> Vec<(f64, f64)> {
        let (rd, h) = (self.dome_radius, self.height);
        let r1 = self.dome_edge();
        let t1 = h - rd + (rd * rd - r1 * r1).sqrt();
        let mut p: Vec<(f64, f64)> = (0..=rings)
            .map(|i| {
                let r = r1 * i as f64 / rings as f64;
                (r, h - rd + (rd * rd - r * r).sqrt())
            })
            .collect();
        let cone_steps = (rings / 2).max(2);
        for i in 1..=cone_steps {
            let f = i as f64 / cone_steps as f64;
            p.push((
                r1 + (self.radius - r1) * f,
                t1 + (self.edge_height - t1) * f,
            ));
        }
        p.push((self.radius, 0.0));
        p
    }

    /// The button as a mesh with its base centre at `base`, dome pointing along `axis`
    /// (unit, towards the femur), edges about `edge` m.
    pub fn mesh(
        &self,
        base: Point3<f64>,
        axis: Vector3<f64>,
        edge: f64,
    ) -> Result<SurfaceMesh, DesignError> {
        let rings = ((self.radius / edge).ceil() as usize).max(4);
        let segments = ((std::f64::consts::TAU * self.radius / edge).ceil() as usize).max(12);
        RevolutionSolid {
            base_centre: base,
            axis,
            profile: self.profile(rings),
        }
        .mesh(segments)
        .map_err(|m| DesignError::Geometry {
            part: "patellar button".into(),
            message: m,
        })
    }
}
