//! The prosthesis model: loading the three components (femur, tibia, patella) from STL files
//! and manifests, checking units and frame, landmarks, mass properties, seating and
//! verification.
//!
//! Inside this crate everything is SI (metres) in the project frame: x medio-lateral (flexion
//! axis, +x = the subject's left), y superior, z anterior.
//!
//! [`Prosthesis::load`] reads an STL or a manifest; [`Prosthesis::from_stl_bytes`] makes one
//! in memory. The manifest's `[contact]` layer, by hand:
//!
//! ```
//! use kneesim_prosthesis::ContactMaterial;
//! let uhmwpe = ContactMaterial::default(); // E 463 MPa, ν 0.46, 5 mm
//! // (1 − ν)·E / ((1 + ν)(1 − 2ν)) = 0.54 · 463 MPa / (1.46 · 0.08)
//! assert!((uhmwpe.confined_modulus_pa() / 1e9 - 2.1406).abs() < 1e-4);
//! ```
// `!(x > 0.0)` is deliberate throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![warn(missing_docs)]

mod anthropometry;
mod circle_fit;
mod component;
mod contact_material;
mod contact_surfaces;
mod femur_landmark_detection;
mod femur_seat;
mod frame;
mod generated_patella;
mod landmark_detection;
mod ligament_placement;
mod load_warning;
mod manifest;
mod manifest_context;
mod manifest_input;
mod manifest_problem;
mod mesh_cast;
mod mesh_distance;
mod model_check;
mod multibody_layout;
mod numerics;
pub mod parry_bridge;
mod patella_balance;
mod patella_landmark_detection;
mod patella_seat;
mod placement;
mod plausibility_checks;
mod prosthesis;
mod prosthesis_error;
mod raw_components;
mod raw_squat_table;
mod seating;
mod seating_settings;
mod shell_classifier;
mod tibia_landmark_detection;
mod units;

pub use anthropometry::{Anthropometry, STANDARD_GRAVITY, SegmentMass};
pub use circle_fit::CircleFit;
pub use component::{Component, ComponentKind};
pub use contact_material::ContactMaterial;
pub use contact_surfaces::{ContactSurfaces, CropSettings};
pub use frame::{Frame, FrameError, NamedFrame};
pub use generated_patella::{GeneratedButton, GeneratedPatella, PatellaShape};
pub use kneesim_anatomy::{Compartment, Side};
pub use kneesim_anatomy::{
    FemurLandmarks, Landmarks, PatellaLandmarks, TibiaLandmarks, WrapCylinder, WrapPath,
};
pub use landmark_detection::{
    LandmarkInputs, PATELLA_CENTRE_DEPTH, PATELLA_POLE_DISTANCE, QUADRICEPS_ORIGIN_ANTERIOR,
    QUADRICEPS_ORIGIN_HEIGHT, QUADRICEPS_TENDON_HALF_THICKNESS, TUBEROSITY_ANTERIOR,
    TUBEROSITY_DEPTH, ToModel, resolve_landmarks,
};
pub use load_warning::{LoadWarning, UPSIDE_DOWN_TILT_RAD};
pub use manifest::{
    ComponentFiles, FemurLandmarkOverrides, LandmarkOverrides, Manifest, PatellaLandmarkOverrides,
    PatellaSource, SegmentOverrides, TibiaLandmarkOverrides, first_non_finite,
};
pub use manifest_input::ManifestInput;
pub use manifest_problem::ManifestProblem;
pub use model_check::ModelCheck;
pub use multibody_layout::{ContactSpec, ForceElementSpec, JointSpec, MultibodyLayout};
pub use patella_balance::PatellaBalance;
pub use placement::{Placement, PlacementError, Placements, xyz_body_fixed};
pub use plausibility_checks::MAX_ASSEMBLY_DISTANCE_M;
pub use prosthesis::Prosthesis;
pub use prosthesis_error::ProsthesisError;
pub use raw_squat_table::RawSquatTable;
pub use seating::SeatedPose;
pub use seating_settings::SeatingSettings;
pub use shell_classifier::{ClassifiedShells, STRAY_SHELL_GAP_RELATIVE, classify_shells};
pub use units::Units;
