//! [`ContactReadings`]: the contacts of the squat read back after a step.

use kneesim_trajectory::ContactSet;

/// Contact read back after a step, on the femur, per collider pair group.
#[derive(Debug, Clone, Default)]
pub struct ContactReadings {
    /// Medial compartment.
    pub medial: ContactSet,
    /// Lateral compartment.
    pub lateral: ContactSet,
    /// Cam–post.
    pub cam_post: ContactSet,
    /// Femur–patella.
    pub patellofemoral: ContactSet,
}
