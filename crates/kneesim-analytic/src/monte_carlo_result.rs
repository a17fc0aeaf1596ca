//! The Monte Carlo bands of the four forces at one angle.

use serde::{Deserialize, Serialize};

use crate::{Fekete2013Forces, Force, ForceBand};

/// Monte Carlo bands of Fq, Fpt, Fpf, Ftf at one flexion angle, from [`crate::MonteCarlo::at`].
///
/// Samples whose parameter set is inadmissible (a λ ≤ 0, φ outside `[0, 1]`) or makes an
/// equation singular (the Eq. 3.3 denominator `λp·sinβ + λt·cosβ ≤ 0`: a patellar tendon
/// that would push) are rejected; `accepted` of `samples` remain, so the bands are conditional
/// on a physically possible geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloResult {
    /// Knee flexion angle (°).
    pub flexion_deg: f64,
    /// Samples drawn.
    pub samples: usize,
    /// Samples accepted.
    pub accepted: usize,
    /// Lower quantile of the bands.
    pub lower_quantile: f64,
    /// Upper quantile of the bands.
    pub upper_quantile: f64,
    /// The nominal forces.
    pub nominal: Fekete2013Forces,
    /// Quadriceps tendon force band (BW).
    pub fq: ForceBand,
    /// Patellar tendon force band (BW).
    pub fpt: ForceBand,
    /// Patellofemoral compression force band (BW).
    pub fpf: ForceBand,
    /// Tibiofemoral compression force band (BW).
    pub ftf: ForceBand,
}

impl MonteCarloResult {
    /// The band of `force`.
    #[must_use]
    pub fn band(&self, force: Force) -> &ForceBand {
        match force {
            Force::Quadriceps => &self.fq,
            Force::PatellarTendon => &self.fpt,
            Force::Patellofemoral => &self.fpf,
            Force::Tibiofemoral => &self.ftf,
        }
    }

    /// Fraction of samples rejected as inadmissible or singular.
    #[must_use]
    pub fn rejected_fraction(&self) -> f64 {
        (self.samples - self.accepted) as f64 / self.samples as f64
    }
}
