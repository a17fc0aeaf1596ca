//! [`SquatWorld`]: the rapier scene of the squat and how to read it — the one seam between the
//! squat and the physics engine.

use kneesim_mesh::SurfaceMesh;
use kneesim_prosthesis::parry_bridge::{to_glam_point, to_isometry, to_point, to_pose, to_vector};
use kneesim_prosthesis::{ContactSurfaces, Landmarks, Prosthesis, SeatedPose, WrapPath};
use kneesim_trajectory::{BodyState, ContactSet, ForceElementState, PressureMap};
use nalgebra::{Point3, Vector3};
use rapier3d_f64::prelude::*;

use crate::compliant_contacts::{CompliantContacts, CompliantLoads};
use crate::{
    Blankevoort1991Ligament, ContactHook, ContactJoint, ContactModel, ContactReference,
    SolverSettings, SquatError, SquatSettings, read_contacts, read_contacts_against,
};

/// Collider handles of one body's articular surfaces.
/// Compartments without a collider are in compliant contact.
struct SurfaceColliders {
    femur: Vec<ColliderHandle>,
    tibia_medial: Option<ColliderHandle>,
    tibia_lateral: Option<ColliderHandle>,
    tibia_intercondylar: Option<ColliderHandle>,
    patella: Option<ColliderHandle>,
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
    compliant: Option<CompliantContacts>,
    contact_joints: Option<[ContactJoint; 3]>,
    damping_s_per_m: f64,
    compliant_readings: Option<CompliantLoads>,
    capture_pressure: bool,
    /// Steps between two evaluations of the compliant contacts.
    contact_update_steps: usize,
    /// Steps since the last evaluation of the compliant contacts.
    steps_since_contact_update: usize,
    pressure_map: Option<PressureMap>,
    quadriceps: ImpulseJointHandle,
    tendon: ImpulseJointHandle,
    ligaments: Vec<Ligament>,
    landmarks: Landmarks,
    quadriceps_stiffness: f64,
    quadriceps_damping: f64,
    quadriceps_rest: f64,
    quadriceps_path: WrapPath,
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

/// The rapier bodies of the squat, before colliders and joints.
struct Bodies {
    ground: RigidBodyHandle,
    femur: RigidBodyHandle,
    tibia: RigidBodyHandle,
    patella: RigidBodyHandle,
}

/// The spring and rope joints of the extensor mechanism and the collateral ligaments.
struct ForceElements {
    quadriceps: ImpulseJointHandle,
    quadriceps_path: WrapPath,
    tendon: ImpulseJointHandle,
    tendon_length: f64,
    ligaments: Vec<Ligament>,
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

/// Ground, femur, tibia and patella at the seated pose, with their segment masses (the
/// patella scaled up to the solver's minimum mass, inertia with it).
fn insert_bodies(
    world: &mut PhysicsWorld,
    p: &Prosthesis,
    seated: &SeatedPose,
    s: &SolverSettings,
) -> Bodies {
    let lm = p.landmarks;
    let a = &p.anthropometry;
    let body =
        |pose: &nalgebra::Isometry3<f64>, com: Point3<f64>, m: &kneesim_prosthesis::SegmentMass| {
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
    let femur_com = lm.femur.hip + (lm.femur.knee_centre() - lm.femur.hip) * a.femur.com_fraction;
    let tibia_com = lm.tibia.plateau_centre()
        + (lm.tibia.ankle - lm.tibia.plateau_centre()) * a.tibia.com_fraction;
    let patella_com = p
        .patella
        .mesh
        .aabb()
        .map_or(lm.patella.dome_apex, |b| b.center());
    let mut patella_mass = a.patella;
    if patella_mass.mass < s.patella_min_mass_kg {
        let f = s.patella_min_mass_kg / patella_mass.mass.max(f64::MIN_POSITIVE);
        patella_mass.mass *= f;
        patella_mass.inertia *= f;
    }
    let mut patella_body = body(&seated.patella, patella_com, &patella_mass);
    patella_body.set_angular_damping(s.patella_angular_damping_per_s);
    Bodies {
        ground: world.bodies.insert(RigidBodyBuilder::fixed()),
        femur: world
            .bodies
            .insert(body(&seated.femur, femur_com, &a.femur)),
        tibia: world
            .bodies
            .insert(body(&seated.tibia, tibia_com, &a.tibia)),
        patella: world.bodies.insert(patella_body),
    }
}

/// Rapier's trimesh colliders: one per femoral and tibial compartment and the patellar dome
/// for the rigid contact model; only the cam and post (if any) for the compliant one. Groups:
/// femur 1 meets tibia 2 and patella 3; tibia and patella never meet.
fn insert_colliders(
    world: &mut PhysicsWorld,
    bodies: &Bodies,
    surfaces: &ContactSurfaces,
    model: ContactModel,
) -> Result<SurfaceColliders, SquatError> {
    let g = |m: Group, f: Group| InteractionGroups::new(m, f, InteractionTestMode::And);
    let fg = g(Group::GROUP_1, Group::GROUP_2 | Group::GROUP_3);
    let tg = g(Group::GROUP_2, Group::GROUP_1);
    let pg = g(Group::GROUP_3, Group::GROUP_1);
    let rigid = model == ContactModel::Rapier;
    let mut insert = |mesh: &SurfaceMesh, groups, name: &str, body| -> Result<_, SquatError> {
        if mesh.is_empty() {
            return Ok(None);
        }
        let c = collider(mesh, groups, name)?;
        Ok(Some(world.colliders.insert_with_parent(
            c,
            body,
            &mut world.bodies,
        )))
    };
    let mut femur = Vec::new();
    if rigid {
        femur.extend(insert(
            &surfaces.femur_medial,
            fg,
            "medial femoral",
            bodies.femur,
        )?);
        femur.extend(insert(
            &surfaces.femur_lateral,
            fg,
            "lateral femoral",
            bodies.femur,
        )?);
    }
    femur.extend(insert(
        &surfaces.femur_intercondylar,
        fg,
        "femoral cam",
        bodies.femur,
    )?);
    let required = |name: &str, c: Option<ColliderHandle>| {
        c.ok_or_else(|| SquatError::Build(format!("the {name} articular surface is empty")))
    };
    let (tibia_medial, tibia_lateral, patella) = if rigid {
        (
            Some(required(
                "medial tibial",
                insert(&surfaces.tibia_medial, tg, "medial tibial", bodies.tibia)?,
            )?),
            Some(required(
                "lateral tibial",
                insert(&surfaces.tibia_lateral, tg, "lateral tibial", bodies.tibia)?,
            )?),
            Some(required(
                "patellar",
                insert(&surfaces.patella, pg, "patellar", bodies.patella)?,
            )?),
        )
    } else {
        (None, None, None)
    };
    let tibia_intercondylar = insert(
        &surfaces.tibia_intercondylar,
        tg,
        "tibial post",
        bodies.tibia,
    )?;
    Ok(SurfaceColliders {
        femur,
        tibia_medial,
        tibia_lateral,
        tibia_intercondylar,
        patella,
    })
}

/// Ankle (spherical joint to ground) and hip point (x and z held, rotations free).
fn insert_constraints(
    world: &mut PhysicsWorld,
    bodies: &Bodies,
    lm: &Landmarks,
    seated: &SeatedPose,
) {
    let ankle_w = seated.tibia * lm.tibia.ankle;
    let hip_w = seated.femur * lm.femur.hip;
    world.impulse_joints.insert(
        bodies.ground,
        bodies.tibia,
        SphericalJointBuilder::new()
            .local_anchor1(to_glam_point(&ankle_w))
            .local_anchor2(to_glam_point(&lm.tibia.ankle)),
        true,
    );
    world.impulse_joints.insert(
        bodies.ground,
        bodies.femur,
        GenericJointBuilder::new(JointAxesMask::LIN_X | JointAxesMask::LIN_Z)
            .local_anchor1(to_glam_point(&hip_w))
            .local_anchor2(to_glam_point(&lm.femur.hip)),
        true,
    );
}

/// Quadriceps spring (rest length of its whole path `quadriceps_rest`, m), inextensible
/// patellar tendon, and the collateral ligaments if modelled (slack at the seated length).
/// The quadriceps spring joint spans only the free end of the path, from where it leaves the
/// femur's wrap cylinder to the patella (see [`SquatWorld::update_quadriceps_path`]).
fn insert_force_elements(
    world: &mut PhysicsWorld,
    bodies: &Bodies,
    p: &Prosthesis,
    seated: &SeatedPose,
    settings: &SquatSettings,
    quadriceps_rest: f64,
) -> ForceElements {
    let lm = &p.landmarks;
    let k = settings.quadriceps_stiffness_n_per_mm * 1e3;
    let c = settings.tendon_damping_ns_per_mm * 1e3;
    let quadriceps_path = lm.quadriceps_path(&seated.femur, &seated.patella);
    let quadriceps = world.impulse_joints.insert(
        bodies.femur,
        bodies.patella,
        SpringJointBuilder::new(quadriceps_rest - quadriceps_path.wrapped_length_m, k, c)
            .local_anchor1(to_glam_point(&quadriceps_path.departure))
            .local_anchor2(to_glam_point(&lm.patella.quadriceps_attachment)),
        true,
    );
    let tendon_length = p.anthropometry.patellar_tendon_length;
    let tendon = world.impulse_joints.insert(
        bodies.tibia,
        bodies.patella,
        RopeJointBuilder::new(tendon_length)
            .local_anchor1(to_glam_point(&lm.tibia.tuberosity))
            .local_anchor2(to_glam_point(&lm.patella.tendon_attachment)),
        true,
    );
    let length = |f: Point3<f64>, t: Point3<f64>| ((seated.femur * f) - (seated.tibia * t)).norm();
    let ligament = |f: Point3<f64>, t: Point3<f64>, k_n_per_mm: f64| Ligament {
        femur: f,
        tibia: t,
        law: Blankevoort1991Ligament::from_stiffness(k_n_per_mm * 1e3, length(f, t), c),
    };
    let ligaments = if settings.ligaments {
        vec![
            ligament(
                lm.femur.medial_epicondyle,
                lm.tibia.mcl_insertion,
                settings.mcl_stiffness_n_per_mm,
            ),
            ligament(
                lm.femur.lateral_epicondyle,
                lm.tibia.lcl_insertion,
                settings.lcl_stiffness_n_per_mm,
            ),
        ]
    } else {
        Vec::new()
    };
    ForceElements {
        quadriceps,
        quadriceps_path,
        tendon,
        tendon_length,
        ligaments,
    }
}

impl SquatWorld {
    /// Builds the scene at the seated pose with the contact model of `settings`. The
    /// quadriceps rest length starts at `quadriceps_rest` (m).
    pub fn new(
        p: &Prosthesis,
        surfaces: &ContactSurfaces,
        seated: &SeatedPose,
        settings: &SquatSettings,
        quadriceps_rest: f64,
    ) -> Result<Self, SquatError> {
        let mut world = physics_world(settings);
        let bodies = insert_bodies(&mut world, p, seated, &settings.solver);
        let colliders = insert_colliders(&mut world, &bodies, surfaces, settings.contact)?;
        insert_constraints(&mut world, &bodies, &p.landmarks, seated);
        let elements =
            insert_force_elements(&mut world, &bodies, p, seated, settings, quadriceps_rest);
        let compliant = match settings.contact {
            ContactModel::ElasticFoundation => Some(CompliantContacts::new(
                surfaces,
                &p.contact_material,
                settings,
            )?),
            ContactModel::Rapier => None,
        };
        let contact_joints = compliant.is_some().then(|| {
            [
                ContactJoint::insert(&mut world, bodies.tibia, bodies.femur),
                ContactJoint::insert(&mut world, bodies.tibia, bodies.femur),
                ContactJoint::insert(&mut world, bodies.patella, bodies.femur),
            ]
        });
        let mut reference: Vec<ColliderHandle> = colliders.tibia_medial.into_iter().collect();
        reference.extend(colliders.tibia_lateral);
        reference.extend(colliders.tibia_intercondylar);
        let hook = ContactHook::new(
            settings.static_friction,
            settings.dynamic_friction,
            settings.stiction_velocity_m_s,
        )
        .with_reference_surfaces(reference, colliders.patella);
        Ok(Self {
            world,
            hook,
            femur: bodies.femur,
            tibia: bodies.tibia,
            patella: bodies.patella,
            colliders,
            compliant,
            contact_joints,
            damping_s_per_m: settings.elastic_foundation.damping_s_per_m,
            compliant_readings: None,
            capture_pressure: false,
            contact_update_steps: settings.solver.contact_update_steps(),
            steps_since_contact_update: usize::MAX,
            pressure_map: None,
            quadriceps: elements.quadriceps,
            tendon: elements.tendon,
            ligaments: elements.ligaments,
            landmarks: p.landmarks,
            quadriceps_stiffness: settings.quadriceps_stiffness_n_per_mm * 1e3,
            quadriceps_damping: settings.tendon_damping_ns_per_mm * 1e3,
            quadriceps_rest,
            quadriceps_path: elements.quadriceps_path,
            tendon_length: elements.tendon_length,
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

    /// Sets the rest length of the whole quadriceps path (m); the next [`step`](Self::step)
    /// re-wraps the path and hands the spring its share.
    pub fn set_quadriceps_rest_length(&mut self, rest: f64) {
        self.quadriceps_rest = rest;
    }

    /// Re-wraps the quadriceps at the current poses: its spring joint runs from where the path
    /// leaves the femur's wrap cylinder ([`WrapPath::departure`], fixed in the femur during
    /// the step) to the patella, with the rest length of the whole path less the wrapped part.
    /// The spring's tension `k·(L − L₀) + c·L̇` is then that of the whole path, its pull on the
    /// patella is along the path's free end, and the femur receives the equal and opposite
    /// force at the departure point, which is what the origin pull and the cylinder's
    /// reaction add up to (see [`kneesim_prosthesis::WrapCylinder`]).
    fn update_quadriceps_path(&mut self) {
        let (femur, patella) = (
            self.body_state(self.femur).pose,
            self.body_state(self.patella).pose,
        );
        let path = self.landmarks.quadriceps_path(&femur, &patella);
        self.quadriceps_path = path;
        let rest = self.quadriceps_rest - path.wrapped_length_m;
        let (k, c) = (self.quadriceps_stiffness, self.quadriceps_damping);
        if let Some(j) = self.world.impulse_joints.get_mut(self.quadriceps, true) {
            j.data
                .set_local_anchor1(to_glam_point(&path.departure))
                .set_motor_position(JointAxis::LinX, rest, k, c);
        }
    }

    /// Current quadriceps rest length (m).
    pub fn quadriceps_rest_length(&self) -> f64 {
        self.quadriceps_rest
    }

    /// Advances one step with a downward hip load of `load` (N): the quadriceps is re-wrapped,
    /// forces are cleared, the load (space-fixed, −y), the ligament forces and the compliant
    /// contact loads applied, then rapier steps.
    pub fn step(&mut self, load: f64) {
        self.update_quadriceps_path();
        self.apply_load(load);
        self.apply_ligaments();
        self.apply_compliant_contact();
        self.world.step_with_events(&self.hook, &());
    }

    /// Clears the forces of the last step and applies the hip load.
    fn apply_load(&mut self, load: f64) {
        let hip = self.landmarks.femur.hip;
        for h in [self.femur, self.tibia, self.patella] {
            if let Some(b) = self.world.bodies.get_mut(h) {
                b.reset_forces(true);
                b.reset_torques(true);
            }
        }
        if let Some(f) = self.world.bodies.get_mut(self.femur) {
            let at = *f.position() * to_glam_point(&hip);
            f.add_force_at_point(Vector::new(0.0, -load, 0.0), at, true);
        }
    }

    /// Applies the collateral ligaments' tensions (Blankevoort 1991) to femur and tibia.
    fn apply_ligaments(&mut self) {
        let states: Vec<_> = self
            .ligaments
            .iter()
            .map(|l| self.force_element(self.femur, l.femur, self.tibia, l.tibia))
            .collect();
        self.ligament_forces.clear();
        for (lig, mut st) in self.ligaments.iter().zip(states) {
            st.force = lig.law.tension(st.length, st.rate);
            st.rest_length = lig.law.slack_length;
            let dir = (st.to - st.from) / st.length.max(f64::MIN_POSITIVE); // femur → tibia
            if let Some(f) = self.world.bodies.get_mut(self.femur) {
                f.add_force_at_point(vec(&(dir * st.force)), to_glam_point(&st.from), true);
            }
            if let Some(t) = self.world.bodies.get_mut(self.tibia) {
                t.add_force_at_point(vec(&(-dir * st.force)), to_glam_point(&st.to), true);
            }
            self.ligament_forces.push(st);
        }
    }

    /// Evaluates the elastic-foundation contacts at the current state (if that is the contact
    /// model and an update is due: every `contact_update_steps`, and in the step a pressure map
    /// is asked for) and hands their linearised loads to the contact joints, which rapier
    /// integrates implicitly during the step (see [`ContactJoint`]); between updates the joints
    /// keep the last linearisation. Friction is applied explicitly at each centre of pressure
    /// (on the femur, its opposite on the tibia or patella), every step.
    fn apply_compliant_contact(&mut self) {
        let (Some(contacts), Some(joints)) =
            (self.compliant.as_mut(), self.contact_joints.as_mut())
        else {
            return;
        };
        self.steps_since_contact_update = self.steps_since_contact_update.saturating_add(1);
        let due = self.steps_since_contact_update >= self.contact_update_steps;
        if due {
            self.steps_since_contact_update = 0;
        }
        // A pressure map is taken at an extra evaluation, off the regular updates.
        if due || self.capture_pressure {
            let states = [self.femur, self.tibia, self.patella].map(|h| body_state(&self.world, h));
            let mut map = self.capture_pressure.then(PressureMap::default);
            let loads = contacts.evaluate(&states[0], &states[1], &states[2], map.as_mut());
            self.capture_pressure = false;
            if map.is_some() {
                self.pressure_map = map;
            }
            for (load, joint) in [&loads.medial, &loads.lateral, &loads.patellofemoral]
                .into_iter()
                .zip(joints.iter_mut())
            {
                joint.carry(&mut self.world, load, self.damping_s_per_m);
            }
            self.compliant_readings = Some(loads);
        } else {
            for joint in joints.iter() {
                joint.predict(&mut self.world);
            }
        }
        self.apply_contact_friction();
    }

    /// Applies the last evaluation's friction forces at their centres of pressure: on the
    /// femur, and their opposites on the tibia and the patella.
    fn apply_contact_friction(&mut self) {
        let Some(loads) = &self.compliant_readings else {
            return;
        };
        let pairs = [
            (&loads.medial, self.tibia),
            (&loads.lateral, self.tibia),
            (&loads.patellofemoral, self.patella),
        ];
        for (load, other) in pairs {
            let at = to_glam_point(&load.centre_of_pressure);
            let friction = vec(&load.friction_n);
            if let Some(f) = self.world.bodies.get_mut(self.femur) {
                f.add_force_at_point(friction, at, true);
            }
            if let Some(o) = self.world.bodies.get_mut(other) {
                o.add_force_at_point(-friction, at, true);
            }
        }
    }

    /// Records the pressure field of the compliant contacts during the next step (see
    /// [`take_pressure_map`](Self::take_pressure_map)).
    pub fn capture_pressure_next_step(&mut self) {
        self.capture_pressure = true;
    }

    /// The pressure field captured during the last step asked for, once; `None` for rigid
    /// contact. Its time and flexion are left for the caller to fill in.
    pub fn take_pressure_map(&mut self) -> Option<PressureMap> {
        self.pressure_map.take()
    }

    /// State of a body.
    pub fn body_state(&self, h: RigidBodyHandle) -> BodyState {
        body_state(&self.world, h)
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

    /// The quadriceps: its free end (`from` where the path leaves the femur, `to` the patellar
    /// attachment), the length of the whole path and its rate, and the tension rapier's spring
    /// applied during the last step (motor impulse / dt).
    pub fn quadriceps(&self) -> ForceElementState {
        let lm = &self.landmarks;
        let mut st = self.force_element(
            self.femur,
            self.quadriceps_path.departure,
            self.patella,
            lm.patella.quadriceps_attachment,
        );
        st.length += self.quadriceps_path.wrapped_length_m;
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

    /// Contact forces and points of the last step, as forces on the femur: the compliant
    /// contacts' centres of pressure and patches, or rapier's solver contacts.
    pub fn contacts(&self) -> ContactReadings {
        let c = &self.colliders;
        let read = |other: ColliderHandle| read_contacts(&self.world, &c.femur, other);
        let cam_post = c.tibia_intercondylar.map(read).unwrap_or_default();
        if let (Some(loads), Some(joints), Some(contacts)) = (
            &self.compliant_readings,
            &self.contact_joints,
            &self.compliant,
        ) {
            // The contact point is the last evaluation's carried to the current poses; the
            // normal force is what the contact joint applied during the step.
            let states = [self.femur, self.tibia, self.patella].map(|h| self.body_state(h));
            let carried = contacts.carried_points(loads, &states[0], &states[1], &states[2]);
            let record =
                |load: &kneesim_contact::ContactLoad,
                 joint: &ContactJoint,
                 point: Option<kneesim_trajectory::ContactPoint>| {
                    let mut set = load.contact.clone();
                    for p in &mut set.points {
                        if let Some(point) = point {
                            *p = point;
                        }
                        p.normal_force = joint.normal_force(&self.world);
                    }
                    set
                };
            let [medial, lateral, patellofemoral] = joints;
            let [m, l, pf] = carried;
            return ContactReadings {
                medial: record(&loads.medial, medial, m),
                lateral: record(&loads.lateral, lateral, l),
                cam_post,
                patellofemoral: record(&loads.patellofemoral, patellofemoral, pf),
            };
        }
        ContactReadings {
            medial: c.tibia_medial.map(read).unwrap_or_default(),
            lateral: c.tibia_lateral.map(read).unwrap_or_default(),
            cam_post,
            patellofemoral: c
                .patella
                .map(|pc| read_contacts_against(&self.world, &c.femur, pc, ContactReference::Femur))
                .unwrap_or_default(),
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

/// State of a body of `world` (the identity at rest if the handle is gone).
fn body_state(world: &PhysicsWorld, h: RigidBodyHandle) -> BodyState {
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
