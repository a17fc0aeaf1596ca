//! The shipped `scripts/batch-array.sbatch`, for real: a single-node SLURM cluster (munged,
//! slurmctld, slurmd on localhost, all started here in a temporary directory) runs a small
//! sharded study as an array job; the merged result must equal the single-machine run bit
//! for bit.
//!
//! Needs Debian's `slurm-wlm` and `munge`, root, and the `batch` example (which `cargo test`
//! builds). Without them the test is skipped with the reason printed — unless
//! `KNEESIM_REQUIRE_SLURM=1` (set by `.ci/run`, which installs SLURM), when it fails instead.

mod batch_support;
mod example_binaries;

use std::io::Write;
use std::path::{Path, PathBuf};

use example_binaries::example_binary;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use kneesim::design::ProsthesisDesign;

/// Children started by the test, killed (by their own pids) when it ends however it ends.
struct Daemons(Vec<(String, Child)>);

impl Drop for Daemons {
    fn drop(&mut self) {
        for (_, c) in self.0.iter_mut().rev() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn find(tool: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/usr/bin", "/sbin"].map(PathBuf::from))
        .map(|d| d.join(tool))
        .find(|p| p.is_file())
}

/// 90 % of the machine's memory (MB), so the node offers what the script's `--mem-per-cpu`
/// asks for without claiming more than it has (slurmd would drain it).
fn real_memory_mb() -> u64 {
    let text = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    let kb: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("MemTotal:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(4 << 20);
    kb / 1024 * 9 / 10
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn wait_for(what: &str, timeout: Duration, log: &Path, mut ok: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ok() {
        if start.elapsed() > timeout {
            let text = std::fs::read_to_string(log).unwrap_or_default();
            panic!(
                "{what} not ready after {timeout:?}; {}:\n{text}",
                log.display()
            );
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

fn spawn(daemons: &mut Daemons, name: &str, cmd: &mut Command, log: &Path) {
    let f = std::fs::File::create(log).unwrap();
    let child = cmd
        .stdout(f.try_clone().unwrap())
        .stderr(f)
        .stdin(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("starting {name}: {e}"));
    daemons.0.push((name.into(), child));
}

#[test]
fn sharded_study_as_slurm_array_equals_single_machine_run() {
    let required = std::env::var("KNEESIM_REQUIRE_SLURM").is_ok_and(|v| v == "1");
    let skip = |why: &str| {
        assert!(!required, "KNEESIM_REQUIRE_SLURM=1 but {why}");
        eprintln!(
            "slurm_array skipped: {why} (set KNEESIM_REQUIRE_SLURM=1 to make this a failure)"
        );
    };
    let tools = [
        "munged",
        "mungekey",
        "slurmctld",
        "slurmd",
        "sbatch",
        "sinfo",
    ];
    let found: Vec<Option<PathBuf>> = tools.iter().map(|t| find(t)).collect();
    if let Some(i) = found.iter().position(Option::is_none) {
        return skip(&format!(
            "`{}` is not installed (apt-get install slurm-wlm munge)",
            tools[i]
        ));
    }
    let tool = |i: usize| found[i].clone().unwrap();
    let (munged, mungekey, slurmctld, slurmd, sbatch, sinfo) =
        (tool(0), tool(1), tool(2), tool(3), tool(4), tool(5));
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    if uid.as_deref().ok() != Some("0") {
        return skip("slurmd must run as root here");
    }
    let Some(batch) = example_binary("batch") else {
        return skip(
            "the batch example is not built (`cargo test` builds it; `cargo test --test slurm_array` alone does not)",
        );
    };

    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for sub in ["munge", "state", "spool", "log"] {
        std::fs::create_dir_all(d.join(sub)).unwrap();
    }
    let mut daemons = Daemons(Vec::new());
    let key = d.join("munge/munge.key");
    let st = Command::new(&mungekey)
        .arg("-c")
        .arg("-k")
        .arg(&key)
        .status()
        .unwrap();
    assert!(st.success(), "mungekey failed");
    let socket = d.join("munge/munge.sock");
    spawn(
        &mut daemons,
        "munged",
        Command::new(&munged)
            .args(["-F", "-f"])
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--key-file={}", key.display()))
            .arg(format!("--log-file={}", d.join("log/munged.log").display()))
            .arg(format!(
                "--pid-file={}",
                d.join("munge/munged.pid").display()
            ))
            .arg(format!("--seed-file={}", d.join("munge/seed").display())),
        &d.join("log/munged.out"),
    );
    wait_for(
        "munged",
        Duration::from_secs(20),
        &d.join("log/munged.out"),
        || socket.exists(),
    );

    let host = Command::new("hostname")
        .arg("-s")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .ok()
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "localhost".into());
    let conf = d.join("slurm.conf");
    let p = |s: &str| d.join(s).display().to_string();
    let mut f = std::fs::File::create(&conf).unwrap();
    write!(
        f,
        "ClusterName=kneesim-test\nSlurmctldHost={host}(127.0.0.1)\nSlurmctldPort={}\nSlurmdPort={}\n\
         SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket={}\n\
         StateSaveLocation={}\nSlurmdSpoolDir={}\nSlurmctldPidFile={}\nSlurmdPidFile={}\n\
         SlurmctldLogFile={}\nSlurmdLogFile={}\nProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
         SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\nSchedulerType=sched/builtin\nMpiDefault=none\n\
         ReturnToService=2\nJobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
         JobCompType=jobcomp/none\nSwitchType=switch/none\n\
         NodeName={host} NodeAddr=127.0.0.1 CPUs=2 RealMemory={} State=UNKNOWN\nPartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
        free_port(),
        free_port(),
        socket.display(),
        p("state"),
        p("spool"),
        p("slurmctld.pid"),
        p("slurmd.pid"),
        p("log/slurmctld.log"),
        p("log/slurmd.log"),
        real_memory_mb(),
    )
    .unwrap();
    drop(f);
    spawn(
        &mut daemons,
        "slurmctld",
        Command::new(&slurmctld).arg("-D").arg("-f").arg(&conf),
        &d.join("log/slurmctld.out"),
    );
    spawn(
        &mut daemons,
        "slurmd",
        Command::new(&slurmd)
            .arg("-D")
            .arg("-f")
            .arg(&conf)
            .arg("-N")
            .arg(&host),
        &d.join("log/slurmd.out"),
    );
    wait_for(
        "the SLURM node",
        Duration::from_secs(60),
        &d.join("log/slurmctld.log"),
        || {
            Command::new(&sinfo)
                .args(["-h", "-o", "%t"])
                .env("SLURM_CONF", &conf)
                .output()
                .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
        },
    );

    // The study: a coarse stand-in × two quadriceps stiffnesses, short descents (a run costs
    // mostly its seating, so two runs are enough: one per array task).
    std::fs::create_dir_all(d.join("knees")).unwrap();
    batch_support::coarse(
        &d.join("knees"),
        &[ProsthesisDesign::single_radius_prototype()],
    );
    let study = d.join("study.toml");
    std::fs::write(
        &study,
        "name = \"slurm test\"\nprostheses = [\"knees\"]\n[squat]\ndrive = { final_flexion_deg = 30.0 }\n\
         [sweep]\n\"squat.quadriceps_stiffness_n_per_mm\" = [40.0, 60.0]\n[analysis]\nbin_width_deg = 1.0\nsmoothing_half_window_s = 0.0\n[average]\nmin_flexion_deg = 25.0\n",
    )
    .unwrap();

    // Single machine.
    let single = d.join("single");
    let st = Command::new(&batch)
        .arg("--study")
        .arg(&study)
        .arg("--out")
        .arg(&single)
        .args(["--threads", "2"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success(), "single-machine batch failed");

    // SLURM: an array of two shards, one CPU each, then the merge.
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/batch-array.sbatch");
    let sharded = d.join("sharded");
    let mut job = Command::new(&sbatch)
        .args(["--wait", "--array=1-2", "--cpus-per-task=1"])
        .arg(format!(
            "--output={}",
            d.join("log/job-%A_%a.out").display()
        ))
        .arg(format!("--chdir={}", d.display()))
        .arg(&script)
        .arg(&study)
        .arg(&sharded)
        .env("SLURM_CONF", &conf)
        .env("KNEESIM_BATCH", &batch)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = job.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(600) {
            let _ = job.kill();
            panic!(
                "the array job did not finish in 10 min; logs in {}",
                d.join("log").display()
            );
        }
        std::thread::sleep(Duration::from_millis(500));
    };
    let logs: Vec<String> = std::fs::read_dir(d.join("log"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with("job-"))
        .map(|e| std::fs::read_to_string(e.path()).unwrap_or_default())
        .collect();
    assert!(
        status.success(),
        "sbatch --wait failed: {status}\n{}",
        logs.join("\n---\n")
    );
    assert_eq!(logs.len(), 2, "one log per array task");
    for shard in ["shard 1/2", "shard 2/2"] {
        assert!(
            logs.iter()
                .any(|l| l.contains("array task") && l.contains(shard)),
            "no task ran {shard}:\n{}",
            logs.join("\n---\n")
        );
    }
    let st = Command::new(&batch)
        .arg("--merge")
        .arg("--out")
        .arg(&sharded)
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success(), "merge failed");
    let csv = std::fs::read_to_string(sharded.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 3, "two runs, three rows each");
    batch_support::assert_same_tree(&single, &sharded);
    drop(daemons);
}
