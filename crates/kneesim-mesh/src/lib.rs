//! Mesh ingest for kneesim: the [`SurfaceMesh`] type, robust STL reading and writing, repair
//! and splitting into connected shells.
//!
//! Coordinates leave this crate in the unit of the file they came from; unit conversion and
//! frame changes belong to the prosthesis loader.

mod surface_mesh;

pub use surface_mesh::{Aabb, SurfaceMesh};
