//! [`Ligament`]: one ligament of the squat between femur and tibia, a straight line with the
//! [`Blankevoort1991Ligament`] law.

use kneesim_prosthesis::SeatedPose;
use kneesim_trajectory::ForceElementState;
use nalgebra::Point3;
use rapier3d_f64::prelude::*;

use crate::Blankevoort1991Ligament;
use crate::body_reading::force_element_state;

/// A ligament from a femoral to a tibial attachment (model frames of the bodies, m), straight
/// between them, with its tension law.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ligament {
    /// Femoral attachment (femur's model frame, m).
    femur: Point3<f64>,
    /// Tibial attachment (tibia's model frame, m).
    tibia: Point3<f64>,
    /// Tension against length and rate.
    law: Blankevoort1991Ligament,
}

impl Ligament {
    /// A ligament of stiffness `stiffness_n_per_m` (N/m) and damping `damping_ns_per_m`
    /// (N·s/m) between the attachments `femur` and `tibia`, slack at its length in the
    /// `seated` pose.
    pub(crate) fn slack_at(
        seated: &SeatedPose,
        (femur, tibia): (Point3<f64>, Point3<f64>),
        stiffness_n_per_m: f64,
        damping_ns_per_m: f64,
    ) -> Self {
        let length = ((seated.femur * femur) - (seated.tibia * tibia)).norm();
        Self {
            femur,
            tibia,
            law: Blankevoort1991Ligament::from_stiffness(
                stiffness_n_per_m,
                length,
                damping_ns_per_m,
            ),
        }
    }

    /// Its state at the bodies' current poses and velocities: `from` on the femur, `to` on
    /// the tibia, length, rate, slack length and tension (N).
    pub(crate) fn state(
        &self,
        world: &PhysicsWorld,
        (femur, tibia): (RigidBodyHandle, RigidBodyHandle),
    ) -> ForceElementState {
        let mut st = force_element_state(world, (femur, self.femur), (tibia, self.tibia));
        st.force_n = self.law.tension(st.length_m, st.rate_m_s);
        st.rest_length_m = self.law.slack_length;
        st
    }
}
