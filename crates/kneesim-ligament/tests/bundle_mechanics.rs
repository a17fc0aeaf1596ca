//! A bundle's forces and lengths against hand values: a straight two-point bundle, one over a
//! wrap cylinder (the quadriceps wrap's pulley case), one over an ellipsoid (a sphere), and
//! the lengthening speed against a finite difference of the length.

use kneesim_anatomy::WrapCylinder;
use kneesim_ligament::*;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

fn bundle(path: Vec<PathPoint>, wraps: Vec<usize>, l0: f64, k: f64) -> LigamentBundle {
    LigamentBundle {
        name: "b".into(),
        group: "G".into(),
        path,
        wraps,
        law: Blankevoort1991Ligament {
            damping_coefficient_ns: 0.0,
            ..Blankevoort1991Ligament::new(l0, k)
        },
    }
}

fn identity_knee() -> KneeKinematics {
    KneeKinematics::at_rest(
        Isometry3::identity(),
        Isometry3::identity(),
        Isometry3::identity(),
    )
}

/// Resultant force and moment about `about` (world) of the loads on `body`.
fn wrench(
    loads: &[PointLoad],
    body: KneeBody,
    about: &Point3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    loads
        .iter()
        .filter(|l| l.body == body)
        .fold((Vector3::zeros(), Vector3::zeros()), |(f, m), l| {
            (f + l.force_n, m + (l.point_m - about).cross(&l.force_n))
        })
}

#[test]
fn a_straight_bundle_pulls_both_bodies_together_along_its_line() {
    // Femur posed off the origin and rotated, so the points' body frames matter.
    let femur = Isometry3::from_parts(
        Translation3::new(0.01, 0.02, -0.005),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.7),
    );
    let knee = KneeKinematics::at_rest(femur, Isometry3::identity(), Isometry3::identity());
    let a = PathPoint::new(KneeBody::Femur, Point3::new(0.02, -0.01, -0.015));
    let b = PathPoint::new(KneeBody::Tibia, Point3::new(0.015, -0.03, -0.01));
    let (aw, bw) = (a.world(&knee), b.world(&knee));
    let length = (bw - aw).norm();
    // Slack 10 % below the length: ε = 1/0.9 − 1 = 0.111 > ε_t, f = k(ε − 0.03).
    let l0 = 0.9 * length;
    let set = LigamentSet {
        bundles: vec![bundle(vec![a, b], vec![], l0, 1500.0)],
        wrap_surfaces: vec![],
    };
    let state = set.evaluate(&knee);
    let f = 1500.0 * (length / l0 - 1.0 - 0.03);
    assert!((state.bundles[0].tension.total_n - f).abs() < 1e-9);
    assert!((state.bundles[0].length_m - length).abs() < 1e-15);
    let joint = Point3::new(0.0, -0.005, 0.0);
    let (ff, mf) = wrench(&state.loads, KneeBody::Femur, &joint);
    let (ft, mt) = wrench(&state.loads, KneeBody::Tibia, &joint);
    let u = (bw - aw) / length;
    // Equal and opposite, along the line, femur pulled towards the tibia.
    assert!((ff - u * f).norm() < 1e-9);
    assert!((ft + u * f).norm() < 1e-9);
    // Moment about a joint point by hand: r × F with r from the joint to the attachment.
    assert!((mf - (aw - joint).cross(&(u * f))).norm() < 1e-9);
    assert!(
        (mf + mt).norm() < 1e-9,
        "a line force: the moments cancel too"
    );
    // Nothing on the patella.
    assert!(state.loads.iter().all(|l| l.body != KneeBody::Patella));
}

#[test]
fn a_slack_bundle_pulls_nothing() {
    let a = PathPoint::new(KneeBody::Femur, Point3::new(0.0, 0.0, 0.0));
    let b = PathPoint::new(KneeBody::Tibia, Point3::new(0.0, -0.03, 0.0));
    let set = LigamentSet {
        bundles: vec![bundle(vec![a, b], vec![], 0.031, 1500.0)],
        wrap_surfaces: vec![],
    };
    let state = set.evaluate(&identity_knee());
    assert_eq!(state.bundles[0].tension.total_n, 0.0);
    assert!(state.loads.is_empty());
    assert!(state.bundles[0].tension.strain < 0.0);
}

/// A cylinder about the x axis (the quadriceps wrap's orientation) expressed as a wrap
/// surface: its own z axis turned onto the body's x.
fn x_cylinder(radius: f64) -> WrapSurface {
    WrapSurface {
        name: "cyl".into(),
        body: KneeBody::Femur,
        frame: Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::x()).unwrap(),
        ),
        shape: WrapShape::Cylinder { radius_m: radius },
        quadrant: WrapQuadrant::All,
    }
}

#[test]
fn over_a_cylinder_the_length_is_the_quadriceps_wraps() {
    // The quadriceps wrap's pulley: origin 0.1 m above the axis on the anterior tangent,
    // insertion 0.1 m below it; L = 0.1 + R·(π/2 − β) + √(0.1² − R²), β = acos(R/0.1). The
    // origin is on the femur (the cylinder's body), the insertion on the patella.
    let r = 0.02;
    let o = Point3::new(0.0, 0.1, r);
    let p = Point3::new(0.0, -0.1, 0.0);
    let beta = (r / 0.1f64).acos();
    let hand = 0.1 + r * (std::f64::consts::FRAC_PI_2 - beta) + (0.01f64 - r * r).sqrt();
    let path = vec![
        PathPoint::new(KneeBody::Femur, o),
        PathPoint::new(KneeBody::Patella, p),
    ];
    let b = bundle(path.clone(), vec![0], 0.2, 1000.0);
    let surfaces = [x_cylinder(r)];
    let knee = identity_knee();
    assert!((b.length_m(&surfaces, &knee) - hand).abs() < 1e-12);
    // The same as the quadriceps' own WrapCylinder, also with a medio-lateral offset.
    let cylinder = WrapCylinder::new(Point3::origin(), r);
    let p_off = Point3::new(0.015, -0.1, -0.01);
    let b_off = bundle(
        vec![path[0], PathPoint::new(KneeBody::Patella, p_off)],
        vec![0],
        0.2,
        1000.0,
    );
    let quadriceps = cylinder.path(&o, &p_off);
    assert!((b_off.length_m(&surfaces, &knee) - quadriceps.length_m).abs() < 1e-12);
    // Loads: the patella is pulled towards the departure point, and the femur takes the
    // rest; together they balance (frictionless wrap, no other body involved).
    let mut loads = Vec::new();
    let state = b_off.evaluate(&surfaces, &knee, &mut loads);
    assert!((state.length_m - quadriceps.length_m).abs() < 1e-12);
    assert!(
        (state.wrapped_length_m
            - r * quadriceps.wrap_angle_rad
                * (state.length_m / (state.length_m.powi(2) - 0.015f64.powi(2)).sqrt()))
        .abs()
            < 1e-9
    );
    let (fp, _) = wrench(&loads, KneeBody::Patella, &Point3::origin());
    let pull = (quadriceps.departure - p_off).normalize() * state.tension.total_n;
    assert!((fp - pull).norm() < 1e-9, "{fp} vs {pull}");
    let (ff, mf) = wrench(&loads, KneeBody::Femur, &Point3::origin());
    let (_, mp) = wrench(&loads, KneeBody::Patella, &Point3::origin());
    assert!((ff + fp).norm() < 1e-9);
    // The femur's moment about the axis: the origin's pull plus the wrap's reaction, equal
    // to that of the departing tension at the departure point.
    let m_dep = (quadriceps.departure - Point3::origin()).cross(&(-pull));
    assert!((mf - m_dep).norm() < 1e-9);
    // The cylinder is on the origin's body: what acts between the bodies is the departing
    // line alone, so the moments cancel as well.
    assert!((mf + mp).norm() < 1e-9);
}

#[test]
fn a_line_that_misses_the_cylinder_or_the_wrong_quadrant_stays_straight_or_goes_round() {
    let r = 0.02;
    let o = Point3::new(0.0, 0.1, 0.03);
    let p = Point3::new(0.0, -0.1, 0.03);
    let b = bundle(
        vec![
            PathPoint::new(KneeBody::Femur, o),
            PathPoint::new(KneeBody::Tibia, p),
        ],
        vec![0],
        0.2,
        1.0,
    );
    assert!((b.length_m(&[x_cylinder(r)], &identity_knee()) - 0.2).abs() < 1e-15);
    // Straight through the axis: both ways round are as long; a quadrant picks the side.
    let o = Point3::new(0.0, 0.1, 0.0);
    let p = Point3::new(0.0, -0.1, 0.0);
    let b = bundle(
        vec![
            PathPoint::new(KneeBody::Femur, o),
            PathPoint::new(KneeBody::Tibia, p),
        ],
        vec![0],
        0.2,
        1.0,
    );
    let beta = (r / 0.1f64).acos();
    let hand = 2.0 * (0.01f64 - r * r).sqrt() + r * (std::f64::consts::PI - 2.0 * beta);
    for (quadrant, side) in [(WrapQuadrant::PlusX, 1.0), (WrapQuadrant::MinusX, -1.0)] {
        // The surface frame turns z onto the body's x about y: its x is the body's −z, and
        // the cross-section is its (x, y) plane.
        let mut s = x_cylinder(r);
        s.quadrant = quadrant;
        let mut loads = Vec::new();
        let st = b.evaluate(std::slice::from_ref(&s), &identity_knee(), &mut loads);
        assert!((st.length_m - hand).abs() < 1e-12);
        // The tangent points (where the femur's loads act besides the origin) lie on the
        // quadrant's side.
        let local_x = |q: &Point3<f64>| s.frame.inverse_transform_point(q).x;
        let tangent = loads
            .iter()
            .find(|l| l.body == KneeBody::Femur && (l.point_m - o).norm() > 1e-9)
            .unwrap();
        assert_eq!(local_x(&tangent.point_m).signum(), side);
    }
}

#[test]
fn over_a_sphere_the_ellipsoid_path_is_the_great_circle_path() {
    // A sphere of radius R (an ellipsoid with equal semi-axes) between two points 0.1 m from
    // its centre on opposite sides: L = 2√(0.1² − R²) + R(π − 2β), β = acos(R/0.1), in any
    // plane (the planar start is already the geodesic; the shooting keeps it within 10⁻⁹).
    let r = 0.025;
    let sphere = WrapSurface {
        name: "s".into(),
        body: KneeBody::Tibia,
        frame: Isometry3::translation(0.01, -0.02, 0.0),
        shape: WrapShape::Ellipsoid { radii_m: [r, r, r] },
        quadrant: WrapQuadrant::All,
    };
    let c = Point3::new(0.01, -0.02, 0.0);
    let dir = Vector3::new(0.3, 0.9, -0.2).normalize();
    let path = vec![
        PathPoint::new(KneeBody::Femur, c + dir * 0.1),
        PathPoint::new(KneeBody::Tibia, c - dir * 0.1),
    ];
    let b = bundle(path, vec![0], 0.2, 1.0);
    let beta = (r / 0.1f64).acos();
    let hand = 2.0 * (0.01f64 - r * r).sqrt() + r * (std::f64::consts::PI - 2.0 * beta);
    let l = b.length_m(std::slice::from_ref(&sphere), &identity_knee());
    assert!((l - hand).abs() < 1e-9 * hand, "{l} vs {hand}");
    // A larger sphere makes the path longer.
    let mut long = sphere.clone();
    long.shape = WrapShape::Ellipsoid {
        radii_m: [1.5 * r, 1.5 * r, 1.5 * r],
    };
    assert!(b.length_m(std::slice::from_ref(&long), &identity_knee()) > l);
}

#[test]
fn the_lengthening_speed_is_the_rate_of_change_of_the_length() {
    // A path femur → tibia over a cylinder on the tibia, with all three bodies moving.
    let r = 0.015;
    let mut cyl = x_cylinder(r);
    cyl.body = KneeBody::Tibia;
    let surfaces = [cyl];
    let path = vec![
        PathPoint::new(KneeBody::Femur, Point3::new(0.005, 0.06, 0.02)),
        PathPoint::new(KneeBody::Patella, Point3::new(0.0, 0.03, 0.004)),
        PathPoint::new(KneeBody::Tibia, Point3::new(-0.004, -0.07, -0.003)),
    ];
    let b = bundle(path, vec![0], 0.1, 1.0);
    let motion = |t: f64| {
        let pose = |w: Vector3<f64>, v: Vector3<f64>| Isometry3::new(v * t, w * t);
        let (wf, vf) = (
            Vector3::new(0.8, 0.1, -0.2),
            Vector3::new(0.01, -0.02, 0.005),
        );
        let (wt, vt) = (
            Vector3::new(-0.3, 0.2, 0.1),
            Vector3::new(-0.004, 0.01, 0.02),
        );
        let (wp, vp) = (Vector3::new(0.1, -0.5, 0.3), Vector3::new(0.0, 0.03, -0.01));
        let body = |w: Vector3<f64>, v: Vector3<f64>| BodyMotion {
            pose: pose(w, v),
            // Isometry3::new(v t, w t) at small t: origin velocity v, angular velocity w.
            linear_velocity_m_s: v,
            angular_velocity_rad_s: w,
        };
        KneeKinematics {
            bodies: [body(wf, vf), body(wt, vt), body(wp, vp)],
        }
    };
    let h = 1e-6;
    let fd = (b.length_m(&surfaces, &motion(h)) - b.length_m(&surfaces, &motion(-h))) / (2.0 * h);
    let mut loads = Vec::new();
    let st = b.evaluate(&surfaces, &motion(0.0), &mut loads);
    assert!(st.wrapped_length_m > 0.0, "the test path must wrap");
    assert!(
        (st.lengthening_speed_m_s - fd).abs() < 1e-7,
        "{} vs {fd}",
        st.lengthening_speed_m_s
    );
}
