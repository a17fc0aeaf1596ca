//! [`StlDocument`]: the content of one STL file — its format, header and named solids.

use serde::{Deserialize, Serialize};

use crate::SurfaceMesh;

/// The two STL encodings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum StlFormat {
    /// Text STL (`solid … endsolid`).
    Ascii,
    /// Binary STL (80-byte header, `u32` count, 50-byte little-endian triangle records).
    Binary,
}

impl std::fmt::Display for StlFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StlFormat::Ascii => "ASCII",
            StlFormat::Binary => "binary",
        })
    }
}

/// One solid of an STL file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NamedSolid {
    /// The name after `solid` (lossy UTF-8, trimmed); `None` for a bare `solid` line and for
    /// binary files.
    pub name: Option<String>,
    /// The triangles, in the file's unit (STL has none; usually millimetres). Bit-identical
    /// vertices are shared; nothing else is repaired (see [`crate::repair`]).
    pub mesh: SurfaceMesh,
}

/// A parsed STL file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StlDocument {
    /// Encoding the file used.
    pub format: StlFormat,
    /// The solids in file order; a binary file has exactly one. Solids with no facet are kept.
    pub solids: Vec<NamedSolid>,
    /// Binary: the 80-byte header as lossy UTF-8 with trailing NULs and whitespace trimmed.
    /// ASCII: the first `solid …` line, trimmed.
    pub header: String,
    /// Tolerated irregularities (trailing bytes, `endsolid` name mismatch, polygons with more
    /// than three vertices, …), one human-readable line each.
    pub warnings: Vec<String>,
}

impl StlDocument {
    /// Total number of triangles over all solids.
    pub fn triangle_count(&self) -> usize {
        self.solids.iter().map(|s| s.mesh.triangle_count()).sum()
    }

    /// All solids appended into one mesh (vertices are not shared between solids).
    pub fn merged_mesh(&self) -> SurfaceMesh {
        let mut out = SurfaceMesh::default();
        for s in &self.solids {
            out.append(&s.mesh);
        }
        out
    }

    /// The first solid whose name equals `name` exactly.
    pub fn solid(&self, name: &str) -> Option<&NamedSolid> {
        self.solids.iter().find(|s| s.name.as_deref() == Some(name))
    }
}
