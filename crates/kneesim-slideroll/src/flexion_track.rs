//! [`FlexionTrack`]: knee flexion per sample by thesis Eq. 3.57 and by Grood & Suntay.

use kneesim_trajectory::Trajectory;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{FlexionMeasure, JointAngles, JointCoordinateSystem};

/// Flexion per sample, both measures (rad).
///
/// **Eq. 3.57.** The thesis writes `α = ∫ω_Fx dt + ∫ω_Tx dt + 20°`, each body's rotation counted
/// positive in its own sense of flexion (in a squat femur and tibia turn in opposite senses about
/// the common x axis). With one world x axis that is the relative angular velocity:
/// `α(t) = α_0 + ∫(ω_T − ω_F)·x̂ dt`, trapezoid rule over the samples, α_0 =
/// [`Trajectory::initial_flexion_rad`]. A positive α turns the tibia about +x relative to the femur,
/// which is flexion in the project frame for either leg.
///
/// **Grood & Suntay.** [`JointCoordinateSystem::angles`] of the sample's poses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlexionTrack {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Eq. 3.57 flexion (rad).
    pub integrated: Vec<f64>,
    /// Grood & Suntay joint coordinates (rad, m).
    pub joint: Vec<JointAngles>,
}

impl FlexionTrack {
    /// Both flexion measures for every sample (finite states assumed, see
    /// [`SlideRollAnalysis::run`](crate::SlideRollAnalysis)).
    pub fn build(traj: &Trajectory, jcs: &JointCoordinateSystem) -> Self {
        let mut integrated = Vec::with_capacity(traj.samples.len());
        let mut alpha = traj.initial_flexion_rad;
        let rate = |i: usize| {
            let s = &traj.samples[i];
            (s.tibia.angvel - s.femur.angvel).dot(&Vector3::x())
        };
        for i in 0..traj.samples.len() {
            if i > 0 {
                let dt = traj.samples[i].time_s - traj.samples[i - 1].time_s;
                alpha += 0.5 * (rate(i - 1) + rate(i)) * dt;
            }
            integrated.push(alpha);
        }
        Self {
            time: traj.samples.iter().map(|s| s.time_s).collect(),
            integrated,
            joint: traj
                .samples
                .iter()
                .map(|s| jcs.angles(&s.femur.pose, &s.tibia.pose))
                .collect(),
        }
    }

    /// Grood & Suntay flexion per sample (rad).
    pub fn grood_suntay(&self) -> Vec<f64> {
        self.joint.iter().map(|j| j.flexion).collect()
    }

    /// The chosen measure per sample (rad).
    pub fn measure(&self, m: FlexionMeasure) -> Vec<f64> {
        match m {
            FlexionMeasure::Integrated => self.integrated.clone(),
            FlexionMeasure::GroodSuntay => self.grood_suntay(),
        }
    }

    /// Eq. 3.57 minus Grood & Suntay flexion per sample (rad).
    pub fn difference(&self) -> Vec<f64> {
        self.integrated
            .iter()
            .zip(&self.joint)
            .map(|(a, j)| a - j.flexion)
            .collect()
    }

    /// Largest |Eq. 3.57 − Grood & Suntay| over the run (rad; 0 when empty).
    pub fn max_difference(&self) -> f64 {
        self.difference().iter().fold(0.0, |m, d| m.max(d.abs()))
    }
}
