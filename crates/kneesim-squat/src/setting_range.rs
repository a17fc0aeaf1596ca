//! [`SettingRange`]: a setting's valid range, and [`check_ranges`].

use crate::SquatError;

/// A setting's name, value and valid range (min, max).
pub(crate) type SettingRange = (&'static str, f64, f64, f64);

/// The first setting that is not finite or outside its range.
pub(crate) fn check_ranges(ranges: &[SettingRange]) -> Result<(), SquatError> {
    for &(name, value, min, max) in ranges {
        if !(value.is_finite() && value >= min && value <= max) {
            return Err(SquatError::SettingOutOfRange {
                name,
                value,
                min,
                max,
            });
        }
    }
    Ok(())
}
