//! Every health check of the squat, provoked on purpose on the coarse default stand-in, stops
//! the run with `SquatError::Unhealthy` naming the problem, the time and the flexion. Runs are
//! cut at a fraction of a second of simulated time (a few seconds each). `squat_health.rs`
//! covers the literal load-driven collapse and refused settings; these are the other checks.

mod common;

use kneesim_prosthesis::Compartment;
use kneesim_prosthesis::Prosthesis;
use kneesim_squat::{
    ContactModel, HealthMonitor, HealthProblem, HealthSettings, SolverSettings, SquatError,
    SquatSettings, SquatSimulation,
};
use kneesim_trajectory::{ForceRow, Trajectory};

fn coarse() -> Prosthesis {
    common::coarse_default()
}

/// The controlled `drive` at another flexion rate (°/s).
fn at_rate(mut drive: kneesim_squat::Drive, rate_deg_s: f64) -> kneesim_squat::Drive {
    if let kneesim_squat::Drive::Controlled {
        flexion_rate_deg_s, ..
    } = &mut drive
    {
        *flexion_rate_deg_s = rate_deg_s;
    }
    drive
}

struct Stop {
    time: f64,
    flexion_deg: f64,
    problem: HealthProblem,
    message: String,
    trajectory: Box<Trajectory>,
}

/// Runs and insists on a health stop whose message carries time and flexion.
fn stopped(p: &Prosthesis, s: &SquatSettings) -> Stop {
    match SquatSimulation::run(p, s, &mut |_| {}) {
        Err(e @ SquatError::Unhealthy { .. }) => {
            let message = e.to_string();
            eprintln!("{message}");
            let SquatError::Unhealthy {
                time,
                flexion_deg,
                problem,
                trajectory,
            } = e
            else {
                unreachable!()
            };
            assert!(message.contains(&format!("t = {time:.4} s")), "{message}");
            assert!(
                message.contains(&format!("flexion {flexion_deg:.1}°")),
                "{message}"
            );
            assert!(message.ends_with(&problem.to_string()), "{message}");
            assert_eq!(trajectory.aborted.as_ref(), Some(&problem));
            let last = trajectory.samples.last().expect("partial trajectory kept");
            assert!(
                (last.time_s - time).abs() < 1e-9,
                "{} vs {time}",
                last.time_s
            );
            Stop {
                time,
                flexion_deg,
                problem,
                message,
                trajectory,
            }
        }
        Ok(run) => panic!("ran healthily to {:?}", run.summary.flexion_range_deg),
        Err(e) => panic!("unexpected error: {e}"),
    }
}

#[test]
fn soft_contacts_under_an_absurd_load_stop_on_penetration() {
    let p = coarse();
    let d = SquatSettings::default();
    // 10 kN on rigid contacts softened to 5 Hz sink in during the 30 ms load ramp.
    let s = SquatSettings {
        contact: ContactModel::Rapier,
        body_weight_n: Some(1e4),
        solver: SolverSettings {
            contact_natural_frequency_hz: 5.0,
            ..d.solver
        },
        max_time_s: 0.3,
        ..d
    };
    let stop = stopped(&p, &s);
    let HealthProblem::Penetration { depth_m, limit_m } = stop.problem else {
        panic!("{}", stop.message)
    };
    assert!(stop.time < 0.1, "{}", stop.message);
    let pen = stop.trajectory.samples.last().unwrap().max_penetration();
    assert_eq!(limit_m, d.health.max_penetration_m);
    assert!(pen > d.health.max_penetration_m && pen == depth_m, "{pen}");
    assert!((stop.flexion_deg - 20.0).abs() < 2.0, "{}", stop.message);
}

#[test]
fn an_absurd_load_on_the_elastic_layer_stops_on_its_depth() {
    let p = coarse();
    let d = SquatSettings::default();
    // 10 kN on the default compliant contact presses the elastic layer beyond its limit. (The
    // knee also starts to collapse under it, at 268 °/s by 0.09 s: the collapse check is
    // switched off so that this test sees the layer's.)
    let s = SquatSettings {
        contact: ContactModel::ElasticFoundation,
        body_weight_n: Some(1e4),
        max_time_s: 0.3,
        health: HealthSettings {
            max_flexion_rate_ratio: 1e6,
            ..d.health
        },
        ..d
    };
    let stop = stopped(&p, &s);
    let HealthProblem::ElasticLayerOverloaded { depth_m, limit_m } = stop.problem else {
        panic!("{}", stop.message)
    };
    assert_eq!(limit_m, d.health.max_compliant_depth_m);
    assert!(depth_m > limit_m, "{depth_m} m");
    let last = stop.trajectory.samples.last().unwrap();
    let compliant_depth = [&last.medial, &last.lateral, &last.patellofemoral]
        .iter()
        .filter(|c| c.patch.is_some())
        .map(|c| c.max_penetration())
        .fold(0.0, f64::max);
    assert_eq!(compliant_depth, depth_m);
}

#[test]
fn a_descent_faster_than_the_rate_limit_stops_as_a_collapse() {
    let p = coarse();
    let d = SquatSettings::default();
    // A 150 °/s descent against a limit of a quarter of that rate, raised to the 50 °/s floor
    // (MIN_FLEXION_RUNAWAY_DEG_S): the check must fire once the descent is under way, with
    // the measured rate between the two.
    let drive = at_rate(d.drive, 150.0);
    let s = SquatSettings {
        health: HealthSettings {
            max_flexion_rate_ratio: 0.25,
            ..d.health
        },
        drive,
        max_time_s: 0.6,
        ..d
    };
    let stop = stopped(&p, &s);
    let HealthProblem::FlexionRunaway {
        rate_deg_s,
        window_s,
        limit_deg_s,
    } = stop.problem
    else {
        panic!("{}", stop.message)
    };
    assert_eq!(limit_deg_s, kneesim_squat::MIN_FLEXION_RUNAWAY_DEG_S);
    assert!(rate_deg_s > 50.0 && rate_deg_s < 600.0, "{}", stop.message);
    assert!((window_s - kneesim_squat::FLEXION_RATE_WINDOW_S).abs() < 1e-3);
    assert!(stop.time > s.descent_start_s(), "{}", stop.message);
    // The recorded flexion over the last window gives the reported rate.
    let tr = &stop.trajectory;
    let last = tr.samples.last().unwrap();
    let first = tr
        .samples
        .iter()
        .rev()
        .find(|x| last.time_s - x.time_s >= window_s - 1e-9)
        .unwrap();
    let measured = (ForceRow::flexion(last) - ForceRow::flexion(first)).to_degrees()
        / (last.time_s - first.time_s);
    assert!(
        (measured - rate_deg_s).abs() < 0.05 * rate_deg_s,
        "{measured} vs {rate_deg_s}"
    );
}

#[test]
fn an_absurdly_stiff_quadriceps_at_a_coarse_step_stops_on_energy_growth() {
    let p = coarse();
    let d = SquatSettings::default();
    // 10⁴ N/mm against a 3 kg patella at dt = 5 ms (ω·dt ≈ 9): the explicit spring pumps energy.
    // (Rigid contact: with the compliant one the layer's depth check stops it first, at 0.14 s.)
    let s = SquatSettings {
        contact: ContactModel::Rapier,
        quadriceps_stiffness_n_per_mm: 1e4,
        solver: SolverSettings {
            dt_s: 5e-3,
            ..d.solver
        },
        max_time_s: 0.5,
        ..d
    };
    let stop = stopped(&p, &s);
    let HealthProblem::EnergyGrowth {
        kinetic_energy_j,
        work_j,
    } = stop.problem
    else {
        panic!("{}", stop.message)
    };
    assert!(stop.time < 0.1, "{}", stop.message);
    let tr = &stop.trajectory;
    let last = tr.samples.last().unwrap();
    let ke = last.kinetic_energy(tr.masses.mass_kg, tr.masses.inertia_kg_m2);
    assert_eq!(ke, kinetic_energy_j);
    assert!(
        ke > d.health.max_kinetic_to_work * work_j + kneesim_squat::ENERGY_ALLOWANCE_J,
        "{ke} J, {work_j} J"
    );
}

#[test]
fn a_lateral_quadriceps_pull_without_friction_dislocates_the_patella() {
    let mut p = coarse();
    // The quadriceps origin 20 mm lateral (−x on a right knee) and frictionless rigid contacts.
    // (The compliant dome keeps to its groove under this pull: that run completes to 52° in
    // its 0.8 s.)
    p.landmarks.femur.quadriceps_origin.x -= 0.02;
    let d = SquatSettings::default();
    let s = SquatSettings {
        contact: ContactModel::Rapier,
        static_friction: 0.0,
        dynamic_friction: 0.0,
        max_time_s: 0.8,
        ..d
    };
    let stop = stopped(&p, &s);
    let HealthProblem::PatellaDislocated { offset_m, limit_m } = stop.problem else {
        panic!("{}", stop.message)
    };
    assert_eq!(limit_m, d.health.max_patella_offset_m);
    // The offset the monitor reports is lateral and past the limit, measured like the monitor.
    let tr = &stop.trajectory;
    let last = tr.samples.last().unwrap();
    let apex = last.patella.pose * tr.landmarks.patella.dome_apex;
    let offset =
        last.femur.pose.inverse_transform_point(&apex).x - tr.landmarks.femur.knee_centre().x;
    assert!(offset < -d.health.max_patella_offset_m, "{offset}");
    assert_eq!(offset, offset_m);
}

#[test]
fn a_start_in_full_extension_loses_the_patella() {
    let p = coarse();
    let d = SquatSettings::default();
    // Seated at 0°, the patella rides at the top of the trochlea and, once loaded, carries
    // nothing for longer than a 20 ms tolerance (with the default 50 ms the energy check stops
    // this run later, at 0.18 s).
    let s = SquatSettings {
        initial_flexion_deg: 0.0,
        health: HealthSettings {
            max_contact_loss_s: 0.02,
            ..d.health
        },
        max_time_s: 0.3,
        ..d
    };
    let stop = stopped(&p, &s);
    assert_eq!(
        stop.problem,
        HealthProblem::PatellaContactLost { limit_s: 0.02 },
        "{}",
        stop.message
    );
    assert!(stop.flexion_deg < 3.0, "{}", stop.message);
    // Unloaded for longer than the limit before the stop.
    let limit = s.health.max_contact_loss_s;
    let unloaded = stop
        .trajectory
        .samples
        .iter()
        .rev()
        .take_while(|x| x.patellofemoral.normal_force() <= 0.0)
        .count() as f64
        * s.solver.dt_s
        * s.record_every as f64;
    assert!(unloaded > limit, "{unloaded} s");
}

#[test]
fn an_unloaded_knee_reports_the_condyle_that_lost_contact() {
    let p = coarse();
    let d = SquatSettings::default();
    // 20 N of body weight barely presses the rigid condyles together; with no tolerance for gaps,
    // the first unloaded sample of one condyle after the ramp stops the run.
    let s = SquatSettings {
        contact: ContactModel::Rapier,
        body_weight_n: Some(20.0),
        health: HealthSettings {
            max_contact_loss_s: 0.0,
            ..d.health
        },
        max_time_s: 0.3,
        ..d
    };
    let stop = stopped(&p, &s);
    let HealthProblem::CondyleContactLost {
        compartment,
        limit_s,
    } = stop.problem
    else {
        panic!("{}", stop.message)
    };
    assert_eq!(limit_s, 0.0);
    assert!(stop.time > s.load_ramp_s, "{}", stop.message);
    let last = stop.trajectory.samples.last().unwrap();
    let side = match compartment {
        Compartment::Medial => &last.medial,
        Compartment::Lateral => &last.lateral,
    };
    assert!(side.normal_force() <= 0.0);
}

#[test]
fn a_nan_femur_mass_freezes_the_femur_and_is_reported_as_leaving_the_tibia() {
    let mut p = coarse();
    // Bypassing the manifest checks (which refuse NaN): rapier treats the NaN-mass femur as
    // immovable rather than propagating NaN, so both condyles unload and the monitor stops
    // the run instead of recording a frozen knee.
    p.anthropometry.femur.mass = f64::NAN;
    let s = SquatSettings {
        max_time_s: 0.3,
        ..SquatSettings::default()
    };
    let stop = stopped(&p, &s);
    assert_eq!(
        stop.problem,
        HealthProblem::FemurLeftTibia,
        "{}",
        stop.message
    );
    let last = stop.trajectory.samples.last().unwrap();
    assert!(last.medial.normal_force() <= 0.0 && last.lateral.normal_force() <= 0.0);
}

#[test]
fn a_soft_thin_layer_is_not_pressed_through() {
    // E = 1 MPa on a 1 mm layer (a careless [contact] table): the body weight presses it
    // millimetres deep. The depth limit is relative to the layer: half its thickness, 0.5 mm,
    // not the absolute 2.5 mm that the default 5 mm layer gives.
    let mut p = coarse();
    p.contact_material.elastic_modulus_pa = 1e6;
    p.contact_material.thickness_m = 1e-3;
    let d = SquatSettings::default();
    let s = SquatSettings {
        contact: ContactModel::ElasticFoundation,
        max_time_s: 0.3,
        ..d
    };
    let stop = stopped(&p, &s);
    let HealthProblem::ElasticLayerOverloaded { depth_m, limit_m } = stop.problem else {
        panic!("{}", stop.message)
    };
    assert_eq!(limit_m, d.health.max_compliant_strain * 1e-3);
    assert!(limit_m < d.health.max_compliant_depth_m);
    assert!(depth_m > limit_m && depth_m < 1e-3, "{depth_m} m");
    assert!(stop.message.contains("thickness_m"), "{}", stop.message);
    // On the default layer the relative limit is the absolute one.
    let monitor = HealthMonitor::new(&d).with_layer_thickness(5e-3);
    assert_eq!(
        monitor.compliant_depth_limit_m(),
        d.health.max_compliant_depth_m
    );
    assert_eq!(HealthMonitor::new(&d).compliant_depth_limit_m(), 2.5e-3);
}

#[test]
fn a_non_finite_state_is_caught_before_anything_else() {
    // rapier does not produce NaN from these inputs (see the test above), so a NaN is put into
    // a recorded sample and handed to the monitor the simulation uses.
    let p = coarse();
    let s = SquatSettings {
        max_time_s: 0.06,
        ..SquatSettings::default()
    };
    let run = SquatSimulation::run(&p, &s, &mut |_| {}).unwrap();
    let tr = &run.trajectory;
    let mut sample = tr.samples.last().unwrap().clone();
    let flexion = ForceRow::flexion(&sample);
    let mut monitor = HealthMonitor::new(&s);
    assert_eq!(
        monitor.check(&sample, flexion, 10.0, &tr.masses, &tr.landmarks),
        Ok(())
    );
    sample.tibia.angvel.y = f64::NAN;
    assert_eq!(
        monitor.check(&sample, flexion, 10.0, &tr.masses, &tr.landmarks),
        Err(HealthProblem::NonFiniteState)
    );
    sample.tibia.angvel.y = 0.0;
    sample.patella.pose.translation.vector.z = f64::INFINITY;
    assert_eq!(
        monitor.check(&sample, flexion, 10.0, &tr.masses, &tr.landmarks),
        Err(HealthProblem::NonFiniteState)
    );
}

/// A cancel flag raised while the squat runs (here from its own progress callback, as a
/// notebook's interrupt or a GUI's stop button would from another thread) stops it at the next
/// step with `SquatError::Cancelled`, at the time and flexion reached.
#[test]
fn a_raised_cancel_flag_stops_the_squat_at_the_next_step() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let p = coarse();
    let settings = SquatSettings::default();
    let cancel = AtomicBool::new(false);
    let mut reports = 0;
    let result = SquatSimulation::run_cancellable(
        &p,
        &settings,
        &mut |progress| {
            reports += 1;
            if progress.time >= 0.1 {
                cancel.store(true, Ordering::Relaxed);
            }
        },
        &cancel,
    );
    match result {
        Err(e @ SquatError::Cancelled { .. }) => {
            let SquatError::Cancelled {
                time_s,
                flexion_deg,
            } = e
            else {
                unreachable!()
            };
            // Progress comes every 0.05 s; the flag is seen at the very next step.
            assert!(
                time_s >= 0.1 && time_s < 0.1 + 2.0 * settings.solver.dt_s,
                "{time_s}"
            );
            assert!((19.0..21.0).contains(&flexion_deg), "{flexion_deg}");
            assert!(e.to_string().contains("cancelled"), "{e}");
        }
        other => panic!("not cancelled: {:?}", other.map(|r| r.summary)),
    }
    assert!(reports >= 3);
}

/// A slow rig (2 °/s) is not a collapse: the seated knee settling under the load ramp moves at
/// up to 17 °/s over 10 ms, which the plain 4 × 2 °/s limit called "the knee collapsed" at
/// 0.02 s on the shipped flat design; with the 50 °/s floor the run goes on until its time
/// runs out, a stopped run for that reason.
#[test]
fn a_slow_drive_settling_under_the_load_is_not_a_collapse() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/multi-radius-flat.stl");
    let p = Prosthesis::load(&path).unwrap();
    let d = SquatSettings::default();
    let drive = at_rate(d.drive, 2.0);
    let s = SquatSettings {
        drive,
        max_time_s: 0.1,
        ..d
    };
    let run = SquatSimulation::run(&p, &s, &mut |_| {})
        .unwrap_or_else(|e| panic!("a slow drive stopped: {e}"));
    assert!(run.trajectory.samples.last().unwrap().time_s > 0.099);
    assert!(matches!(
        run.summary.cut_short(&s),
        Some(HealthProblem::FinalFlexionNotReached { .. })
    ));
}
