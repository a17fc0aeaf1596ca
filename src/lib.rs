//! kneesim: simulate a knee prosthesis through a squat and report how much the femur slides
//! versus rolls on the tibia.
//!
//! This facade re-exports the pipeline-stage crates; see `ARCHITECTURE.md`. One squat, from a
//! prosthesis to a complete output directory (trajectory, forces and χ tables and figures,
//! `summary.json` with provenance, `timing.json`), is one [`SquatJob`]:
//!
//! ```
//! use kneesim::prelude::*;
//! # fn main() -> anyhow::Result<()> {
//! # let tmp = tempfile::tempdir()?;
//! # let dir = tmp.path();
//! // A coarse stand-in of the default prosthesis, and 0.1 s of squat (load ramp and hold).
//! let design = ProsthesisDesign::multi_radius_primary().generate(Resolution::Coarse)?;
//! design.write(dir)?;
//! let prosthesis = Prosthesis::load(&dir.join("multi-radius-primary.stl"))?;
//! let settings = SquatSettings { max_time_s: 0.1, ..SquatSettings::default() };
//! let output = SquatJob::new(prosthesis, settings).run(&dir.join("out"), &mut |_| {})?;
//! assert_eq!(output.status, JobStatus::Complete);
//! assert!(output.dir.join("summary.json").is_file());
//! println!("{} samples, peak Ftf {:.2} BW", output.summary.samples, output.summary.peak_ftf_bw);
//! # Ok(())
//! # }
//! ```
//!
//! [`SquatJob::load`] reads a prosthesis file and applies its manifest's `[squat]` table.

pub mod prelude;

pub use kneesim_analytic as analytic;
pub use kneesim_anatomy as anatomy;
pub use kneesim_batch as batch;
pub use kneesim_design as design;
pub use kneesim_io as io;
pub use kneesim_job as job;
pub use kneesim_job::{JobOutput, JobStatus, SquatJob};
pub use kneesim_mesh as mesh;
pub use kneesim_osim as osim;
pub use kneesim_plot as plot;
pub use kneesim_prosthesis as prosthesis;
pub use kneesim_report as report;
pub use kneesim_slideroll as slideroll;
pub use kneesim_squat as squat;
pub use kneesim_trajectory as trajectory;
/// The linear algebra of every public type (points, vectors, isometries: `nalgebra` 0.35, f64).
pub use nalgebra;
