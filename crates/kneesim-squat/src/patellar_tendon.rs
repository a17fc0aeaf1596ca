//! [`PatellarTendon`]: the inextensible patellar tendon of the squat.

use kneesim_prosthesis::Landmarks;
use kneesim_prosthesis::parry_bridge::to_glam_point;
use kneesim_trajectory::ForceElementState;
use rapier3d_f64::prelude::*;

use crate::body_reading::{force_element_state, joint_tension};

/// The patellar tendon: a rapier rope joint of fixed length from the tibial tuberosity to the
/// patellar tendon attachment.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PatellarTendon {
    /// The rope joint tibia → patella.
    joint: ImpulseJointHandle,
    /// Its length (m): the segments' `patellar_tendon_length`.
    length_m: f64,
}

impl PatellarTendon {
    /// Inserts the rope of length `length_m` (m) between `tibia` and `patella`.
    pub(crate) fn insert(
        world: &mut PhysicsWorld,
        (tibia, patella): (RigidBodyHandle, RigidBodyHandle),
        landmarks: &Landmarks,
        length_m: f64,
    ) -> Self {
        let joint = world.impulse_joints.insert(
            tibia,
            patella,
            RopeJointBuilder::new(length_m)
                .local_anchor1(to_glam_point(&landmarks.tibia.tuberosity))
                .local_anchor2(to_glam_point(&landmarks.patella.tendon_attachment)),
            true,
        );
        Self { joint, length_m }
    }

    /// Its geometry, and its tension (rope limit impulse / dt).
    pub(crate) fn state(
        &self,
        world: &PhysicsWorld,
        landmarks: &Landmarks,
        (tibia, patella): (RigidBodyHandle, RigidBodyHandle),
    ) -> ForceElementState {
        let mut st = force_element_state(
            world,
            (tibia, landmarks.tibia.tuberosity),
            (patella, landmarks.patella.tendon_attachment),
        );
        st.rest_length_m = self.length_m;
        let impulse = world
            .impulse_joints
            .get(self.joint)
            .and_then(|j| j.data.limits(JointAxis::LinX))
            .map_or(0.0, |l| l.impulse);
        st.force_n = joint_tension(world, impulse);
        st
    }
}
