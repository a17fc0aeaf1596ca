//! Names of the seven Table 3.6 quantities, for sensitivities and uncertainty.

use serde::{Deserialize, Serialize};

use crate::{Fekete2013Parameters, LinearFit, SquatGeometry};

/// One of the seven quantities of Table 3.6 (Fekete 2013 thesis) that enter the
/// analytical-kinetical model. Perturbations and sensitivities are expressed in the unit of
/// the table: dimensionless for the λ's and φ, **degrees** for β.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Parameter {
    /// λ1(α) (-).
    Lambda1,
    /// λ3(α) (-).
    Lambda3,
    /// β(α) (°).
    Beta,
    /// φ(α) = γ/α (-).
    Phi,
    /// λt (-).
    LambdaT,
    /// λp (-).
    LambdaP,
    /// λf (-).
    LambdaF,
}

impl Parameter {
    /// All seven, in Table 3.6 order.
    pub const ALL: [Parameter; 7] = [
        Parameter::Lambda1,
        Parameter::Lambda3,
        Parameter::Beta,
        Parameter::Phi,
        Parameter::LambdaT,
        Parameter::LambdaP,
        Parameter::LambdaF,
    ];

    /// Short ASCII name (`lambda1`, `beta_deg`, …), as used in CSV headers.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Lambda1 => "lambda1",
            Parameter::Lambda3 => "lambda3",
            Parameter::Beta => "beta_deg",
            Parameter::Phi => "phi",
            Parameter::LambdaT => "lambda_t",
            Parameter::LambdaP => "lambda_p",
            Parameter::LambdaF => "lambda_f",
        }
    }

    /// The thesis symbol (`λ1`, `β`, …).
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Parameter::Lambda1 => "λ1",
            Parameter::Lambda3 => "λ3",
            Parameter::Beta => "β",
            Parameter::Phi => "φ",
            Parameter::LambdaT => "λt",
            Parameter::LambdaP => "λp",
            Parameter::LambdaF => "λf",
        }
    }

    /// Unit of the quantity in Table 3.6 (`"-"` or `"deg"`).
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::Beta => "deg",
            _ => "-",
        }
    }

    /// The Table 3.6 fit of this quantity in `parameters`.
    #[must_use]
    pub fn fit(self, parameters: &Fekete2013Parameters) -> &LinearFit {
        match self {
            Parameter::Lambda1 => &parameters.lambda1,
            Parameter::Lambda3 => &parameters.lambda3,
            Parameter::Beta => &parameters.beta_deg,
            Parameter::Phi => &parameters.phi,
            Parameter::LambdaT => &parameters.lambda_t,
            Parameter::LambdaP => &parameters.lambda_p,
            Parameter::LambdaF => &parameters.lambda_f,
        }
    }

    /// The value of this quantity in `geometry`, in Table 3.6 units (β in degrees).
    #[must_use]
    pub fn value(self, geometry: &SquatGeometry) -> f64 {
        match self {
            Parameter::Lambda1 => geometry.lambda1,
            Parameter::Lambda3 => geometry.lambda3,
            Parameter::Beta => geometry.beta_rad.to_degrees(),
            Parameter::Phi => geometry.phi,
            Parameter::LambdaT => geometry.lambda_t,
            Parameter::LambdaP => geometry.lambda_p,
            Parameter::LambdaF => geometry.lambda_f,
        }
    }

    /// `geometry` with this quantity shifted by `delta` in Table 3.6 units (β in degrees).
    #[must_use]
    pub fn shifted(self, geometry: &SquatGeometry, delta: f64) -> SquatGeometry {
        let mut g = *geometry;
        match self {
            Parameter::Lambda1 => g.lambda1 += delta,
            Parameter::Lambda3 => g.lambda3 += delta,
            Parameter::Beta => g.beta_rad += delta.to_radians(),
            Parameter::Phi => g.phi += delta,
            Parameter::LambdaT => g.lambda_t += delta,
            Parameter::LambdaP => g.lambda_p += delta,
            Parameter::LambdaF => g.lambda_f += delta,
        }
        g
    }
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}
