//! [`JobOutput`]: what a squat job wrote and what it found.

use std::path::PathBuf;

use kneesim_squat::HealthProblem;

use crate::SquatOutcome;

/// How the squat of a job ended.
#[derive(Debug, Clone, PartialEq)]
pub enum JobStatus {
    /// The drive reached its final flexion, or the run its set duration.
    Complete,
    /// A health check stopped the squat; the outputs cover the squat up to there.
    Stopped {
        /// Simulated time of the stop (s).
        time_s: f64,
        /// Knee flexion at the stop (°).
        flexion_deg: f64,
        /// What the health check found.
        problem: HealthProblem,
    },
}

impl std::fmt::Display for JobStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            JobStatus::Complete => write!(f, "complete"),
            JobStatus::Stopped {
                time_s,
                flexion_deg,
                problem,
            } => write!(
                f,
                "stopped at t = {time_s:.4} s, flexion {flexion_deg:.1}°: {problem}"
            ),
        }
    }
}

/// A finished job: its output directory and the [`SquatOutcome`] written there (its fields
/// read through: `output.status`, `output.summary`, `output.analysis`, …).
#[derive(Debug, Clone)]
pub struct JobOutput {
    /// The output directory, complete.
    pub dir: PathBuf,
    /// What was simulated and written: status, settings, trajectory, the simulation's own
    /// summary (its wall-clock times went to `timing.json`, the rest into `summary.json`),
    /// the `summary.json` contents and the χ analysis.
    pub outcome: SquatOutcome,
}

impl JobOutput {
    /// The output of `outcome` written into `dir`.
    pub fn new(dir: PathBuf, outcome: SquatOutcome) -> Self {
        Self { dir, outcome }
    }
}

impl std::ops::Deref for JobOutput {
    type Target = SquatOutcome;

    fn deref(&self) -> &SquatOutcome {
        &self.outcome
    }
}
