//! A linear fit `f(α) = C1 + C2·α` with the standard deviation of its data (Table 3.6).

use serde::{Deserialize, Serialize};

use crate::FlexionAngle;

/// A linear fit `f(α) = C1 + C2·α` of Fekete 2013 thesis, Table 3.6, where α is the knee
/// flexion angle **in degrees** (so `c2` is per degree), and `sd` is the standard deviation
/// the thesis lists for the fitted quantity (same unit as `f`).
///
/// The unit of `f` (and hence of `c1` and `sd`) depends on the quantity: dimensionless for
/// λ1, λ3, φ, λt, λp, λf; degrees for β. Constants have `c2 = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearFit {
    /// Intercept `C1` (unit of f).
    pub c1: f64,
    /// Slope `C2` [unit of f per degree of flexion].
    pub c2: f64,
    /// Standard deviation `SD` of the quantity (unit of f) (Table 3.6, column SD).
    pub sd: f64,
}

impl LinearFit {
    /// A fit `c1 + c2·α` with standard deviation `sd`.
    #[must_use]
    pub const fn new(c1: f64, c2: f64, sd: f64) -> Self {
        Self { c1, c2, sd }
    }

    /// A constant `c1` (slope zero) with standard deviation `sd`.
    #[must_use]
    pub const fn constant(c1: f64, sd: f64) -> Self {
        Self { c1, c2: 0.0, sd }
    }

    /// `C1 + C2·α`, α in degrees as the fit is defined (unit of f).
    #[must_use]
    pub fn value_at(&self, flexion: FlexionAngle) -> f64 {
        self.c1 + self.c2 * flexion.degrees()
    }

    /// Whether `c1`, `c2` and `sd` are all finite and `sd ≥ 0`.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.c1.is_finite() && self.c2.is_finite() && self.sd.is_finite() && self.sd >= 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluates_in_degrees() {
        // λ1 of Table 3.6 at 90°: 0.492 + 0.0024·90 = 0.708.
        let f = LinearFit::new(0.492, 0.0024, 0.15);
        let v = f.value_at(FlexionAngle::from_degrees(90.0).unwrap());
        assert!((v - 0.708).abs() < 1e-12);
        assert!(f.is_valid());
        assert!(!LinearFit::new(0.0, 0.0, -1.0).is_valid());
    }
}
