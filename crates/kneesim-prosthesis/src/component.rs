//! [`Component`]: one of the three bodies' meshes, loaded, repaired and in SI units.

use std::path::PathBuf;

use kneesim_mesh::{RepairReport, SurfaceMesh};
use serde::{Deserialize, Serialize};

/// Which body a component belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ComponentKind {
    /// Femoral component.
    Femur,
    /// Tibial tray and insert.
    Tibia,
    /// Patellar button.
    Patella,
}

impl ComponentKind {
    /// All three, in body order.
    pub const ALL: [ComponentKind; 3] = [
        ComponentKind::Femur,
        ComponentKind::Tibia,
        ComponentKind::Patella,
    ];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            ComponentKind::Femur => "femur",
            ComponentKind::Tibia => "tibia",
            ComponentKind::Patella => "patella",
        }
    }

    /// Plausible range of the largest extent of this component (m).
    pub fn plausible_extent(self) -> (f64, f64) {
        match self {
            ComponentKind::Femur => (0.025, 0.20),
            ComponentKind::Tibia => (0.025, 0.30),
            ComponentKind::Patella => (0.010, 0.08),
        }
    }
}

/// A component's surface: metres, project frame, as assembled in the input (the model frame),
/// repaired (welded, degenerate and duplicate triangles dropped, consistently oriented).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Component {
    /// Which body.
    pub kind: ComponentKind,
    /// All shells of the component in one mesh.
    pub mesh: SurfaceMesh,
    /// Each connected shell separately.
    pub shells: Vec<SurfaceMesh>,
    /// The file it came from.
    pub source: PathBuf,
    /// What the repair changed.
    pub repair: RepairReport,
}
