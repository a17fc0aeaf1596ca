//! [`Side`]: which leg a prosthesis is for, which decides medial versus lateral.

use serde::{Deserialize, Serialize};

/// The leg a prosthesis is implanted in.
///
/// In the project frame (x medio-lateral, y superior, z anterior, right-handed), +x points to
/// the subject's left. So for a right knee the medial side is +x, for a left knee it is −x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Right knee: medial is +x.
    #[default]
    Right,
    /// Left knee: medial is −x.
    Left,
}

impl Side {
    /// Sign of x on the medial side (+1 for a right knee, −1 for a left one).
    pub fn medial_sign(self) -> f64 {
        match self {
            Side::Right => 1.0,
            Side::Left => -1.0,
        }
    }

    /// Whether a point at medio-lateral coordinate `x` (relative to the sagittal mid-plane) lies
    /// on the medial side.
    pub fn is_medial(self, x: f64) -> bool {
        x * self.medial_sign() > 0.0
    }
}

/// One of the two compartments (condyles) of the knee.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Compartment {
    /// The compartment nearer the body midline.
    Medial,
    /// The compartment away from the body midline.
    Lateral,
}

impl Compartment {
    /// Both compartments, medial first.
    pub const BOTH: [Compartment; 2] = [Compartment::Medial, Compartment::Lateral];

    /// Lower-case name, as used in file columns (`chi_medial`).
    pub fn name(self) -> &'static str {
        match self {
            Compartment::Medial => "medial",
            Compartment::Lateral => "lateral",
        }
    }

    /// Sign of x of this compartment for the given side.
    pub fn x_sign(self, side: Side) -> f64 {
        match self {
            Compartment::Medial => side.medial_sign(),
            Compartment::Lateral => -side.medial_sign(),
        }
    }
}
