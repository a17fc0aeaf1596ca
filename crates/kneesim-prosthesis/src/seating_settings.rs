//! [`SeatingSettings`]: the parameters of the seating search.

use serde::{Deserialize, Serialize};

/// Settings of the seating search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SeatingSettings {
    /// Knee flexion of the start pose (degrees, at this boundary); the thesis starts at 20°. (default: 20°)
    pub flexion_deg: f64,
    /// Gap left between touching surfaces (m): touching without penetration. (default: 1e-6 m)
    pub contact_gap: f64,
    /// Antero-posterior search range of the femur on the tibia, ± (m). (default: 0.02 m)
    pub ap_range: f64,
    /// Varus–valgus search range, ± (degrees). (default: 4°)
    pub roll_range_deg: f64,
    /// Search range of the patella along the trochlea, ± (degrees about the flexion axis). (default: 90°)
    pub patella_range_deg: f64,
    /// Search range of the patella's equilibrium tilt about its dome apex, ± (degrees). (default: 80°)
    pub patella_tilt_range_deg: f64,
}

impl Default for SeatingSettings {
    fn default() -> Self {
        Self {
            flexion_deg: 20.0,
            contact_gap: 1e-6,
            ap_range: 0.02,
            roll_range_deg: 4.0,
            patella_range_deg: 90.0,
            patella_tilt_range_deg: 80.0,
        }
    }
}
