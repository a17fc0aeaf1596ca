//! [`SquatWorld`]: the rapier scene of the squat and how to read it — the one seam between the
//! squat and the physics engine.

use kneesim_mesh::SurfaceMesh;
use kneesim_prosthesis::parry_bridge::{to_glam_point, to_isometry, to_point, to_pose, to_vector};
use kneesim_prosthesis::{ContactSurfaces, Landmarks, Prosthesis, SeatedPose};
use kneesim_trajectory::{BodyState, ContactSet, ForceElementState};
use nalgebra::{Point3, Vector3};
use rapier3d_f64::prelude::*;

use crate::{
    Blankevoort1991Ligament, ContactHook, ContactReference, SquatError, SquatSettings,
    read_contacts, read_contacts_against,
};

/// Collider handles of one body's articular surfaces.
struct SurfaceColliders {
    femur: Vec<ColliderHandle>,
    tibia_medial: ColliderHandle,
    tibia_lateral: ColliderHandle,
    tibia_intercondylar: Option<ColliderHandle>,
    patella: ColliderHandle,
}

/// A collateral ligament: femoral and tibial attachments (model frame) and its law.
#[derive(Debug, Clone, Copy)]
struct Ligament {
    femur: Point3<f64>,
    tibia: Point3<f64>,
    law: Blankevoort1991Ligament,
}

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

/// The rapier scene: ground, femur, tibia and patella with their articular colliders, the ankle
/// and hip constraints, the quadriceps spring, the patellar tendon and optional ligaments.
/// Bodies' local frames are the prosthesis's model frame.
pub struct SquatWorld {
    world: PhysicsWorld,
    hook: ContactHook,
    /// Femur body.
    pub femur: RigidBodyHandle,
    /// Tibia body.
    pub tibia: RigidBodyHandle,
    /// Patella body.
    pub patella: RigidBodyHandle,
    colliders: SurfaceColliders,
    quadriceps: ImpulseJointHandle,
    tendon: ImpulseJointHandle,
    ligaments: Vec<Ligament>,
    landmarks: Landmarks,
    quadriceps_stiffness: f64,
    quadriceps_damping: f64,
    quadriceps_rest: f64,
    tendon_length: f64,
    ligament_forces: Vec<ForceElementState>,
}

fn collider(
    mesh: &SurfaceMesh,
    groups: InteractionGroups,
    name: &str,
) -> Result<Collider, SquatError> {
    if mesh.is_empty() {
        return Err(SquatError::Build(format!(
            "the {name} articular surface is empty"
        )));
    }
    let vertices = mesh.vertices.iter().map(to_glam_point).collect();
    let builder = ColliderBuilder::trimesh_with_flags(
        vertices,
        mesh.triangles.clone(),
        TriMeshFlags::MERGE_DUPLICATE_VERTICES,
    )
    .map_err(|e| SquatError::Build(format!("{name} collision mesh: {e:?}")))?;
    Ok(builder
        .density(0.0)
        .friction(0.0)
        .collision_groups(groups)
        .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
        .build())
}

fn vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

impl SquatWorld {
    /// Builds the scene at the seated pose. The quadriceps rest length starts at
    /// `quadriceps_rest` (m).
    pub fn new(
        p: &Prosthesis,
        surfaces: &ContactSurfaces,
        seated: &SeatedPose,
        settings: &SquatSettings,
        quadriceps_rest: f64,
    ) -> Result<Self, SquatError> {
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
        ip.contact_recycling = false;
        ip.contact_clustering = s.contact_clustering;
        ip.friction_model = FrictionModel::Coulomb;

        let lm = p.landmarks;
        let a = &p.anthropometry;
        let ground = world.bodies.insert(RigidBodyBuilder::fixed());
        let body = |pose: &nalgebra::Isometry3<f64>,
                    com: Point3<f64>,
                    m: &kneesim_prosthesis::SegmentMass| {
            RigidBodyBuilder::dynamic()
                .pose(to_pose(pose))
                .additional_mass_properties(MassProperties::new(
                    to_glam_point(&com),
                    m.mass,
                    vec(&m.inertia),
                ))
                .can_sleep(false)
                .build()
        };
        let femur_com =
            lm.femur.hip + (lm.femur.knee_centre() - lm.femur.hip) * a.femur.com_fraction;
        let tibia_com = lm.tibia.plateau_centre()
            + (lm.tibia.ankle - lm.tibia.plateau_centre()) * a.tibia.com_fraction;
        let patella_com = p
            .patella
            .mesh
            .aabb()
            .map_or(lm.patella.dome_apex, |b| b.center());
        let femur = world
            .bodies
            .insert(body(&seated.femur, femur_com, &a.femur));
        let tibia = world
            .bodies
            .insert(body(&seated.tibia, tibia_com, &a.tibia));
        let mut patella_mass = a.patella;
        if patella_mass.mass < s.patella_min_mass_kg {
            let f = s.patella_min_mass_kg / patella_mass.mass.max(1e-12);
            patella_mass.mass *= f;
            patella_mass.inertia *= f;
        }
        let mut patella_body = body(&seated.patella, patella_com, &patella_mass);
        patella_body.set_angular_damping(s.patella_angular_damping_per_s);
        let patella = world.bodies.insert(patella_body);

        // Groups: femur 1 meets tibia 2 and patella 3; tibia and patella never meet.
        let g = |m: Group, f: Group| InteractionGroups::new(m, f, InteractionTestMode::And);
        let fg = g(Group::GROUP_1, Group::GROUP_2 | Group::GROUP_3);
        let tg = g(Group::GROUP_2, Group::GROUP_1);
        let pg = g(Group::GROUP_3, Group::GROUP_1);
        let insert = |c: Collider, h: RigidBodyHandle, w: &mut PhysicsWorld| {
            w.colliders.insert_with_parent(c, h, &mut w.bodies)
        };
        let mut femur_colliders = Vec::new();
        for (m, name) in [
            (&surfaces.femur_medial, "medial femoral"),
            (&surfaces.femur_lateral, "lateral femoral"),
            (&surfaces.femur_intercondylar, "femoral cam"),
        ] {
            if !m.is_empty() {
                femur_colliders.push(insert(collider(m, fg, name)?, femur, &mut world));
            }
        }
        let tibia_medial = insert(
            collider(&surfaces.tibia_medial, tg, "medial tibial")?,
            tibia,
            &mut world,
        );
        let tibia_lateral = insert(
            collider(&surfaces.tibia_lateral, tg, "lateral tibial")?,
            tibia,
            &mut world,
        );
        let tibia_intercondylar = if surfaces.tibia_intercondylar.is_empty() {
            None
        } else {
            Some(insert(
                collider(&surfaces.tibia_intercondylar, tg, "tibial post")?,
                tibia,
                &mut world,
            ))
        };
        let patella_c = insert(
            collider(&surfaces.patella, pg, "patellar")?,
            patella,
            &mut world,
        );

        // Ankle: spherical joint to ground; hip point: x and z held, rotations free.
        let ankle_w = seated.tibia * lm.tibia.ankle;
        let hip_w = seated.femur * lm.femur.hip;
        world.impulse_joints.insert(
            ground,
            tibia,
            SphericalJointBuilder::new()
                .local_anchor1(to_glam_point(&ankle_w))
                .local_anchor2(to_glam_point(&lm.tibia.ankle)),
            true,
        );
        world.impulse_joints.insert(
            ground,
            femur,
            GenericJointBuilder::new(JointAxesMask::LIN_X | JointAxesMask::LIN_Z)
                .local_anchor1(to_glam_point(&hip_w))
                .local_anchor2(to_glam_point(&lm.femur.hip)),
            true,
        );
        let k = settings.quadriceps_stiffness_n_per_mm * 1e3;
        let c = settings.tendon_damping_ns_per_mm * 1e3;
        let quadriceps = world.impulse_joints.insert(
            femur,
            patella,
            SpringJointBuilder::new(quadriceps_rest, k, c)
                .local_anchor1(to_glam_point(&lm.femur.quadriceps_origin))
                .local_anchor2(to_glam_point(&lm.patella.quadriceps_attachment)),
            true,
        );
        let tendon_length = a.patellar_tendon_length;
        let tendon = world.impulse_joints.insert(
            tibia,
            patella,
            RopeJointBuilder::new(tendon_length)
                .local_anchor1(to_glam_point(&lm.tibia.tuberosity))
                .local_anchor2(to_glam_point(&lm.patella.tendon_attachment)),
            true,
        );
        let ligaments = if settings.ligaments {
            let length =
                |f: Point3<f64>, t: Point3<f64>| ((seated.femur * f) - (seated.tibia * t)).norm();
            let lig = |f: Point3<f64>, t: Point3<f64>, k_mm: f64| Ligament {
                femur: f,
                tibia: t,
                law: Blankevoort1991Ligament::from_stiffness(k_mm * 1e3, length(f, t), c),
            };
            vec![
                lig(
                    lm.femur.medial_epicondyle,
                    lm.tibia.mcl_insertion,
                    settings.mcl_stiffness_n_per_mm,
                ),
                lig(
                    lm.femur.lateral_epicondyle,
                    lm.tibia.lcl_insertion,
                    settings.lcl_stiffness_n_per_mm,
                ),
            ]
        } else {
            Vec::new()
        };
        let mut reference = vec![tibia_medial, tibia_lateral];
        reference.extend(tibia_intercondylar);
        let hook = ContactHook::new(
            settings.static_friction,
            settings.dynamic_friction,
            settings.stiction_velocity_m_s,
        )
        .with_reference_surfaces(reference, patella_c);
        Ok(Self {
            world,
            hook,
            femur,
            tibia,
            patella,
            colliders: SurfaceColliders {
                femur: femur_colliders,
                tibia_medial,
                tibia_lateral,
                tibia_intercondylar,
                patella: patella_c,
            },
            quadriceps,
            tendon,
            ligaments,
            landmarks: lm,
            quadriceps_stiffness: k,
            quadriceps_damping: c,
            quadriceps_rest,
            tendon_length,
            ligament_forces: Vec::new(),
        })
    }

    /// Time step (s).
    pub fn dt(&self) -> f64 {
        self.world.integration_parameters.dt
    }

    fn substeps(&self) -> f64 {
        self.world.integration_parameters.num_solver_iterations as f64
    }

    /// Sets the quadriceps rest length (m).
    pub fn set_quadriceps_rest_length(&mut self, rest: f64) {
        self.quadriceps_rest = rest;
        let (k, c) = (self.quadriceps_stiffness, self.quadriceps_damping);
        if let Some(j) = self.world.impulse_joints.get_mut(self.quadriceps, true) {
            j.data.set_motor_position(JointAxis::LinX, rest, k, c);
        }
    }

    /// Current quadriceps rest length (m).
    pub fn quadriceps_rest_length(&self) -> f64 {
        self.quadriceps_rest
    }

    /// Advances one step with a downward hip load of `load` (N): forces are cleared, the load
    /// (space-fixed, −y) and the ligament forces applied, then rapier steps.
    pub fn step(&mut self, load: f64) {
        let hip = self.landmarks.femur.hip;
        let states: Vec<_> = self
            .ligaments
            .iter()
            .map(|l| self.force_element(self.femur, l.femur, self.tibia, l.tibia))
            .collect();
        if let Some(f) = self.world.bodies.get_mut(self.femur) {
            f.reset_forces(true);
            f.reset_torques(true);
            let at = *f.position() * to_glam_point(&hip);
            f.add_force_at_point(Vector::new(0.0, -load, 0.0), at, true);
        }
        if let Some(t) = self.world.bodies.get_mut(self.tibia) {
            t.reset_forces(true);
            t.reset_torques(true);
        }
        self.ligament_forces.clear();
        for (lig, mut st) in self.ligaments.iter().zip(states) {
            st.force = lig.law.tension(st.length, st.rate);
            st.rest_length = lig.law.slack_length;
            let dir = (st.to - st.from) / st.length.max(1e-12); // femur → tibia
            if let Some(f) = self.world.bodies.get_mut(self.femur) {
                f.add_force_at_point(vec(&(dir * st.force)), to_glam_point(&st.from), true);
            }
            if let Some(t) = self.world.bodies.get_mut(self.tibia) {
                t.add_force_at_point(vec(&(-dir * st.force)), to_glam_point(&st.to), true);
            }
            self.ligament_forces.push(st);
        }
        self.world.step_with_events(&self.hook, &());
    }

    /// State of a body.
    pub fn body_state(&self, h: RigidBodyHandle) -> BodyState {
        match self.world.bodies.get(h) {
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

    fn force_element(
        &self,
        b1: RigidBodyHandle,
        p1: Point3<f64>,
        b2: RigidBodyHandle,
        p2: Point3<f64>,
    ) -> ForceElementState {
        let s1 = self.body_state(b1);
        let s2 = self.body_state(b2);
        let (from, to) = (s1.to_world(&p1), s2.to_world(&p2));
        let d = to - from;
        let length = d.norm();
        let u = d / length.max(1e-12);
        let rate = (s2.velocity_at(&to) - s1.velocity_at(&from)).dot(&u);
        ForceElementState {
            from,
            to,
            length,
            rate,
            rest_length: 0.0,
            force: 0.0,
        }
    }

    /// The quadriceps spring: geometry, and the tension rapier's spring applied during the last
    /// step (motor impulse / dt).
    pub fn quadriceps(&self) -> ForceElementState {
        let lm = &self.landmarks;
        let mut st = self.force_element(
            self.femur,
            lm.femur.quadriceps_origin,
            self.patella,
            lm.patella.quadriceps_attachment,
        );
        st.rest_length = self.quadriceps_rest;
        let impulse = self
            .world
            .impulse_joints
            .get(self.quadriceps)
            .and_then(|j| j.data.motor(JointAxis::LinX))
            .map_or(0.0, |m| m.impulse);
        // Joint impulses are per solver substep (the last one).
        st.force = impulse.abs() * self.substeps() / self.dt();
        st
    }

    /// The patellar tendon: geometry, and its tension (rope limit impulse / dt).
    pub fn patellar_tendon(&self) -> ForceElementState {
        let lm = &self.landmarks;
        let mut st = self.force_element(
            self.tibia,
            lm.tibia.tuberosity,
            self.patella,
            lm.patella.tendon_attachment,
        );
        st.rest_length = self.tendon_length;
        let impulse = self
            .world
            .impulse_joints
            .get(self.tendon)
            .and_then(|j| j.data.limits(JointAxis::LinX))
            .map_or(0.0, |l| l.impulse);
        st.force = impulse.abs() * self.substeps() / self.dt();
        st
    }

    /// Ligament states of the last step (empty without ligaments).
    pub fn ligaments(&self) -> &[ForceElementState] {
        &self.ligament_forces
    }

    /// Contact forces and points of the last step, as forces on the femur.
    pub fn contacts(&self) -> ContactReadings {
        let c = &self.colliders;
        let read = |other: ColliderHandle| read_contacts(&self.world, &c.femur, other);
        ContactReadings {
            medial: read(c.tibia_medial),
            lateral: read(c.tibia_lateral),
            cam_post: c.tibia_intercondylar.map(read).unwrap_or_default(),
            patellofemoral: read_contacts_against(
                &self.world,
                &c.femur,
                c.patella,
                ContactReference::Femur,
            ),
        }
    }

    /// Rate of knee flexion (rad/s): the tibia's angular velocity relative to the femur about
    /// the tibial medio-lateral axis.
    pub fn flexion_rate(&self) -> f64 {
        let f = self.body_state(self.femur);
        let t = self.body_state(self.tibia);
        -(f.angvel - t.angvel).dot(&(t.pose.rotation * Vector3::x()))
    }

    /// Knee flexion (rad): the angle of the femoral long axis to the tibial one in the tibia's
    /// sagittal plane, zero at the model's extension.
    pub fn flexion(&self) -> f64 {
        self.body_state(self.femur)
            .flexion_relative_to(&self.body_state(self.tibia))
    }
}
