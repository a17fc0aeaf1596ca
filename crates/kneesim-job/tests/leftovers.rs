//! Interrupted runs leave nothing hidden behind for good: the staging directories and
//! temporary files of a process that is gone are swept when the next job prepares its output
//! beside them; those of running processes and of other hosts are kept.

use std::path::Path;
use std::time::{Duration, SystemTime};

use kneesim_job::{Leftovers, OutputDirectory, STALE_TEMPORARY_S, host_tag};

/// A pid above Linux's largest (`pid_max` ≤ 2²² = 4 194 304): never a running process.
const DEAD_PID: u32 = 4_194_999;

fn hidden(dir: &Path) -> Vec<String> {
    let mut n: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with('.'))
        .collect();
    n.sort();
    n
}

fn age(path: &Path, seconds: u64) {
    let f = std::fs::File::options().write(true).open(path).unwrap();
    f.set_modified(SystemTime::now() - Duration::from_secs(seconds))
        .unwrap();
}

#[test]
fn stale_leftovers_are_swept_at_the_next_start_and_live_ones_kept() {
    if !Path::new("/proc/self").exists() {
        eprintln!("no /proc: liveness unknown, nothing is swept; skipped");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let host = host_tag();
    let me = std::process::id();
    let mk_dir = |name: &str| {
        std::fs::create_dir(dir.join(name)).unwrap();
        std::fs::write(
            dir.join(name).join(".trajectory.json.1.0.tmp"),
            vec![0u8; 1000],
        )
        .unwrap();
    };
    // A killed squat's staging directory (with its half-written trajectory) and the earlier
    // output a killed publish moved aside: swept.
    mk_dir(&format!(".knee.staging-{host}-{DEAD_PID}-0"));
    mk_dir(&format!(".knee.old-{host}-{DEAD_PID}-1"));
    // A killed writer's temporary file, 20 minutes old: swept; a fresh one: kept (it may be
    // another node's write in progress).
    let old_tmp = dir.join(format!(".summary.json.{DEAD_PID}.3.tmp"));
    std::fs::write(&old_tmp, b"{").unwrap();
    age(&old_tmp, STALE_TEMPORARY_S * 2);
    let fresh_tmp = format!(".chi.csv.{DEAD_PID}.4.tmp");
    std::fs::write(dir.join(&fresh_tmp), b"x").unwrap();
    // A running process's staging directory, and one of another host: kept.
    let live = format!(".knee.staging-{host}-{me}-99");
    mk_dir(&live);
    let other_host = format!(".knee.staging-{host}x-{DEAD_PID}-0");
    mk_dir(&other_host);
    // Someone's own hidden file: kept.
    std::fs::write(dir.join(".notes"), b"mine").unwrap();
    // A killed run's lock: swept; another host's: kept.
    std::fs::write(
        dir.join(".dead.kneesim-lock"),
        format!("{host} {DEAD_PID}\n"),
    )
    .unwrap();
    let far_lock = ".far.kneesim-lock".to_string();
    std::fs::write(dir.join(&far_lock), format!("{host}x {DEAD_PID}\n")).unwrap();

    let out = OutputDirectory::prepare(&dir.join("knee")).unwrap();
    let staging = out
        .staging()
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    let mut want = vec![
        fresh_tmp,
        live.clone(),
        other_host,
        ".notes".into(),
        staging,
        far_lock,
        // The job's own lock, while it holds the directory.
        ".knee.kneesim-lock".into(),
    ];
    want.sort();
    assert_eq!(hidden(dir), want);
    out.discard();
    assert!(!hidden(dir).contains(&".knee.kneesim-lock".to_string()));

    // This process's own, when it is interrupted: all of them, and nothing else.
    let own_tmp = format!(".forces.csv.{me}.7.tmp");
    std::fs::write(dir.join(&own_tmp), b"x").unwrap();
    std::fs::write(dir.join(".mine.kneesim-lock"), format!("{host} {me}\n")).unwrap();
    let removed = Leftovers::in_dirs([dir.to_path_buf()]).remove_own();
    assert_eq!(removed.len(), 3, "{removed:?}");
    assert!(!hidden(dir).contains(&".mine.kneesim-lock".to_string()));
    assert!(!hidden(dir).contains(&live) && !hidden(dir).contains(&own_tmp));
    assert!(hidden(dir).contains(&".notes".to_string()));
}
