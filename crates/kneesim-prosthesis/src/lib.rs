//! The prosthesis model: loading the three components (femur, tibia, patella) from STL files
//! and manifests, checking units and frame, landmarks, mass properties, seating and
//! verification.
//!
//! Inside this crate everything is SI (metres) in the project frame: x medio-lateral (flexion
//! axis, +x = the subject's left), y superior, z anterior.

mod anthropometry;
mod circle_fit;
mod component;
mod frame;
mod landmark_detection;
mod landmarks;
mod manifest;
mod prosthesis;
mod prosthesis_error;
mod shell_classifier;
mod side;
mod units;

pub use anthropometry::{Anthropometry, STANDARD_GRAVITY, SegmentMass};
pub use circle_fit::CircleFit;
pub use component::{Component, ComponentKind};
pub use frame::{Frame, FrameError, NamedFrame};
pub use landmark_detection::{
    PATELLA_CENTRE_DEPTH, PATELLA_POLE_DISTANCE, QUADRICEPS_ORIGIN_ANTERIOR,
    QUADRICEPS_ORIGIN_HEIGHT, TUBEROSITY_ANTERIOR, TUBEROSITY_DEPTH, resolve_landmarks,
};
pub use landmarks::{FemurLandmarks, Landmarks, PatellaLandmarks, TibiaLandmarks};
pub use manifest::{
    ComponentFiles, FemurLandmarkOverrides, LandmarkOverrides, Manifest, PatellaLandmarkOverrides,
    SegmentOverrides, TibiaLandmarkOverrides,
};
pub use prosthesis::Prosthesis;
pub use prosthesis_error::ProsthesisError;
pub use shell_classifier::{ClassifiedShells, classify_shells};
pub use side::{Compartment, Side};
pub use units::Units;
