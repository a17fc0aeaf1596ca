//! Sensitivity of the four forces to one Table 3.6 quantity.

use serde::{Deserialize, Serialize};

use crate::{ForceValues, Parameter};

/// Sensitivity of Fq, Fpt, Fpf, Ftf to one quantity of Table 3.6 at one angle, from
/// [`crate::SensitivityAnalysis::at`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParameterSensitivity {
    /// The quantity.
    pub parameter: Parameter,
    /// Its nominal value at this angle, in Table 3.6 units (β in degrees).
    pub value: f64,
    /// Its Table 3.6 standard deviation (β in degrees).
    pub sd: f64,
    /// Partial derivatives `∂F/∂p` [BW per unit of p; per degree for β].
    pub derivative: ForceValues,
    /// `∂F/∂p · SD_p`: first-order change of each force for a one-SD change of p (BW).
    pub per_sd: ForceValues,
    /// Elasticities `(p/F)·∂F/∂p` (-) (% change of F per % change of p); `None` where a force
    /// is zero (at 0° flexion).
    pub elasticity: Option<ForceValues>,
}
