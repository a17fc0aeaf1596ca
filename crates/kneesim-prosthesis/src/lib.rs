//! The prosthesis model: loading the three components (femur, tibia, patella) from STL files
//! and manifests, checking units and frame, landmarks, mass properties, seating and
//! verification.
//!
//! Inside this crate everything is SI (metres) in the project frame: x medio-lateral (flexion
//! axis, +x = the subject's left), y superior, z anterior.

mod frame;
mod landmarks;
mod manifest;
mod prosthesis_error;
mod side;
mod units;

pub use frame::{Frame, FrameError, NamedFrame};
pub use landmarks::{FemurLandmarks, Landmarks, PatellaLandmarks, TibiaLandmarks};
pub use manifest::{
    ComponentFiles, FemurLandmarkOverrides, LandmarkOverrides, Manifest, PatellaLandmarkOverrides,
    SegmentOverrides, TibiaLandmarkOverrides,
};
pub use prosthesis_error::ProsthesisError;
pub use side::{Compartment, Side};
pub use units::Units;
