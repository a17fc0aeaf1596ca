//! Parameters of the standard-squat model of Mason et al. (2008): Table 2.2 of the thesis.

use serde::{Deserialize, Serialize};

use crate::{AnalyticError, CubicFit};

/// Parameters of the standard squat of Mason et al. 2008 (J. J. Mason et al., *Patellofemoral
/// joint forces*, J. Biomech. 2008), as restated in Fekete 2013 thesis §2.2.4, by default the
/// cubic fits of **Table 2.2**, `f(α) = C1 + C2·α + C3·α² + C4·α³`, α in degrees:
///
/// | field | quantity | C1 | C2 | C3 | C4 | SD |
/// |---|---|---|---|---|---|---|
/// | `g` | g(α) = Fpt/Fq (-) (Van Eijden et al. 1986, Eq. 2.7) | 1.102 | −2.21e−3 | −1.49e−4 | 1.14e−6 | 0.1 |
/// | `k` | k(α) = Fpf/Fq (-) (Van Eijden et al. 1986, Eq. 2.8) | 0.486 | 1.32e−2 | −1.15e−4 | 3.35e−7 | 0.1 |
/// | `l_eff_m` | L_eff(α), effective quadriceps moment arm (m) | 0.046 | 2.8e−4 | −1.3e−5 | 8e−8 | N/A |
///
/// Table 2.2 heads the L_eff row "(mm)", but its coefficients (C1 = 0.046) are metres: 46 mm
/// is a realistic quadriceps moment arm, 0.046 mm is not. They are used as metres.
///
/// `femur_length_m` is l30 of Eq. 2.4–2.5, 0.45 m in Mason et al.'s calculations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Mason2008Parameters {
    /// g(α) = Fpt/Fq (-).
    pub g: CubicFit,
    /// k(α) = Fpf/Fq (-).
    pub k: CubicFit,
    /// L_eff(α) (m).
    pub l_eff_m: CubicFit,
    /// Femur length l30 (m).
    pub femur_length_m: f64,
}

impl Default for Mason2008Parameters {
    fn default() -> Self {
        Self {
            g: CubicFit::new(1.102, -2.21e-3, -1.49e-4, 1.14e-6, Some(0.1)),
            k: CubicFit::new(0.486, 1.32e-2, -1.15e-4, 3.35e-7, Some(0.1)),
            l_eff_m: CubicFit::new(0.046, 2.8e-4, -1.3e-5, 8e-8, None),
            femur_length_m: 0.45,
        }
    }
}

impl Mason2008Parameters {
    /// Checks that all fits are finite and l30 is a positive length.
    ///
    /// # Errors
    /// [`AnalyticError::InvalidParameter`] naming the offending field.
    pub fn validate(&self) -> Result<(), AnalyticError> {
        for (name, fit) in [("g", &self.g), ("k", &self.k), ("l_eff_m", &self.l_eff_m)] {
            if !fit.is_valid() {
                return Err(AnalyticError::InvalidParameter {
                    name,
                    value: fit.c1,
                    reason: "cubic coefficients must be finite (SD finite, non-negative)",
                });
            }
        }
        if !(self.femur_length_m.is_finite() && self.femur_length_m > 0.0) {
            return Err(AnalyticError::InvalidParameter {
                name: "femur_length_m",
                value: self.femur_length_m,
                reason: "must be a positive finite length in metres",
            });
        }
        Ok(())
    }
}
