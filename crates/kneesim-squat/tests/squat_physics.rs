//! Physics checks of the squat on a coarse stand-in: the constraints hold, the springs obey
//! their laws, the load is the STEP ramp, and the contact forces close the load path.

mod common;

use kneesim_prosthesis::Prosthesis;
use kneesim_squat::{AdamsStep, Drive, SquatSettings, SquatSimulation};
use kneesim_trajectory::Trajectory;

fn coarse_run(max_time: f64) -> (Prosthesis, Trajectory, SquatSettings) {
    let p = common::coarse_default();
    // Load ramp then hold at the initial flexion: the quasi-static part of every run.
    let drive = Drive::Controlled {
        flexion_rate_deg_s: 50.0,
        final_flexion_deg: 60.0,
        settle_s: 10.0,
        gain_mm_per_deg: 10.0,
        integral_time_s: 0.2,
        derivative_time_s: 0.05,
        derivative_filter_hz: Drive::DEFAULT_DERIVATIVE_FILTER_HZ,
    };
    let s = SquatSettings {
        drive,
        max_time_s: max_time,
        ..SquatSettings::default()
    };
    let run = SquatSimulation::run(&p, &s, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    (p, run.trajectory, s)
}

#[test]
fn constraints_springs_load_and_load_path() {
    let (p, tr, s) = coarse_run(0.25);
    let lm = &p.landmarks;
    let first = &tr.samples[0];
    let ankle0 = first.tibia.pose * lm.tibia.ankle;
    let hip0 = first.femur.pose * lm.femur.hip;
    let ramp = AdamsStep::new(0.0, 0.0, s.load_ramp_s, p.anthropometry.body_weight);
    let k = s.quadriceps_stiffness_n_per_mm * 1e3;
    let c = s.tendon_damping_ns_per_mm * 1e3;
    let (mut ankle_drift, mut hip_drift, mut tendon_err) = (0.0f64, 0.0f64, 0.0f64);
    let mut previous = None;
    for smp in &tr.samples {
        let ankle = smp.tibia.pose * lm.tibia.ankle;
        ankle_drift = ankle_drift.max((ankle - ankle0).norm());
        let hip = smp.femur.pose * lm.femur.hip;
        hip_drift = hip_drift.max((hip.x - hip0.x).abs().max((hip.z - hip0.z).abs()));
        tendon_err = tendon_err
            .max((smp.patellar_tendon.length_m - p.anthropometry.patellar_tendon_length).abs());
        // The load is the STEP ramp.
        assert!((smp.applied_load.y + ramp.value(smp.time_s)).abs() < 1e-9);
        // Friction never exceeds µs·N at any contact. (The compliant contact's friction is
        // explicit: it comes from the pressure resultant at the start of the step, i.e. the
        // state the previous sample recorded, while the recorded normal force is what the
        // contact joint applied during the step, which adds the step's change of approach: just
        // after the load ramp they differ by up to ~1.1 %, so the bound is checked to 2 %.)
        let now = [&smp.medial, &smp.lateral, &smp.patellofemoral];
        let before = previous
            .map(|p: &kneesim_trajectory::Sample| [&p.medial, &p.lateral, &p.patellofemoral]);
        for (k, cs) in now.iter().enumerate() {
            let earlier = before
                .and_then(|b| b[k].points.first())
                .map_or(0.0, |p| p.normal_force_n);
            for pt in &cs.points {
                let normal = pt.normal_force_n.max(earlier);
                assert!(
                    pt.friction_force_n.norm() <= s.static_friction * normal * 1.02 + 1e-6,
                    "friction {} N against {normal} N at t = {}",
                    pt.friction_force_n.norm(),
                    smp.time_s
                );
            }
        }
        previous = Some(smp);
    }
    println!(
        "ankle drift {ankle_drift:.2e} m, hip off its line {hip_drift:.2e} m, tendon length error {tendon_err:.2e} m"
    );
    // The ankle stays put and the hip point on its vertical line (1e-6 m); the patellar tendon
    // is inextensible (0.05 mm).
    assert!(
        ankle_drift < 1e-6 && hip_drift < 1e-6,
        "ankle {ankle_drift:.2e} m, hip {hip_drift:.2e} m"
    );
    assert!(tendon_err < 5e-5, "tendon length error {tendon_err:.2e} m");
    // Load values at the thesis's check points.
    assert_eq!(ramp.value(0.0), 0.0);
    assert!((ramp.value(0.015) - 400.0).abs() < 1e-9);
    assert!((ramp.value(0.03) - 800.0).abs() < 1e-9);

    // Quasi-static hold (after the ramp): averaged over the last 0.1 s.
    let hold: Vec<_> = tr.samples.iter().filter(|x| x.time_s > 0.15).collect();
    let mean = |f: &dyn Fn(&kneesim_trajectory::Sample) -> f64| {
        hold.iter().map(|x| f(x)).sum::<f64>() / hold.len() as f64
    };
    // The quadriceps force the solver applied equals k·stretch + c·rate of the recorded geometry.
    let law = mean(&|x| {
        k * (x.quadriceps.length_m - x.quadriceps.rest_length_m) + c * x.quadriceps.rate_m_s
    });
    let solver = mean(&|x| x.quadriceps.force_n);
    assert!(
        (law - solver).abs() < 0.03 * law,
        "quadriceps: law {law:.1} N, solver {solver:.1} N"
    );
    // Load path on the femur: load + tibiofemoral + patellofemoral + quadriceps + hip reaction
    // ≈ 0 (its acceleration is small); the vertical tibiofemoral force carries the body weight
    // plus the vertical pull of the quadriceps minus the patellofemoral lift.
    let vertical = mean(&|x| {
        let q = (x.quadriceps.to - x.quadriceps.from).normalize() * x.quadriceps.force_n;
        x.tibiofemoral_force().y + x.patellofemoral.total_force().y + q.y + x.applied_load.y
    });
    let w = p.anthropometry.body_weight;
    assert!(
        vertical.abs() < 0.05 * w,
        "vertical imbalance on the femur {vertical:.1} N"
    );
    // Patella equilibrium: quadriceps, tendon and patellofemoral contact balance on average over
    // the hold (mass-scaled patella, quasi-static; the per-step read-back fluctuates because the
    // spring and tendon forces come from the last solver substep, the contacts from the step).
    let residual = hold
        .iter()
        .map(|x| {
            let q = (x.quadriceps.from - x.quadriceps.to).normalize() * x.quadriceps.force_n;
            let t = (x.patellar_tendon.from - x.patellar_tendon.to).normalize()
                * x.patellar_tendon.force_n;
            q + t - x.patellofemoral.total_force()
        })
        .sum::<nalgebra::Vector3<f64>>()
        / hold.len() as f64;
    let fq = mean(&|x| x.quadriceps.force_n);
    assert!(
        residual.norm() < 0.05 * fq,
        "patella imbalance {:.1} N of {fq:.1} N",
        residual.norm()
    );
    // Tibia: moments about the ankle balance (spherical joint: no moment).
    let moment = mean(&|x| {
        let ankle = x.tibia.pose * lm.tibia.ankle;
        let mut m = nalgebra::Vector3::zeros();
        for cs in [&x.medial, &x.lateral, &x.cam_post] {
            for pt in &cs.points {
                m += (pt.world - ankle)
                    .cross(&-(pt.normal * pt.normal_force_n + pt.friction_force_n));
            }
        }
        let t =
            (x.patellar_tendon.to - x.patellar_tendon.from).normalize() * x.patellar_tendon.force_n;
        m += (x.patellar_tendon.from - ankle).cross(&t);
        m.x
    });
    let scale = mean(&|x| x.tibiofemoral_force().norm()) * 0.1;
    assert!(
        moment.abs() < 0.05 * scale,
        "tibia moment about the ankle {moment:.2} N·m (scale {scale:.1})"
    );
}
