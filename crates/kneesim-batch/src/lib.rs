//! Batch squats: many prostheses and parameter studies, run in parallel or in shards, merged
//! into one cross-prosthesis comparison (thesis Figs. 4.16–4.23, Eq. 4.3).
//!
//! A [`Study`] (a TOML file, or just a list of prostheses) expands into a [`Plan`] of
//! [`RunSpec`]s in a canonical order. A [`BatchRunner`] runs one [`Shard`] of it on a rayon
//! pool, each run through [`run_one`] (the squat, its `kneesim-report` outputs in `OUT/<id>/`
//! and a [`RunRecord`] in `OUT/records/`). [`collect_records`] gathers every shard's records
//! and [`BatchReport`] writes `summary.csv`, `average.json`, `report.md` and the figures.
//!
//! ```
//! use kneesim_batch::{Shard, evaluate_cubic, fit_cubic};
//! let shard: Shard = "2/3".parse()?; // the second of three shards of a plan
//! assert!(shard.contains(1) && !shard.contains(0));
//! // A weighted cubic through χ(α) points (α °, χ, weight), as the thesis's Eq. 4.3.
//! let points: Vec<_> = (0..10).map(|k| {
//!     let a = 20.0 + 10.0 * k as f64;
//!     (a, 0.2 + 1e-3 * a + 1e-6 * a * a * a, 1.0)
//! }).collect();
//! let fit = fit_cubic(&points).expect("enough points");
//! assert!((evaluate_cubic(&fit, 50.0) - (0.25 + 0.125)).abs() < 1e-9);
//! # Ok::<(), kneesim_batch::BatchError>(())
//! ```
#![warn(missing_docs)]

mod average_options;
mod batch_error;
pub mod batch_figures;
mod batch_report;
mod batch_runner;
mod chi_definition;
mod cubic_least_squares;
mod group_average;
mod inputs;
mod ligament_mode;
mod literature;
mod markdown_report;
mod plan;
mod progress_bars;
mod prosthesis_source;
mod run_observer;
mod run_record;
mod run_spec;
mod shard;
mod single_run;
mod study;
mod summary_table;
mod toml_paths;

pub use average_options::AverageOptions;
pub use batch_error::BatchError;
pub use batch_report::{AverageFile, BatchOutcome, BatchReport};
pub use batch_runner::{BATCH_TOOL, BatchRunner, claim_output, collect_records, leftover_dirs};
pub use chi_definition::ChiDefinition;
pub use cubic_least_squares::{evaluate as evaluate_cubic, fit_cubic};
pub use group_average::{BandPoint, DefinitionAverage, Exclusion, GroupAverage};
pub use inputs::expand_inputs;
pub use ligament_mode::LigamentMode;
pub use literature::{FEKETE2013_EQ_4_3, LITERATURE_RANGES, LiteratureRange};
pub(crate) use markdown_report::markdown_report;
pub use plan::{PLAN_FILE, Plan};
pub use progress_bars::ProgressBars;
pub use prosthesis_source::ProsthesisSource;
pub use run_observer::{RunObserver, Silent};
pub use run_record::{CONTENT_HASH_KEY, CurvePoint, RECORDS_DIR, RunRecord, RunStatus, SideResult};
pub use run_spec::{Parameter, RunSpec};
pub use shard::Shard;
pub use single_run::{FIT_RANGE_DEG, run_one};
pub use study::{DEFAULT_MAX_RUNS, MAX_STUDY_BYTES, Study};
pub use summary_table::CHI_ANGLES_DEG;
pub(crate) use summary_table::summary_csv;
