//! [`ContactJoint`]: a compliant contact's load carried by a rapier joint, so that its
//! stiffness and damping are integrated implicitly.

use kneesim_contact::ContactLoad;
#[cfg(doc)]
use kneesim_contact::ContactStiffness;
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

/// The joint's frame moves at most this far from the centre of pressure along the normal
/// (m): beyond it a patch is flat enough that the coupling does not matter.
const MAX_PIVOT_OFFSET_M: f64 = 0.2;

/// One compliant contact's load as an implicit spring–damper between the compliant body and
/// the femur. At each contact update (every `solver.contact_update_interval_s`, 1 ms by
/// default) the elastic-foundation load is evaluated at the current state and linearised about
/// it; until the next update this joint — free in all six directions, with force-based motors on
/// the normal (`LinX`), the two tangents (`LinY`, `LinZ`) and the two tilts about the tangent
/// axes (`AngY`, `AngZ`), x along the contact normal `n` — then applies
///
/// `F = F₀ + k·Δδ + c·δ̇` along the normal, `F_t = −k_t·Δu_t − c_t·u̇_t` along each tangent,
/// `M = −k_θ·Δθ − c_θ·θ̇` about each tangent axis,
///
/// solved by rapier inside its step. `F₀` is the pressure resultant, `k` the normal stiffness;
/// `k_t`, `k_θ` are the diagonal of the material [`ContactStiffness`] `K = Σ kᵢ·gᵢ·gᵢᵀ` and
/// `c`, `c_t`, `c_θ` that of the per-element Hunt–Crossley damping `β·Σ pᵢAᵢ·gᵢ·gᵢᵀ`
/// (`gᵢ = [nᵢ; (xᵢ − o) × nᵢ]`), both about the joint's origin `o`.
///
/// **The origin.** The joint's axes are independent springs, so the translation–rotation
/// coupling of `K` is not carried implicitly. About the centre of pressure that coupling is as
/// large as it can be on a conforming patch (turning the femur about its condyle's centre
/// presses no element, but reads there as a tangential shift plus a tilt, each resisted).
/// The origin is therefore put on the normal through the centre of pressure at the point
/// where the antero-posterior translation and the flexion tilt uncouple
/// ([`ContactStiffness::sagittal_pivot`]): the centre of the sagittal curvature the patch
/// conforms to. There rolling and spinning of the condyle press nothing and are not braked,
/// while an antero-posterior shift of the femur in its dish meets the patch's stiffness and
/// damping. Measured on the default stand-in (`docs/notes/compliant-contact.md`): the
/// tibia's ~85 Hz antero-posterior vibration fell from 0.14 mm to 0.02 mm rms of the centre
/// of pressure, the forces unchanged within 0.5 %.
///
/// The same loads applied as explicit forces are unstable at the squat's time step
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

/// Sets `axis`'s force-based motor to the spring–damper `k`, `c` about `target`. A motor with
/// no stiffness and no damping would be a hard lock in rapier (its constraint force mixing
/// becomes zero), so such an axis gets a zero force limit instead: it carries nothing.
fn set_spring(joint: &mut GenericJoint, axis: JointAxis, target: f64, k: f64, c: f64) {
    joint.set_motor(axis, target, 0.0, k, c);
    let free = !(k > 0.0 || c > 0.0);
    joint.set_motor_max_force(axis, if free { 0.0 } else { f64::INFINITY });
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
            set_spring(&mut joint, axis, 0.0, 0.0, 0.0);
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
                set_spring(&mut joint.data, axis, 0.0, 0.0, 0.0);
            }
            return;
        }
        let n = load.pressure_force_n / force;
        let (t1, t2) = tangent_axes(&n);
        // The frame sits on the normal through the centre of pressure, at the point about which
        // the antero-posterior translation and the flexion tilt do not couple (the centre of
        // the sagittal curvature the patch conforms to): the coupling the joint's independent
        // axes cannot carry is then nil there, and rolling about that centre presses nothing.
        let pivot = load.stiffness.sagittal_pivot(
            &load.centre_of_pressure,
            &n,
            &t1,
            &t2,
            MAX_PIVOT_OFFSET_M,
        );
        let rotation = UnitQuaternion::from_matrix(&Matrix3::from_columns(&[n, t1, t2]));
        let frame = to_pose(&Isometry3::from_parts(
            Translation3::from(pivot.coords),
            rotation,
        ));
        joint
            .data
            .set_local_frame1(compliant_pose.inverse() * frame);
        joint.data.set_local_frame2(femur_pose.inverse() * frame);
        let k_blocks = load.stiffness.about(&pivot);
        // Per-element Hunt–Crossley damping, linearised about the same point: β·Σ pᵢAᵢ·gᵢgᵢᵀ.
        let c_blocks = load.pressure_tensor.about(&pivot);
        let along = |m: &Matrix3<f64>, a: &Vector3<f64>| a.dot(&(m * a)).max(0.0);
        let (kt, kr) = (&k_blocks.translation, &k_blocks.rotation);
        let (ct, cr) = (&c_blocks.translation, &c_blocks.rotation);
        set_spring(
            &mut joint.data,
            JointAxis::LinX,
            force / k,
            k,
            beta * along(ct, &n),
        );
        // The tangential restoring force of a conforming patch, implicit within the step (the
        // resultant F₀ already holds the current one).
        for (axis, t) in [(JointAxis::LinY, &t1), (JointAxis::LinZ, &t2)] {
            set_spring(
                &mut joint.data,
                axis,
                0.0,
                along(kt, t),
                beta * along(ct, t),
            );
        }
        // About the pivot, turning about the flexion axis t1 presses a conforming patch hardly
        // at all, so its stiffness and damping there are small and do not brake the flexion.
        for (axis, t) in [(JointAxis::AngY, &t1), (JointAxis::AngZ, &t2)] {
            set_spring(
                &mut joint.data,
                axis,
                0.0,
                along(kr, t),
                beta * along(cr, t),
            );
        }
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
