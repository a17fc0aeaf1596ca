//! The three-body squat of `docs/model.md` §1 in rapier: femur, tibia and patella with the prosthesis
//! colliders, quadriceps spring and patellar tendon, Coulomb contact, the ramped body-weight
//! load, recording into a [`kneesim_trajectory::Trajectory`] and health checks.
//!
//! This is the only crate that touches rapier; [`SquatWorld`] is the seam.
//!
//! [`SquatSimulation::run`] simulates a loaded [`kneesim_prosthesis::Prosthesis`] with
//! [`SquatSettings`] (the thesis's values by default; a manifest's `[squat]` table):
//!
//! ```
//! use kneesim_squat::{ContactModel, LigamentChoice, SquatSettings};
//! let table: toml::Table = toml::from_str("ligaments = \"full\"\n[solver]\ndt_s = 5e-4")?;
//! let s = SquatSettings::from_toml_table(&table)?;
//! assert!(s.ligaments == LigamentChoice::Full && s.solver.dt_s == 5e-4);
//! assert_eq!(s.contact, ContactModel::ElasticFoundation, "a default kept");
//! s.validate()?;
//! let typo: toml::Table = toml::from_str("[solver]\ndt = 5e-4")?;
//! let e = SquatSettings::from_toml_table(&typo).unwrap_err();
//! assert!(e.to_string().contains("did you mean `dt_s`?"), "{e}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod body_reading;
mod compliant_contact_state;
mod compliant_contacts;
mod contact_hook;
mod contact_joint;
mod contact_linearisation;
mod contact_model;
mod contact_reader;
mod contact_readings;
mod descent;
mod descent_controller;
mod drive;
mod health_monitor;
mod health_settings;
mod knee_bodies;
mod ligament_choice;
mod ligament_forces;
mod patellar_tendon;
mod quadriceps;
mod run_estimate;
mod setting_range;
mod solver_settings;
mod squat_error;
mod squat_scene_builder;
mod squat_settings;
mod squat_simulation;
mod squat_world;
mod start_state;
mod surface_colliders;

pub use compliant_contacts::{CompliantContacts, CompliantLoads};
pub use contact_hook::ContactHook;
pub use contact_joint::ContactJoint;
pub use contact_linearisation::ContactLinearisation;
pub use contact_model::ContactModel;
pub use contact_reader::{ContactReference, read_contacts, read_contacts_against};
pub use contact_readings::ContactReadings;
pub use descent_controller::DescentController;
pub use drive::Drive;
pub use health_monitor::{
    ENERGY_ALLOWANCE_J, FLEXION_RATE_WINDOW_S, HealthMonitor, MIN_FLEXION_RUNAWAY_DEG_S,
};
pub use health_settings::HealthSettings;
pub use kneesim_contact::{AdamsStep, CullStatistics};
pub use kneesim_ligament::Blankevoort1991Ligament;
pub use kneesim_trajectory::HealthProblem;
pub use ligament_choice::LigamentChoice;
pub use ligament_forces::PATELLAR_TENDON_GROUP;
pub use run_estimate::{DEFAULT_STEP_COST_S, RunEstimate, SAMPLE_JSON_BYTES, SAMPLE_MEMORY_BYTES};
pub use solver_settings::SolverSettings;
pub use squat_error::SquatError;
pub use squat_settings::{MAX_RECORDED_SAMPLES, SquatSettings};
pub use squat_simulation::{
    PRESSURE_MAP_FLEXIONS_DEG, Progress, RunSummary, SquatRun, SquatSimulation,
};
pub use squat_world::SquatWorld;
