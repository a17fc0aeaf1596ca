//! Reports of a recorded squat: force and χ tables, figures and `summary.json`.
#![warn(missing_docs)]

mod contact_path_figure;
mod provenance;
mod report_error;
mod report_summary;
mod squat_report;
mod wall_clock;

pub use contact_path_figure::ContactPathFigure;
pub use provenance::{InputFile, Provenance, sha256_file};
pub use report_error::ReportError;
pub use report_summary::{ChiAt, ReportSummary};
pub use squat_report::SquatReport;
pub use wall_clock::{WALL_CLOCK_KEYS, split_wall_clock, step_cost};
