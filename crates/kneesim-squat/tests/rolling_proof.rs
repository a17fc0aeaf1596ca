//! χ through the real pipeline: a cylinder rolling without slip on a fixed plane in rapier
//! (spin held by a velocity servo, carried forward by friction),
//! recorded with the squat's contact reader and analysed by `kneesim-slideroll`, gives
//! χ_path = 0; the thesis χ is undefined because the "tibia" (the plane) never moves.

mod common;

use common::{
    DT, analyse, cylinder_mass, cylinder_mesh, sample, state, trajectory, trimesh_collider,
};
use kneesim_squat::read_contacts;
use kneesim_trajectory::ContactSet;
use nalgebra::Point3;
use rapier3d_f64::prelude::*;

const R: f64 = 0.03;

#[test]
fn a_cylinder_rolling_without_slip_has_zero_chi_path() {
    let mut world = common::world();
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
    let v = 0.05; // m/s, rolling towards −z with ω_x = −v/R: flexion increases (Eq. 3.57).
    let femur = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 1e-6, 0.0))
            .additional_mass_properties(cylinder_mass(R))
            .linvel(Vector::new(0.0, 0.0, -v))
            .angvel(Vector::new(-v / R, 0.0, 0.0))
            .can_sleep(false),
    );
    let mut c = trimesh_collider(&cylinder_mesh(R, 384), 1.0);
    c.set_density(0.0);
    let femur_c = world
        .colliders
        .insert_with_parent(c, femur, &mut world.bodies);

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
        samples.push(sample(
            step as f64 * DT,
            state(&world, femur),
            state(&world, tibia),
            medial,
        ));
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
    assert!(samples.iter().all(|s| s.lateral == ContactSet::default()));

    let a = analyse(&trajectory("rolling cylinder", R, samples), 10.0);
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
