//! χ through the real pipeline: a cylinder rolling without slip on a fixed plane in rapier
//! (spin held by a velocity servo, carried forward by friction),
//! recorded with the squat's contact reader and analysed by `kneesim-slideroll`, gives
//! χ_path = 0; the thesis χ is undefined because the "tibia" (the plane) never moves.

use kneesim_design::RevolutionSolid;
use kneesim_mesh::SurfaceMesh;
use kneesim_prosthesis::parry_bridge::{to_glam_point, to_isometry, to_point, to_vector};
use kneesim_prosthesis::{FemurLandmarks, Landmarks, PatellaLandmarks, Side, TibiaLandmarks};
use kneesim_slideroll::{Settings, SlideRollAnalysis};
use kneesim_squat::read_contacts;
use kneesim_trajectory::{
    BodyMasses, BodyState, ContactSet, ForceElementState, Sample, TRAJECTORY_FORMAT, Trajectory,
};
use nalgebra::{Point3, Vector3};
use rapier3d_f64::prelude::*;

const R: f64 = 0.03;

fn collider(mesh: &SurfaceMesh, friction: f64) -> Collider {
    let v = mesh.vertices.iter().map(to_glam_point).collect();
    ColliderBuilder::trimesh_with_flags(
        v,
        mesh.triangles.clone(),
        TriMeshFlags::MERGE_DUPLICATE_VERTICES,
    )
    .unwrap()
    .friction(friction)
    .build()
}

fn state(world: &PhysicsWorld, h: RigidBodyHandle) -> BodyState {
    let b = &world.bodies[h];
    BodyState {
        pose: to_isometry(b.position()),
        linvel: to_vector(b.linvel()),
        angvel: to_vector(b.angvel()),
        com: to_point(b.center_of_mass()),
    }
}

fn landmarks() -> Landmarks {
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    Landmarks {
        femur: FemurLandmarks {
            medial_condyle: p(0.02, 0.0, 0.0),
            lateral_condyle: p(-0.02, 0.0, 0.0),
            medial_condyle_centre: p(0.02, R, 0.0),
            lateral_condyle_centre: p(-0.02, R, 0.0),
            trochlear_groove: p(0.0, R, R),
            quadriceps_origin: p(0.0, 0.1, 0.04),
            medial_epicondyle: p(0.02, R, 0.0),
            lateral_epicondyle: p(-0.02, R, 0.0),
            hip: p(0.0, R + 0.45, 0.0),
        },
        tibia: TibiaLandmarks {
            medial_dwell: p(0.02, 0.0, 0.0),
            lateral_dwell: p(-0.02, 0.0, 0.0),
            tuberosity: p(0.0, -0.035, 0.03),
            mcl_insertion: p(0.03, -0.05, 0.0),
            lcl_insertion: p(-0.03, -0.025, 0.0),
            ankle: p(0.0, -0.41, 0.0),
        },
        patella: PatellaLandmarks {
            superior_pole: p(0.0, 0.05, 0.05),
            inferior_pole: p(0.0, 0.01, 0.05),
            quadriceps_attachment: p(0.0, 0.05, 0.05),
            tendon_attachment: p(0.0, 0.01, 0.05),
            dome_apex: p(0.0, 0.03, 0.04),
        },
    }
}

#[test]
fn a_cylinder_rolling_without_slip_has_zero_chi_path() {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, -9.81, 0.0);
    let ip = &mut world.integration_parameters;
    ip.dt = 1e-3;
    ip.normalized_prediction_distance = 1e-4;
    ip.normalized_allowed_linear_error = 1e-5;
    ip.normalized_max_corrective_velocity = 0.05;
    ip.contact_recycling = false;
    ip.friction_model = FrictionModel::Coulomb;
    ip.num_solver_iterations = 8;

    // "Tibia": a fixed flat block, top at y = 0 (a cuboid: a triangulated plane's internal
    // edges catch the cylinder's facets and stop it).
    // Colliders sit at their bodies' origins, as in the squat (contact points are read in the
    // collider's frame).
    let tibia = world
        .bodies
        .insert(RigidBodyBuilder::fixed().translation(Vector::new(0.0, -0.01, -0.1)));
    let plane = ColliderBuilder::cuboid(0.05, 0.01, 0.15)
        .friction(1.0)
        .build();
    let tibia_c = world
        .colliders
        .insert_with_parent(plane, tibia, &mut world.bodies);
    // "Femur": a cylinder along x, radius 30 mm, 384 facets (0.5 mm), touching the plane.
    let cylinder = RevolutionSolid {
        base_centre: Point3::new(-0.02, R, 0.0),
        axis: Vector3::x(),
        profile: vec![(0.0, 0.04), (R, 0.04), (R, 0.0)],
    }
    .mesh(384)
    .unwrap();
    let v = 0.05; // m/s, rolling towards −z with ω_x = −v/R: flexion increases (Eq. 3.57).
    let femur = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 1e-6, 0.0))
            .additional_mass_properties(MassProperties::new(
                Vector::new(0.0, R, 0.0),
                1.0,
                Vector::new(
                    0.5 * R * R,
                    0.25 * R * R + 0.04 * 0.04 / 12.0,
                    0.25 * R * R + 0.04 * 0.04 / 12.0,
                ),
            ))
            .linvel(Vector::new(0.0, 0.0, -v))
            .angvel(Vector::new(-v / R, 0.0, 0.0))
            .can_sleep(false),
    );
    let mut c = collider(&cylinder, 1.0);
    c.set_density(0.0);
    let femur_c = world
        .colliders
        .insert_with_parent(c, femur, &mut world.bodies);

    let dt = world.integration_parameters.dt;
    let rest = BodyState {
        pose: nalgebra::Isometry3::identity(),
        linvel: Vector3::zeros(),
        angvel: Vector3::zeros(),
        com: Point3::origin(),
    };
    let none = ForceElementState {
        from: Point3::origin(),
        to: Point3::new(0.0, 1.0, 0.0),
        length: 1.0,
        rate: 0.0,
        rest_length: 1.0,
        force: 0.0,
    };
    let mut samples = Vec::new();
    for step in 1..=1600 {
        // A velocity servo on the spin keeps it rolling (polygon pivots and soft contact lose
        // energy); friction (µ = 1) carries it forward without slip.
        let b = &mut world.bodies[femur];
        let w = b.angvel().x;
        b.reset_torques(true);
        b.add_torque(Vector::new(0.05 * (-v / R - w), 0.0, 0.0), true);
        world.step();
        let medial = read_contacts(&world, &[femur_c], tibia_c);
        samples.push(Sample {
            time: step as f64 * dt,
            femur: state(&world, femur),
            tibia: state(&world, tibia),
            patella: rest,
            medial,
            lateral: ContactSet::default(),
            cam_post: ContactSet::default(),
            patellofemoral: ContactSet::default(),
            quadriceps: none,
            patellar_tendon: none,
            mcl: None,
            lcl: None,
            applied_load: Vector3::zeros(),
            hip_reaction: Vector3::zeros(),
            ankle_reaction: Vector3::zeros(),
        });
    }
    // It really rolled: the contact point's speed on the plane matches v, with no slip.
    let last = samples.last().unwrap();
    let slip = last
        .femur
        .velocity_at(&Point3::new(0.0, 0.0, last.femur.com.z))
        .norm();
    assert!(slip < 5e-3, "contact point slips at {slip} m/s");
    assert!(
        (last.femur.linvel.z + v).abs() < 5e-3,
        "{:?}",
        last.femur.linvel
    );

    let trajectory = Trajectory {
        format: TRAJECTORY_FORMAT,
        tool_version: "test".into(),
        prosthesis: "rolling cylinder".into(),
        side: Side::Right,
        landmarks: landmarks(),
        body_weight: 9.81,
        initial_flexion: 20f64.to_radians(),
        dt,
        masses: BodyMasses {
            mass: [1.0, 1.0, 1.0],
            inertia: [Vector3::new(1e-4, 1e-4, 1e-4); 3],
        },
        settings: serde_json::Value::Null,
        samples,
        aborted: None,
    };
    let a = SlideRollAnalysis::run(
        &trajectory,
        &Settings {
            bin_width_deg: 10.0,
            ..Settings::default()
        },
    )
    .unwrap();
    let bins: Vec<_> = a
        .table
        .bins
        .iter()
        .filter(|b| b.medial.chi_path.is_some())
        .collect();
    assert!(bins.len() >= 8, "only {} bins with χ_path", bins.len());
    for b in &bins {
        let chi = b.medial.chi_path.unwrap();
        assert!(
            chi.abs() < 0.01,
            "χ_path = {chi:.4} at {:.0}°: rolling without slip is 0",
            b.flexion_deg
        );
        // The tibia (the plane) never moves: the thesis χ is undefined, not ±inf.
        assert!(
            b.medial.chi.is_none(),
            "thesis χ defined with a fixed tibia: {:?}",
            b.medial.chi
        );
    }
    println!(
        "χ_path per 10° bin: {:?}",
        bins.iter()
            .map(|b| (b.flexion_deg, b.medial.chi_path.unwrap()))
            .collect::<Vec<_>>()
    );
}
