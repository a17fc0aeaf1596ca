//! Sliding-rolling post-processor (thesis 3.6.5, Eqs. 3.43–3.58): turns a recorded squat
//! [`Trajectory`](kneesim_trajectory::Trajectory) into χ(α) for the medial and lateral
//! compartments — both the thesis's literal definition (material velocities in the absolute
//! frame) and the frame-invariant contact-path definition — with the flexion by Eq. 3.57 and by
//! the Grood & Suntay joint coordinate system, and the forces per body weight on the same
//! flexion bins.
//!
//! World frame: x medio-lateral (the flexion axis, +x = the subject's left), y up, z anterior;
//! body-local frames are the prosthesis's model frame. SI inside; degrees only in names ending
//! in `_deg`.
//!
//! # Why the thesis χ reads far below χ_path (frame dependence)
//!
//! The thesis χ = (Δs_tibia − Δs_femur)/Δs_tibia integrates the *material* velocities of the
//! two bodies at the contact point, projected on the contact-path tangent e_C, in the absolute
//! frame. Its numerator is minus the sliding distance, `−∫(v_CF − v_CT)·e_C dt`, which is frame
//! invariant; its denominator `∫v_CT·e_C dt` is the distance the *tibial material* travels in
//! the world, which is not. Scene (tested in `tests/frame_dependence.rs`): the tibia rotates
//! about a fixed ankle at rate ω_T, the plateau a lever L from the ankle; a femoral condyle of
//! radius R rolls and slides on the flat plateau with relative flexion rate α̇ and contact-path
//! ratio χ_path. Then
//!
//! * the tibial material at the contact moves with `ω_T × (r_C − r_ankle)`, whose tangential
//!   part is `ω_T·L` (the part along the lever is normal to the plateau and drops out);
//! * the femoral contact point travels `R·α̇` per unit time on the condyle, the tibial one
//!   `(1 − χ_path)·R·α̇` on the plateau, so the sliding speed is `χ_path·R·α̇`, directed
//!   anteriorly (the condyle's underside moves forward as the femur rolls back in flexion);
//! * hence `χ = −χ_path · (R/L) · (α̇/ω_T)`.
//!
//! With the thesis's squat, ω_T ≈ φ·α̇ with φ = γ/α ≈ 0.5 (Table 3.6), so |χ| ≈ 2·χ_path·R/L:
//! for R = 25 mm and L = 0.40 m, |χ| ≈ 0.125·χ_path. The sign is negative in this project's
//! conventions (the femoral material moves faster forward than the tibial material). With the
//! tibia fixed (ω_T = 0) the denominator vanishes and the thesis χ is undefined (`None`). Under a
//! uniform rigid motion of both bodies χ_path is unchanged, the thesis χ is not: adding a
//! common velocity w along the path gives `χ = −v_slip/(v_T·e_C + w)`.
//!
//! [`SlideRollAnalysis::run`] takes a recorded [`Trajectory`](kneesim_trajectory::Trajectory)
//! and [`SlideRollSettings`] (windows in seconds, converted by the recording interval); its
//! [`table`](SlideRollAnalysis::table) holds χ per flexion bin (the facade's top page, `kneesim`,
//! shows a whole squat read this way):
//!
//! ```
//! use kneesim_slideroll::{MonotonicDescent, SlideRollSettings};
//! let settings = SlideRollSettings::default(); // 5° bins, ±0.05 s smoothing
//! assert_eq!(settings.smoothing_half_window_samples(2.5e-4), 200); // at 4000 samples/s
//! assert!(settings.validate().is_ok());
//! // Only new records of the flexion are binned: the dip to 21° (sample 2) is left out.
//! let descent = MonotonicDescent::of(&[20.0, 22.0, 21.0, 23.0, 25.0]);
//! assert_eq!(descent.increments().collect::<Vec<_>>(), [(0, 1), (1, 3), (3, 4)]);
//! ```
#![warn(missing_docs)]

mod chi_bin;
mod chi_table;
mod compartment_bin;
mod contact_track;
mod flexion_measure;
mod flexion_track;
mod joint_angles;
mod joint_coordinate_system;
mod monotonic_descent;
mod slide_roll_analysis;
mod slide_roll_error;
mod slide_roll_settings;
mod tolerances;
mod track_point;

pub use chi_bin::ChiBin;
pub use chi_table::{CHI_CSV_HEADER, ChiTable};
pub use compartment_bin::CompartmentBin;
pub use contact_track::ContactTrack;
pub use flexion_measure::FlexionMeasure;
pub use flexion_track::FlexionTrack;
pub use joint_angles::JointAngles;
pub use joint_coordinate_system::JointCoordinateSystem;
pub use monotonic_descent::MonotonicDescent;
pub use slide_roll_analysis::SlideRollAnalysis;
pub use slide_roll_error::SlideRollError;
pub use slide_roll_settings::{
    MAX_BIN_WIDTH_DEG, MAX_SMOOTHING_HALF_WINDOW_S, MIN_BIN_WIDTH_DEG, SlideRollSettings,
};
pub use tolerances::{MIN_DIRECTION_NORM, MIN_FLOATING_AXIS_NORM, MIN_TANGENT_NORM};
pub use track_point::TrackPoint;
