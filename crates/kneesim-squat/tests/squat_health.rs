//! Health checks stop a bad run with a clear error, the time and flexion, and keep the partial
//! trajectory; bad settings are refused before anything runs.

use kneesim_design::{ProsthesisDesign, Resolution};
use kneesim_prosthesis::Prosthesis;
use kneesim_squat::{Drive, SquatError, SquatSettings, SquatSimulation};

fn coarse() -> (Prosthesis, tempfile::TempDir) {
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    g.write(dir.path()).unwrap();
    (
        Prosthesis::load(&dir.path().join(format!("{}.stl", g.name))).unwrap(),
        dir,
    )
}

#[test]
fn the_literal_load_driven_squat_collapses_and_is_stopped() {
    let (p, _dir) = coarse();
    // The thesis's literal setting: a 40 N/mm quadriceps with no preload cannot hold 800 N.
    let s = SquatSettings {
        drive: Drive::LoadDriven {
            duration_s: 1.0,
            preload_n: 0.0,
        },
        ..SquatSettings::default()
    };
    match SquatSimulation::run(&p, &s, &mut |_| {}) {
        Err(SquatError::Unhealthy {
            time,
            flexion_deg,
            problem,
            trajectory,
        }) => {
            assert!(time > 0.0 && time < 1.0, "{time}");
            assert!(flexion_deg > 25.0, "the knee collapsed: {flexion_deg}°");
            assert!(!trajectory.samples.is_empty());
            assert_eq!(trajectory.aborted.as_ref(), Some(&problem));
            let msg = SquatError::Unhealthy {
                time,
                flexion_deg,
                problem,
                trajectory,
            }
            .to_string();
            assert!(msg.contains("t = ") && msg.contains("flexion"), "{msg}");
        }
        Ok(run) => panic!(
            "a collapsing knee ran to {:?}",
            run.summary.flexion_range_deg
        ),
        Err(e) => panic!("unexpected error {e}"),
    }
}

#[test]
fn out_of_range_settings_are_refused() {
    let (p, _dir) = coarse();
    for s in [
        SquatSettings {
            quadriceps_stiffness_n_per_mm: -40.0,
            ..SquatSettings::default()
        },
        SquatSettings {
            body_weight_n: Some(0.0),
            ..SquatSettings::default()
        },
        SquatSettings {
            initial_flexion_deg: 170.0,
            ..SquatSettings::default()
        },
        SquatSettings {
            dynamic_friction: 0.01,
            static_friction: 0.003,
            ..SquatSettings::default()
        },
    ] {
        match SquatSimulation::run(&p, &s, &mut |_| {}) {
            Err(e @ SquatError::SettingOutOfRange { .. }) => {
                assert!(e.to_string().contains('='), "{e}")
            }
            other => panic!(
                "accepted bad settings: {:?}",
                other.map(|r| r.summary.steps)
            ),
        }
    }
    let table: toml::Table = toml::from_str("no_such_setting = 1").unwrap();
    assert!(matches!(
        SquatSettings::from_toml_table(&table),
        Err(SquatError::Settings(_))
    ));
}

#[test]
fn recordings_that_resolve_nothing_or_exhaust_memory_are_refused_before_simulating() {
    // Issue 25: `record_every = 1e9` ran with zero samples; `solver.dt_s = 1e-6` recorded 10⁷
    // samples (1.7 GB) and ran out of memory; `pgs_iterations = 1e9` hung without a line.
    let d = SquatSettings::default();
    let refused = |s: SquatSettings, name: &str| match s.validate() {
        Err(e @ SquatError::SettingOutOfRange { .. }) => {
            let m = e.to_string();
            assert!(m.contains(name), "{m}");
        }
        other => panic!("{name}: {other:?}"),
    };
    refused(
        SquatSettings {
            record_every: 1_000_000_000,
            ..d
        },
        "record_every",
    );
    // At 50 °/s and 0.25 ms a step, a sample every degree is every 80 steps.
    assert!(
        SquatSettings {
            record_every: 80,
            ..d
        }
        .validate()
        .is_ok()
    );
    refused(
        SquatSettings {
            record_every: 81,
            ..d
        },
        "record_every",
    );
    let mut fine = d;
    fine.solver.dt_s = 1e-6;
    refused(fine, "record_every");
    // 10 s at 1 µs with a sample every 10 steps is 10⁶ samples: allowed.
    fine.record_every = 10;
    assert!(fine.validate().is_ok());
    let mut slow = d;
    slow.solver.pgs_iterations = 1_000_000_000;
    refused(slow, "solver.pgs_iterations");
    let mut slow = d;
    slow.solver.solver_iterations = 1001;
    refused(slow, "solver.solver_iterations");
}
