//! [`ContactPoint`] and [`ContactSet`]: recorded contact between two bodies.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// One solver contact point between a femoral surface and the other body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Contact point in the world, midway between the two surface points (m).
    pub world: Point3<f64>,
    /// The femoral surface point in the femur's local (model) frame (m).
    pub on_femur: Point3<f64>,
    /// The other body's surface point in that body's local (model) frame (m).
    pub on_other: Point3<f64>,
    /// Unit contact normal in the world, pointing from the other body to the femur (the
    /// direction of the normal force on the femur).
    pub normal: Vector3<f64>,
    /// Normal force magnitude (N, ≥ 0).
    #[serde(alias = "normal_force")]
    pub normal_force_n: f64,
    /// Friction force on the femur (N, world, tangent to the contact).
    #[serde(alias = "friction_force")]
    pub friction_force_n: Vector3<f64>,
    /// Penetration depth (m, > 0 when the surfaces overlap, < 0 for a gap).
    #[serde(alias = "penetration")]
    pub penetration_m: f64,
}

/// The loaded patch of a compliant (elastic-foundation) contact at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactPatch {
    /// Area of the surface elements under pressure (m²).
    pub area_m2: f64,
    /// Largest element pressure (Pa).
    pub peak_pressure_pa: f64,
    /// Normal force over the loaded area (Pa).
    pub mean_pressure_pa: f64,
    /// Surface elements under pressure.
    pub loaded_elements: usize,
}

/// All contact points of one collider pair (e.g. the medial compartment) at one instant.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactSet {
    /// Individual solver contacts (rigid contact), or the one centre-of-pressure point carrying
    /// the whole load (compliant contact).
    pub points: Vec<ContactPoint>,
    /// The pressure patch, for compliant contact (absent for rigid contact).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub patch: Option<ContactPatch>,
}

impl ContactSet {
    /// Total force on the femur: normal plus friction (N, world).
    pub fn total_force(&self) -> Vector3<f64> {
        self.points
            .iter()
            .map(|p| p.normal * p.normal_force_n + p.friction_force_n)
            .sum()
    }

    /// Sum of the normal-force magnitudes (N).
    pub fn normal_force(&self) -> f64 {
        self.points.iter().map(|p| p.normal_force_n).sum()
    }

    /// Sum of the friction-force magnitudes (N).
    pub fn friction_force(&self) -> f64 {
        self.points.iter().map(|p| p.friction_force_n.norm()).sum()
    }

    /// Largest penetration (m; negative if all points have a gap; 0 if there are none).
    pub fn max_penetration(&self) -> f64 {
        self.points
            .iter()
            .map(|p| p.penetration_m)
            .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))))
            .unwrap_or(0.0)
    }

    /// The contact point of the compartment: the normal-force-weighted centroid of the points
    /// that carry force (world, m); with a single loaded point, that point; `None` when no point
    /// carries force.
    pub fn centroid(&self) -> Option<Point3<f64>> {
        self.weighted(|p| p.world.coords)
    }

    /// Normal-force-weighted centroid of the femoral surface points (femur frame).
    pub fn centroid_on_femur(&self) -> Option<Point3<f64>> {
        self.weighted(|p| p.on_femur.coords)
    }

    /// Normal-force-weighted centroid of the other body's surface points (its frame).
    pub fn centroid_on_other(&self) -> Option<Point3<f64>> {
        self.weighted(|p| p.on_other.coords)
    }

    /// Normal-force-weighted mean normal (unit), `None` without force.
    pub fn mean_normal(&self) -> Option<Vector3<f64>> {
        let n: Vector3<f64> = self
            .points
            .iter()
            .map(|p| p.normal * p.normal_force_n)
            .sum();
        n.try_normalize(1e-12)
    }

    fn weighted(&self, f: impl Fn(&ContactPoint) -> Vector3<f64>) -> Option<Point3<f64>> {
        let w: f64 = self.normal_force();
        (w > 0.0).then(|| {
            Point3::from(
                self.points
                    .iter()
                    .map(|p| f(p) * p.normal_force_n)
                    .sum::<Vector3<f64>>()
                    / w,
            )
        })
    }
}
