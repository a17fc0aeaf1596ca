//! What a squat from Rust takes: `use kneesim::prelude::*;`.

pub use kneesim_design::{ProsthesisDesign, Resolution};
pub use kneesim_job::{JobError, JobOutput, JobStatus, SquatJob};
pub use kneesim_prosthesis::{Compartment, Prosthesis, Side};
pub use kneesim_slideroll::SlideRollSettings;
pub use kneesim_squat::{Drive, HealthProblem, Progress, SquatSettings};
pub use kneesim_trajectory::Trajectory;
