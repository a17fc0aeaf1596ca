//! The quadriceps wraps over the femur's trochlear cylinder in deep flexion: in the rapier
//! world its tension obeys the spring law on the whole path's length, and its free end leaves
//! the cylinder tangentially, so the pull on the patella is tangent to the trochlea.

mod common;

use kneesim_prosthesis::{ContactSurfaces, CropSettings, SeatedPose, SeatingSettings};
use kneesim_squat::{AdamsStep, SquatSettings, SquatWorld};

#[test]
fn the_wrapped_quadriceps_obeys_its_law_and_leaves_the_trochlea_tangentially() {
    let p = common::coarse_default();
    let surfaces = ContactSurfaces::new(&p, &CropSettings::default());
    let lm = p.landmarks;
    let wrap = lm.femur.quadriceps_wrap;
    assert!(wrap.is_active());
    let seat = |deg: f64| {
        SeatedPose::seat(
            &p,
            &surfaces,
            &SeatingSettings {
                flexion_deg: deg,
                ..SeatingSettings::default()
            },
        )
        .unwrap()
    };
    // Extended, the quadriceps runs straight; deeply flexed it wraps.
    let extended = seat(20.0);
    assert_eq!(
        lm.quadriceps_path(&extended.femur, &extended.patella)
            .wrap_angle_rad,
        0.0
    );
    let seated = seat(110.0);
    let path = lm.quadriceps_path(&seated.femur, &seated.patella);
    assert!(
        path.wrap_angle_rad > 10f64.to_radians(),
        "wrap angle at 110°: {:.1}°",
        path.wrap_angle_rad.to_degrees()
    );
    // The wrapped path is longer than the straight line through the femur.
    let straight = (seated.femur * lm.femur.quadriceps_origin
        - seated.patella * lm.patella.quadriceps_attachment)
        .norm();
    assert!(path.length_m > straight);

    // A quadriceps 1 % shorter than the path at rest, stepped under a ramped body weight.
    let settings = SquatSettings::default();
    let rest = path.length_m * 0.99;
    let mut world = SquatWorld::new(&p, &surfaces, &seated, &settings, rest).unwrap();
    let w = p.anthropometry.body_weight;
    let ramp = AdamsStep::new(0.0, 0.0, 0.02, w);
    let (k, c) = (
        settings.quadriceps_stiffness_n_per_mm * 1e3,
        settings.tendon_damping_ns_per_mm * 1e3,
    );
    let (mut law_sum, mut solver_sum) = (0.0, 0.0);
    let mut worst_tangent = 0.0f64;
    let mut first_tangent = None;
    for i in 1..=160 {
        world.step(ramp.value(i as f64 * world.dt()));
        let q = world.quadriceps();
        if i > 80 {
            // The read-back is the last solver substep's: compare means over the ramp's end.
            law_sum += k * (q.length_m - q.rest_length_m) + c * q.rate_m_s;
            solver_sum += q.force_n;
        }
        // `from` lies on the cylinder and the free end is tangent to it (sagittal projection,
        // femur frame). The departure point is found at the start of the step and the patella
        // moves during it: with the knee sinking at up to 0.1° per step here, the free end
        // turns by up to about 0.7° (cos 0.012) before it is re-wrapped.
        let femur = world.body_state(world.femur).pose;
        let (from, to) = (
            femur.inverse_transform_point(&q.from),
            femur.inverse_transform_point(&q.to),
        );
        let radial = nalgebra::Vector2::new(from.y - wrap.centre.y, from.z - wrap.centre.z);
        let free = nalgebra::Vector2::new(to.y - from.y, to.z - from.z);
        assert!(
            (radial.norm() - wrap.radius_m).abs() < 1e-9,
            "departure off the cylinder"
        );
        let cos = (radial.dot(&free) / (radial.norm() * free.norm())).abs();
        first_tangent.get_or_insert(cos);
        worst_tangent = worst_tangent.max(cos);
    }
    assert!(
        (law_sum - solver_sum).abs() < 0.03 * law_sum,
        "quadriceps: law {:.1} N, solver {:.1} N (means)",
        law_sum / 80.0,
        solver_sum / 80.0
    );
    // At rest (the first step) the lag is nil.
    assert!(first_tangent.unwrap() < 1e-5, "{first_tangent:?}");
    assert!(
        worst_tangent < 0.02,
        "free end not tangent: cos {worst_tangent:.2e}"
    );
}
