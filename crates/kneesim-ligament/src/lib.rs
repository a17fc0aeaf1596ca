//! The knee's soft tissue as ligament bundles: OpenSim's [`Blankevoort1991Ligament`] force
//! law along a path of points fixed in femur, tibia or patella, over frictionless wrap
//! cylinders and ellipsoids ([`WrapSurface`]), grouped per structure (`PCL`, `MCL` …) in a
//! [`LigamentSet`]. No physics engine: the squat (`kneesim-squat`) gives the bodies'
//! [`KneeKinematics`] and applies the [`PointLoad`]s it gets back. SI, world frame for the
//! loads; points in their bodies' model frames (x medio-lateral, y superior, z anterior).
//!
//! ```
//! use kneesim_ligament::*;
//! use nalgebra::{Isometry3, Point3, Vector3};
//! // A posterior cruciate bundle from the femur to the tibia, 5 % strained at this pose.
//! let femur = PathPoint::new(KneeBody::Femur, Point3::new(0.0, 0.0, 0.0));
//! let tibia = PathPoint::new(KneeBody::Tibia, Point3::new(0.0, -0.042, 0.0));
//! let law = Blankevoort1991Ligament::new(0.04, 2000.0); // l0 = 40 mm, k = 2000 N
//! let set = LigamentSet {
//!     bundles: vec![LigamentBundle { name: "PCLpm".into(), group: "PCL".into(),
//!         path: vec![femur, tibia], wraps: vec![], law }],
//!     wrap_surfaces: vec![],
//! };
//! let knee = KneeKinematics::at_rest(Isometry3::identity(), Isometry3::identity(), Isometry3::identity());
//! let state = set.evaluate(&knee);
//! // ε = 0.05 < ε_t: ½·(2000/0.06)·0.05² = 41.67 N, pulling the femur down.
//! assert!((state.bundles[0].tension.total_n - 41.666_666).abs() < 1e-5);
//! assert_eq!(state.loads[0].body, KneeBody::Femur);
//! assert!((state.loads[0].force_n - Vector3::new(0.0, -41.666_666_666, 0.0)).norm() < 1e-6);
//! assert_eq!(set.group_totals(&state), vec![state.bundles[0].tension.total_n]);
//! ```
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![warn(missing_docs)]

mod blankevoort1991_ligament;
mod ellipsoid_path;
mod knee_body;
mod knee_kinematics;
mod ligament_bundle;
mod ligament_error;
mod ligament_model;
mod ligament_set;
mod ligaments_table;
mod path_point;
mod slack_length;
mod wrap_hint;
mod wrap_section;
mod wrap_surface;

pub use blankevoort1991_ligament::{
    Blankevoort1991Ligament, DAMPING_PHASE_IN_STRAIN, DEFAULT_DAMPING_COEFFICIENT,
    DEFAULT_TRANSITION_STRAIN, LigamentTension,
};
pub use knee_body::KneeBody;
pub use knee_kinematics::{BodyMotion, KneeKinematics};
pub use ligament_bundle::{BundleState, LigamentBundle, PointLoad};
pub use ligament_error::LigamentError;
pub use ligament_model::{BundleModel, LigamentModel};
pub use ligament_set::{LigamentSet, LigamentSetState};
pub use ligaments_table::{BundleEntry, LigamentsTable, PointEntry, WrapEntry, WrapShapeName};
pub use path_point::PathPoint;
pub use slack_length::SlackLength;
pub use wrap_hint::{WrapHint, WrapHints};
pub use wrap_surface::{WrapQuadrant, WrapShape, WrapSurface, Wrapping};
