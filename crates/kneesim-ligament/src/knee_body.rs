//! [`KneeBody`]: the three bodies a ligament path point can be fixed in.

use serde::{Deserialize, Serialize};

/// One of the squat's three moving bodies. A path point or a wrap surface is fixed in one of
/// them, at coordinates in that body's model frame (m; x medio-lateral, y superior,
/// z anterior).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KneeBody {
    /// The femur with its femoral component.
    Femur,
    /// The tibia with its tray and insert.
    Tibia,
    /// The patella with its button.
    Patella,
}

impl KneeBody {
    /// All three, in index order.
    pub const ALL: [KneeBody; 3] = [KneeBody::Femur, KneeBody::Tibia, KneeBody::Patella];

    /// 0, 1, 2 for femur, tibia, patella.
    pub fn index(self) -> usize {
        self as usize
    }

    /// `"femur"`, `"tibia"` or `"patella"`.
    pub fn name(self) -> &'static str {
        match self {
            KneeBody::Femur => "femur",
            KneeBody::Tibia => "tibia",
            KneeBody::Patella => "patella",
        }
    }
}
