//! [`ForceElementState`]: a recorded spring, tendon or ligament.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// State of a force element (quadriceps, patellar tendon, ligament) at one instant. For the
/// quadriceps, which wraps over the femur, `from`–`to` is the free end of its path (`from`
/// where it leaves the femur) and `length` the length of the whole path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceElementState {
    /// First attachment in the world (m), or where a wrapping path leaves its wrap.
    pub from: Point3<f64>,
    /// Second attachment in the world (m).
    pub to: Point3<f64>,
    /// Current length (m).
    #[serde(alias = "length")]
    pub length_m: f64,
    /// Rate of lengthening (m/s).
    #[serde(alias = "rate")]
    pub rate_m_s: f64,
    /// Rest (slack) length (m); for an inextensible tendon its fixed length.
    #[serde(alias = "rest_length")]
    pub rest_length_m: f64,
    /// Tension (N, ≥ 0 pulls the attachments together).
    #[serde(alias = "force")]
    pub force_n: f64,
}
