//! Hostile and careless batch input (issue 16): a study too large to run is refused with its
//! run count before anything is written; swept keys are checked against the real settings,
//! with the nearest valid name; merges refuse records that are not the plan's; an empty
//! shard says so and fails.
//!
//! The CLI checks run the `batch` example from `target/<profile>/examples/` (built by `cargo
//! test`); without it they are skipped with a note.

mod batch_support;
mod example_binaries;

use std::path::{Path, PathBuf};
use std::process::Command;

use example_binaries::example_binary;
use kneesim::batch::{
    BatchError, BatchRunner, DEFAULT_MAX_RUNS, RunRecord, Shard, Silent, Study, collect_records,
};
use kneesim::design::ProsthesisDesign;

/// Ten values for each of nine swept keys: 10⁹ runs per prosthesis.
fn billion_run_sweep() -> String {
    let keys = [
        "squat.quadriceps_stiffness_n_per_mm",
        "squat.tendon_damping_ns_per_mm",
        "squat.static_friction",
        "squat.mcl_stiffness_n_per_mm",
        "squat.lcl_stiffness_n_per_mm",
        "squat.load_ramp_s",
        "squat.initial_flexion_deg",
        "friction_ratio",
        "segments.body_weight_n",
    ];
    let mut text = String::from("[sweep]\n");
    for k in keys {
        let values: Vec<String> = (1..=10).map(|i| format!("{}.0", i + 10)).collect();
        text.push_str(&format!("\"{k}\" = [{}]\n", values.join(", ")));
    }
    text
}

fn knees(dir: &Path) -> PathBuf {
    let knees = dir.join("knees");
    std::fs::create_dir_all(&knees).unwrap();
    batch_support::coarse(&knees, &[ProsthesisDesign::single_radius_prototype()]);
    knees
}

#[test]
fn a_study_above_the_run_limit_is_refused_with_its_count() {
    let dir = tempfile::tempdir().unwrap();
    knees(dir.path());
    let path = dir.path().join("study.toml");
    std::fs::write(
        &path,
        format!("prostheses = [\"knees\"]\n{}", billion_run_sweep()),
    )
    .unwrap();
    let study = Study::read(&path).unwrap();
    assert_eq!(study.max_runs, DEFAULT_MAX_RUNS);
    let start = std::time::Instant::now();
    let e = study.plan(&path, &[]).unwrap_err().to_string();
    assert!(
        e.contains("study.toml") && e.contains("1000000000 runs") && e.contains("max-runs"),
        "{e}"
    );
    // Refused from the count, not after expanding (which took 2.8 s and then aborted).
    assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());

    // The limit is the study's: 2 runs against a limit of 1 are refused, a limit of 2 runs them.
    let two = "prostheses = [\"knees\"]\n[sweep]\nfriction_ratio = [2.0, 3.0]\n";
    std::fs::write(&path, format!("max_runs = 1\n{two}")).unwrap();
    let e = Study::read(&path)
        .unwrap()
        .plan(&path, &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("expands to 2 runs") && e.contains("limit of 1"),
        "{e}"
    );
    std::fs::write(&path, format!("max_runs = 2\n{two}")).unwrap();
    assert_eq!(
        Study::read(&path)
            .unwrap()
            .plan(&path, &[])
            .unwrap()
            .runs
            .len(),
        2
    );

    // The CLI refuses it at once, writes nothing, and --max-runs is the override.
    let Some(bin) = example_binary("batch") else {
        eprintln!(
            "batch example not built (run `cargo test` for the workspace): CLI checks skipped"
        );
        return;
    };
    std::fs::write(
        &path,
        format!("prostheses = [\"knees\"]\n{}", billion_run_sweep()),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = Command::new(&bin)
        .arg("--study")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{stderr}");
    assert!(stderr.contains("1000000000 runs"), "{stderr}");
    assert!(stderr.len() < 4_000, "{} bytes of stderr", stderr.len());
    assert!(!out.exists(), "nothing written");
    std::fs::write(&path, two).unwrap();
    let o = Command::new(&bin)
        .arg("--study")
        .arg(&path)
        .args(["--max-runs", "1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && stderr.contains("expands to 2 runs"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn sweep_keys_are_checked_against_the_real_settings_with_the_nearest_name() {
    let dir = tempfile::tempdir().unwrap();
    knees(dir.path());
    let path = dir.path().join("study.toml");
    let plan_error = |sweep: &str| {
        std::fs::write(
            &path,
            format!("prostheses = [\"knees\"]\n[sweep]\n{sweep}\n"),
        )
        .unwrap();
        Study::read(&path)
            .and_then(|s| s.plan(&path, &[]))
            .map(|p| p.runs.len())
            .unwrap_err()
            .to_string()
    };
    for (sweep, key, near) in [
        (
            "\"squat.solver.dt\" = [1e-4, 2e-4]",
            "squat.solver.dt",
            "squat.solver.dt_s",
        ),
        (
            "\"squat.health.max_penetration\" = [1e-3]",
            "squat.health.max_penetration",
            "squat.health.max_penetration_m",
        ),
        (
            "\"squat.drive.final_flexion\" = [60.0]",
            "squat.drive.final_flexion",
            "squat.drive.final_flexion_deg",
        ),
        (
            "\"squat.quadriceps_stiffnes_n_per_mm\" = [15.0]",
            "squat.quadriceps_stiffnes_n_per_mm",
            "squat.quadriceps_stiffness_n_per_mm",
        ),
        (
            "\"segments.femur_lenght_m\" = [0.4]",
            "segments.femur_lenght_m",
            "segments.femur_length_m",
        ),
        (
            "friction_ration = [3.0]",
            "friction_ration",
            "friction_ratio",
        ),
    ] {
        let e = plan_error(sweep);
        assert!(
            e.contains("study.toml")
                && e.contains(&format!("`{key}`"))
                && e.contains(&format!("did you mean `{near}`?")),
            "{sweep}: {e}"
        );
    }
    // The layer's material is not a squat setting (issue 25: "`contact` … is a value, not a
    // table").
    let e = plan_error("\"squat.contact.elastic_modulus_pa\" = [4e8, 6e8]");
    assert!(
        e.contains("study.toml")
            && e.contains("`squat.contact.elastic_modulus_pa`")
            && e.contains("manifest's [contact] table")
            && !e.contains("not a table"),
        "{e}"
    );
    // A typo in the study's own [squat] table, at depth, is named too.
    std::fs::write(
        &path,
        "prostheses = [\"knees\"]\n[squat.solver]\ndt = 1e-4\n",
    )
    .unwrap();
    let e = Study::read(&path)
        .and_then(|s| s.plan(&path, &[]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("did you mean `dt_s`?") && e.contains("solver"),
        "{e}"
    );
}

/// A 2-run plan in `out` with a (failed, not simulated) record for each run: enough for the
/// merge, which reads only records.
fn two_run_batch(dir: &Path) -> (kneesim::batch::Plan, PathBuf) {
    knees(dir);
    let path = dir.join("study.toml");
    std::fs::write(
        &path,
        "prostheses = [\"knees\"]\n[sweep]\nfriction_ratio = [2.0, 3.0]\n",
    )
    .unwrap();
    let plan = Study::read(&path).unwrap().plan(&path, &[]).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    plan.write(&out).unwrap();
    for spec in &plan.runs {
        RunRecord::failed(&plan.hash, spec, "not simulated here".into())
            .write(&out)
            .unwrap();
    }
    assert_eq!(collect_records(&out, &[]).unwrap().1.len(), 2);
    (plan, out)
}

#[test]
fn merges_refuse_edited_and_foreign_records_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let (plan, out) = two_run_batch(dir.path());
    let [a, b] = [&plan.runs[0].id, &plan.runs[1].id];
    let file_a = RunRecord::path(&out, a);
    let good = std::fs::read(&file_a).unwrap();
    let merge_error = || {
        collect_records(&out, &[])
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };

    // The id edited by hand (as in the issue: exit 0, the report listed the edited run).
    let text = String::from_utf8(good.clone()).unwrap();
    let edited = text.replacen(&format!("\"id\": \"{a}\""), "\"id\": \"renamed\"", 1);
    assert_ne!(edited, text);
    std::fs::write(&file_a, &edited).unwrap();
    let e = merge_error();
    assert!(
        e.contains(&format!("{a}.json")) && e.contains("edited"),
        "{e}"
    );

    // The same edit with a recomputed content hash: refused against the plan.
    let mut r = RunRecord::read(&out, b).unwrap();
    r.id = "renamed".into();
    r.write(&out).unwrap();
    std::fs::rename(RunRecord::path(&out, "renamed"), &file_a).unwrap();
    let e = merge_error();
    assert!(
        e.contains(&format!("{a}.json")) && e.contains("`renamed`") && e.contains(a.as_str()),
        "{e}"
    );

    // A record of another plan under this run's name: the run has no record, and the foreign
    // file is named.
    let mut r = RunRecord::read(&out, b).unwrap();
    r.plan_hash = "0".repeat(64);
    r.id = a.clone();
    r.index = 0;
    r.parameters = plan.runs[0].parameters.clone();
    r.write(&out).unwrap();
    let e = merge_error();
    assert!(
        e.contains("1 of 2 runs") && e.contains("another plan") && e.contains(&format!("{a}.json")),
        "{e}"
    );

    // Put back, the merge goes through again.
    std::fs::write(&file_a, &good).unwrap();
    assert_eq!(collect_records(&out, &[]).unwrap().1.len(), 2);

    // The CLI: non-zero, naming the file, and the report left as it was (none here).
    let Some(bin) = example_binary("batch") else {
        eprintln!("batch example not built: CLI checks skipped");
        return;
    };
    std::fs::write(&file_a, &edited).unwrap();
    let o = Command::new(&bin)
        .args(["--merge", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && stderr.contains(&format!("{a}.json")),
        "{stderr}"
    );
    assert!(!out.join("summary.csv").exists() && !out.join("report.md").exists());
}

#[test]
fn an_empty_shard_says_so_and_fails_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let (plan, _) = two_run_batch(dir.path());
    let fresh = dir.path().join("fresh");
    let e = BatchRunner {
        threads: 1,
        shard: Shard::new(3, 5).unwrap(),
    }
    .run(&plan, &fresh, &Silent)
    .unwrap_err();
    assert!(matches!(e, BatchError::EmptyShard { runs: 2, .. }), "{e}");
    assert!(
        e.to_string().contains("3/5") && e.to_string().contains("empty"),
        "{e}"
    );
    assert!(!fresh.exists(), "nothing written");
    let Some(bin) = example_binary("batch") else {
        eprintln!("batch example not built: CLI checks skipped");
        return;
    };
    let o = Command::new(&bin)
        .arg("--study")
        .arg(dir.path().join("study.toml"))
        .args(["--shard", "3/5", "--out"])
        .arg(&fresh)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{stderr}");
    assert!(
        stderr.contains("2 runs in the plan")
            && stderr.contains("shard 3/5 of a 2-run plan is empty"),
        "{stderr}"
    );
    assert!(!fresh.exists(), "nothing written");
}
