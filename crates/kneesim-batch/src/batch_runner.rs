//! [`BatchRunner`]: runs a plan's shard in parallel; [`collect_records`] gathers the records
//! of every shard for the merge.

use std::path::{Path, PathBuf};

use kneesim_io::OutputMarker;
use rayon::prelude::*;

use crate::{BatchError, Plan, RunObserver, RunRecord, RunSpec, Shard, run_one};

/// Runs the runs of one shard of a plan on a rayon pool.
///
/// **Bounded memory.** At most `threads` runs are in flight; each holds one prosthesis and
/// one trajectory, which it drops once its outputs are written, and only the small
/// [`RunRecord`]s are kept. **Deterministic.** A run's results depend only on its
/// [`RunSpec`](crate::RunSpec); the records come back in plan order whatever the thread
/// count or the order runs finish in.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BatchRunner {
    /// Worker threads; 0 = one per core.
    pub threads: usize,
    /// Which runs of the plan.
    pub shard: Shard,
}

impl BatchRunner {
    /// Refuses a shard that holds no run ([`BatchError::EmptyShard`]: `--shard 3/5` of a
    /// 2-run plan) and an output directory that is not a batch's ([`claim_output`]), then
    /// writes `out/plan.json`, runs this shard's runs (outputs in `out/<id>/`, records in
    /// `out/records/`) and returns their records in plan order. A failing run is a record
    /// with [`RunStatus::Failed`](crate::RunStatus), not an error.
    pub fn run(
        &self,
        plan: &Plan,
        out: &Path,
        observer: &dyn RunObserver,
    ) -> Result<Vec<RunRecord>, BatchError> {
        let selected: Vec<_> = plan
            .runs
            .iter()
            .filter(|r| self.shard.contains(r.index))
            .collect();
        if selected.is_empty() {
            return Err(BatchError::EmptyShard {
                shard: self.shard.to_string(),
                runs: plan.runs.len(),
            });
        }
        claim_output(out)?;
        // Leftovers of killed batches (staging directories, temporary files) of processes
        // gone from this machine.
        kneesim_job::Leftovers::in_dirs(leftover_dirs(out)).sweep_stale();
        plan.write(out)?;
        let threads = if self.threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            self.threads
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| BatchError::Threads {
                threads,
                message: e.to_string(),
            })?;
        let records = pool.install(|| {
            selected
                .par_iter()
                .with_max_len(1)
                .map(|spec| run_one(plan, spec, out, observer))
                .collect::<Vec<_>>()
        });
        Ok(records)
    }
}

/// The tool named in the [`OutputMarker`] of a batch's output directory.
pub const BATCH_TOOL: &str = "batch";

/// Makes `out` a batch's output directory: refuses it unless it is absent, empty or already
/// a batch's (its [`OutputMarker`] says so: a `report.md` or `summary.csv` alone does not),
/// then creates it and writes the marker if it has none. Shards of one batch share the
/// directory, so this takes no lock; each run's own directory is locked by its job.
///
/// # Errors
/// [`BatchError::Output`] naming `out` and the files in the way; [`BatchError::Io`] or
/// [`BatchError::Write`] if it cannot be made.
pub fn claim_output(out: &Path) -> Result<(), BatchError> {
    OutputMarker::check_dir(out, BATCH_TOOL, false)?;
    std::fs::create_dir_all(out).map_err(BatchError::io(out))?;
    if OutputMarker::read(out).is_none() {
        OutputMarker::new(BATCH_TOOL, std::iter::empty::<String>()).write(out)?;
    }
    Ok(())
}

/// Reads the plan of `out` and the record of each of its runs, looking in `out/records/`
/// and then in the `records/` of each of `more` (shards that ran into other directories).
/// Errors list every run without a record of this plan (missing shard, or a record left from
/// another study) and name the command that makes them; records of the same input must carry
/// the same input hash.
pub fn collect_records(out: &Path, more: &[PathBuf]) -> Result<(Plan, Vec<RunRecord>), BatchError> {
    let plan = Plan::read(out)?;
    let mut records = Vec::with_capacity(plan.runs.len());
    let mut missing = Vec::new();
    let mut foreign = Vec::new();
    for spec in &plan.runs {
        let mut found = None;
        for d in std::iter::once(out).chain(more.iter().map(PathBuf::as_path)) {
            let path = RunRecord::path(d, &spec.id);
            if !path.exists() {
                continue;
            }
            // A record that exists but is edited, unreadable or of another run is refused by
            // name; one of another plan (an earlier study in this directory) is passed over.
            let r = RunRecord::read(d, &spec.id)?;
            if r.plan_hash != plan.hash {
                foreign.push(path.display().to_string());
                continue;
            }
            check_against_plan(&r, spec, &path, out)?;
            found = Some(r);
            break;
        }
        match found {
            Some(r) => records.push(r),
            None => missing.push(spec.id.clone()),
        }
    }
    if !missing.is_empty() {
        return Err(BatchError::Merge {
            dir: out.to_path_buf(),
            message: format!(
                "{} of {} runs have no record of this plan ({}){}: run the missing shards (`--shard i/n`) into this directory, or give the directories they ran into (`--merge --out OUT DIR…`)",
                missing.len(),
                plan.runs.len(),
                first_few(&missing),
                if foreign.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; records of another plan (another study, or the plan was re-made): {}",
                        first_few(&foreign)
                    )
                }
            ),
        });
    }
    for a in &records {
        for b in &records {
            if a.stem == b.stem
                && a.input_sha256.is_some()
                && b.input_sha256.is_some()
                && a.input_sha256 != b.input_sha256
            {
                return Err(BatchError::Merge {
                    dir: out.to_path_buf(),
                    message: format!(
                        "runs {} and {} read different files for `{}` (input hashes differ): every shard must see the same prosthesis files",
                        a.id, b.id, a.stem
                    ),
                });
            }
        }
    }
    Ok((plan, records))
}

/// Up to five names, comma-separated, then "…".
fn first_few(names: &[String]) -> String {
    let mut s = names.iter().take(5).cloned().collect::<Vec<_>>().join(", ");
    if names.len() > 5 {
        s.push_str(&format!(", … ({} in all)", names.len()));
    }
    s
}

/// A record of this plan must be the run its file name says: same id, index, stem, swept
/// values and ligament switch as the plan's run.
fn check_against_plan(
    r: &RunRecord,
    spec: &RunSpec,
    path: &Path,
    out: &Path,
) -> Result<(), BatchError> {
    let mismatch = if r.id != spec.id {
        Some(format!("id `{}`", r.id))
    } else if r.index != spec.index {
        Some(format!("index {} (the plan's is {})", r.index, spec.index))
    } else if r.stem != spec.stem {
        Some(format!("prosthesis stem `{}`", r.stem))
    } else if r.parameters != spec.parameters {
        Some("other swept values".to_string())
    } else if spec.ligaments.is_some_and(|l| l != r.ligaments) {
        Some(format!("ligaments = {}", r.ligaments))
    } else {
        None
    };
    match mismatch {
        None => Ok(()),
        Some(what) => Err(BatchError::Merge {
            dir: out.to_path_buf(),
            message: format!(
                "{} has {what}, not that of the plan's run `{}`: it was edited or copied from another run; delete it and re-run that run (its shard)",
                path.display(),
                spec.id
            ),
        }),
    }
}

/// The directories of a batch output where an interrupted batch can leave hidden staging
/// directories and temporary files: `out`, `out/records`, `out/figures`.
pub fn leftover_dirs(out: &Path) -> Vec<PathBuf> {
    vec![
        out.to_path_buf(),
        out.join(crate::RECORDS_DIR),
        out.join("figures"),
    ]
}
