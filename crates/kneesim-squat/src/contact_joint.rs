//! [`ContactJoint`]: a compliant contact's load carried by a rapier joint, so that its
//! stiffness and damping are integrated implicitly.

use kneesim_contact::ContactLoad;
use kneesim_prosthesis::parry_bridge::to_pose;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

/// The joint axes that carry the contact: the approach along the normal, the two tangential
/// translations and the two tilts.
const CARRYING_AXES: [JointAxis; 5] = [
    JointAxis::LinX,
    JointAxis::LinY,
    JointAxis::LinZ,
    JointAxis::AngY,
    JointAxis::AngZ,
];

/// One compliant contact's load as an implicit spring–damper between the compliant body and
/// the femur. Each step the elastic-foundation load is evaluated at the current state and
/// linearised about it; this joint — free in all six directions, with force-based motors on
/// the normal (`LinX`), the two tangents (`LinY`, `LinZ`) and the two tilts about the tangent
/// axes (`AngY`, `AngZ`), its frame at the centre of pressure with x along the contact
/// normal — then applies
///
/// `F = F₀ + k·Δδ + c·δ̇` along the normal, `F_t = −k_t·Δu_t` along each tangent,
/// `M = k_θ·Δθ (+ c_θ·θ̇)` about each tangent axis,
///
/// with `F₀` the pressure resultant, `k`, `k_t = tᵀ·K·t` and `k_θ` the foundation's normal,
/// tangential (from the translational tensor `K`: a conforming dish centres the femur) and
/// tilt stiffness, `c = β·F₀` (Hunt–Crossley) and `c_θ = k_θ·c/k` about the second tangent axis
/// only — not about the first, the medio-lateral flexion axis, where a damper would brake
/// the flexion (measured: it halved the extensor forces at 60°) —, solved by rapier inside
/// its step. The same loads applied as explicit forces are unstable at the squat's time step
/// (`docs/notes/compliant-contact.md`). Friction is small (µ ≤ 0.003) and is applied
/// explicitly at the centre of pressure.
#[derive(Debug, Clone, Copy)]
pub struct ContactJoint {
    handle: ImpulseJointHandle,
    compliant: RigidBodyHandle,
    femur: RigidBodyHandle,
}

/// Unit tangent axes completing the normal `n` to a right-handed frame `(n, t1, t2)`, `t1` as
/// close to the medio-lateral x axis as the normal allows.
fn tangent_axes(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let seed = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::z()
    };
    let t1 = (seed - n * n.dot(&seed)).normalize();
    (t1, n.cross(&t1))
}

impl ContactJoint {
    /// An inert contact joint between `compliant` (insert or patella) and `femur`.
    pub fn insert(
        world: &mut PhysicsWorld,
        compliant: RigidBodyHandle,
        femur: RigidBodyHandle,
    ) -> Self {
        let mut joint = GenericJointBuilder::new(JointAxesMask::empty()).build();
        for axis in CARRYING_AXES {
            joint.set_motor_model(axis, MotorModel::ForceBased);
            joint.set_motor(axis, 0.0, 0.0, 0.0, 0.0);
        }
        let handle = world.impulse_joints.insert(compliant, femur, joint, true);
        Self {
            handle,
            compliant,
            femur,
        }
    }

    /// Sets the joint to carry `load` (evaluated at the bodies' current poses) during the
    /// next step, with Hunt–Crossley damping `beta` (s/m); an unloaded contact makes it inert.
    pub fn carry(&self, world: &mut PhysicsWorld, load: &ContactLoad, beta: f64) {
        let poses = (
            world.bodies.get(self.compliant).map(|b| *b.position()),
            world.bodies.get(self.femur).map(|b| *b.position()),
        );
        let (Some(compliant_pose), Some(femur_pose)) = poses else {
            return;
        };
        let Some(joint) = world.impulse_joints.get_mut(self.handle, false) else {
            return;
        };
        let force = load.pressure_force_n.norm();
        let k = load.normal_stiffness_n_per_m;
        if !(force > 0.0 && k > 0.0) {
            for axis in CARRYING_AXES {
                joint.data.set_motor(axis, 0.0, 0.0, 0.0, 0.0);
            }
            return;
        }
        let n = load.pressure_force_n / force;
        let (t1, t2) = tangent_axes(&n);
        let rotation = UnitQuaternion::from_matrix(&Matrix3::from_columns(&[n, t1, t2]));
        let frame = to_pose(&Isometry3::from_parts(
            Translation3::from(load.centre_of_pressure.coords),
            rotation,
        ));
        joint
            .data
            .set_local_frame1(compliant_pose.inverse() * frame);
        joint.data.set_local_frame2(femur_pose.inverse() * frame);
        let c = beta * force;
        let s = &load.tilt_stiffness;
        // Tilt about t1 moves the elements along n by θ·(d·t2), about t2 by −θ·(d·t1).
        let k_about_t1 = t2.dot(&(s * t2));
        let k_about_t2 = t1.dot(&(s * t1));
        joint.data.set_motor(JointAxis::LinX, force / k, 0.0, k, c);
        // The tangential restoring force of a conforming patch, implicit within the step (the
        // resultant F₀ already holds the current one).
        let kt = &load.translation_stiffness;
        joint
            .data
            .set_motor(JointAxis::LinY, 0.0, 0.0, t1.dot(&(kt * t1)).max(0.0), 0.0);
        joint
            .data
            .set_motor(JointAxis::LinZ, 0.0, 0.0, t2.dot(&(kt * t2)).max(0.0), 0.0);
        // No damping about t1, the flexion (rolling) axis: the femur turns about it all through
        // the squat, and a damper there brakes the flexion like a viscous hinge.
        joint
            .data
            .set_motor(JointAxis::AngY, 0.0, 0.0, k_about_t1, 0.0);
        joint
            .data
            .set_motor(JointAxis::AngZ, 0.0, 0.0, k_about_t2, k_about_t2 * c / k);
    }

    /// The normal force the joint applied on the femur during the last step (N, a push
    /// positive, never below zero): the normal motor's impulse of the last solver substep over
    /// the substep length (rapier's motor impulse is negative when it pushes the bodies apart).
    pub fn normal_force(&self, world: &PhysicsWorld) -> f64 {
        let substeps = world.integration_parameters.num_solver_iterations as f64;
        let dt = world.integration_parameters.dt;
        world
            .impulse_joints
            .get(self.handle)
            .and_then(|j| j.data.motor(JointAxis::LinX))
            .map_or(0.0, |m| (-m.impulse * substeps / dt).max(0.0))
    }
}
