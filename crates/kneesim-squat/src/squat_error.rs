//! [`SquatError`]: why a squat could not be set up or did not finish.

use kneesim_prosthesis::ProsthesisError;
use kneesim_trajectory::{HealthProblem, Trajectory};

/// A squat that could not be set up, or whose health check stopped it.
#[derive(Debug, thiserror::Error)]
pub enum SquatError {
    /// The settings could not be read (unknown key, wrong type).
    #[error("invalid squat settings: {0}")]
    Settings(String),
    /// A numeric setting is NaN, infinite or outside its valid range.
    #[error(
        "squat setting {name} = {value} is outside its valid range [{min}, {max}]{}; set it within the range in the [squat] table",
        if value.is_finite() { "" } else { " (not a finite number)" }
    )]
    SettingOutOfRange {
        /// Setting name as in the `[squat]` table, with its unit (`initial_flexion_deg`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
    /// A count setting is zero where at least one is needed.
    #[error(
        "squat setting {name} = 0 must be at least 1; set it to a positive integer in the [squat] table"
    )]
    SettingZero {
        /// Setting name.
        name: &'static str,
    },
    /// The prosthesis could not be seated or checked.
    #[error(transparent)]
    Prosthesis(#[from] ProsthesisError),
    /// The rapier scene could not be built.
    #[error("cannot build the simulation: {0}")]
    Build(String),
    /// A health check failed; the partial trajectory up to that instant is kept for diagnosis.
    #[error("simulation stopped at t = {time:.4} s, flexion {flexion_deg:.1}°: {problem}")]
    Unhealthy {
        /// Simulated time (s).
        time: f64,
        /// Knee flexion at that time (°).
        flexion_deg: f64,
        /// What went wrong.
        problem: HealthProblem,
        /// Everything recorded until then.
        trajectory: Box<Trajectory>,
    },
    /// The caller's cancel flag was raised ([`SquatSimulation::run_cancellable`](crate::SquatSimulation::run_cancellable)):
    /// a Ctrl-C in a notebook, a GUI's stop button.
    #[error("squat cancelled at t = {time_s:.4} s, flexion {flexion_deg:.1}°")]
    Cancelled {
        /// Simulated time (s).
        time_s: f64,
        /// Knee flexion at that time (°).
        flexion_deg: f64,
    },
}
