//! [`TrackPoint`]: the contact point of one compartment at one sample, with the quantities of
//! thesis Eqs. 3.47–3.51.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// The contact of one compartment at one sample. World frame unless stated; SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackPoint {
    /// Contact point r_C: normal-force-weighted centroid of the compartment's contact points
    /// (optionally smoothed, see [`SlideRollSettings::smoothing_half_window_s`](crate::SlideRollSettings)) (m).
    pub world: Point3<f64>,
    /// The same centroid of the femoral surface points, femur local (m).
    pub on_femur: Point3<f64>,
    /// The same centroid of the tibial surface points, tibia local (m).
    pub on_tibia: Point3<f64>,
    /// Force-weighted mean contact normal (unit, tibia → femur).
    pub normal: Vector3<f64>,
    /// Femoral material velocity at r_C, `v_CMF + ω_F × (r_C − r_CMF)` (m/s, Eq. 3.47).
    pub v_femur: Vector3<f64>,
    /// Tibial material velocity at r_C, `v_CMT + ω_T × (r_C − r_CMT)` (m/s, Eq. 3.48).
    pub v_tibia: Vector3<f64>,
    /// Unit tangent e_C of the contact path in the absolute frame (in the tangent plane,
    /// oriented towards the tibia's posterior); `None` where it cannot be defined.
    pub tangent: Option<Vector3<f64>>,
    /// `v_CF·e_C` (m/s, Eq. 3.49); 0 without tangent.
    pub v_femur_t: f64,
    /// `v_CT·e_C` (m/s, Eq. 3.50); 0 without tangent.
    pub v_tibia_t: f64,
    /// Validity residual of Eq. 3.51, `(v_CF − v_CT)·n` (m/s): 0 while the surfaces neither
    /// separate (> 0) nor crush into each other (< 0).
    pub normal_residual: f64,
}
