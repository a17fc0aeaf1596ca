//! [`JointAngles`]: the six Grood & Suntay joint coordinates of the knee at one instant.

use serde::{Deserialize, Serialize};

/// Grood & Suntay (1983) joint coordinates of the tibia relative to the femur (rad, m).
///
/// Axes: e1 = femoral flexion axis (fixed in the femur, towards +x of the model, the subject's
/// left), e3 = tibial long axis (fixed in the tibia, ankle → plateau), e2 = e1 × e3 (floating,
/// anterior). Angle signs are clinical and side-independent (the side's medial sign is applied).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointAngles {
    /// Flexion about e1 (rad, + = flexion): angle from the femoral anterior axis to e2.
    pub flexion: f64,
    /// Adduction (varus, +) / abduction (valgus, −) (rad): `asin(−e1·e3)` times the medial sign.
    pub adduction: f64,
    /// Internal (+) / external (−) tibial rotation about e3 (rad): angle from e2 to the tibial
    /// anterior axis, times the medial sign.
    pub internal_rotation: f64,
    /// Medial shift of the tibial origin (plateau centre) from the femoral origin (knee centre)
    /// along e1 (m, + = medial).
    pub medial_shift: f64,
    /// Anterior drawer of the tibial origin along e2 (m, + = anterior).
    pub anterior_drawer: f64,
    /// Height of the femoral origin above the tibial origin along e3 (m); grows when the joint
    /// distracts.
    pub distraction: f64,
}
