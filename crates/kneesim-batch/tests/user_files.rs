//! A user's files are never lost (issue 25): a batch writes only into a directory that is
//! absent, empty or a batch's own output (recognised by its marker), so a user's `report.md`
//! and `summary.csv` are not overwritten. The one run of each plan is an unreadable STL,
//! which fails at once: nothing is simulated.

use std::path::Path;

use kneesim_batch::{BATCH_TOOL, BatchError, BatchReport, BatchRunner, Plan, Silent, Study};
use kneesim_io::OutputMarker;

/// A plan of one run of a broken STL in `dir`.
fn plan(dir: &Path) -> Plan {
    let broken = dir.join("broken.stl");
    std::fs::write(&broken, b"solid broken\n  garbage\nendsolid\n").unwrap();
    Study {
        prostheses: vec![broken],
        ..Study::default()
    }
    .plan(&dir.join("study.toml"), &[])
    .unwrap()
}

/// A user's directory holding their own `report.md` and `summary.csv`.
fn users_directory(dir: &Path) -> Vec<(&'static str, &'static [u8])> {
    let files: Vec<(&str, &[u8])> = vec![
        ("report.md", b"# My report\n"),
        ("summary.csv", b"knee,chi\nmine,0.5\n"),
    ];
    std::fs::create_dir_all(dir).unwrap();
    for (name, bytes) in &files {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
    files
}

fn assert_untouched(dir: &Path, files: &[(&str, &[u8])]) {
    for (name, bytes) in files {
        assert_eq!(&std::fs::read(dir.join(name)).unwrap(), bytes, "{name}");
    }
    let count = std::fs::read_dir(dir).unwrap().count();
    assert_eq!(
        count,
        files.len(),
        "something was added to {}",
        dir.display()
    );
}

fn assert_refusal(e: BatchError, dir: &Path) {
    assert!(matches!(e, BatchError::Output(_)), "{e}");
    let message = e.to_string();
    assert!(
        message.contains(&dir.display().to_string())
            && message.contains("report.md")
            && message.contains("--out"),
        "{message}"
    );
}

#[test]
fn batch_out_holding_a_users_report_md_and_summary_csv_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan(tmp.path());
    let dir = tmp.path().join("dir");
    let files = users_directory(&dir);
    // Running a shard there…
    let e = BatchRunner::default()
        .run(&plan, &dir, &Silent)
        .unwrap_err();
    assert_refusal(e, &dir);
    assert_untouched(&dir, &files);
    // …or writing (merging) the report there.
    let e = BatchReport {
        plan: &plan,
        records: &[],
    }
    .write(&dir)
    .unwrap_err();
    assert_refusal(e, &dir);
    assert_untouched(&dir, &files);
}

#[test]
fn batch_out_of_an_earlier_batch_is_written_again() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan(tmp.path());
    let out = tmp.path().join("out");
    for _ in 0..2 {
        let records = BatchRunner::default().run(&plan, &out, &Silent).unwrap();
        BatchReport {
            plan: &plan,
            records: &records,
        }
        .write(&out)
        .unwrap();
        let marker = OutputMarker::read(&out).unwrap();
        assert_eq!(marker.tool, BATCH_TOOL);
        assert!(out.join("report.md").is_file() && out.join("summary.csv").is_file());
    }
    // A user's file added to a batch's output is kept: the batch only overwrites its own.
    std::fs::write(out.join("notes.txt"), b"mine").unwrap();
    BatchRunner::default().run(&plan, &out, &Silent).unwrap();
    assert_eq!(std::fs::read(out.join("notes.txt")).unwrap(), b"mine");
    // A squat's output is not a batch's.
    let squat = tmp.path().join("squat");
    std::fs::create_dir(&squat).unwrap();
    OutputMarker::new("squat", ["summary.json"])
        .write(&squat)
        .unwrap();
    let e = BatchRunner::default()
        .run(&plan, &squat, &Silent)
        .unwrap_err();
    assert!(e.to_string().contains("kneesim squat"), "{e}");
}
