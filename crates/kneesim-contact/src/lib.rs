//! Compliant articular contact for the squat, without a physics engine: an elastic foundation
//! between a rigid surface (the CoCr femoral component) and a compliant layer (the UHMWPE
//! insert, the patellar button), with Coulomb friction and stiction. The simulation crate
//! evaluates an [`ArticularContact`] per compartment from the bodies' states at every contact
//! update (every millisecond by default) and hands the [`ContactLoad`] and its linearisation
//! to its bodies; between updates [`ArticularContact::carried_point`] moves the recorded
//! contact point with the bodies ([`CentreOfPressureMotion`]).
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod active_set;
mod adams_step;
mod articular_contact;
mod centre_of_pressure_motion;
mod contact_error;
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
pub use articular_contact::{ArticularContact, ContactLoad};
pub use centre_of_pressure_motion::{CarriedCentre, CentreOfPressureMotion};
pub use contact_error::ContactError;
pub use contact_stiffness::{ContactStiffness, StiffnessBlocks};
pub use coulomb_friction::CoulombFriction;
pub use covered_part::CoveredPart;
pub use cull_statistics::CullStatistics;
pub use elastic_foundation::{ElasticFoundation, FoundationLaw};
pub use elastic_foundation_settings::ElasticFoundationSettings;
pub use height_field::{GridSample, HeightField, SurfaceSample};
pub use surface_elements::{ElementCluster, SurfaceElement, SurfaceElements};
