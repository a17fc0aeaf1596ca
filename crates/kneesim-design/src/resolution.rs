//! [`Resolution`]: how finely a parametric prosthesis is triangulated.

use serde::{Deserialize, Serialize};

use crate::DesignError;

/// Target edge length of the articular triangulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Resolution {
    /// 4 mm edges (a few thousand triangles per prosthesis): for tests.
    Coarse,
    /// 2 mm edges: the shipped assets.
    Shipped,
    /// 0.5 mm edges (≥ 50 000 triangles on the femoral component), like a 3D scan.
    Scan,
    /// A given edge length (m).
    Edge(f64),
}

impl Resolution {
    /// Edge length in metres; errors if not in (0.1 mm, 20 mm].
    pub fn edge_length(self) -> Result<f64, DesignError> {
        let e = match self {
            Resolution::Coarse => 4e-3,
            Resolution::Shipped => 2e-3,
            Resolution::Scan => 0.5e-3,
            Resolution::Edge(e) => e,
        };
        if !(e > 1e-4 && e <= 0.02) {
            return Err(DesignError::Resolution { edge_m: e });
        }
        Ok(e)
    }
}
