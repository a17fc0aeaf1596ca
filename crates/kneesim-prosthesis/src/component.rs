//! [`Component`]: one of the three bodies' meshes, loaded, repaired and in SI units.

use std::path::PathBuf;

use kneesim_mesh::{RepairReport, SurfaceMesh};
use serde::{Deserialize, Serialize};

use crate::GeneratedPatella;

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

/// A component's surface: metres, project frame, as assembled in the input or by the manifest's
/// `[placement]` (the model frame),
/// repaired (welded, degenerate and duplicate triangles dropped, consistently oriented).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Component {
    /// Which body.
    pub kind: ComponentKind,
    /// All shells of the component in one mesh.
    pub mesh: SurfaceMesh,
    /// Each connected shell separately.
    pub shells: Vec<SurfaceMesh>,
    /// The file it came from (for a generated component, the manifest that asked for it).
    pub source: PathBuf,
    /// How the component was generated, if it was not read from a file (a patellar dome for
    /// a knee without a button); reports say so.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated: Option<GeneratedPatella>,
    /// What the repair changed.
    pub repair: RepairReport,
}

impl Component {
    /// Where the component came from, for reports: the file, or how it was generated.
    pub fn origin(&self) -> String {
        match &self.generated {
            Some(g) => g.describe(),
            None => self.source.display().to_string(),
        }
    }
}
