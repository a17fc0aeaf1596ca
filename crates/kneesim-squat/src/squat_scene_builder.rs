//! [`SquatSceneBuilder`]: builds the rapier scene of the squat at the seated pose — the
//! physics world, the bodies, their colliders, the ankle and hip constraints, the extensor
//! mechanism, the ligaments and the compliant contacts.

use kneesim_prosthesis::parry_bridge::{to_glam_point, to_glam_vector, to_pose};
use kneesim_prosthesis::{ContactSurfaces, Landmarks, Prosthesis, SeatedPose, SegmentMass};
use nalgebra::{Isometry3, Point3};
use rapier3d_f64::prelude::*;

use crate::compliant_contact_state::CompliantContactState;
use crate::knee_bodies::KneeBodies;
use crate::ligament_forces::LigamentForces;
use crate::patellar_tendon::PatellarTendon;
use crate::quadriceps::Quadriceps;
use crate::surface_colliders::SurfaceColliders;
use crate::{ContactHook, ContactModel, SolverSettings, SquatError, SquatSettings};

/// The built scene, handed to [`SquatWorld`](crate::SquatWorld).
pub(crate) struct SquatScene {
    /// The physics world with every body, collider and joint.
    pub world: PhysicsWorld,
    /// One-sided tibial and patellar contact with slip-dependent friction.
    pub hook: ContactHook,
    /// Femur, tibia and patella.
    pub bodies: KneeBodies,
    /// The articular colliders.
    pub colliders: SurfaceColliders,
    /// The elastic-foundation contacts (`None` for rapier's contact).
    pub compliant: Option<CompliantContactState>,
    /// The quadriceps spring.
    pub quadriceps: Quadriceps,
    /// The patellar tendon rope.
    pub tendon: PatellarTendon,
    /// The ligaments (explicit forces).
    pub ligaments: LigamentForces,
}

/// What the scene is built from: the prosthesis, its cropped articular surfaces, the seated
/// pose and the settings.
pub(crate) struct SquatSceneBuilder<'a> {
    /// The loaded prosthesis (landmarks, segments, contact material).
    pub prosthesis: &'a Prosthesis,
    /// Its articular surfaces per compartment.
    pub surfaces: &'a ContactSurfaces,
    /// The start pose.
    pub seated: &'a SeatedPose,
    /// The squat's settings.
    pub settings: &'a SquatSettings,
}

impl SquatSceneBuilder<'_> {
    /// Builds the scene with the quadriceps rest length `quadriceps_rest` (m, whole path).
    /// Inserted in this order (rapier's results depend on it): bodies, colliders, ankle and
    /// hip constraints, quadriceps, tendon, compliant contact joints.
    pub(crate) fn build(&self, quadriceps_rest: f64) -> Result<SquatScene, SquatError> {
        let (p, settings) = (self.prosthesis, self.settings);
        let mut world = physics_world(settings);
        let (ground, bodies) = self.insert_bodies(&mut world);
        let colliders =
            SurfaceColliders::insert(&mut world, &bodies, self.surfaces, settings.contact)?;
        insert_constraints(&mut world, (ground, &bodies), &p.landmarks, self.seated);
        let quadriceps = Quadriceps::insert(
            &mut world,
            (bodies.femur, bodies.patella),
            &p.landmarks,
            self.seated,
            settings,
            quadriceps_rest,
        );
        let tendon = PatellarTendon::insert(
            &mut world,
            (bodies.tibia, bodies.patella),
            &p.landmarks,
            p.anthropometry.patellar_tendon_length,
        );
        let ligaments = LigamentForces::collaterals(&p.landmarks, self.seated, settings);
        let compliant = match settings.contact {
            ContactModel::ElasticFoundation => Some(CompliantContactState::insert(
                &mut world,
                &bodies,
                self.surfaces,
                &p.contact_material,
                settings,
            )?),
            ContactModel::Rapier => None,
        };
        let hook = ContactHook::new(
            settings.static_friction,
            settings.dynamic_friction,
            settings.stiction_velocity_m_s,
        )
        .with_reference_surfaces(colliders.tibial_references(), colliders.patella);
        Ok(SquatScene {
            world,
            hook,
            bodies,
            colliders,
            compliant,
            quadriceps,
            tendon,
            ligaments,
        })
    }

    /// Ground, femur, tibia and patella at the seated pose, with their segment masses (the
    /// patella scaled up to the solver's minimum mass, inertia with it).
    fn insert_bodies(&self, world: &mut PhysicsWorld) -> (RigidBodyHandle, KneeBodies) {
        let (p, seated, s) = (self.prosthesis, self.seated, &self.settings.solver);
        let lm = p.landmarks;
        let a = &p.anthropometry;
        let femur_com =
            lm.femur.hip + (lm.femur.knee_centre() - lm.femur.hip) * a.femur.com_fraction;
        let tibia_com = lm.tibia.plateau_centre()
            + (lm.tibia.ankle - lm.tibia.plateau_centre()) * a.tibia.com_fraction;
        let patella_com = p
            .patella
            .mesh
            .aabb()
            .map_or(lm.patella.dome_apex, |b| b.center());
        let mut patella_body = body(&seated.patella, patella_com, &patella_mass(a.patella, s));
        patella_body.set_angular_damping(s.patella_angular_damping_per_s);
        let ground = world.bodies.insert(RigidBodyBuilder::fixed());
        let femur = world
            .bodies
            .insert(body(&seated.femur, femur_com, &a.femur));
        let tibia = world
            .bodies
            .insert(body(&seated.tibia, tibia_com, &a.tibia));
        let patella = world.bodies.insert(patella_body);
        (
            ground,
            KneeBodies {
                femur,
                tibia,
                patella,
            },
        )
    }
}

/// A dynamic body at `pose` with the mass properties `m` about its centre of mass `com`
/// (model frame), never sleeping.
fn body(pose: &Isometry3<f64>, com: Point3<f64>, m: &SegmentMass) -> RigidBody {
    RigidBodyBuilder::dynamic()
        .pose(to_pose(pose))
        .additional_mass_properties(MassProperties::new(
            to_glam_point(&com),
            m.mass,
            to_glam_vector(&m.inertia),
        ))
        .can_sleep(false)
        .build()
}

/// The patella's mass properties, scaled up (inertia with the mass) to the solver's
/// `patella_min_mass_kg` if lighter.
fn patella_mass(mut patella: SegmentMass, s: &SolverSettings) -> SegmentMass {
    if patella.mass < s.patella_min_mass_kg {
        let f = s.patella_min_mass_kg / patella.mass.max(f64::MIN_POSITIVE);
        patella.mass *= f;
        patella.inertia *= f;
    }
    patella
}

/// A physics world with the solver settings of the squat.
fn physics_world(settings: &SquatSettings) -> PhysicsWorld {
    let s = &settings.solver;
    let mut world = PhysicsWorld::new();
    world.gravity = if settings.gravity {
        Vector::new(0.0, -kneesim_prosthesis::STANDARD_GRAVITY, 0.0)
    } else {
        Vector::ZERO
    };
    let ip = &mut world.integration_parameters;
    ip.dt = s.dt_s;
    ip.normalized_prediction_distance = s.prediction_distance_m;
    ip.normalized_allowed_linear_error = s.allowed_linear_error_m;
    ip.normalized_max_corrective_velocity = s.max_corrective_velocity_m_s;
    ip.contact_softness.natural_frequency = s.contact_natural_frequency_hz;
    ip.static_contact_softness.natural_frequency = 2.0 * s.contact_natural_frequency_hz;
    ip.num_solver_iterations = s.solver_iterations;
    ip.num_internal_pgs_iterations = s.pgs_iterations;
    ip.contact_recycling = false;
    ip.contact_clustering = s.contact_clustering;
    ip.friction_model = FrictionModel::Coulomb;
    world
}

/// Ankle (spherical joint to ground) and hip point (x and z held, rotations free).
fn insert_constraints(
    world: &mut PhysicsWorld,
    (ground, bodies): (RigidBodyHandle, &KneeBodies),
    lm: &Landmarks,
    seated: &SeatedPose,
) {
    let ankle_w = seated.tibia * lm.tibia.ankle;
    let hip_w = seated.femur * lm.femur.hip;
    world.impulse_joints.insert(
        ground,
        bodies.tibia,
        SphericalJointBuilder::new()
            .local_anchor1(to_glam_point(&ankle_w))
            .local_anchor2(to_glam_point(&lm.tibia.ankle)),
        true,
    );
    world.impulse_joints.insert(
        ground,
        bodies.femur,
        GenericJointBuilder::new(JointAxesMask::LIN_X | JointAxesMask::LIN_Z)
            .local_anchor1(to_glam_point(&hip_w))
            .local_anchor2(to_glam_point(&lm.femur.hip)),
        true,
    );
}
