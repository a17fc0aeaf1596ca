//! Same inputs, same outputs, bit for bit: two short coarse squat jobs run at the same time on
//! two threads, and two runs of the `squat` CLI, write byte-identical files. The only exception
//! is `timing.json`, where the wall-clock times are kept apart (`split_wall_clock`) so
//! that nothing else has to be excluded. `summary.json` records the tool version, the settings
//! and the SHA-256 of each input file. (Thread counts and batch order: the batch crate's
//! `tests/batch_determinism.rs`.)

use std::collections::BTreeMap;
mod example_binaries;

use std::path::{Path, PathBuf};
use std::process::Command;

use kneesim::prelude::*;
use kneesim::report::{ReportSummary, sha256_file};

/// A coarse default stand-in and a manifest running about 0.22 s of it (ramp, hold, 20° →
/// 22°), within 0.25 s.
fn inputs(dir: &Path) -> PathBuf {
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .unwrap();
    g.write(dir).unwrap();
    let manifest = dir.join("short.toml");
    std::fs::write(
        &manifest,
        format!(
            "name = \"short\"\nstl = \"{}.stl\"\n[squat]\nmax_time_s = 0.25\n[squat.drive]\nmode = \"controlled\"\nflexion_rate_deg_s = 50.0\nfinal_flexion_deg = 22.0\nsettle_s = 0.15\ngain_mm_per_deg = 4.0\nintegral_time_s = 0.2\nderivative_time_s = 0.02\n",
            g.name
        ),
    )
    .unwrap();
    manifest
}

/// Every file under `dir` (relative name → bytes).
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

fn assert_identical(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>) {
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in a {
        assert!(bytes == &b[name], "{name} differs between the two runs");
    }
}

#[test]
fn two_concurrent_runs_write_identical_files() {
    let tmp = tempfile::tempdir().unwrap();
    let manifest = inputs(tmp.path());
    // The job applies the manifest's [squat] table itself.
    let job = SquatJob::load(&manifest).unwrap();
    assert_eq!(job.settings.max_time_s, 0.25);
    let run_into = |out: PathBuf| {
        let output = job.run(&out, &mut |_| {}).unwrap();
        assert_eq!(output.status, JobStatus::Complete);
        files(&out)
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| run_into(tmp.path().join("a")));
        let b = s.spawn(|| run_into(tmp.path().join("b")));
        (a.join().unwrap(), b.join().unwrap())
    });
    for f in [
        "trajectory.json",
        "forces.csv",
        "chi.csv",
        "summary.json",
        "forces.png",
        "timing.json",
    ] {
        assert!(a.contains_key(f), "{f} not written");
    }
    let (mut a, mut b) = (a, b);
    a.remove("timing.json");
    b.remove("timing.json");
    assert_identical(&a, &b);
    let summary: ReportSummary = serde_json::from_slice(&a["summary.json"]).unwrap();
    let prov = summary.provenance.unwrap();
    assert_eq!(prov.inputs.len(), 2, "manifest and STL");
    for (input, path) in prov.inputs.iter().zip(job.prosthesis.input_files()) {
        assert_eq!(input.sha256, sha256_file(&path).unwrap().1);
        assert_eq!(input.bytes, std::fs::metadata(&path).unwrap().len());
    }
    assert_eq!(prov.settings["squat"]["max_time_s"], 0.25);
}

/// The `squat` example beside this test binary, if `cargo test` built it.
fn squat_binary() -> Option<PathBuf> {
    example_binaries::example_binary("squat")
}

#[test]
fn two_cli_runs_write_identical_files_but_for_timing() {
    let Some(bin) = squat_binary() else {
        eprintln!(
            "squat example not built (run `cargo test` for the workspace): CLI check skipped"
        );
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let manifest = inputs(tmp.path());
    let run = |out: &Path| {
        let o = Command::new(&bin)
            .arg(&manifest)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut f = files(out);
        let timing: serde_json::Value =
            serde_json::from_slice(&f.remove("timing.json").expect("timing.json")).unwrap();
        assert!(timing["wall_time_s"].as_f64().unwrap() > 0.0, "{timing}");
        f
    };
    let a = run(&tmp.path().join("a"));
    let b = run(&tmp.path().join("b"));
    assert_identical(&a, &b);
    let text = String::from_utf8(a["summary.json"].clone()).unwrap();
    assert!(
        !text.contains("wall_time_s") && !text.contains("seating_time_s"),
        "{text}"
    );
    let summary: ReportSummary = serde_json::from_str(&text).unwrap();
    let prov = summary.provenance.expect("provenance");
    assert_eq!(prov.tool_version, env!("CARGO_PKG_VERSION"));
    assert_eq!(prov.settings["squat"]["max_time_s"], 0.25);
    assert!(prov.settings["post_processing"]["bin_width_deg"].is_number());
    let names: Vec<_> = prov.inputs.iter().map(|i| i.path.clone()).collect();
    assert!(
        names[0].ends_with("short.toml") && names[1].ends_with("multi-radius-primary.stl"),
        "{names:?}"
    );
    for i in &prov.inputs {
        assert_eq!(i.sha256, sha256_file(Path::new(&i.path)).unwrap().1);
    }
}
