//! [`FlexionMeasure`]: which flexion angle the χ bins are laid on.

use serde::{Deserialize, Serialize};

/// The flexion angle used as the abscissa of the bins (both are always computed and reported).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlexionMeasure {
    /// Thesis Eq. 3.57: initial flexion plus the time integral (trapezoid) of the relative
    /// angular velocity of tibia and femur about the world x axis.
    #[default]
    Integrated,
    /// Grood & Suntay (1983) joint-coordinate-system flexion from the relative orientation of
    /// the femoral and tibial landmark frames.
    GroodSuntay,
}
