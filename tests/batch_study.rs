//! A study file expands into the Cartesian product of its swept values, each run with the
//! settings it names; shards partition it; typos fail before anything runs, naming the key.

mod batch_support;

use std::collections::BTreeSet;

use kneesim::batch::{LigamentMode, ProsthesisSource, Shard, Study};
use kneesim::design::ProsthesisDesign;

const STUDY: &str = r#"
name = "sweep"
prostheses = ["knees"]
ligaments = "both"
[squat]
static_friction = 0.003
[sweep]
"squat.quadriceps_stiffness_n_per_mm" = [83.0, 15.0, 40.0]
friction_ratio = [3.0, 10.0]
"segments.femur_length_m" = [0.40, 0.45]
"#;

#[test]
fn study_expands_into_runs_with_their_settings() {
    let dir = tempfile::tempdir().unwrap();
    let knees = dir.path().join("knees");
    std::fs::create_dir_all(&knees).unwrap();
    batch_support::coarse(&knees, &[ProsthesisDesign::single_radius_prototype()]);
    let path = dir.path().join("study.toml");
    std::fs::write(&path, STUDY).unwrap();
    let study = Study::read(&path).unwrap();
    assert_eq!(study.ligaments, Some(LigamentMode::Both));
    let plan = study.plan(&path, &[]).unwrap();
    // 3 stiffnesses × 2 friction ratios × 2 femur lengths × with/without ligaments.
    assert_eq!(plan.runs.len(), 24);
    let ids: BTreeSet<_> = plan.runs.iter().map(|r| r.id.clone()).collect();
    assert_eq!(ids.len(), 24, "ids are unique");
    assert!(ids.contains(
        "single-radius-prototype__friction_ratio=3__femur_length_m=0.4__quadriceps_stiffness_n_per_mm=15__ligaments"
    ));
    // Keys in sorted order, values sorted by value (not as written): the first run has the
    // smallest of each.
    let first = &plan.runs[0];
    assert_eq!(
        first
            .parameters
            .iter()
            .map(|p| p.value.to_string())
            .collect::<Vec<_>>(),
        ["3.0", "0.4", "15.0"]
    );
    assert_eq!(first.ligaments, Some(false));
    for (k, r) in plan.runs.iter().enumerate() {
        assert_eq!(r.index, k);
        let s = r.settings(None).unwrap();
        let want_k = r.parameters[2].value.as_float().unwrap();
        let ratio = r.parameters[0].value.as_float().unwrap();
        assert_eq!(s.quadriceps_stiffness_n_per_mm, want_k);
        assert_eq!(s.dynamic_friction, 0.003 / ratio);
        assert_eq!(s.ligaments.any(), r.ligaments.unwrap());
    }
    // Segment lengths reach the model: the hip lies one femur length above the knee.
    let short = ProsthesisSource::new(&plan.runs[0].prosthesis)
        .load(&plan.runs[0].segments)
        .unwrap();
    let long = plan
        .runs
        .iter()
        .find(|r| r.segments.femur_length_m == Some(0.45))
        .unwrap();
    let long = ProsthesisSource::new(&long.prosthesis)
        .load(&long.segments)
        .unwrap();
    assert_eq!(short.anthropometry.femur_length, 0.40);
    assert!((long.landmarks.femur.hip.y - short.landmarks.femur.hip.y - 0.05).abs() < 1e-12);
    // Four shards hold every run exactly once.
    let mut seen = Vec::new();
    for i in 1..=4 {
        let s = Shard::new(i, 4).unwrap();
        seen.extend(
            plan.runs
                .iter()
                .filter(|r| s.contains(r.index))
                .map(|r| r.id.clone()),
        );
    }
    seen.sort();
    assert_eq!(seen, ids.into_iter().collect::<Vec<_>>());
}

#[test]
fn typos_and_bad_values_fail_before_running() {
    let dir = tempfile::tempdir().unwrap();
    let knees = dir.path().join("knees");
    std::fs::create_dir_all(&knees).unwrap();
    batch_support::coarse(&knees, &[ProsthesisDesign::single_radius_prototype()]);
    let path = dir.path().join("study.toml");
    let plan_of = |text: &str| {
        std::fs::write(&path, text).unwrap();
        Study::read(&path)
            .and_then(|s| s.plan(&path, &[]))
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let e = plan_of("prostheses = [\"knees\"]\n[sweep]\n\"squat.quadriceps_stiffnes\" = [15.0]\n");
    assert!(
        e.contains("study.toml") && e.contains("quadriceps_stiffnes"),
        "{e}"
    );
    let e = plan_of("prostheses = [\"knees\"]\n[sweep]\nstiffness = [15.0]\n");
    assert!(
        e.contains("`stiffness`") && e.contains("squat.<setting>"),
        "{e}"
    );
    let e = plan_of("prostheses = [\"knees\"]\n[sweep]\nfriction_ratio = [0.5]\n");
    assert!(e.contains("friction_ratio"), "{e}");
    let e = plan_of("prostheses = [\"knees\"]\n[sweep]\n\"segments.femur_lenght_m\" = [0.4]\n");
    assert!(e.contains("femur_lenght_m"), "{e}");
    let e = plan_of(
        "prostheses = [\"knees\"]\n[sweep]\n\"squat.quadriceps_stiffness_n_per_mm\" = []\n",
    );
    assert!(e.contains("no values"), "{e}");
    let e = plan_of("prostheses = [\"nowhere\"]\n");
    assert!(e.contains("nowhere") && e.contains("no such file"), "{e}");
    let e = plan_of("prostheses = [\"knees\"]\nunknown_key = 1\n");
    assert!(e.contains("study.toml") && e.contains("unknown_key"), "{e}");
}
