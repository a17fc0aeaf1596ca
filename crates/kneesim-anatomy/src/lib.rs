//! Plain anatomical data shared by the loader, the simulation, the trajectory and the
//! post-processor: the named [`Landmarks`] of the three bodies, the leg [`Side`] and the knee
//! [`Compartment`]s, and the [`WrapCylinder`] the quadriceps wraps over. Metres, in each body's model frame (x medio-lateral, y superior, z
//! anterior).
//!
//! This crate depends on nalgebra and serde only, so that the recorded trajectory
//! (`kneesim-trajectory`) and the post-processor (`kneesim-slideroll`) do not pull in the
//! geometry engine (parry) or the physics engine (rapier). `kneesim-prosthesis` re-exports
//! every item.
//!
//! ```
//! use kneesim_anatomy::WrapCylinder;
//! use nalgebra::Point3;
//! // A rope over a 20 mm pulley on the x axis: from 0.1 m above the axis on its anterior
//! // tangent to 0.1 m below it. By hand, β = acos(R/0.1), φ = π/2 − β and
//! // L = 0.1 + R·φ + √(0.1² − R²).
//! let r = 0.02;
//! let path = WrapCylinder::new(Point3::origin(), r)
//!     .path(&Point3::new(0.0, 0.1, r), &Point3::new(0.0, -0.1, 0.0));
//! let phi = std::f64::consts::FRAC_PI_2 - (r / 0.1f64).acos();
//! assert!((path.wrap_angle_rad - phi).abs() < 1e-12);
//! assert!((path.length_m - (0.1 + r * phi + (0.01f64 - r * r).sqrt())).abs() < 1e-12);
//! ```
#![warn(missing_docs)]

mod landmarks;
mod side;
mod wrap_cylinder;

pub use landmarks::{FemurLandmarks, Landmarks, PatellaLandmarks, TibiaLandmarks};
pub use side::{Compartment, Side};
pub use wrap_cylinder::{WrapCylinder, WrapPath, segment_cuts_circle};
