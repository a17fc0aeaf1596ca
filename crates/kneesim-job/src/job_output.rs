//! [`JobOutput`]: what a squat job wrote and what it found.

use std::path::PathBuf;

use kneesim_report::ReportSummary;
use kneesim_slideroll::SlideRollAnalysis;
use kneesim_squat::{HealthProblem, RunSummary, SquatSettings};
use kneesim_trajectory::Trajectory;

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

/// A finished job: its directory, how the squat ended, and what was written there.
#[derive(Debug, Clone)]
pub struct JobOutput {
    /// The output directory, complete.
    pub dir: PathBuf,
    /// How the squat ended.
    pub status: JobStatus,
    /// The squat settings that were simulated (the manifest's `[squat]` table applied).
    pub settings: SquatSettings,
    /// The recorded trajectory (partial when stopped).
    pub trajectory: Trajectory,
    /// The simulation's own summary, wall-clock times included (complete runs only; its
    /// wall-clock times went to `timing.json`, the rest into `summary.json`).
    pub run: Option<RunSummary>,
    /// The contents of `summary.json`; its [`peak_ftf_bw`](ReportSummary::peak_ftf_bw) is the
    /// run's peak tibiofemoral force.
    pub summary: ReportSummary,
    /// The χ analysis behind `chi.csv` and the figures.
    pub analysis: SlideRollAnalysis,
}

impl JobOutput {
    /// The output of `outcome` written into `dir`.
    pub fn new(dir: PathBuf, outcome: SquatOutcome) -> Self {
        let SquatOutcome {
            status,
            settings,
            trajectory,
            run,
            summary,
            analysis,
        } = outcome;
        Self {
            dir,
            status,
            settings,
            trajectory,
            run,
            summary,
            analysis,
        }
    }

    /// Whether the squat ran to its end.
    pub fn is_complete(&self) -> bool {
        self.status == JobStatus::Complete
    }
}
