//! Reports of a recorded squat: force and χ tables, figures and `summary.json`.
#![warn(missing_docs)]

mod contact_path_figure;
mod pressure_map_figure;
mod provenance;
mod report_error;
mod report_summary;
mod squat_report;
mod vtp_poly_data;
mod wall_clock;

pub use contact_path_figure::ContactPathFigure;
pub use pressure_map_figure::PressureMapFigure;
pub use provenance::{InputFile, Provenance, sha256_file};
pub use report_error::ReportError;
pub use report_summary::{CHI_REPORT_FLEXIONS_DEG, ChiAt, ReportSummary};
pub use squat_report::{SquatAnalysis, SquatReport};
pub use vtp_poly_data::VtpPolyData;
pub use wall_clock::{WALL_CLOCK_KEYS, split_wall_clock, step_cost};
