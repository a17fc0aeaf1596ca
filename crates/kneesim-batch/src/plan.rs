//! [`Plan`]: the runs of a batch or study, as every shard sees them (`OUT/plan.json`).

use std::path::Path;

use kneesim_io::write_atomically;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::{AverageOptions, BatchError, LigamentMode, RunSpec, Study};

/// File name of the plan in a batch output directory.
pub const PLAN_FILE: &str = "plan.json";

/// The expanded study: every run with its settings, in a canonical order (prosthesis stem,
/// swept values, ligaments) that does not depend on the order the inputs were given in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Study name.
    pub study: String,
    /// Swept keys (the parameter columns of `summary.csv`).
    pub sweep_keys: Vec<String>,
    /// Ligament mode of the study.
    pub ligaments: Option<LigamentMode>,
    /// The runs, `runs[k].index == k`.
    pub runs: Vec<RunSpec>,
    /// χ post-processing settings.
    pub analysis: kneesim_slideroll::SlideRollSettings,
    /// Which runs enter the average.
    pub average: AverageOptions,
    /// Whether runs write `trajectory.json`.
    pub write_trajectory: bool,
    /// SHA-256 (hex) of everything above except the runs' input paths (so shards started from
    /// different mount points agree); each run record carries it, and merging refuses records
    /// of another plan.
    pub hash: String,
}

impl Plan {
    pub(crate) fn new(study: &Study, runs: Vec<RunSpec>) -> Result<Self, BatchError> {
        let mut plan = Plan {
            study: study.name.clone(),
            sweep_keys: study.sweep.keys().cloned().collect(),
            ligaments: study.ligaments,
            runs,
            analysis: study.analysis.clone(),
            average: study.average.clone(),
            write_trajectory: study.write_trajectory,
            hash: String::new(),
        };
        plan.hash = plan.compute_hash()?;
        Ok(plan)
    }

    /// The hash of this plan's content (see [`Plan::hash`]).
    pub fn compute_hash(&self) -> Result<String, BatchError> {
        let json = |source| BatchError::Json {
            path: PLAN_FILE.into(),
            source,
        };
        let mut v = serde_json::to_value(self).map_err(json)?;
        if let Some(o) = v.as_object_mut() {
            o.remove("hash");
            if let Some(runs) = o.get_mut("runs").and_then(|r| r.as_array_mut()) {
                for r in runs {
                    if let Some(r) = r.as_object_mut() {
                        r.remove("prosthesis");
                    }
                }
            }
        }
        let bytes = serde_json::to_vec(&v).map_err(json)?;
        Ok(Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect())
    }

    /// Writes `dir/plan.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<(), BatchError> {
        let path = dir.join(PLAN_FILE);
        let text = serde_json::to_string_pretty(self).map_err(|source| BatchError::Json {
            path: path.clone(),
            source,
        })?;
        Ok(write_atomically(&path, text.as_bytes())?)
    }

    /// Reads `dir/plan.json` and checks its hash.
    pub fn read(dir: &Path) -> Result<Self, BatchError> {
        let path = dir.join(PLAN_FILE);
        let text = std::fs::read_to_string(&path).map_err(BatchError::io(&path))?;
        let plan: Plan = serde_json::from_str(&text).map_err(|source| BatchError::Json {
            path: path.clone(),
            source,
        })?;
        if plan.compute_hash()? != plan.hash {
            return Err(BatchError::Merge {
                dir: dir.to_path_buf(),
                message: format!(
                    "{} was edited (its hash does not match its content): re-run the batch",
                    path.display()
                ),
            });
        }
        Ok(plan)
    }
}
