//! [`SquatError`]: why a squat could not be set up or did not finish.

use kneesim_prosthesis::ProsthesisError;
use kneesim_trajectory::Trajectory;

/// A squat that could not be set up, or whose health check stopped it.
#[derive(Debug, thiserror::Error)]
pub enum SquatError {
    /// A setting is out of range or unreadable.
    #[error("invalid squat settings: {0}")]
    Settings(String),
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
        problem: String,
        /// Everything recorded until then.
        trajectory: Box<Trajectory>,
    },
}
