//! Mesh ingest for kneesim: the [`SurfaceMesh`] type, robust STL reading and writing, repair,
//! splitting into connected shells, [`RevolutionSolid`]s and [`SphereCap`]s.
//!
//! Coordinates leave this crate in the unit of the file they came from; unit conversion and
//! frame changes belong to the prosthesis loader.
//!
//! Reading never panics, whatever the bytes: malformed input gives a [`MeshError`] naming
//! the file and saying how to fix it.
//!
//! ```
//! use kneesim_mesh::{RepairSettings, parse_stl, repair, split_shells};
//!
//! let text = b"solid tri\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n\
//!              vertex 0 1 0\n  endloop\n endfacet\nendsolid tri\n";
//! let doc = parse_stl(text, "tri.stl")?;
//! assert_eq!(doc.solids[0].name.as_deref(), Some("tri"));
//! let (mesh, report) = repair(&doc.solids[0].mesh, &RepairSettings::default());
//! assert_eq!((report.shells, report.open_shells), (1, 1));
//! assert_eq!(split_shells(&mesh).len(), 1);
//! # Ok::<(), kneesim_mesh::MeshError>(())
//! ```
#![warn(missing_docs)]

mod ascii_stl_parser;
mod ascii_stl_writer;
mod binary_stl;
mod edge_adjacency;
mod fast_hash;
mod mesh_error;
mod repair;
mod repair_report;
mod repair_settings;
mod revolution_solid;
mod sphere_cap;
mod split_shells;
mod stl_document;
mod stl_reader;
mod surface_mesh;
mod union_find;
mod vertex_welder;

pub use ascii_stl_writer::write_stl_ascii;
pub use binary_stl::write_stl_binary;
pub use mesh_error::MeshError;
pub use repair::{DEGENERATE_AREA_RELATIVE, repair};
pub use repair_report::RepairReport;
pub use repair_settings::RepairSettings;
pub use revolution_solid::RevolutionSolid;
pub use sphere_cap::SphereCap;
pub use split_shells::split_shells;
pub use stl_document::{NamedSolid, StlDocument, StlFormat};
pub use stl_reader::{
    MAX_STL_BYTES, detect_stl_format, parse_stl, read_stl_file, read_stl_file_with_limit,
};
pub use surface_mesh::{Aabb, SurfaceMesh};
