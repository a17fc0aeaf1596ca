//! The three-body squat of `docs/model.md` §1 in rapier: femur, tibia and patella with the prosthesis
//! colliders, quadriceps spring and patellar tendon, Coulomb contact, the ramped body-weight
//! load, recording into a [`kneesim_trajectory::Trajectory`] and health checks.
//!
//! This is the only crate that touches rapier; [`SquatWorld`] is the seam.
#![warn(missing_docs)]

mod adams_step;
mod blankevoort1991_ligament;
mod contact_hook;
mod contact_reader;
mod health_monitor;
mod squat_error;
mod squat_settings;
mod squat_simulation;
mod squat_world;

pub use adams_step::AdamsStep;
pub use blankevoort1991_ligament::Blankevoort1991Ligament;
pub use contact_hook::ContactHook;
pub use contact_reader::{ContactReference, read_contacts, read_contacts_against};
pub use health_monitor::{ENERGY_ALLOWANCE_J, HealthMonitor};
pub use kneesim_trajectory::HealthProblem;
pub use squat_error::SquatError;
pub use squat_settings::{Drive, HealthSettings, SolverSettings, SquatSettings};
pub use squat_simulation::{Progress, RunSummary, SquatRun, SquatSimulation};
pub use squat_world::{ContactReadings, SquatWorld};
