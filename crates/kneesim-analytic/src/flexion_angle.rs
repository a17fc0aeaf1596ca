//! The validated knee flexion angle α.

use crate::AnalyticError;

/// Knee flexion angle α, validated to lie in the model's applicability range
/// `0° ≤ α ≤ 120°` (Fekete 2013 thesis, 1st thesis statement and §4.1.2).
///
/// Degrees are used only at the boundary ([`FlexionAngle::from_degrees`],
/// [`FlexionAngle::degrees`]); trigonometry inside the crate uses [`FlexionAngle::radians`].
/// The Table 3.6 and Table 2.2 fits are, by their definition in the thesis, polynomials in α
/// *expressed in degrees*; they read [`FlexionAngle::degrees`].
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct FlexionAngle {
    degrees: f64,
    radians: f64,
}

impl FlexionAngle {
    /// Lower end of the valid range (°).
    pub const MIN_DEG: f64 = 0.0;
    /// Upper end of the valid range (°) (thesis: "Applicability limit of the model:
    /// 0° ≤ α ≤ 120°").
    pub const MAX_DEG: f64 = 120.0;

    /// Validates a flexion angle given in degrees.
    ///
    /// # Errors
    /// [`AnalyticError::NonFinite`] for NaN/∞, [`AnalyticError::FlexionOutOfRange`] outside
    /// `[0°, 120°]`.
    pub fn from_degrees(flexion_deg: f64) -> Result<Self, AnalyticError> {
        if !flexion_deg.is_finite() {
            return Err(AnalyticError::NonFinite {
                name: "flexion_deg",
                value: flexion_deg,
            });
        }
        if !(Self::MIN_DEG..=Self::MAX_DEG).contains(&flexion_deg) {
            return Err(AnalyticError::FlexionOutOfRange {
                flexion_deg,
                min_deg: Self::MIN_DEG,
                max_deg: Self::MAX_DEG,
            });
        }
        Ok(Self {
            degrees: flexion_deg,
            radians: flexion_deg.to_radians(),
        })
    }

    /// Validates a flexion angle given in radians (same range, `0 ≤ α ≤ 2π/3`).
    ///
    /// # Errors
    /// As [`FlexionAngle::from_degrees`].
    pub fn from_radians(flexion_rad: f64) -> Result<Self, AnalyticError> {
        if !flexion_rad.is_finite() {
            return Err(AnalyticError::NonFinite {
                name: "flexion_rad",
                value: flexion_rad,
            });
        }
        Self::from_degrees(flexion_rad.to_degrees()).map(|a| Self {
            degrees: a.degrees,
            radians: flexion_rad,
        })
    }

    /// The angle in radians.
    #[must_use]
    pub fn radians(self) -> f64 {
        self.radians
    }

    /// The angle in degrees (the unit of the thesis's fits and tables), exactly as given to
    /// [`FlexionAngle::from_degrees`].
    #[must_use]
    pub fn degrees(self) -> f64 {
        self.degrees
    }

    /// Angles from `start_deg` to `end_deg` inclusive every `step_deg` (the last one is
    /// `end_deg` even if the step does not divide the span). Used for tables and plots.
    ///
    /// # Errors
    /// [`AnalyticError::InvalidSettings`] if `step_deg` is not positive and finite or
    /// `end_deg < start_deg`; range errors as [`FlexionAngle::from_degrees`] for the ends.
    pub fn sweep(start_deg: f64, end_deg: f64, step_deg: f64) -> Result<Vec<Self>, AnalyticError> {
        if !(step_deg.is_finite() && step_deg > 0.0) {
            return Err(AnalyticError::InvalidSettings(
                "angle step must be a positive finite number of degrees",
            ));
        }
        let start = Self::from_degrees(start_deg)?;
        let end = Self::from_degrees(end_deg)?;
        if end_deg < start_deg {
            return Err(AnalyticError::InvalidSettings(
                "sweep end angle must not be below its start angle",
            ));
        }
        let span = end_deg - start_deg;
        let steps = (span / step_deg + 1e-9).floor();
        if steps > 1.0e6 {
            return Err(AnalyticError::InvalidSettings(
                "angle step too small: more than a million angles",
            ));
        }
        // `steps` is a small non-negative integer here.
        let n = steps as usize;
        let mut out = Vec::with_capacity(n + 2);
        out.push(start);
        for i in 1..=n {
            let deg = start_deg + i as f64 * step_deg;
            if deg < end_deg - 1e-9 {
                out.push(Self::from_degrees(deg)?);
            }
        }
        if span > 0.0 {
            out.push(end);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_is_enforced() {
        assert!(FlexionAngle::from_degrees(0.0).is_ok());
        assert!(FlexionAngle::from_degrees(120.0).is_ok());
        assert!(matches!(
            FlexionAngle::from_degrees(-0.1),
            Err(AnalyticError::FlexionOutOfRange { .. })
        ));
        assert!(matches!(
            FlexionAngle::from_degrees(120.001),
            Err(AnalyticError::FlexionOutOfRange { .. })
        ));
        assert!(matches!(
            FlexionAngle::from_degrees(f64::NAN),
            Err(AnalyticError::NonFinite { .. })
        ));
        assert!(FlexionAngle::from_radians(3.0).is_err());
    }

    #[test]
    fn degrees_radians_round_trip() {
        let a = FlexionAngle::from_degrees(90.0).unwrap();
        assert!((a.radians() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(a.degrees(), 90.0);
        assert_eq!(FlexionAngle::from_degrees(30.0).unwrap().degrees(), 30.0);
    }

    #[test]
    fn sweep_includes_both_ends() {
        let s = FlexionAngle::sweep(0.0, 120.0, 10.0).unwrap();
        assert_eq!(s.len(), 13);
        assert!((s[12].degrees() - 120.0).abs() < 1e-12);
        let s = FlexionAngle::sweep(0.0, 120.0, 50.0).unwrap();
        let d: Vec<f64> = s.iter().map(|a| a.degrees().round()).collect();
        assert_eq!(d, vec![0.0, 50.0, 100.0, 120.0]);
        assert_eq!(FlexionAngle::sweep(30.0, 30.0, 1.0).unwrap().len(), 1);
        assert!(FlexionAngle::sweep(0.0, 120.0, 0.0).is_err());
        assert!(FlexionAngle::sweep(0.0, 130.0, 1.0).is_err());
        assert!(FlexionAngle::sweep(60.0, 30.0, 1.0).is_err());
    }
}
