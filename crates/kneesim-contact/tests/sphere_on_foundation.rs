//! Proof of the elastic foundation against the closed form: a rigid sphere of radius R pressed
//! by δ into a linear foundation of stiffness K carries F = π·K·R·δ² (paraboloid limit; the
//! exact sphere integral is used for the tight check), centred under the sphere.

mod common;

use common::at_rest;

use kneesim_contact::{
    ArticularContact, CoulombFriction, ElasticFoundation, ElasticFoundationSettings, FoundationLaw,
};
use kneesim_mesh::SurfaceMesh;
use nalgebra::{Isometry3, Point3, Vector3};

const R: f64 = 0.02;

/// The lower cap (polar angle ≤ 12°) of a sphere of radius `R` about the origin, `rings`
/// latitude rings of `4·rings` segments, outward normals.
fn sphere_cap(rings: usize) -> SurfaceMesh {
    kneesim_mesh::SphereCap {
        radius_m: R,
        polar_angle_max: 12f64.to_radians(),
        rings,
    }
    .mesh()
}

/// A flat square plate at y = 0 facing +y.
fn plate() -> SurfaceMesh {
    let h = 0.015;
    SurfaceMesh::new(
        vec![
            Point3::new(-h, 0.0, -h),
            Point3::new(h, 0.0, -h),
            Point3::new(h, 0.0, h),
            Point3::new(-h, 0.0, h),
        ],
        vec![[0, 2, 1], [0, 3, 2]],
    )
}

/// ∫ K·(δ − R + √(R² − r²))·2πr dr over the contact circle.
fn exact_force(k: f64, delta: f64) -> f64 {
    let a2 = 2.0 * R * delta - delta * delta;
    2.0 * std::f64::consts::PI
        * k
        * ((delta - R) * a2 / 2.0 - ((R * R - a2).powf(1.5) - R.powi(3)) / 3.0)
}

fn plate_contact(rings: usize, max_element_area_m2: f64) -> ArticularContact {
    plate_contact_with(
        rings,
        max_element_area_m2,
        ElasticFoundationSettings::default(),
    )
}

fn plate_contact_with(
    rings: usize,
    max_element_area_m2: f64,
    base: ElasticFoundationSettings,
) -> ArticularContact {
    let foundation = ElasticFoundation::new(463e6, 0.46, 5e-3, FoundationLaw::Linear);
    let settings = ElasticFoundationSettings {
        law: FoundationLaw::Linear,
        max_element_area_m2,
        ..base
    };
    let frictionless = CoulombFriction {
        static_coefficient: 0.0,
        dynamic_coefficient: 0.0,
        stiction_velocity_m_s: 1e-3,
        transition_velocity_m_s: 2e-3,
    };
    ArticularContact::new(
        "plate",
        &sphere_cap(rings),
        &plate(),
        Vector3::y(),
        foundation,
        frictionless,
        &settings,
    )
    .unwrap()
}

fn pressed(rings: usize, max_element_area_m2: f64, delta: f64) -> (f64, Point3<f64>, usize) {
    let mut contact = plate_contact(rings, max_element_area_m2);
    let sphere = at_rest(Isometry3::translation(0.0, R - delta, 0.0));
    let ground = at_rest(Isometry3::identity());
    let load = contact.evaluate(&sphere, &ground, None);
    assert!(
        load.force_n.x.abs() < 1e-9 * load.force_n.y
            && load.force_n.z.abs() < 1e-9 * load.force_n.y
    );
    let cop = load.contact.points[0].world;
    (
        load.force_n.y,
        cop,
        load.contact.patch.unwrap().loaded_elements,
    )
}

#[test]
fn sphere_force_matches_the_closed_form_within_one_percent() {
    let k = ElasticFoundation::new(463e6, 0.46, 5e-3, FoundationLaw::Linear)
        .linear_stiffness_pa_per_m();
    for delta in [2e-5, 5e-5, 1e-4] {
        let (f, cop, loaded) = pressed(60, 0.01e-6, delta);
        let hertz_like = std::f64::consts::PI * k * R * delta * delta;
        let exact = exact_force(k, delta);
        assert!(
            (f / exact - 1.0).abs() < 0.01,
            "δ = {delta}: F = {f} N, exact {exact} N ({loaded} elements)"
        );
        assert!(
            (f / hertz_like - 1.0).abs() < 0.01,
            "δ = {delta}: F = {f} N, πKRδ² = {hertz_like} N"
        );
        // Centre of pressure under the sphere's centre.
        assert!(cop.x.abs() < 1e-6 && cop.z.abs() < 1e-6, "{cop:?}");
    }
}

#[test]
fn force_converges_with_mesh_refinement() {
    let k = ElasticFoundation::new(463e6, 0.46, 5e-3, FoundationLaw::Linear)
        .linear_stiffness_pa_per_m();
    let delta = 5e-5;
    let exact = exact_force(k, delta);
    let errors: Vec<f64> = [(8, 1.0), (16, 1.0), (32, 0.04e-6), (64, 0.01e-6)]
        .iter()
        .map(|&(rings, area)| (pressed(rings, area, delta).0 / exact - 1.0).abs())
        .collect();
    println!("relative force errors at 8/16/32/64 rings: {errors:?}");
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "errors {errors:?}");
    assert!(errors[3] < 0.005, "errors {errors:?}");
}

#[test]
fn translational_stiffness_predicts_the_force_change() {
    // On a flat foundation K = k·n·nᵀ: its normal part is the normal stiffness, its tangential
    // part nil, and it predicts the force of a small further approach (linear law: exactly
    // up to the growth of the patch).
    let mut contact = plate_contact(60, 0.01e-6);
    let ground = at_rest(Isometry3::identity());
    let delta = 5e-5;
    let load = contact.evaluate(
        &at_rest(Isometry3::translation(0.0, R - delta, 0.0)),
        &ground,
        None,
    );
    let kt = load.stiffness.translation;
    // The pressure-weighted tensor's normal part is the pressure resultant (flat: all normals
    // equal), and on a flat patch nothing couples, so the sagittal pivot is the centre of
    // pressure itself.
    let pt = load.pressure_tensor.translation;
    assert!((pt[(1, 1)] / load.pressure_force_n.y - 1.0).abs() < 1e-12);
    let cop = load.centre_of_pressure;
    let pivot =
        load.stiffness
            .sagittal_pivot(&cop, &Vector3::y(), &Vector3::x(), &-Vector3::z(), 0.2);
    assert!((pivot - cop).norm() < 1e-12, "{pivot} vs {cop}");
    assert!((kt[(1, 1)] / load.normal_stiffness_n_per_m - 1.0).abs() < 1e-12);
    assert!(kt[(0, 0)].abs() < 1e-9 * kt[(1, 1)] && kt[(2, 2)].abs() < 1e-9 * kt[(1, 1)]);
    let du = 1e-7;
    let nearer = contact.evaluate(
        &at_rest(Isometry3::translation(0.0, R - delta - du, 0.0)),
        &ground,
        None,
    );
    let predicted = load.force_n.y + kt[(1, 1)] * du;
    assert!(
        (nearer.force_n.y / predicted - 1.0).abs() < 0.01,
        "{} vs {predicted}",
        nearer.force_n.y
    );
}

#[test]
fn the_active_set_gives_the_loads_of_all_candidates_element_for_element() {
    // A sphere rolling and bobbing over the plate for 400 small steps: evaluating only the
    // candidates within the active margin gives the same loads, bit for bit, as evaluating
    // every candidate each step (active margin = search margin), while evaluating fewer.
    let all = ElasticFoundationSettings {
        active_margin_m: ElasticFoundationSettings::default().search_margin_m,
        ..ElasticFoundationSettings::default()
    };
    let mut reference = plate_contact_with(40, 0.04e-6, all);
    let mut fast = plate_contact(40, 0.04e-6);
    let ground = at_rest(Isometry3::identity());
    let (mut loaded, mut fewer) = (0, 0);
    for k in 0..400 {
        let t = k as f64 * 2.5e-4;
        let angle = 2.0 * t;
        let pose = Isometry3::new(
            Vector3::new(0.0, R - 5e-5 + 3e-5 * (40.0 * t).sin(), -R * angle),
            Vector3::x() * angle,
        );
        let a = reference.evaluate(&at_rest(pose), &ground, None);
        let b = fast.evaluate(&at_rest(pose), &ground, None);
        assert_eq!(a, b, "step {k}");
        if a.normal_stiffness_n_per_m > 0.0 {
            loaded += 1;
        }
        if fast.active_count() < reference.active_count() {
            fewer += 1;
        }
    }
    assert!(loaded > 300, "loaded in {loaded} of 400 steps");
    assert!(
        fewer > 300,
        "fewer elements evaluated in only {fewer} of 400 steps"
    );
}

/// A flat rigid plate of `cell` m squares (two triangles each) at y = 0 facing −y, |x|, |z| ≤
/// 12 mm.
fn facing_down_plate(cell: f64) -> SurfaceMesh {
    let n = (0.024 / cell).round() as usize;
    let mut vertices = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            vertices.push(Point3::new(
                -0.012 + cell * i as f64,
                0.0,
                -0.012 + cell * j as f64,
            ));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            triangles.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
            triangles.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    SurfaceMesh::new(vertices, triangles)
}

/// Peak-to-peak force ripple (fraction of the mean) and centre-of-pressure wander (m) of a
/// flat plate of 2 mm squares slid 4 mm over a compliant dome (R 20 mm, a smooth height field)
/// at a constant 50 µm depth, with surface elements of at most `max_element_area_m2` and the
/// dome's height field on a grid of `grid_cell_m`.
fn sliding_ripple(max_element_area_m2: f64, grid_cell_m: f64) -> (f64, f64) {
    let mut dome = kneesim_mesh::SphereCap {
        radius_m: R,
        polar_angle_max: 0.5,
        rings: 120,
    }
    .mesh();
    dome.rotate(&nalgebra::Rotation3::from_axis_angle(
        &Vector3::x_axis(),
        std::f64::consts::PI,
    ));
    let foundation = ElasticFoundation::new(463e6, 0.46, 5e-3, FoundationLaw::Nonlinear);
    let settings = ElasticFoundationSettings {
        max_element_area_m2,
        grid_cell_m,
        ..ElasticFoundationSettings::default()
    };
    let frictionless = CoulombFriction {
        static_coefficient: 0.0,
        dynamic_coefficient: 0.0,
        stiction_velocity_m_s: 1e-3,
        transition_velocity_m_s: 2e-3,
    };
    let mut contact = ArticularContact::new(
        "dome",
        &facing_down_plate(2e-3),
        &dome,
        Vector3::y(),
        foundation,
        frictionless,
        &settings,
    )
    .unwrap();
    let ground = at_rest(Isometry3::identity());
    let (mut forces, mut cop) = (Vec::new(), Vec::new());
    for k in 0..400 {
        let z = k as f64 * 1e-5 - 2e-3;
        let load = contact.evaluate(
            &at_rest(Isometry3::translation(0.0, R - 5e-5, z)),
            &ground,
            None,
        );
        forces.push(load.force_n.y);
        cop.push(load.centre_of_pressure.z);
    }
    let span = |v: &[f64]| {
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let mean = forces.iter().sum::<f64>() / forces.len() as f64;
    (span(&forces) / mean, span(&cop))
}

#[test]
fn a_plate_sliding_over_the_layer_ripples_little() {
    // The exact load is constant; the sum over the plate's elements as their lattice slides
    // through the patch ripples ("cogging"). With the elements that straddle the patch's edge
    // carrying only their pressed part, what is left at the default element size is mostly
    // the height field's grid: measured 0.72 % peak to peak and 2.1 µm of centre-of-pressure
    // wander on the 0.25 mm grid, 0.10 % and 1.3 µm on a 0.05 mm grid (pressing every
    // straddling element at its centroid's depth gave 1.21 % and 12.7 µm on the 0.25 mm grid).
    let default = ElasticFoundationSettings::default();
    let coarse = sliding_ripple(default.max_element_area_m2, default.grid_cell_m);
    let fine = sliding_ripple(default.max_element_area_m2, 0.05e-3);
    println!(
        "force ripple / centre-of-pressure wander, 0.25 and 0.05 mm grid: {coarse:?} {fine:?}"
    );
    assert!(coarse.0 < 0.01 && coarse.1 < 5e-6, "{coarse:?}");
    assert!(
        fine.0 < 0.3 * coarse.0 && fine.1 < 3e-6,
        "{fine:?} vs {coarse:?}"
    );
    // And with finer elements still less.
    let finer = sliding_ripple(0.06e-6, 0.05e-3);
    assert!(finer.0 < fine.0, "{finer:?} vs {fine:?}");
}

#[test]
fn the_search_margin_changes_the_cost_not_the_loads() {
    // Issue 25: a search margin of 0.1 m or 1 m changed the squat (it stopped at 57–83°):
    // the candidates were rebuilt only after a third of the margin of motion, and an element
    // off the surface's grid at a rebuild cannot be a candidate, so the condyles rotating
    // onto the insert were missed. Here the sphere slides onto the plate from beyond its
    // edge (|z| ≤ 15 mm) and presses it: the loads are the same, bit for bit, at any margin.
    let with_margin = |search_margin_m: f64| {
        plate_contact_with(
            40,
            0.04e-6,
            ElasticFoundationSettings {
                search_margin_m,
                ..ElasticFoundationSettings::default()
            },
        )
    };
    let default_margin = ElasticFoundationSettings::default().search_margin_m;
    let mut contacts: Vec<ArticularContact> = [default_margin, 0.1, 1.0]
        .into_iter()
        .map(with_margin)
        .collect();
    let ground = at_rest(Isometry3::identity());
    let mut loaded = 0;
    for k in 0..300 {
        // From z = −25 mm (the whole cap off the plate) to z = +5 mm, 0.1 mm a step.
        let z = -0.025 + 1e-4 * k as f64;
        let pose = Isometry3::translation(0.0, R - 5e-5, z);
        let loads: Vec<_> = contacts
            .iter_mut()
            .map(|c| c.evaluate(&at_rest(pose), &ground, None))
            .collect();
        if loads[0].force_n.y > 0.0 {
            loaded += 1;
        }
        assert_eq!(loads[0], loads[1], "margin 0.1 m, step {k}");
        assert_eq!(loads[0], loads[2], "margin 1 m, step {k}");
    }
    assert!(loaded > 100, "loaded in {loaded} of 300 steps");
}
