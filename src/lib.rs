//! kneesim: simulate a knee prosthesis through a squat and report how much the femur slides
//! versus rolls on the tibia.
//!
//! This facade re-exports the pipeline-stage crates; see `ARCHITECTURE.md`.

pub use kneesim_analytic as analytic;
pub use kneesim_batch as batch;
pub use kneesim_design as design;
pub use kneesim_mesh as mesh;
pub use kneesim_osim as osim;
pub use kneesim_plot as plot;
pub use kneesim_prosthesis as prosthesis;
pub use kneesim_report as report;
pub use kneesim_slideroll as slideroll;
pub use kneesim_squat as squat;
pub use kneesim_trajectory as trajectory;
