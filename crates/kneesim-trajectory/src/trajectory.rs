//! [`Trajectory`]: a recorded squat, the only input of the post-processor.

use std::path::Path;

use kneesim_anatomy::{Landmarks, Side};
use serde::{Deserialize, Serialize};

use crate::{HealthProblem, PressureMap, Sample, TrajectoryError};

/// Version of the on-disk trajectory format.
pub const TRAJECTORY_FORMAT: u32 = 1;

/// Mass properties of the three bodies, as simulated (kg; kg·m² about the centre of mass in
/// model axes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyMasses {
    /// Femur, tibia, patella masses (kg).
    pub mass: [f64; 3],
    /// Femur, tibia, patella principal inertias (kg·m²).
    pub inertia: [nalgebra::Vector3<f64>; 3],
}

/// A recorded squat: what was simulated and every recorded sample. No physics-engine types:
/// it can be written, read back and re-analysed without re-simulating.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Format version ([`TRAJECTORY_FORMAT`]).
    pub format: u32,
    /// Tool version that wrote it.
    pub tool_version: String,
    /// Prosthesis name.
    pub prosthesis: String,
    /// Leg side (decides medial vs lateral).
    pub side: Side,
    /// Landmarks in each body's local (model) frame (m).
    pub landmarks: Landmarks,
    /// Body weight (N).
    pub body_weight: f64,
    /// Initial flexion of the seated pose (rad).
    pub initial_flexion: f64,
    /// Integration time step (s).
    pub dt: f64,
    /// Mass properties used.
    pub masses: BodyMasses,
    /// The simulation settings, as the simulation serialised them.
    pub settings: serde_json::Value,
    /// Recorded samples in time order.
    pub samples: Vec<Sample>,
    /// Why the health check stopped the run early, if it did.
    pub aborted: Option<HealthProblem>,
    /// Contact pressure fields at chosen flexions (compliant contact only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pressure_maps: Vec<PressureMap>,
}

/// Contact-loss window used when the recorded settings do not say (s): the squat's default
/// `health.max_contact_loss_s`.
const DEFAULT_CONTACT_LOSS_S: f64 = 0.05;

impl Trajectory {
    /// Until when (s, exclusive) the run was healthy: `None` for a run no health check
    /// stopped. A stopped run's last sample is the one that failed the check; a lost contact
    /// (a condyle, the patella, both condyles) had been lost for the tolerance before that
    /// (the problem's `limit_s`, else the recorded `health.max_contact_loss_s`), so the run was
    /// unhealthy from then on. Peaks and summaries use only the samples before this time.
    pub fn healthy_until_s(&self) -> Option<f64> {
        let problem = self.aborted.as_ref()?;
        let stop = self.samples.last().map_or(0.0, |s| s.time);
        let window = match problem {
            HealthProblem::CondyleContactLost { limit_s, .. }
            | HealthProblem::PatellaContactLost { limit_s } => *limit_s,
            HealthProblem::FemurLeftTibia => self
                .settings
                .pointer("/health/max_contact_loss_s")
                .and_then(serde_json::Value::as_f64)
                .unwrap_or(DEFAULT_CONTACT_LOSS_S),
            _ => 0.0,
        };
        Some(stop - window)
    }

    /// The samples of the healthy part of the run ([`healthy_until_s`](Self::healthy_until_s)):
    /// all of them for a run no health check stopped.
    pub fn healthy_samples(&self) -> &[Sample] {
        match self.healthy_until_s() {
            None => &self.samples,
            Some(until) => {
                let n = self.samples.partition_point(|s| s.time < until);
                &self.samples[..n]
            }
        }
    }

    /// Writes the trajectory as JSON, atomically ([`write_file_atomically`](crate::write_file_atomically)).
    pub fn write_json(&self, path: &Path) -> Result<(), TrajectoryError> {
        let io = |e: std::io::Error| TrajectoryError::Io {
            path: path.to_path_buf(),
            source: e,
        };
        crate::write_file_atomically(path, |w| {
            serde_json::to_writer(w, self).map_err(std::io::Error::other)
        })
        .map_err(io)
    }

    /// Reads a trajectory written by [`write_json`](Self::write_json).
    pub fn read_json(path: &Path) -> Result<Self, TrajectoryError> {
        let io = |e: std::io::Error| TrajectoryError::Io {
            path: path.to_path_buf(),
            source: e,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let t: Trajectory =
            serde_json::from_reader(std::io::BufReader::new(file)).map_err(|e| {
                TrajectoryError::Format {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                }
            })?;
        if t.format != TRAJECTORY_FORMAT {
            return Err(TrajectoryError::Format {
                path: path.to_path_buf(),
                message: format!(
                    "format version {} (this tool reads {TRAJECTORY_FORMAT}): re-run the squat",
                    t.format
                ),
            });
        }
        Ok(t)
    }
}
