//! [`PressureMap`]: the contact pressure fields of a compliant-contact squat at one instant.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// One loaded surface element of a compliant contact: where it presses on the compliant
/// surface and how hard.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PressureElement {
    /// The point of the compliant surface (insert, patellar button) under the element (m, that
    /// body's local frame).
    pub on_surface: Point3<f64>,
    /// Pressure (Pa).
    pub pressure_pa: f64,
    /// The element's footprint on the compliant surface (m²).
    pub area_m2: f64,
    /// Outward unit normal of the compliant surface there (that body's frame).
    pub normal: Vector3<f64>,
    /// Index of the compliant surface's triangle under it (in that compartment's cropped
    /// articular mesh).
    pub triangle: u32,
}

/// Pressure fields of the medial and lateral tibial compartments and of the patellar button at
/// one instant of the squat.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PressureMap {
    /// Simulated time (s).
    #[serde(alias = "time")]
    pub time_s: f64,
    /// Knee flexion (°) the map was taken at.
    pub flexion_deg: f64,
    /// Medial tibial compartment (tibia frame).
    pub medial: Vec<PressureElement>,
    /// Lateral tibial compartment (tibia frame).
    pub lateral: Vec<PressureElement>,
    /// Patellar button (patella frame).
    pub patellofemoral: Vec<PressureElement>,
    /// The direction the patellar button's articular surface faces (patella frame, unit): the
    /// view direction of its map.
    pub patella_axis: Vector3<f64>,
}
