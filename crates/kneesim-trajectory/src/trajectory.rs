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

impl Trajectory {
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
