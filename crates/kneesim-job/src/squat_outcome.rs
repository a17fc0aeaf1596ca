//! [`SquatOutcome`]: a squat simulated and analysed in memory.

use kneesim_report::ReportSummary;
use kneesim_slideroll::SlideRollAnalysis;
use kneesim_squat::{RunSummary, SquatSettings};
use kneesim_trajectory::Trajectory;

use crate::JobStatus;

/// What [`SquatJob::simulate`](crate::SquatJob::simulate) returns: the squat, its χ analysis
/// and its summary, in memory — nothing written. [`SquatJob::write`](crate::SquatJob::write)
/// writes it as an output directory.
#[derive(Debug, Clone)]
pub struct SquatOutcome {
    /// How the squat ended: a health stop is [`JobStatus::Stopped`], not an error.
    pub status: JobStatus,
    /// The squat settings that were simulated (the manifest's `[squat]` table applied).
    pub settings: SquatSettings,
    /// The recorded trajectory (partial when stopped).
    pub trajectory: Trajectory,
    /// The simulation's own summary, wall-clock times included (complete runs only).
    pub run: Option<RunSummary>,
    /// The contents of `summary.json` (wall-clock times left out); its
    /// [`peak_ftf_bw`](ReportSummary::peak_ftf_bw) is the run's peak tibiofemoral force.
    pub summary: ReportSummary,
    /// The χ analysis (per compartment and flexion bin: [`SlideRollAnalysis::table`]).
    pub analysis: SlideRollAnalysis,
}

impl SquatOutcome {
    /// Whether the squat ran to its end.
    pub fn is_complete(&self) -> bool {
        self.status == JobStatus::Complete
    }
}
