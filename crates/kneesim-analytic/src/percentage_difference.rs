//! The percentage difference ΔK of the thesis (Eq. 3.38 = Eq. 4.2).

use crate::AnalyticError;

/// Percentage difference of a quantity between the two squats, Fekete 2013 thesis Eq. 3.38
/// (= Eq. 4.2): `ΔK = (1 − K_non-standard / K_standard)·100` (%).
///
/// Positive when the non-standard (moving centre of gravity) value is smaller.
///
/// # Errors
/// [`AnalyticError::UndefinedPercentageDifference`] if `standard` is zero or either value is
/// not finite (all forces vanish at 0° flexion, so ΔK is undefined there).
pub fn percentage_difference(non_standard: f64, standard: f64) -> Result<f64, AnalyticError> {
    if !(non_standard.is_finite() && standard.is_finite()) || standard == 0.0 {
        return Err(AnalyticError::UndefinedPercentageDifference {
            non_standard,
            standard,
        });
    }
    Ok((1.0 - non_standard / standard) * 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formula_and_errors() {
        assert!((percentage_difference(0.8, 1.0).unwrap() - 20.0).abs() < 1e-12);
        assert!((percentage_difference(1.5, 1.0).unwrap() + 50.0).abs() < 1e-12);
        assert!(percentage_difference(0.0, 0.0).is_err());
        assert!(percentage_difference(f64::NAN, 1.0).is_err());
    }
}
