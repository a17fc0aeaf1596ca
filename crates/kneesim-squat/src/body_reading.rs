//! Reading bodies and two-point force elements back from the rapier world: [`body_state`] and
//! [`force_element_state`].

use kneesim_prosthesis::parry_bridge::{to_isometry, to_point, to_vector};
use kneesim_trajectory::{BodyState, ForceElementState};
use nalgebra::{Point3, Vector3};
use rapier3d_f64::prelude::*;

/// State of a body of `world` (the identity at rest if the handle is gone).
pub(crate) fn body_state(world: &PhysicsWorld, h: RigidBodyHandle) -> BodyState {
    match world.bodies.get(h) {
        Some(b) => BodyState {
            pose: to_isometry(b.position()),
            linvel: to_vector(b.linvel()),
            angvel: to_vector(b.angvel()),
            com: to_point(b.center_of_mass()),
        },
        None => BodyState {
            pose: nalgebra::Isometry3::identity(),
            linvel: Vector3::zeros(),
            angvel: Vector3::zeros(),
            com: Point3::origin(),
        },
    }
}

/// The geometry of a straight force element from `p1` on body `b1` to `p2` on body `b2`
/// (both in their body's model frame): world end points (m), length (m) and lengthening rate
/// (m/s); its rest length and force are left at 0 for the element to fill in.
pub(crate) fn force_element_state(
    world: &PhysicsWorld,
    (b1, p1): (RigidBodyHandle, Point3<f64>),
    (b2, p2): (RigidBodyHandle, Point3<f64>),
) -> ForceElementState {
    let s1 = body_state(world, b1);
    let s2 = body_state(world, b2);
    let (from, to) = (s1.to_world(&p1), s2.to_world(&p2));
    let d = to - from;
    let length = d.norm();
    let u = d / length.max(1e-12);
    let rate = (s2.velocity_at(&to) - s1.velocity_at(&from)).dot(&u);
    ForceElementState {
        from,
        to,
        length_m: length,
        rate_m_s: rate,
        rest_length_m: 0.0,
        force_n: 0.0,
    }
}

/// The tension (N) of a joint whose last solver substep applied `impulse` (N·s): joint
/// impulses are per substep, so the force is `|impulse| · substeps / dt`.
pub(crate) fn joint_tension(world: &PhysicsWorld, impulse: f64) -> f64 {
    let ip = &world.integration_parameters;
    impulse.abs() * ip.num_solver_iterations as f64 / ip.dt
}
