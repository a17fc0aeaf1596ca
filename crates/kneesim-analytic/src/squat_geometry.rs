//! The seven anthropometric quantities of the analytical-kinetical model at one flexion angle.

use serde::{Deserialize, Serialize};

use crate::{Fekete2013Parameters, FlexionAngle};

/// The values of the seven Table 3.6 quantities at one knee flexion angle (Fekete 2013 thesis,
/// Table 3.3 definitions). Angles are stored in radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SquatGeometry {
    /// λ1 = l1/l10: length of the tibial axis cut off by the line of action of BW, over the
    /// tibia length (-).
    pub lambda1: f64,
    /// λ3 = l3/l30: length of the femoral axis cut off by the line of action of BW, over the
    /// femur length (-).
    pub lambda3: f64,
    /// β: angle between the tibial axis and the patellar tendon (rad).
    pub beta_rad: f64,
    /// φ = γ/α: ratio of the tibia-to-BW-line angle γ to the flexion angle α (-).
    pub phi: f64,
    /// λt = lt/l10: moment arm of the tibial tuberosity over the tibia length (-).
    pub lambda_t: f64,
    /// λp = lp/l10: patellar tendon length over the tibia length (-).
    pub lambda_p: f64,
    /// λf = lf/l30: moment arm of the quadriceps line of action over the femur length (-).
    pub lambda_f: f64,
}

impl SquatGeometry {
    /// The nominal geometry at `flexion`: each Table 3.6 fit `C1 + C2·α` (α in degrees),
    /// β converted from degrees to radians.
    #[must_use]
    pub fn nominal(parameters: &Fekete2013Parameters, flexion: FlexionAngle) -> Self {
        Self {
            lambda1: parameters.lambda1.value_at(flexion),
            lambda3: parameters.lambda3.value_at(flexion),
            beta_rad: parameters.beta_deg.value_at(flexion).to_radians(),
            phi: parameters.phi.value_at(flexion),
            lambda_t: parameters.lambda_t.value_at(flexion),
            lambda_p: parameters.lambda_p.value_at(flexion),
            lambda_f: parameters.lambda_f.value_at(flexion),
        }
    }

    /// Whether all seven values are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        [
            self.lambda1,
            self.lambda3,
            self.beta_rad,
            self.phi,
            self.lambda_t,
            self.lambda_p,
            self.lambda_f,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    /// Whether the geometry is physically admissible: all λ positive (they are ratios of
    /// lengths) and `0 ≤ φ ≤ 1` (so that γ = φ·α and δ = α − γ are both in `[0, α]`, i.e. the
    /// line of action of BW lies between the femoral and tibial axes as in thesis Fig. 3.4).
    #[must_use]
    pub fn is_admissible(&self) -> bool {
        self.is_finite()
            && self.lambda1 > 0.0
            && self.lambda3 > 0.0
            && self.lambda_t > 0.0
            && self.lambda_p > 0.0
            && self.lambda_f > 0.0
            && (0.0..=1.0).contains(&self.phi)
    }
}
