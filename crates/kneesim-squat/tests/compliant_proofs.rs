//! Proofs of the compliant (elastic-foundation) contact through the squat's recorder and the
//! post-processor, and of its integration in rapier:
//! - a cylinder on a plane pressed 50 µm into the foundation, moved kinematically: rolling
//!   gives χ_path = 0, a prescribed slip 0.5, a pure spin 1 — in every 5° bin, unsmoothed;
//! - a frictionless, undamped sphere dropped onto the foundation through [`ContactJoint`]
//!   gains no energy.

mod common;

use common::{DT, analyse, cylinder_mesh, sample, state, trajectory};
use kneesim_contact::{
    ArticularContact, CoulombFriction, ElasticFoundation, ElasticFoundationSettings, FoundationLaw,
};
use kneesim_mesh::SurfaceMesh;
use kneesim_squat::ContactJoint;
use kneesim_trajectory::BodyState;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

const R: f64 = 0.03;
const PRESS: f64 = 5e-5;

fn frictionless() -> CoulombFriction {
    CoulombFriction {
        static_coefficient: 0.0,
        dynamic_coefficient: 0.0,
        stiction_velocity_m_s: 1e-3,
        transition_velocity_m_s: 2e-3,
    }
}

fn uhmwpe() -> ElasticFoundation {
    ElasticFoundation::new(463e6, 0.46, 5e-3, FoundationLaw::Nonlinear)
}

/// A flat plate at y = 0 facing +y, |x| ≤ 60 mm, −150 mm ≤ z ≤ 50 mm, in 5 mm squares.
fn plate() -> SurfaceMesh {
    let (nx, nz) = (24, 40);
    let mut vertices = Vec::new();
    for j in 0..=nz {
        for i in 0..=nx {
            vertices.push(Point3::new(
                -0.06 + 0.12 * i as f64 / nx as f64,
                0.0,
                -0.15 + 0.2 * j as f64 / nz as f64,
            ));
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut triangles = Vec::new();
    for j in 0..nz {
        for i in 0..nx {
            triangles.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            triangles.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    SurfaceMesh::new(vertices, triangles)
}

fn at(
    pose: Isometry3<f64>,
    com: Point3<f64>,
    linvel: Vector3<f64>,
    angvel: Vector3<f64>,
) -> BodyState {
    BodyState {
        pose,
        linvel,
        angvel,
        com,
    }
}

/// χ_path per 5° bin of a cylinder (axis along x) translating at `v` towards −z while
/// spinning at ω = `spin`·v/R about −x: slip `1 − 1/spin`… expressed directly as the ratio
/// of the surface speeds.
fn chi_path_bins(translation_speed: f64, surface_speed: f64) -> Vec<(f64, f64)> {
    let cylinder = cylinder_mesh(R, 720);
    let settings = ElasticFoundationSettings::default();
    let mut contact = ArticularContact::new(
        "plate",
        &cylinder,
        &plate(),
        Vector3::y(),
        uhmwpe(),
        frictionless(),
        &settings,
    )
    .unwrap();
    let tibia = at(
        Isometry3::identity(),
        Point3::origin(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let omega = surface_speed / R;
    let mut samples = Vec::new();
    for step in 1..=1600 {
        let t = step as f64 * DT;
        let axis = Point3::new(0.0, R - PRESS, -translation_speed * t);
        // Body frame: axis at (y = R, z = 0); rotate about the axis.
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -omega * t);
        let pose = Isometry3::from_parts(axis.coords.into(), rotation)
            * Isometry3::translation(0.0, -R, 0.0);
        let femur = at(
            pose,
            axis,
            Vector3::new(0.0, 0.0, -translation_speed),
            Vector3::new(-omega, 0.0, 0.0),
        );
        let load = contact.evaluate(&femur, &tibia, None);
        samples.push(sample(t, femur, tibia, load.contact));
    }
    let a = analyse(&trajectory("compliant cylinder", R, samples), 5.0);
    a.table
        .bins
        .iter()
        .filter_map(|b| b.medial.chi_path.map(|c| (b.flexion_deg, c)))
        .collect()
}

fn assert_bins(bins: &[(f64, f64)], expected: f64) {
    assert!(bins.len() >= 15, "only {} bins: {bins:?}", bins.len());
    for (flexion, chi) in bins {
        assert!(
            (chi - expected).abs() < 0.02,
            "χ_path {chi:.4} at {flexion}° (expected {expected}): {bins:?}"
        );
    }
}

#[test]
fn rolling_on_the_foundation_has_zero_chi_path() {
    assert_bins(&chi_path_bins(0.05, 0.05), 0.0);
}

#[test]
fn prescribed_slip_of_one_half() {
    assert_bins(&chi_path_bins(0.025, 0.05), 0.5);
}

#[test]
fn spinning_in_place_is_pure_sliding() {
    assert_bins(&chi_path_bins(0.0, 0.05), 1.0);
}

/// The lower half of a sphere of radius `r` about the origin, outward normals.
fn hemisphere(r: f64, rings: usize) -> SurfaceMesh {
    kneesim_mesh::SphereCap {
        radius_m: r,
        polar_angle_max: std::f64::consts::FRAC_PI_2,
        rings,
    }
    .mesh()
}

#[test]
fn a_frictionless_undamped_drop_gains_no_energy() {
    let g = 9.81;
    let (mass, r, drop) = (1.0, 0.02, 2e-3);
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, -g, 0.0);
    world.integration_parameters.dt = 2.5e-4;
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    let ball = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, r + drop, 0.0))
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                mass,
                Vector::splat(0.4 * mass * r * r),
            ))
            .can_sleep(false),
    );
    let joint = ContactJoint::insert(&mut world, ground, ball);
    let settings = ElasticFoundationSettings {
        damping_s_per_m: 0.0,
        ..ElasticFoundationSettings::default()
    };
    let mut contact = ArticularContact::new(
        "plate",
        &hemisphere(r, 48),
        &plate(),
        Vector3::y(),
        uhmwpe(),
        frictionless(),
        &settings,
    )
    .unwrap();
    let energy = |s: &BodyState| 0.5 * mass * s.linvel.norm_squared() + mass * g * s.com.y;
    // (Rapier fills the world centre of mass in at the first step.)
    let e0 = mass * g * (r + drop);
    let (mut contacts, mut lowest, mut highest_after) = (0, f64::INFINITY, f64::NEG_INFINITY);
    for _ in 0..4000 {
        let (b, o) = (state(&world, ball), state(&world, ground));
        let load = contact.evaluate(&b, &o, None);
        if load.normal_stiffness_n_per_m > 0.0 {
            contacts += 1;
        }
        joint.carry(&mut world, &load, settings.damping_s_per_m);
        world.step();
        let s = state(&world, ball);
        lowest = lowest.min(s.com.y);
        if contacts > 0 && s.linvel.y > 0.0 {
            highest_after = highest_after.max(s.com.y);
        }
        // Mechanical energy outside the layer never exceeds the start (the layer's elastic
        // energy is ≥ 0).
        assert!(
            energy(&s) <= e0 * (1.0 + 1e-3),
            "energy {} > {e0}",
            energy(&s)
        );
    }
    assert!(
        contacts > 0,
        "the ball never touched the foundation (lowest centre {lowest} m)"
    );
    println!(
        "{contacts} steps in contact, lowest centre {lowest} m, highest rebound {highest_after} m"
    );
    assert!(lowest < r, "the ball never pressed into the foundation");
    // It bounces off the layer, but not above where it was dropped from. (The implicit
    // integration of the contact stiffness dissipates: at ω·dt ≈ 0.75 the rebound is ~1 % of
    // the drop height, a restitution of ~0.1 — welcome in a quasi-static squat.)
    assert!(
        highest_after <= r + drop + 1e-6,
        "rebound to {highest_after} > {}",
        r + drop
    );
    assert!(highest_after > r, "no rebound: {highest_after}");
}

/// A ball of radius 20 mm in a compliant spherical dish of 20.5 mm (conformity 0.976), 10 kg
/// on it under gravity, frictionless: spun about its own centre (sliding in place, χ = 1) it
/// keeps its spin, because the contact joint's origin sits at the dish's centre of curvature
/// where turning presses no element; anchored at the centre of pressure instead, the joint's
/// tangential spring and tilt resisted that slip and braked the spin (measured: 2 → 0.18 rad/s
/// in 0.1 s).
#[test]
fn a_ball_spinning_in_a_conforming_dish_keeps_its_spin() {
    let (g, mass, r, dish_r) = (9.81, 10.0, 0.02, 0.0205);
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, -g, 0.0);
    world.integration_parameters.dt = 2.5e-4;
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    let inertia = 0.4 * mass * r * r;
    let ball = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, r, 0.0))
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                mass,
                Vector::splat(inertia),
            ))
            .can_sleep(false),
    );
    let joint = ContactJoint::insert(&mut world, ground, ball);
    let settings = ElasticFoundationSettings::default();
    let mut dish = kneesim_mesh::SphereCap {
        radius_m: dish_r,
        polar_angle_max: 0.7,
        rings: 40,
    }
    .mesh();
    dish.flip();
    dish.transform(&Isometry3::translation(0.0, dish_r, 0.0));
    let mut contact = ArticularContact::new(
        "dish",
        &hemisphere(r, 64),
        &dish,
        Vector3::y(),
        uhmwpe(),
        frictionless(),
        &settings,
    )
    .unwrap();
    let mut run = |world: &mut PhysicsWorld, steps: usize| {
        for _ in 0..steps {
            let (b, o) = (state(world, ball), state(world, ground));
            let load = contact.evaluate(&b, &o, None);
            joint.carry(world, &load, settings.damping_s_per_m);
            world.step();
        }
        state(world, ball)
    };
    // Settle on the layer.
    run(&mut world, 400);
    // Spin about the medio-lateral axis through the ball's centre.
    let spin = 2.0;
    world
        .bodies
        .get_mut(ball)
        .unwrap()
        .set_angvel(Vector::new(spin, 0.0, 0.0), true);
    let after = run(&mut world, 400);
    println!(
        "spin after 0.1 s: {} rad/s (of {spin}); centre at {:?}",
        after.angvel.x, after.com
    );
    assert!(
        after.angvel.x > 0.95 * spin,
        "the spin was braked to {} rad/s",
        after.angvel.x
    );
    assert!(
        after.com.z.abs() < 5e-4,
        "the ball wandered to z = {}",
        after.com.z
    );
}
