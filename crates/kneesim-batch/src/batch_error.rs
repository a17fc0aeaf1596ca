//! [`BatchError`]: why a batch, a study or a merge could not be set up or written.
//!
//! A single run that fails is *not* a `BatchError`: it becomes a
//! [`RunStatus::Failed`](crate::RunStatus) record and the others go on.

use std::path::PathBuf;

/// A batch that could not be planned, run, merged or reported.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// The study file is unreadable or invalid.
    #[error("study {path}: {message}")]
    Study {
        /// The study file (or `<command line>`).
        path: PathBuf,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// An input path is missing, or a directory holds no prosthesis.
    #[error("input {path}: {message}")]
    Input {
        /// The path given.
        path: PathBuf,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// `--shard i/n` is malformed.
    #[error("invalid shard `{0}`: write i/n with 1 ≤ i ≤ n (e.g. 2/4)")]
    Shard(String),
    /// Merging found missing, stale or inconsistent records.
    #[error("merge of {dir}: {message}")]
    Merge {
        /// The batch output directory.
        dir: PathBuf,
        /// What is missing or inconsistent.
        message: String,
    },
    /// A run record whose content was changed after its run wrote it.
    #[error("{}: {reason}, so it was edited after its run wrote it: delete it and re-run that run (its shard)", path.display())]
    EditedRecord {
        /// The record file.
        path: PathBuf,
        /// What does not match.
        reason: String,
    },
    /// A shard that holds no run of the plan.
    #[error(
        "shard {shard} of a {runs}-run plan is empty (shard i/n holds the runs k with k mod n = i − 1): use at most {runs} shards"
    )]
    EmptyShard {
        /// The shard, `i/n`.
        shard: String,
        /// Runs in the plan.
        runs: usize,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A JSON file could not be parsed or written.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The parse error.
        source: serde_json::Error,
    },
    /// The output directory holds files that are not a batch's (a user's `report.md`, a
    /// squat's output): writing there would lose them.
    #[error(transparent)]
    Output(#[from] kneesim_io::OutputRefusal),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] kneesim_plot::PlotError),
    /// A record, the plan, a table or the report could not be written.
    #[error(transparent)]
    Write(#[from] kneesim_io::WriteError),
    /// The thread pool could not be built.
    #[error("cannot start {threads} worker threads: {message}")]
    Threads {
        /// Requested thread count.
        threads: usize,
        /// The error.
        message: String,
    },
}

impl BatchError {
    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| BatchError::Io { path, source }
    }
}
