//! The compliant contacts evaluated every millisecond (`solver.contact_update_interval_s`, four
//! steps of 0.25 ms) give the squat of evaluating them at every step: between two updates the
//! contact joints carry the last linearisation, the recorded patches are the last
//! evaluation's, and the recorded contact points are carried with the bodies.

mod common;

use kneesim_squat::{SolverSettings, SquatSettings, SquatSimulation};
use kneesim_trajectory::{Sample, Trajectory};

/// A coarse default squat through the load ramp and the first degrees of the descent, its
/// contacts evaluated every `interval_s`.
fn run(p: &kneesim_prosthesis::Prosthesis, interval_s: f64) -> Trajectory {
    let settings = SquatSettings {
        max_time_s: 0.5,
        solver: SolverSettings {
            contact_update_interval_s: interval_s,
            ..SolverSettings::default()
        },
        ..SquatSettings::default()
    };
    SquatSimulation::run(p, &settings, &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"))
        .trajectory
}

/// Means over the samples after `from_s` of the tibiofemoral normal force, the quadriceps
/// tension and the flexion (N, N, rad).
fn late_means(tr: &Trajectory, from_s: f64) -> [f64; 3] {
    let late: Vec<&Sample> = tr.samples.iter().filter(|s| s.time_s > from_s).collect();
    let mean =
        |f: &dyn Fn(&Sample) -> f64| late.iter().map(|s| f(s)).sum::<f64>() / late.len() as f64;
    [
        mean(&|s| s.medial.normal_force() + s.lateral.normal_force()),
        mean(&|s| s.quadriceps.force_n),
        mean(&|s| s.femur.flexion_relative_to(&s.tibia)),
    ]
}

#[test]
fn the_update_interval_rounds_to_whole_steps() {
    let at = |interval_s: f64| SolverSettings {
        contact_update_interval_s: interval_s,
        ..SolverSettings::default()
    };
    assert_eq!(SolverSettings::default().contact_update_steps(), 4);
    assert_eq!(at(0.0).contact_update_steps(), 1);
    assert_eq!(at(1e-4).contact_update_steps(), 1);
    assert_eq!(at(1.1e-3).contact_update_steps(), 4);
    assert_eq!(at(1.2e-3).contact_update_steps(), 5);
}

#[test]
fn contacts_updated_every_millisecond_give_the_squat_of_every_step() {
    let p = common::coarse_default();
    let every_step = run(&p, 0.0);
    let default = run(&p, SolverSettings::default().contact_update_interval_s);
    assert_eq!(every_step.samples.len(), default.samples.len());
    // The loads and the motion after the ramp agree within 0.5 %.
    let (a, b) = (late_means(&every_step, 0.2), late_means(&default, 0.2));
    println!("every step {a:?}, every millisecond {b:?}");
    for (name, x, y) in [
        ("tibiofemoral force", a[0], b[0]),
        ("quadriceps tension", a[1], b[1]),
        ("flexion", a[2], b[2]),
    ] {
        assert!(
            (x - y).abs() <= 5e-3 * x.abs(),
            "{name}: {y} updating every millisecond against {x} every step"
        );
    }
    // The recorded patch is refreshed only at the updates (the first step and every fourth
    // after it) and at the extra evaluation of a pressure map; the contact point is carried
    // with the bodies in between, so it moves at every step, and its step at an update (where
    // the fresh evaluation replaces the carried point) is about its step in between.
    let dt = SolverSettings::default().dt_s;
    let map_samples: Vec<usize> = default
        .pressure_maps
        .iter()
        .map(|m| (m.time_s / dt).round() as usize - 1)
        .collect();
    let patch = |s: &Sample| s.medial.patch.map(|p| (p.area_m2, p.loaded_elements));
    let point = |s: &Sample| s.medial.points.first().map(|p| p.on_other);
    let mut patch_changed_between_updates = 0;
    let (mut at_updates, mut between) = (Vec::new(), Vec::new());
    for (k, pair) in default.samples.windows(2).enumerate() {
        let step = k + 1; // the index of the later sample's step, from 0
        if map_samples.contains(&step) || map_samples.contains(&(step - 1)) {
            continue;
        }
        let (Some(before), Some(after)) = (point(&pair[0]), point(&pair[1])) else {
            continue;
        };
        let moved = (after - before).norm();
        if step % 4 == 0 {
            at_updates.push(moved);
        } else {
            between.push(moved);
            if patch(&pair[0]) != patch(&pair[1]) {
                patch_changed_between_updates += 1;
            }
        }
    }
    assert_eq!(patch_changed_between_updates, 0);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (update_step, carried_step) = (mean(&at_updates), mean(&between));
    println!(
        "medial tibial contact point: {:.3} µm per step between updates, {:.3} µm at updates",
        carried_step * 1e6,
        update_step * 1e6
    );
    assert!(
        carried_step > 0.0 && update_step < 2.0 * carried_step,
        "the contact point moved {carried_step} m per step between updates and {update_step} m \
         at the updates"
    );
}
