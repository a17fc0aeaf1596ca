//! Fixtures shared by the contact crate's integration tests.

use kneesim_trajectory::BodyState;
use nalgebra::{Isometry3, Point3, Vector3};

/// A body at `pose`, at rest, its centre of mass at its frame's origin.
pub fn at_rest(pose: Isometry3<f64>) -> BodyState {
    BodyState {
        pose,
        linvel: Vector3::zeros(),
        angvel: Vector3::zeros(),
        com: Point3::from(pose.translation.vector),
    }
}
