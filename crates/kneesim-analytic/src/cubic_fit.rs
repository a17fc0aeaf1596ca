//! A cubic fit `f(α) = C1 + C2·α + C3·α² + C4·α³` (Table 2.2).

use serde::{Deserialize, Serialize};

use crate::FlexionAngle;

/// A cubic fit `f(α) = C1 + C2·α + C3·α² + C4·α³` of Fekete 2013 thesis, Table 2.2 (the
/// functions g, k and L_eff that Mason et al. 2008 take from Van Eijden et al. 1986 and
/// Salem & Powers 2001), with α the knee flexion angle **in degrees**.
///
/// `sd` is the standard deviation the table lists (0.1 for g and k, "N/A" for `L_eff`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CubicFit {
    /// `C1` (unit of f).
    pub c1: f64,
    /// `C2` [unit of f per degree].
    pub c2: f64,
    /// `C3` [unit of f per degree²].
    pub c3: f64,
    /// `C4` [unit of f per degree³].
    pub c4: f64,
    /// Standard deviation of the fitted data (unit of f), if the table gives one.
    #[serde(default)]
    pub sd: Option<f64>,
}

impl CubicFit {
    /// A cubic with coefficients `c1..c4` and an optional standard deviation.
    #[must_use]
    pub const fn new(c1: f64, c2: f64, c3: f64, c4: f64, sd: Option<f64>) -> Self {
        Self { c1, c2, c3, c4, sd }
    }

    /// `C1 + C2·α + C3·α² + C4·α³`, α in degrees as the fit is defined (unit of f).
    #[must_use]
    pub fn value_at(&self, flexion: FlexionAngle) -> f64 {
        let a = flexion.degrees();
        // Horner form.
        self.c1 + a * (self.c2 + a * (self.c3 + a * self.c4))
    }

    /// Whether all coefficients (and the SD, if present) are finite, and the SD is ≥ 0.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        [self.c1, self.c2, self.c3, self.c4]
            .iter()
            .all(|c| c.is_finite())
            && self.sd.is_none_or(|s| s.is_finite() && s >= 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluates_in_degrees() {
        // L_eff of Table 2.2 at 90°: 0.046 + 2.8e-4·90 − 1.3e-5·90² + 8e-8·90³
        //   = 0.046 + 0.0252 − 0.1053 + 0.05832 = 0.02422 m.
        let f = CubicFit::new(0.046, 2.8e-4, -1.3e-5, 8e-8, None);
        let v = f.value_at(FlexionAngle::from_degrees(90.0).unwrap());
        assert!((v - 0.02422).abs() < 1e-12);
        assert!(f.is_valid());
    }
}
