//! Careless command lines (issue 16, round two): each gives a clear, immediate error, exits
//! non-zero and leaves nothing behind. Runs the `squat` and `analytic` examples from
//! `target/<profile>/examples/` (built by `cargo test`); without them the checks are skipped
//! with a note.

mod example_binaries;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The example `name`, or `None` with a note that these checks are skipped.
fn example_binary(name: &str) -> Option<PathBuf> {
    let found = example_binaries::example_binary(name);
    if found.is_none() {
        eprintln!("{name} example not built (run `cargo test` for the workspace): skipped");
    }
    found
}

fn run(bin: &Path, args: &[&std::ffi::OsStr]) -> (Output, String) {
    let o = Command::new(bin).args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (o, stderr)
}

fn shipped_stl() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/multi-radius-primary.stl")
}

#[test]
fn reanalyse_with_out_is_refused_not_ignored() {
    let Some(bin) = example_binary("squat") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("elsewhere");
    let (o, stderr) = run(
        &bin,
        &[
            "--reanalyse".as_ref(),
            tmp.path().as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
    );
    assert!(!o.status.success(), "{stderr}");
    assert!(
        stderr.contains("--out") && stderr.contains("--reanalyse"),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn analytic_with_a_nan_body_weight_leaves_no_directory() {
    let Some(bin) = example_binary("analytic") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("plots");
    for bw in ["NaN", "0", "-800", "inf"] {
        let arg = format!("--body-weight-n={bw}");
        let (o, stderr) = run(
            &bin,
            &[
                arg.as_ref(),
                "--samples".as_ref(),
                "10".as_ref(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
        );
        assert!(!o.status.success(), "{bw}: {stderr}");
        assert!(stderr.contains("--body-weight-n"), "{bw}: {stderr}");
        assert!(!out.exists(), "{bw}: {} made", out.display());
        assert!(o.stdout.is_empty(), "{bw}: printed a table first");
    }
}

#[cfg(unix)]
#[test]
fn a_symlink_loop_is_named_as_such() {
    let Some(bin) = example_binary("squat") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let looped = tmp.path().join("loop.stl");
    std::os::unix::fs::symlink(&looped, &looped).unwrap();
    let out = tmp.path().join("out");
    let (o, stderr) = run(
        &bin,
        &[looped.as_os_str(), "--out".as_ref(), out.as_os_str()],
    );
    assert!(!o.status.success(), "{stderr}");
    assert!(
        stderr.contains("loop.stl") && stderr.contains("symbolic links"),
        "{stderr}"
    );
    assert!(!stderr.contains("no such file"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn a_huge_array_under_squat_is_not_echoed() {
    // 150 000 numbers (about 750 kB, under the 1 MiB manifest limit) where a number belongs:
    // the message names the key, not the value (a 3-million-element array gave 15 MB of
    // stderr).
    let Some(bin) = example_binary("squat") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let manifest = tmp.path().join("huge.toml");
    let values = vec!["1.0"; 150_000].join(",");
    std::fs::write(
        &manifest,
        format!(
            "stl = {:?}\n[squat]\nquadriceps_stiffness_n_per_mm = [{values}]\n",
            shipped_stl().to_str().unwrap()
        ),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let (o, stderr) = run(
        &bin,
        &[manifest.as_os_str(), "--out".as_ref(), out.as_os_str()],
    );
    assert!(!o.status.success(), "{stderr}");
    assert!(
        stderr.contains("huge.toml") && stderr.contains("quadriceps_stiffness_n_per_mm"),
        "{stderr}"
    );
    assert!(stderr.len() < 4_000, "{} bytes of stderr", stderr.len());
    assert!(!out.exists());
}

#[cfg(unix)]
#[test]
fn an_interrupted_squat_leaves_nothing_hidden_behind() {
    use kneesim::design::{ProsthesisDesign, Resolution};
    let Some(bin) = example_binary("squat") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let g = ProsthesisDesign::multi_radius_primary()
        .generate(Resolution::Coarse)
        .unwrap();
    g.write(tmp.path()).unwrap();
    let stl = tmp.path().join(format!("{}.stl", g.name));
    let results = tmp.path().join("results");
    std::fs::create_dir(&results).unwrap();
    let out = results.join("knee");
    let mut child = Command::new(&bin)
        .arg(&stl)
        .arg("--out")
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let hidden = || -> Vec<String> {
        std::fs::read_dir(&results)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n.starts_with('.'))
            .collect()
    };
    // Wait for the staging directory (made before simulating), then a little more.
    let start = std::time::Instant::now();
    while hidden().is_empty() {
        assert!(
            start.elapsed().as_secs() < 60,
            "no staging directory appeared"
        );
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the squat ended before it was interrupted: {status}");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(hidden().is_empty(), "left {:?}", hidden());
    assert!(!out.exists());
}

#[test]
fn squat_out_holding_a_summary_json_and_user_files_is_refused_by_the_cli() {
    let Some(bin) = example_binary("squat") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let mydata = tmp.path().join("mydata");
    std::fs::create_dir_all(mydata.join("sub")).unwrap();
    let files: [(&str, &[u8]); 3] = [
        ("summary.json", b"{\"mine\": 1}"),
        ("notes.txt", b"my notes"),
        ("sub/data.csv", b"1,2"),
    ];
    for (name, bytes) in files {
        std::fs::write(mydata.join(name), bytes).unwrap();
    }
    let start = std::time::Instant::now();
    let (o, stderr) = run(
        &bin,
        &[
            shipped_stl().as_os_str(),
            "--out".as_ref(),
            mydata.as_os_str(),
        ],
    );
    assert!(!o.status.success(), "{stderr}");
    assert!(
        stderr.contains(&mydata.display().to_string()) && stderr.contains("notes.txt"),
        "{stderr}"
    );
    assert!(
        !String::from_utf8_lossy(&o.stdout).contains("results in"),
        "claimed results"
    );
    assert!(start.elapsed().as_secs() < 30, "simulated before refusing");
    for (name, bytes) in files {
        assert_eq!(std::fs::read(mydata.join(name)).unwrap(), bytes, "{name}");
    }
    assert_eq!(
        std::fs::read_dir(tmp.path()).unwrap().count(),
        1,
        "left something beside"
    );
}
