//! A batch gives bit-identical outputs whatever the thread count, the order the prostheses
//! are given in, and whether it runs whole or as shards merged afterwards.

mod batch_support;

use kneesim::batch::{BatchReport, BatchRunner, RunStatus, Shard, Silent, collect_records};
use kneesim::design::ProsthesisDesign;

#[test]
fn threads_order_and_shards_give_identical_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = batch_support::coarse(
        dir.path(),
        &[
            ProsthesisDesign::single_radius_prototype(),
            ProsthesisDesign::multi_radius_flat(),
        ],
    );
    let mut study = batch_support::short_study(inputs.clone(), 27.0);
    study.sweep.insert(
        "squat.quadriceps_stiffness_n_per_mm".into(),
        vec![toml::Value::Float(40.0), toml::Value::Float(60.0)],
    );
    let origin = dir.path().join("study.toml");
    let plan_a = study.plan(&origin, &[]).unwrap();
    assert_eq!(plan_a.runs.len(), 4);

    // A: the whole plan on one thread.
    let out_a = dir.path().join("a");
    let runner = BatchRunner {
        threads: 1,
        shard: Shard::default(),
    };
    runner.run(&plan_a, &out_a, &Silent).unwrap();
    let (plan, records_a) = collect_records(&out_a, &[]).unwrap();
    BatchReport {
        plan: &plan,
        records: &records_a,
    }
    .write(&out_a)
    .unwrap();
    for r in &records_a {
        assert_eq!(
            r.status,
            RunStatus::Complete,
            "{}: {}",
            r.id,
            r.status.message()
        );
        let medial = r.medial.as_ref().unwrap();
        assert!(
            medial.chi_path_cubic.is_some(),
            "{}: no cubic, the comparison would be empty",
            r.id
        );
        assert!(r.max_flexion_deg().unwrap() > 26.0);
    }
    // The two stiffnesses must actually differ, or the sweep did nothing.
    assert_ne!(records_a[0].curve, records_a[1].curve);

    // B: the inputs reversed, two shards of two threads each, merged.
    study.prostheses.reverse();
    let plan_b = study.plan(&origin, &[]).unwrap();
    assert_eq!(plan_b, plan_a, "the plan depends on the input order");
    let out_b = dir.path().join("b");
    BatchRunner {
        threads: 2,
        shard: Shard::new(2, 2).unwrap(),
    }
    .run(&plan_b, &out_b, &Silent)
    .unwrap();
    let missing = collect_records(&out_b, &[]).unwrap_err().to_string();
    assert!(missing.contains("2 of 4 runs have no record"), "{missing}");
    // The other shard ran elsewhere (another machine's output directory): merged from there,
    // then its files copied in, as a user would after the fact.
    let out_c = dir.path().join("c");
    BatchRunner {
        threads: 2,
        shard: Shard::new(1, 2).unwrap(),
    }
    .run(&plan_b, &out_c, &Silent)
    .unwrap();
    let (_, records_bc) = collect_records(&out_b, std::slice::from_ref(&out_c)).unwrap();
    assert_eq!(records_bc, records_a);
    batch_support::copy_tree(&out_c, &out_b);
    let (plan, records_b) = collect_records(&out_b, &[]).unwrap();
    assert_eq!(records_b, records_a);
    BatchReport {
        plan: &plan,
        records: &records_b,
    }
    .write(&out_b)
    .unwrap();

    batch_support::assert_same_tree(&out_a, &out_b);
}
