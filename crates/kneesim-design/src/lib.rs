//! Parametric knee-prosthesis geometry: the five stand-in families for the scanned prostheses
//! of Fekete's 2013 thesis (`docs/model.md` §1, dimensions from `docs/model.md` §3).
//!
//! All lengths are metres, angles radians. A design builds closed, outward-oriented solids:
//! femoral components are a [`CoronalProfile`] swept along a [`JCurve`] ([`SweptSolid`]), tibial
//! inserts are [`HeightfieldSolid`]s, patellar buttons [`RevolutionSolid`]s.
// `!(x > 0.0)` is deliberate throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
//!
//! ```
//! use kneesim_design::{ProsthesisDesign, Resolution};
//! let design = ProsthesisDesign::multi_radius_primary().generate(Resolution::Coarse)?;
//! assert_eq!(design.name, "multi-radius-primary");
//! assert!(design.triangle_count() > 1000);
//! // The binary STL (mm) and its sidecar manifest with the exact landmarks, in memory.
//! assert_eq!(&design.stl_bytes()[80..84], &(design.triangle_count() as u32).to_le_bytes());
//! assert!(design.sidecar_toml().contains("[landmarks"));
//! # Ok::<(), kneesim_design::DesignError>(())
//! ```
#![warn(missing_docs)]

mod coronal_profile;
mod design_error;
mod femoral_design;
mod generated_prosthesis;
mod heightfield_solid;
mod j_curve;
mod patellar_design;
mod prosthesis_design;
mod resolution;
mod stand_in_ligaments;
mod swept_solid;
mod tibial_design;

pub use coronal_profile::CoronalProfile;
pub use design_error::DesignError;
pub use femoral_design::{CamDesign, FemoralDesign, FemoralShell};
pub use generated_prosthesis::GeneratedProsthesis;
pub use heightfield_solid::HeightfieldSolid;
pub use j_curve::{JArc, JCurve};
/// Solids of revolution live in `kneesim-mesh` (the prosthesis loader generates patellar domes
/// with them too); re-exported here for the designs.
pub use kneesim_mesh::RevolutionSolid;
pub use patellar_design::PatellarDesign;
pub use prosthesis_design::{Family, ProsthesisDesign};
pub use resolution::Resolution;
pub use swept_solid::SweptSolid;
pub use tibial_design::{DishDesign, FemoralClearance, InsertLayout, PostDesign, TibialDesign};
