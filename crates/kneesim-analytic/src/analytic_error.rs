//! The crate's one error type.

/// Everything that can go wrong when evaluating the closed-form squat models.
///
/// The library never panics on user input: an angle outside the model's range, a parameter set
/// that makes an equation singular, or invalid Monte Carlo settings all come back as one of
/// these variants.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalyticError {
    /// The knee flexion angle is outside the applicability limit `0° ≤ α ≤ 120°` of the
    /// analytical-kinetical model (Fekete 2013 thesis, 1st thesis statement; Table 2.2 fits of
    /// Mason et al. 2008 are also only given over 0°–120°). The models do not extrapolate.
    #[error(
        "flexion angle {flexion_deg}° is outside the valid range {min_deg}°–{max_deg}° \
         (Fekete 2013 applicability limit); the model does not extrapolate"
    )]
    FlexionOutOfRange {
        /// The angle that was asked for (°).
        flexion_deg: f64,
        /// Lower end of the valid range (°).
        min_deg: f64,
        /// Upper end of the valid range (°).
        max_deg: f64,
    },

    /// An input that must be a finite number was NaN or infinite.
    #[error("{name} must be a finite number, got {value}")]
    NonFinite {
        /// Which input.
        name: &'static str,
        /// The offending value.
        value: f64,
    },

    /// A model parameter is outside the range where the equations make physical sense
    /// (for example a non-positive dimensionless thickness λf, or a negative femur length).
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },

    /// An equation is singular or unphysical for this geometry at this angle, e.g. the
    /// denominator `λp·sinβ + λt·cosβ` of Eq. 3.3 is not positive (the patellar tendon would
    /// have to push), or the effective moment arm `L_eff` of Mason et al. is not positive.
    #[error("{quantity} is undefined at {flexion_deg}° flexion: {reason}")]
    Singular {
        /// Which quantity could not be evaluated.
        quantity: &'static str,
        /// The flexion angle (°).
        flexion_deg: f64,
        /// Why.
        reason: &'static str,
    },

    /// The percentage difference `ΔK = (1 − K_non/K_std)·100` (Eq. 3.38 / 4.2) is undefined
    /// because the standard-squat value is zero or not finite (e.g. every force at 0° flexion).
    #[error(
        "percentage difference undefined: standard-squat value is {standard} \
         (non-standard {non_standard})"
    )]
    UndefinedPercentageDifference {
        /// `K_non-standard`.
        non_standard: f64,
        /// `K_standard`.
        standard: f64,
    },

    /// Settings of an evaluation (Monte Carlo sample count, quantiles, angle step, …) are
    /// invalid.
    #[error("invalid settings: {0}")]
    InvalidSettings(&'static str),
}
