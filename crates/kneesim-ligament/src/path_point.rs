//! [`PathPoint`]: a point of a ligament's path fixed in one body.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::{KneeBody, KneeKinematics};

/// A path point: fixed in `body` at `location_m` (m, that body's model frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathPoint {
    /// The body it is fixed in.
    pub body: KneeBody,
    /// Its coordinates (m, the body's model frame).
    pub location_m: Point3<f64>,
}

impl PathPoint {
    /// A point fixed in `body` at `location_m` (m, body frame).
    pub fn new(body: KneeBody, location_m: Point3<f64>) -> Self {
        Self { body, location_m }
    }

    /// Where it is in the world (m).
    pub fn world(&self, knee: &KneeKinematics) -> Point3<f64> {
        knee.body(self.body).pose * self.location_m
    }
}
