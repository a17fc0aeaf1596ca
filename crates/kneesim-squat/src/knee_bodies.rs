//! [`KneeBodies`]: the rapier handles of the squat's three moving bodies.

use rapier3d_f64::prelude::RigidBodyHandle;

/// The femur, tibia and patella bodies of a rapier world (their local frames are the
/// prosthesis's model frame).
#[derive(Debug, Clone, Copy)]
pub(crate) struct KneeBodies {
    /// Femur body.
    pub femur: RigidBodyHandle,
    /// Tibia body.
    pub tibia: RigidBodyHandle,
    /// Patella body.
    pub patella: RigidBodyHandle,
}

impl KneeBodies {
    /// Femur, tibia and patella, in that order.
    pub fn all(&self) -> [RigidBodyHandle; 3] {
        [self.femur, self.tibia, self.patella]
    }
}
