//! A path over a wrap ellipsoid against references that share none of its code: the helix
//! of a cylinder (a long ellipsoid of revolution near its equator), and the shortest polyline
//! on the surface found by plain gradient descent (a triaxial ellipsoid with both ends off
//! every principal plane, where the planar path through the centre is not the shortest).

use kneesim_ligament::*;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

fn knee() -> KneeKinematics {
    KneeKinematics::at_rest(
        Isometry3::identity(),
        Isometry3::identity(),
        Isometry3::identity(),
    )
}

fn surface(frame: Isometry3<f64>, shape: WrapShape) -> WrapSurface {
    WrapSurface {
        name: "w".into(),
        body: KneeBody::Tibia,
        frame,
        shape,
        quadrant: WrapQuadrant::All,
    }
}

/// `|T₁ − P| + arc + |S − T₂|` (m).
fn total(w: &Wrapping, p: &Point3<f64>, s: &Point3<f64>) -> f64 {
    (w.tangent_in - p).norm() + w.arc_length_m + (s - w.tangent_out).norm()
}

/// `|x ∘ (1/a)|² − 1` and the outward unit normal at `x` (ellipsoid frame).
fn level_and_normal(a: &Vector3<f64>, x: &Point3<f64>) -> (f64, Vector3<f64>) {
    let u = x.coords.component_div(a);
    (u.norm_squared() - 1.0, u.component_div(a).normalize())
}

/// The point of the ellipsoid of semi-axes `a` nearest to `q` (ellipsoid frame):
/// `xᵢ = aᵢ² qᵢ/(aᵢ² + t)` with `t` the root of `Σ (aᵢ qᵢ/(aᵢ² + t))² = 1` (Newton from 0).
fn nearest_on_surface(a: &Vector3<f64>, q: &Vector3<f64>) -> Vector3<f64> {
    let a2 = a.component_mul(a);
    let mut t = 0.0;
    for _ in 0..50 {
        let d = a2.add_scalar(t);
        let f = (0..3).map(|i| (a[i] * q[i] / d[i]).powi(2)).sum::<f64>() - 1.0;
        let df = (0..3)
            .map(|i| -2.0 * (a[i] * q[i]).powi(2) / d[i].powi(3))
            .sum::<f64>();
        let step = f / df;
        // Never past the pole of the smallest axis' term.
        t = (t - step).max(0.5 * (t - a2.min()));
        if step.abs() < 1e-18 {
            break;
        }
    }
    a2.component_mul(q).component_div(&a2.add_scalar(t))
}

/// The taut string from `P` to `S` (m, ellipsoid frame) round the ellipsoid of semi-axes
/// `a`, starting bowed by `bow` (m) at its middle: `m` points, each moved in turn to the
/// midpoint of its neighbours and, if that lies inside, to the surface point nearest it. At
/// the fixed point the string is straight off the surface and, on it, bends only along the
/// normal: a discrete geodesic. Returns its length (m).
fn taut_string(
    a: &Vector3<f64>,
    p: &Vector3<f64>,
    s: &Vector3<f64>,
    bow: &Vector3<f64>,
    m: usize,
) -> f64 {
    let mut x: Vec<Vector3<f64>> = (0..m + 2)
        .map(|i| {
            let t = i as f64 / (m + 1) as f64;
            p * (1.0 - t) + s * t + bow * (std::f64::consts::PI * t).sin()
        })
        .collect();
    let inside = |q: &Vector3<f64>| q.component_div(a).norm_squared() < 1.0;
    for _ in 0..8 * m * m {
        for i in 1..=m {
            let mid = 0.5 * (x[i - 1] + x[i + 1]);
            x[i] = if inside(&mid) {
                nearest_on_surface(a, &mid)
            } else {
                mid
            };
        }
    }
    x.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// The shortest of the taut strings bowed either way, extrapolated from `m` and `2m` points
/// (the chords' shortfall falls as `1/m²`).
fn shortest_string(a: &Vector3<f64>, p: &Vector3<f64>, s: &Vector3<f64>, m: usize) -> f64 {
    // Bow towards and away from the centre across the line, by the ellipsoid's size.
    let d = s - p;
    let closest = p + d * (-p.dot(&d) / d.norm_squared());
    let away = -closest.normalize() * (2.0 * a.max());
    [away, -away]
        .iter()
        .map(|bow| {
            let (coarse, fine) = (
                taut_string(a, p, s, bow, m),
                taut_string(a, p, s, bow, 2 * m),
            );
            (4.0 * fine - coarse) / 3.0
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_long_ellipsoid_of_revolution_wraps_like_its_cylinder() {
    // Semi-axes (r, r, c) with c = 400 r: within |z| ≤ 0.02 the section's radius is
    // r·√(1 − z²/c²), at most 6·10⁻⁶ r smaller than the cylinder's. Ends off every principal
    // plane (x, y and z all non-zero): the planar path through the centre would run in a
    // tilted plane, round an ellipse, and not along the helix.
    let r = 0.012;
    let frame = Isometry3::from_parts(
        Translation3::new(0.004, -0.03, 0.01),
        UnitQuaternion::from_euler_angles(0.3, -0.5, 0.2),
    );
    let cylinder = surface(frame, WrapShape::Cylinder { radius_m: r });
    let ellipsoid = surface(
        frame,
        WrapShape::Ellipsoid {
            radii_m: [r, r, 400.0 * r],
        },
    );
    for (p, s) in [
        (
            Point3::new(-0.04, 0.006, -0.012),
            Point3::new(0.05, 0.004, 0.015),
        ),
        (
            Point3::new(-0.03, -0.02, 0.02),
            Point3::new(0.035, 0.01, -0.01),
        ),
    ] {
        let (p, s) = (frame * p, frame * s);
        let c = cylinder
            .wrap(&p, &s, &knee())
            .expect("the line enters the cylinder");
        let e = ellipsoid.wrap(&p, &s, &knee()).expect("and the ellipsoid");
        let (lc, le) = (total(&c, &p, &s), total(&e, &p, &s));
        assert!((lc - le).abs() < 1e-7, "cylinder {lc} ellipsoid {le}");
        assert!((c.tangent_in - e.tangent_in).norm() < 1e-5);
        assert!((c.tangent_out - e.tangent_out).norm() < 1e-5);
    }
}

#[test]
fn off_the_principal_planes_the_path_is_the_shortest_on_the_surface() {
    let a = Vector3::new(0.011, 0.016, 0.024);
    let frame = Isometry3::from_parts(
        Translation3::new(-0.01, 0.02, 0.005),
        UnitQuaternion::from_euler_angles(-0.4, 0.25, 0.9),
    );
    let wrap = surface(
        frame,
        WrapShape::Ellipsoid {
            radii_m: [a.x, a.y, a.z],
        },
    );
    let (pl, sl) = (
        Point3::new(-0.035, 0.012, 0.02),
        Point3::new(0.03, -0.004, -0.025),
    );
    let (p, s) = (frame * pl, frame * sl);
    let w = wrap
        .wrap(&p, &s, &knee())
        .expect("the line enters the ellipsoid");
    let length = total(&w, &p, &s);
    // Both tangent points on the surface, both straight parts tangent to it.
    for (t, end) in [(w.tangent_in, pl), (w.tangent_out, sl)] {
        let t = frame.inverse_transform_point(&t);
        let (level, normal) = level_and_normal(&a, &t);
        assert!(level.abs() < 1e-9, "{level}");
        assert!(normal.dot(&(end - t).normalize()).abs() < 1e-6);
    }
    let reference = shortest_string(&a, &pl.coords, &sl.coords, 60);
    assert!(
        (length - reference).abs() < 1e-6 * length,
        "geodesic {length}, taut string {reference}"
    );
}

/// Started from the last evaluation's path (`wrap_from` with a hint kept from step to step),
/// the geodesic is the one found from the planar path, to the solver's tolerance, at every
/// step of a sweep of the end point round a triaxial ellipsoid — including the steps where
/// the shortest way round changes side (the hint then lies on the wrong side and is not
/// used) and those where the segment stops touching the surface.
#[test]
fn a_warm_started_geodesic_equals_the_cold_one_along_a_sweep_that_changes_side() {
    let w = surface(
        Isometry3::identity(),
        WrapShape::Ellipsoid {
            radii_m: [0.02, 0.012, 0.016],
        },
    );
    let k = knee();
    let p = Point3::new(0.004, -0.035, 0.006);
    let mut hint = WrapHint::default();
    let (mut wrapped, mut warm_used) = (0, 0);
    let mut sides = (false, false);
    let mut straight = 0;
    for i in 0..=400 {
        // S sweeps across the far side, from one side of the line P–centre to the other,
        // and out past the silhouette where the straight line misses the ellipsoid.
        let angle = -1.2 + 2.4 * i as f64 / 400.0;
        let s = Point3::new(
            0.03 * angle.sin(),
            0.034 * angle.cos(),
            -0.005 + 0.01 * angle,
        );
        let had_hint = hint != WrapHint::default();
        let cold = w.wrap(&p, &s, &k);
        let warm = w.wrap_from(&p, &s, &k, &mut hint);
        match (cold, warm) {
            (None, None) => straight += 1,
            (Some(c), Some(h)) => {
                wrapped += 1;
                warm_used += usize::from(had_hint);
                // Which way round: the side of the plane through P, S and the centre.
                let side = p.coords.cross(&s.coords).dot(&c.tangent_in.coords) > 0.0;
                if side {
                    sides.0 = true
                } else {
                    sides.1 = true
                }
                let (lc, lh) = (total(&c, &p, &s), total(&h, &p, &s));
                assert!((lc - lh).abs() < 1e-9 * lc, "step {i}: cold {lc} warm {lh}");
                assert!((c.tangent_in - h.tangent_in).norm() < 1e-6, "step {i}");
                assert!((c.tangent_out - h.tangent_out).norm() < 1e-6, "step {i}");
            }
            other => panic!("step {i}: cold and warm disagree on wrapping: {other:?}"),
        }
    }
    assert!(
        wrapped > 100 && warm_used > 100,
        "{wrapped} wrapped, {warm_used} warm"
    );
    assert!(
        sides.0 && sides.1,
        "the sweep never changed side: {sides:?}"
    );
    assert!(straight > 0, "the segment always touched the surface");
}
