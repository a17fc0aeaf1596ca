//! The contact point of an evaluation carried to nearby poses without visiting the elements
//! ([`ArticularContact::carried_point`], first order in the motion) against fresh evaluations
//! there: a sphere pressed into a flat layer, rolled, slid and pressed further.

mod common;

use common::at_rest;

use kneesim_contact::{
    ArticularContact, ContactLoad, CoulombFriction, ElasticFoundation, ElasticFoundationSettings,
    FoundationLaw,
};
use kneesim_mesh::SurfaceMesh;
use kneesim_trajectory::ContactPoint;
use nalgebra::{Isometry3, Point3, Vector3};

const R: f64 = 0.02;
/// How far the sphere is pressed in at the evaluation (m).
const DEPTH: f64 = 1e-4;

/// A flat square layer at y = 0 facing +y, 30 mm across, split into 16 × 16 quads.
fn layer() -> SurfaceMesh {
    let (n, h) = (16, 0.015);
    let mut vertices = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (x, z) = (
                -h + 2.0 * h * i as f64 / n as f64,
                -h + 2.0 * h * j as f64 / n as f64,
            );
            vertices.push(Point3::new(x, 0.0, z));
        }
    }
    let at = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..n {
            triangles.push([at(i, j), at(i, j + 1), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    SurfaceMesh::new(vertices, triangles)
}

fn contact(law: FoundationLaw) -> ArticularContact {
    let sphere = kneesim_mesh::SphereCap {
        radius_m: R,
        polar_angle_max: 15f64.to_radians(),
        rings: 60,
    }
    .mesh();
    let frictionless = CoulombFriction {
        static_coefficient: 0.0,
        dynamic_coefficient: 0.0,
        stiction_velocity_m_s: 1e-3,
        transition_velocity_m_s: 2e-3,
    };
    let settings = ElasticFoundationSettings {
        law,
        max_element_area_m2: 0.01e-6,
        ..ElasticFoundationSettings::default()
    };
    ArticularContact::new(
        "layer",
        &sphere,
        &layer(),
        Vector3::y(),
        ElasticFoundation::new(463e6, 0.46, 5e-3, law),
        frictionless,
        &settings,
    )
    .unwrap()
}

/// The sphere's pose pressed by `DEPTH` at x = 0, then rolled by `roll_m` along +x (its centre
/// moving with it), slid by `slide_m` along +z without turning, and pressed `press_m` deeper.
fn sphere_pose(roll_m: f64, slide_m: f64, press_m: f64) -> Isometry3<f64> {
    Isometry3::new(
        Vector3::new(roll_m, R - DEPTH - press_m, slide_m),
        Vector3::z() * (-roll_m / R),
    )
}

/// Distances (m) between the two points on the layer and on the sphere.
fn apart(a: &ContactPoint, b: &ContactPoint) -> (f64, f64) {
    (
        (a.on_other - b.on_other).norm(),
        (a.on_femur - b.on_femur).norm(),
    )
}

fn evaluated(contact: &mut ArticularContact, pose: Isometry3<f64>) -> ContactLoad {
    contact.evaluate(&at_rest(pose), &at_rest(Isometry3::identity()), None)
}

#[test]
fn at_the_evaluation_the_carried_point_is_the_recorded_one() {
    let mut c = contact(FoundationLaw::Nonlinear);
    let pose = sphere_pose(1e-3, -0.5e-3, 0.0);
    let load = evaluated(&mut c, pose);
    let carried = c
        .carried_point(&load, &at_rest(pose), &at_rest(Isometry3::identity()))
        .unwrap();
    let recorded = load.contact.points[0];
    let (layer, sphere) = apart(&carried, &recorded);
    assert!(layer < 1e-12 && sphere < 1e-12, "{layer} m, {sphere} m");
    assert!((carried.penetration_m - recorded.penetration_m).abs() < 1e-15);
}

/// A motion of 0.1 mm (about what the default squat's femur does between two evaluations at
/// 2 ms) moves the contact point by up to 0.1 mm on each surface; carried, the point lands on
/// the fresh evaluation's within 1 µm (the first order's error is about the travel times
/// twice the relative change of the depth: rolled 0.1 mm while pressed 3 % deeper, the sphere's
/// point lands 5.5 µm short; between two of the squat's evaluations the depth changes by
/// about 0.1 %), and the penetration (the deepest element's) follows the
/// approach within 10 % and half a micrometre of element discretisation.
#[test]
fn the_carried_point_follows_rolling_sliding_and_pressing() {
    for law in [FoundationLaw::Linear, FoundationLaw::Nonlinear] {
        let mut c = contact(law);
        let start = sphere_pose(0.0, 0.0, 0.0);
        let load = evaluated(&mut c, start);
        let held = load.contact.points[0];
        for (name, roll, slide, press) in [
            ("rolled", 1e-4, 0.0, 0.0),
            ("slid", 0.0, 1e-4, 0.0),
            ("pressed", 0.0, 0.0, 3e-6),
            ("all three", -1e-4, 0.6e-4, -3e-7),
        ] {
            let pose = sphere_pose(roll, slide, press);
            let carried = c
                .carried_point(&load, &at_rest(pose), &at_rest(Isometry3::identity()))
                .unwrap();
            let fresh = evaluated(&mut contact(law), pose).contact.points[0];
            let (layer, sphere) = apart(&carried, &fresh);
            let (held_layer, held_sphere) = apart(&held, &fresh);
            println!(
                "{law:?} {name}: carried {:.3} / {:.3} µm off, held {:.1} / {:.1} µm",
                layer * 1e6,
                sphere * 1e6,
                held_layer * 1e6,
                held_sphere * 1e6
            );
            assert!(layer < 1e-6 && sphere < 1e-6, "{law:?} {name}");
            assert!(
                (carried.penetration_m - fresh.penetration_m).abs() < 0.1 * press.abs() + 5e-7,
                "{law:?} {name}: penetration {} against {}",
                carried.penetration_m,
                fresh.penetration_m
            );
            assert!(
                (carried.normal - fresh.normal).norm() < 1e-6,
                "{law:?} {name}"
            );
        }
    }
}

#[test]
fn an_unloaded_evaluation_carries_no_point() {
    let mut c = contact(FoundationLaw::Nonlinear);
    let apart = Isometry3::translation(0.0, R + 1e-3, 0.0);
    let load = evaluated(&mut c, apart);
    assert!(
        c.carried_point(&load, &at_rest(apart), &at_rest(Isometry3::identity()))
            .is_none()
    );
}
