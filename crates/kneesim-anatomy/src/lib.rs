//! Plain anatomical data shared by the loader, the simulation, the trajectory and the
//! post-processor: the named [`Landmarks`] of the three bodies, the leg [`Side`] and the knee
//! [`Compartment`]s, and the [`WrapCylinder`] the quadriceps wraps over. Metres, in each body's model frame (x medio-lateral, y superior, z
//! anterior).
//!
//! This crate depends on nalgebra and serde only, so that the recorded trajectory
//! (`kneesim-trajectory`) and the post-processor (`kneesim-slideroll`) do not pull in the
//! geometry engine (parry) or the physics engine (rapier). `kneesim-prosthesis` re-exports
//! every item.
#![warn(missing_docs)]

mod landmarks;
mod side;
mod wrap_cylinder;

pub use landmarks::{FemurLandmarks, Landmarks, PatellaLandmarks, TibiaLandmarks};
pub use side::{Compartment, Side};
pub use wrap_cylinder::{WrapCylinder, WrapPath};
