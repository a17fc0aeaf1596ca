//! [`BatchRunner`]: runs a plan's shard in parallel; [`collect_records`] gathers the records
//! of every shard for the merge.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::{BatchError, Plan, RunObserver, RunRecord, Shard, run_one};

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
    /// Writes `out/plan.json`, runs this shard's runs (outputs in `out/<id>/`, records in
    /// `out/records/`) and returns their records in plan order. A failing run is a record
    /// with [`RunStatus::Failed`](crate::RunStatus), not an error.
    pub fn run(
        &self,
        plan: &Plan,
        out: &Path,
        observer: &dyn RunObserver,
    ) -> Result<Vec<RunRecord>, BatchError> {
        std::fs::create_dir_all(out).map_err(BatchError::io(out))?;
        plan.write(out)?;
        let selected: Vec<_> = plan
            .runs
            .iter()
            .filter(|r| self.shard.contains(r.index))
            .collect();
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

/// Reads the plan of `out` and the record of each of its runs, looking in `out/records/`
/// and then in the `records/` of each of `more` (shards that ran into other directories).
/// Errors list every run without a record of this plan (missing shard, or a record left from
/// another study) and name the command that makes them; records of the same input must carry
/// the same input hash.
pub fn collect_records(out: &Path, more: &[PathBuf]) -> Result<(Plan, Vec<RunRecord>), BatchError> {
    let plan = Plan::read(out)?;
    let mut records = Vec::with_capacity(plan.runs.len());
    let mut missing = Vec::new();
    for spec in &plan.runs {
        let found = std::iter::once(out)
            .chain(more.iter().map(PathBuf::as_path))
            .filter_map(|d| RunRecord::read(d, &spec.id).ok())
            .find(|r| r.plan_hash == plan.hash);
        match found {
            Some(r) => records.push(r),
            None => missing.push(spec.id.clone()),
        }
    }
    if !missing.is_empty() {
        return Err(BatchError::Merge {
            dir: out.to_path_buf(),
            message: format!(
                "{} of {} runs have no record of this plan ({}{}): run the missing shards (`--shard i/n`) into this directory, or give the directories they ran into (`--merge --out OUT DIR…`)",
                missing.len(),
                plan.runs.len(),
                missing
                    .iter()
                    .take(5)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", "),
                if missing.len() > 5 { ", …" } else { "" }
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
