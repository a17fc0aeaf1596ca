//! The recorded squat trajectory: the serde-serialisable hand-over from the simulation
//! (`kneesim-squat`) to the post-processor (`kneesim-slideroll`). World frame: x
//! medio-lateral, y up, z anterior; SI units.
#![warn(missing_docs)]

mod body_state;
mod contact_point;
mod force_element_state;
mod force_table;
mod health_problem;
mod pressure_map;
mod sample;
mod trajectory;
mod trajectory_error;

pub use body_state::BodyState;
pub use contact_point::{ContactPatch, ContactPoint, ContactSet};
pub use force_element_state::ForceElementState;
pub use force_table::ForceRow;
pub use health_problem::HealthProblem;
pub use pressure_map::{PressureElement, PressureMap};
pub use sample::Sample;
pub use trajectory::{BodyMasses, MAX_TRAJECTORY_BYTES, TRAJECTORY_FORMAT, Trajectory};
pub use trajectory_error::TrajectoryError;
