//! [`RunObserver`]: how a batch reports its progress.

use kneesim_squat::{Progress, SquatSettings};

use crate::{RunRecord, RunSpec};

/// Receives the progress of the runs of a batch, from the worker threads.
pub trait RunObserver: Sync {
    /// A run has loaded its prosthesis and settings and starts simulating.
    fn started(&self, _spec: &RunSpec, _settings: &SquatSettings) {}
    /// Progress of a running squat (about every 0.05 s of simulated time).
    fn progress(&self, _spec: &RunSpec, _progress: &Progress) {}
    /// A run has ended (its outputs and record are written).
    fn finished(&self, _spec: &RunSpec, _record: &RunRecord) {}
}

/// Reports nothing.
pub struct Silent;

impl RunObserver for Silent {}
