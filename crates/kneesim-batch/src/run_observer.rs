//! [`RunObserver`]: how a batch reports its progress.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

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
    /// A flag that, once set, cancels the running squats at their next step and the runs not
    /// yet started (each a failed record saying so): a Python caller's Ctrl-C. None by
    /// default.
    fn cancel_flag(&self) -> Option<Arc<AtomicBool>> {
        None
    }
}

/// Reports nothing.
pub struct Silent;

impl RunObserver for Silent {}
