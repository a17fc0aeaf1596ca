//! [`Quadriceps`]: the quadriceps spring of the squat, wrapped over the femur's cylinder.

use kneesim_prosthesis::parry_bridge::to_glam_point;
use kneesim_prosthesis::{Landmarks, SeatedPose, WrapPath};
use kneesim_trajectory::ForceElementState;
use rapier3d_f64::prelude::*;

use crate::SquatSettings;
use crate::body_reading::{body_state, force_element_state, joint_tension};

/// The quadriceps: a rapier spring joint from where its path leaves the femur's wrap cylinder
/// to the patellar attachment, whose rest length is that of the whole path less the wrapped
/// part (see [`update_path`](Self::update_path)).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Quadriceps {
    /// The spring joint femur → patella.
    joint: ImpulseJointHandle,
    /// Spring stiffness k (N/m).
    stiffness_n_per_m: f64,
    /// Spring damping c (N·s/m).
    damping_ns_per_m: f64,
    /// Rest length of the whole path (m).
    rest_length_m: f64,
    /// The path at the last re-wrap (model frame of the femur).
    path: WrapPath,
}

impl Quadriceps {
    /// Inserts the spring between the femur and the patella at their seated poses, with the
    /// stiffness `quadriceps_stiffness_n_per_mm` and damping `tendon_damping_ns_per_mm` of
    /// `settings` and the rest length of its whole path `rest_length_m` (m). The joint spans
    /// only the free end of the path.
    pub(crate) fn insert(
        world: &mut PhysicsWorld,
        (femur, patella): (RigidBodyHandle, RigidBodyHandle),
        landmarks: &Landmarks,
        seated: &SeatedPose,
        settings: &SquatSettings,
        rest_length_m: f64,
    ) -> Self {
        let stiffness_n_per_m = settings.quadriceps_stiffness_n_per_mm * 1e3;
        let damping_ns_per_m = settings.tendon_damping_ns_per_mm * 1e3;
        let path = landmarks.quadriceps_path(&seated.femur, &seated.patella);
        let joint = world.impulse_joints.insert(
            femur,
            patella,
            SpringJointBuilder::new(
                rest_length_m - path.wrapped_length_m,
                stiffness_n_per_m,
                damping_ns_per_m,
            )
            .local_anchor1(to_glam_point(&path.departure))
            .local_anchor2(to_glam_point(&landmarks.patella.quadriceps_attachment)),
            true,
        );
        Self {
            joint,
            stiffness_n_per_m,
            damping_ns_per_m,
            rest_length_m,
            path,
        }
    }

    /// Rest length of the whole path (m).
    pub(crate) fn rest_length(&self) -> f64 {
        self.rest_length_m
    }

    /// Sets the rest length of the whole path (m), handed to the spring at the next
    /// [`update_path`](Self::update_path).
    pub(crate) fn set_rest_length(&mut self, rest_length_m: f64) {
        self.rest_length_m = rest_length_m;
    }

    /// Re-wraps the quadriceps at the current poses: its spring joint runs from where the path
    /// leaves the femur's wrap cylinder ([`WrapPath::departure`], fixed in the femur during
    /// the step) to the patella, with the rest length of the whole path less the wrapped part.
    /// The spring's tension `k·(L − L₀) + c·L̇` is then that of the whole path, its pull on the
    /// patella is along the path's free end, and the femur receives the equal and opposite
    /// force at the departure point, which is what the origin pull and the cylinder's
    /// reaction add up to (see [`kneesim_prosthesis::WrapCylinder`]).
    pub(crate) fn update_path(
        &mut self,
        world: &mut PhysicsWorld,
        landmarks: &Landmarks,
        (femur, patella): (RigidBodyHandle, RigidBodyHandle),
    ) {
        let (femur_pose, patella_pose) = (
            body_state(world, femur).pose,
            body_state(world, patella).pose,
        );
        let path = landmarks.quadriceps_path(&femur_pose, &patella_pose);
        self.path = path;
        let rest = self.rest_length_m - path.wrapped_length_m;
        let (k, c) = (self.stiffness_n_per_m, self.damping_ns_per_m);
        if let Some(j) = world.impulse_joints.get_mut(self.joint, true) {
            j.data
                .set_local_anchor1(to_glam_point(&path.departure))
                .set_motor_position(JointAxis::LinX, rest, k, c);
        }
    }

    /// Its free end (`from` where the path leaves the femur, `to` the patellar attachment),
    /// the length of the whole path and its rate, and the tension rapier's spring applied
    /// during the last step (motor impulse / dt).
    pub(crate) fn state(
        &self,
        world: &PhysicsWorld,
        landmarks: &Landmarks,
        (femur, patella): (RigidBodyHandle, RigidBodyHandle),
    ) -> ForceElementState {
        let mut st = force_element_state(
            world,
            (femur, self.path.departure),
            (patella, landmarks.patella.quadriceps_attachment),
        );
        st.length_m += self.path.wrapped_length_m;
        st.rest_length_m = self.rest_length_m;
        let impulse = world
            .impulse_joints
            .get(self.joint)
            .and_then(|j| j.data.motor(JointAxis::LinX))
            .map_or(0.0, |m| m.impulse);
        st.force_n = joint_tension(world, impulse);
        st
    }
}
