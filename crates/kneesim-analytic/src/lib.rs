//! The analytical-kinetical squat model of G. Fekete's 2013 PhD thesis (*Kinetics and
//! kinematics of the human knee joint under standard and non-standard squat movement*, Szent
//! István University, §3.3, §3.4, §4.1) and the standard-squat model of Mason et al. 2008 it is
//! compared with. Closed-form, quasi-static, sagittal plane; no physics engine.
//!
//! * [`Fekete2013Squat`] — non-standard squat (moving centre of gravity): Fpt (Eq. 3.3),
//!   φ_tf (3.6), Ftf (3.7), Fq (3.9, ψ = 0; 3.8 for ψ ≠ 0), Fpf (3.12), Ys (3.37), net knee
//!   moment (4.1), with the Table 3.6 fits in [`Fekete2013Parameters`].
//! * [`Mason2008StandardSquat`] — M_N, L_eff, g, k (Table 2.2), Fq, Fpt, Fpf.
//! * [`SquatComparison`] — ΔK percentage differences (Eq. 4.2, Table 4.1 form) at any angle, and
//!   a Table 4.2-style comparison with the literature ([`Table42Comparison`]).
//! * [`MonteCarlo`] and [`SensitivityAnalysis`] — propagation of the Table 3.6 SDs (5–95 %
//!   bands, linearised ±1 SD) and sensitivities of each force to each parameter.
//!
//! All forces are per body weight (BW); angles are degrees at the API boundary (names end in
//! `_deg`) and radians inside (`_rad`). Angles outside 0°–120° are an error, never
//! extrapolated. Where the thesis's printed tables and figures disagree with its printed
//! equations is documented, with numbers, in `DISCREPANCIES.md` beside this crate's manifest.

//!
//! ```
//! use kneesim_analytic::Fekete2013Squat;
//! let squat = Fekete2013Squat::default(); // Table 3.6 fits, 800 N
//! let f = squat.forces(90.0)?; // Eqs. 3.3–3.12 at 90° of flexion
//! assert!((f.ftf_bw - 4.968).abs() < 1e-3, "tibiofemoral force {} BW", f.ftf_bw);
//! assert!(squat.forces(130.0).is_err()); // beyond the thesis's 120°
//! # Ok::<(), kneesim_analytic::AnalyticError>(())
//! ```
#![warn(missing_docs)]

mod analytic_error;
mod cubic_fit;
mod fekete2013_forces;
mod fekete2013_parameters;
mod fekete2013_squat;
mod flexion_angle;
mod force;
mod force_band;
mod force_differences;
mod force_values;
mod linear_fit;
mod literature_entry;
mod mason2008_forces;
mod mason2008_parameters;
mod mason2008_standard_squat;
mod monte_carlo;
mod monte_carlo_result;
mod monte_carlo_settings;
mod parameter;
mod parameter_sensitivity;
mod peak;
mod percentage_difference;
mod sensitivity_analysis;
mod squat_comparison;
mod squat_geometry;
mod table41_row;
mod table42_comparison;
mod thesis_table41;
mod thesis_table42;

pub use analytic_error::AnalyticError;
pub use cubic_fit::CubicFit;
pub use fekete2013_forces::Fekete2013Forces;
pub use fekete2013_parameters::Fekete2013Parameters;
pub use fekete2013_squat::Fekete2013Squat;
pub use flexion_angle::FlexionAngle;
pub use force::Force;
pub use force_band::ForceBand;
pub use force_differences::ForceDifferences;
pub use force_values::ForceValues;
pub use linear_fit::LinearFit;
pub use literature_entry::{LiteratureEntry, TABLE_4_2_LITERATURE};
pub use mason2008_forces::Mason2008Forces;
pub use mason2008_parameters::Mason2008Parameters;
pub use mason2008_standard_squat::Mason2008StandardSquat;
pub use monte_carlo::MonteCarlo;
pub use monte_carlo_result::MonteCarloResult;
pub use monte_carlo_settings::MonteCarloSettings;
pub use parameter::Parameter;
pub use parameter_sensitivity::ParameterSensitivity;
pub use peak::Peak;
pub use percentage_difference::percentage_difference;
pub use sensitivity_analysis::SensitivityAnalysis;
pub use squat_comparison::SquatComparison;
pub use squat_geometry::SquatGeometry;
pub use table41_row::Table41Row;
pub use table42_comparison::Table42Comparison;
pub use thesis_table41::{THESIS_TABLE_4_1, ThesisTable41Row};
pub use thesis_table42::{
    TABLE_4_2_PRINTED_MEAN, TABLE_4_2_PRINTED_PRESENT_MODEL, TABLE_4_2_PRINTED_SD,
};
