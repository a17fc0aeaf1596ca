//! [`ContactJoint`]: a compliant contact's load carried by a rapier joint, so that its
//! stiffness and damping are integrated implicitly.

use kneesim_contact::ContactLoad;
#[cfg(doc)]
use kneesim_contact::ContactStiffness;
use kneesim_prosthesis::parry_bridge::{to_glam_point, to_glam_vector, to_isometry, to_pose};
use nalgebra::Point3;
use rapier3d_f64::prelude::*;

use crate::ContactLinearisation;

/// The joint axes in joint-coordinate order (`LinX` the normal … `AngZ`).
const AXES: [JointAxis; 6] = [
    JointAxis::LinX,
    JointAxis::LinY,
    JointAxis::LinZ,
    JointAxis::AngX,
    JointAxis::AngY,
    JointAxis::AngZ,
];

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
/// the femur. At each contact update (every `solver.contact_update_interval_s`, 1 ms by
/// default) the elastic-foundation load is evaluated at the current state and linearised about
/// it; until the next update this joint — free in all six directions, with force-based motors on
/// the normal (`LinX`), the two tangents (`LinY`, `LinZ`) and the two tilts about the tangent
/// axes (`AngY`, `AngZ`), x along the contact normal `n` — then applies
///
/// `F = F₀ + k·Δδ + c·δ̇` along the normal, `F_t = −k_t·Δu_t − c_t·u̇_t` along each tangent,
/// `M = −k_θ·Δθ − c_θ·θ̇` about each tangent axis,
///
/// solved by rapier inside its step, and at each step between two updates
/// [`predict`](Self::predict) adds the coupling between the axes that these independent
/// springs leave out, explicitly: the joint then carries the whole linear prediction
/// `Q₀ − K·q` of the load. `F₀` is the pressure resultant, `k` the normal stiffness;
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
    linearisation: Option<ContactLinearisation>,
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
            linearisation: None,
        }
    }

    /// Sets the joint to carry `load` (evaluated at the bodies' current poses) from the next
    /// step on ([`ContactLinearisation`]), with Hunt–Crossley damping `beta` (s/m); an
    /// unloaded contact makes it inert.
    pub fn carry(&mut self, world: &mut PhysicsWorld, load: &ContactLoad, beta: f64) {
        self.linearisation = None;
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
        let lin = ContactLinearisation::new(
            load,
            beta,
            &to_isometry(&compliant_pose),
            &to_isometry(&femur_pose),
        );
        let Some(lin) = lin else {
            for axis in CARRYING_AXES {
                set_spring(&mut joint.data, axis, 0.0, 0.0, 0.0);
            }
            return;
        };
        joint
            .data
            .set_local_frame1(to_pose(&lin.frame_on_compliant));
        joint.data.set_local_frame2(to_pose(&lin.frame_on_femur));
        // The resultant as the normal spring's offset; the tangents and tilts restore the
        // evaluation's pose, implicit within each step (the resultant already holds the
        // current tangential load). About the origin, turning about the flexion axis presses a
        // conforming patch hardly at all, so that tilt's stiffness and damping are small and do
        // not brake the flexion.
        for (i, axis) in AXES.into_iter().enumerate() {
            if CARRYING_AXES.contains(&axis) {
                let target = if i == 0 {
                    lin.resultant_n / lin.springs[0]
                } else {
                    0.0
                };
                set_spring(
                    &mut joint.data,
                    axis,
                    target,
                    lin.springs[i],
                    lin.dampers[i],
                );
            }
        }
        self.linearisation = Some(lin);
    }

    /// Between two evaluations: the part of the full linear prediction `Q = Q₀ − K·q` of the
    /// load that the joint's independent axes do not carry, applied as a force and torque on
    /// the femur at the joint's origin and their opposites on the compliant body. `q` is the
    /// bodies' relative displacement since the last evaluation; each carrying axis keeps its
    /// own spring implicit, and the coupling `−Σⱼ≠ᵢ Kᵢⱼ·qⱼ` enters explicitly, one step
    /// behind — as it does, through the resultant, when the contact is evaluated at every
    /// step. The twist about the normal stays uncarried, as in an evaluation.
    pub fn predict(&self, world: &mut PhysicsWorld) {
        let Some(lin) = &self.linearisation else {
            return;
        };
        let poses = (
            world
                .bodies
                .get(self.compliant)
                .map(|b| to_isometry(b.position())),
            world
                .bodies
                .get(self.femur)
                .map(|b| to_isometry(b.position())),
        );
        let (Some(compliant), Some(femur)) = poses else {
            return;
        };
        let coupling = lin.coupling(&lin.displacement(&compliant, &femur));
        let axes = (compliant * lin.frame_on_compliant).rotation;
        let force = axes * coupling.fixed_rows::<3>(0);
        let torque = axes * coupling.fixed_rows::<3>(3);
        let at = to_glam_point(&Point3::from(
            (femur * lin.frame_on_femur).translation.vector,
        ));
        if let Some(f) = world.bodies.get_mut(self.femur) {
            f.add_force_at_point(to_glam_vector(&force), at, true);
            f.add_torque(to_glam_vector(&torque), true);
        }
        if let Some(c) = world.bodies.get_mut(self.compliant) {
            c.add_force_at_point(to_glam_vector(&-force), at, true);
            c.add_torque(to_glam_vector(&-torque), true);
        }
    }

    /// The linearisation the joint carries, if the contact was loaded at its last evaluation.
    pub fn linearisation(&self) -> Option<&ContactLinearisation> {
        self.linearisation.as_ref()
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
