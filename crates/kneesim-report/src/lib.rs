//! Reports of a recorded squat: force and χ tables, figures and `summary.json`.
#![warn(missing_docs)]

mod contact_path_figure;
mod report_error;
mod report_summary;
mod squat_report;

pub use contact_path_figure::ContactPathFigure;
pub use report_error::ReportError;
pub use report_summary::{ChiAt, ReportSummary};
pub use squat_report::SquatReport;
