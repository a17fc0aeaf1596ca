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
