//! [`RepairReport`]: what [`crate::repair`] found and changed.

use serde::{Deserialize, Serialize};

/// Counts of what [`crate::repair`] found and changed. All fields are plain counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default)]
pub struct RepairReport {
    /// Triangles in the input mesh.
    pub input_triangles: usize,
    /// Vertices in the input mesh.
    pub input_vertices: usize,
    /// Triangles in the repaired mesh.
    pub output_triangles: usize,
    /// Vertices in the repaired mesh (only referenced ones are kept).
    pub output_vertices: usize,
    /// Triangles dropped because they index a missing vertex or one with a NaN/infinite
    /// coordinate.
    pub invalid_triangles_removed: usize,
    /// Input vertices that were not referenced by any valid triangle (dropped).
    pub unused_vertices_removed: usize,
    /// Referenced input vertices merged into another vertex (bit-identical or within
    /// [`crate::RepairSettings::weld_tolerance`]).
    pub welded_vertices: usize,
    /// Triangles dropped after welding because two corners coincide or the area is zero
    /// relative to the mesh size (twice the area ≤ 1e-14 × largest bounding-box extent²).
    pub degenerate_triangles_removed: usize,
    /// Triangles dropped because an earlier triangle has the same three vertices (in any
    /// order or winding).
    pub duplicate_triangles_removed: usize,
    /// Triangles whose winding was reversed to agree with their edge neighbours (the
    /// minority of each edge-connected patch). Whole-shell inversions are counted in
    /// `inverted_shells_flipped` instead.
    pub flipped_triangles: usize,
    /// Connected shells (components over shared vertices) of the output.
    pub shells: usize,
    /// Shells in which every edge is shared by exactly two triangles.
    pub closed_shells: usize,
    /// Shells with at least one boundary edge (an edge used by only one triangle).
    pub open_shells: usize,
    /// Edges used by exactly one triangle.
    pub boundary_edges: usize,
    /// Edges used by more than two triangles (orientation is not propagated across them).
    pub non_manifold_edges: usize,
    /// Closed edge-connected patches that were inside-out (negative signed volume) and were
    /// reversed to face outward.
    pub inverted_shells_flipped: usize,
    /// Two-triangle edges whose windings still disagree after orientation (the surface is
    /// non-orientable, e.g. a Möbius strip). Zero for any sane part.
    pub orientation_conflicts: usize,
}

impl std::fmt::Display for RepairReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} -> {} triangles ({} invalid, {} degenerate, {} duplicate removed; {} flipped), \
             {} -> {} vertices ({} welded, {} unused), {} shell(s) ({} closed, {} open, \
             {} inverted fixed), {} boundary / {} non-manifold edges",
            self.input_triangles,
            self.output_triangles,
            self.invalid_triangles_removed,
            self.degenerate_triangles_removed,
            self.duplicate_triangles_removed,
            self.flipped_triangles,
            self.input_vertices,
            self.output_vertices,
            self.welded_vertices,
            self.unused_vertices_removed,
            self.shells,
            self.closed_shells,
            self.open_shells,
            self.inverted_shells_flipped,
            self.boundary_edges,
            self.non_manifold_edges,
        )?;
        if self.orientation_conflicts > 0 {
            write!(
                f,
                ", {} orientation conflicts (non-orientable)",
                self.orientation_conflicts
            )?;
        }
        Ok(())
    }
}
