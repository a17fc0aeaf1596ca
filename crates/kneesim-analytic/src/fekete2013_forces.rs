//! The result of evaluating the analytical-kinetical model at one angle.

use serde::{Deserialize, Serialize};

use crate::{ForceValues, SquatGeometry};

/// Forces of the non-standard squat (moving centre of gravity) at one knee flexion angle,
/// Fekete 2013 thesis §3.3.4, all per body weight (BW), with the intermediate angles.
///
/// Computed by [`crate::Fekete2013Squat::forces`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fekete2013Forces {
    /// Knee flexion angle α (°).
    pub flexion_deg: f64,
    /// The Table 3.6 quantities used.
    pub geometry: SquatGeometry,
    /// γ = φ·α: angle between the tibial axis and the line of action of BW (rad).
    pub gamma_rad: f64,
    /// δ = α − γ: angle between the femoral axis and the line of action of BW (rad).
    pub delta_rad: f64,
    /// φ_tf: angle between the tibial axis and the tibiofemoral force, Eq. 3.6 (rad)
    /// (the thesis writes it φ; named `phi_tf` here to keep it apart from φ = γ/α).
    pub phi_tf_rad: f64,
    /// Patellar tendon force `Fpt/BW`, Eq. 3.3 (BW).
    pub fpt_bw: f64,
    /// Tibiofemoral compression force `Ftf/BW`, Eq. 3.7 (BW).
    pub ftf_bw: f64,
    /// Quadriceps tendon force `Fq/BW`, Eq. 3.9 (ψ = 0) (BW).
    pub fq_bw: f64,
    /// Patellofemoral compression force `Fpf/BW`, Eq. 3.12 (BW).
    pub fpf_bw: f64,
}

impl Fekete2013Forces {
    /// The four forces (BW).
    #[must_use]
    pub fn values(&self) -> ForceValues {
        ForceValues {
            fq: self.fq_bw,
            fpt: self.fpt_bw,
            fpf: self.fpf_bw,
            ftf: self.ftf_bw,
        }
    }
}
