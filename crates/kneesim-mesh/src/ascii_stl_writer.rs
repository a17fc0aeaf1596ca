//! Writing ASCII STL with any number of named solids ([`write_stl_ascii`]).

use std::io::{self, Write};

use crate::binary_stl::check_writable;
use crate::surface_mesh::SurfaceMesh;

/// Writes `solids` as one ASCII STL file, each as `solid <name> … endsolid <name>`.
///
/// Coordinates are written in the mesh's unit with the shortest representation that
/// round-trips the `f64` exactly (so [`crate::parse_stl`] reads back identical values);
/// facet normals are unit right-hand-rule normals (zero for degenerate triangles). Line breaks
/// in names are replaced by spaces; an empty name gives a bare `solid` line.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] — before anything is written — if a triangle indexes a
/// missing vertex or a used coordinate is not finite; otherwise any error of `w`.
pub fn write_stl_ascii(w: &mut impl Write, solids: &[(&str, &SurfaceMesh)]) -> io::Result<()> {
    for (_, mesh) in solids {
        check_writable(mesh, false)?;
    }
    let mut out = io::BufWriter::with_capacity(1 << 16, w);
    for (name, mesh) in solids {
        let name: String = name
            .chars()
            .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
            .collect();
        let name = name.trim();
        if name.is_empty() {
            writeln!(out, "solid")?;
        } else {
            writeln!(out, "solid {name}")?;
        }
        for i in 0..mesh.triangles.len() {
            let n = mesh.triangle_unit_normal(i);
            writeln!(out, "  facet normal {:e} {:e} {:e}", n.x, n.y, n.z)?;
            writeln!(out, "    outer loop")?;
            for p in mesh.triangle(i) {
                writeln!(out, "      vertex {:e} {:e} {:e}", p.x, p.y, p.z)?;
            }
            writeln!(out, "    endloop")?;
            writeln!(out, "  endfacet")?;
        }
        if name.is_empty() {
            writeln!(out, "endsolid")?;
        } else {
            writeln!(out, "endsolid {name}")?;
        }
    }
    out.flush()
}
