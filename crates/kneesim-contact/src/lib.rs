//! Compliant articular contact for the squat, without a physics engine: an elastic foundation
//! between a rigid surface (the CoCr femoral component) and a compliant layer (the UHMWPE
//! insert, the patellar button), with Coulomb friction and stiction. The simulation crate
//! evaluates an [`ArticularContact`] per compartment from the bodies' states at every contact
//! update (every millisecond by default) and hands the [`ContactLoad`] and its linearisation
//! to its bodies; between updates [`ArticularContact::carried_point`] moves the recorded
//! contact point with the bodies ([`CentreOfPressureMotion`]).
//!
//! The foundation's pressure law and the friction law, by hand:
//!
//! ```
//! use kneesim_contact::{CoulombFriction, ElasticFoundation, FoundationLaw};
//! // UHMWPE, 5 mm thick: confined modulus M = (1−ν)E/((1+ν)(1−2ν)) = 2.14 GPa.
//! let layer = ElasticFoundation::new(463e6, 0.46, 5e-3, FoundationLaw::Nonlinear);
//! let p = layer.pressure_pa(0.1e-3); // pressed 0.1 mm
//! assert!((p - -layer.confined_modulus_pa * (1.0f64 - 0.02).ln()).abs() < 1e-3);
//! assert!((p / 1e6 - 43.2).abs() < 0.1, "{p} Pa");
//! let friction = CoulombFriction {
//!     static_coefficient: 0.003,
//!     dynamic_coefficient: 0.001,
//!     stiction_velocity_m_s: 1e-3,
//!     transition_velocity_m_s: 2e-3,
//! };
//! assert_eq!(friction.coefficient(0.0), 0.0); // no friction at rest,
//! assert!((friction.coefficient(1e-3) - 0.003).abs() < 1e-15); // µs at v_s,
//! assert!((friction.coefficient(5e-3) - 0.001).abs() < 1e-15); // µd beyond 2·v_s.
//! ```
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod active_set;
mod adams_step;
mod articular_contact;
mod centre_of_pressure_motion;
mod contact_error;
mod contact_load;
mod contact_stiffness;
mod coulomb_friction;
mod covered_part;
mod cull_statistics;
mod elastic_foundation;
mod elastic_foundation_settings;
mod height_field;
mod recheck_schedule;
mod stiffness_sum;
mod surface_elements;

pub use adams_step::AdamsStep;
pub use articular_contact::ArticularContact;
pub use centre_of_pressure_motion::{CarriedCentre, CentreOfPressureMotion};
pub use contact_error::ContactError;
pub use contact_load::ContactLoad;
pub use contact_stiffness::{ContactStiffness, StiffnessBlocks};
pub use coulomb_friction::CoulombFriction;
pub use covered_part::CoveredPart;
pub use cull_statistics::CullStatistics;
pub use elastic_foundation::{ElasticFoundation, FoundationLaw};
pub use elastic_foundation_settings::ElasticFoundationSettings;
pub use height_field::{GridSample, HeightField, SurfaceSample};
pub use surface_elements::{ElementCluster, SurfaceElement, SurfaceElements};
