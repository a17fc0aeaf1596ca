//! The three-body squat of MODEL.md §1 in rapier: femur, tibia and patella with the prosthesis
//! colliders, quadriceps spring and patellar tendon, Coulomb contact, the ramped body-weight
//! load, recording into a [`kneesim_trajectory::Trajectory`] and health checks.
//!
//! This is the only crate that touches rapier.
#![warn(missing_docs)]

mod adams_step;

pub use adams_step::AdamsStep;
