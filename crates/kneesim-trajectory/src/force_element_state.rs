//! [`ForceElementState`]: a recorded spring, tendon or ligament.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// State of a two-point force element (quadriceps, patellar tendon, ligament) at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceElementState {
    /// First attachment in the world (m).
    pub from: Point3<f64>,
    /// Second attachment in the world (m).
    pub to: Point3<f64>,
    /// Current length (m).
    pub length: f64,
    /// Rate of lengthening (m/s).
    pub rate: f64,
    /// Rest (slack) length (m); for an inextensible tendon its fixed length.
    pub rest_length: f64,
    /// Tension (N, ≥ 0 pulls the attachments together).
    pub force: f64,
}
