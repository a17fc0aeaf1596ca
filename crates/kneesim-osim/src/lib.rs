//! OpenSim model import for kneesim: reads an OpenSim 4 model (`.osim` XML) of a knee — the
//! femur, tibia and patella bodies (right or left), their `Smith2018ContactMesh`es, the
//! `PhysicalOffsetFrame`s and joints at the coordinates' default values, its
//! `Blankevoort1991Ligament` bundles and their wrap objects — and writes the kneesim manifest
//! that loads its contact meshes assembled: `[components]`, `[placement.…]`, `[contact]`,
//! side, frame and `[ligaments]` (every bundle that cannot be represented listed with its
//! reason in the manifest's header).
//!
//! Inside, everything is SI (metres, radians) in the model's ground frame until the manifest
//! names the frame; see [`KneeImport`].
#![allow(clippy::neg_cmp_op_on_partial_ord)]
//!
//! ```
//! use kneesim_osim::TransformFunction;
//! // A SpatialTransform's LinearFunction: `coefficients = "0.5 0.01"` of its coordinate q.
//! let f = TransformFunction::Linear { slope: 0.5, intercept: 0.01 };
//! assert!((f.value(0.2) - 0.11).abs() < 1e-15);
//! assert!((f.slope(0.2) - 0.5).abs() < 1e-9); // a central difference
//! ```
#![warn(missing_docs)]

mod ground_frame;
mod knee_import;
mod knee_manifest;
mod ligament_import;
mod model_parser;
mod osim_error;
mod osim_ligament;
mod osim_model;
mod poser;
mod spatial_transform;
mod transform_function;

pub use knee_import::{ImportedMesh, KneeImport, MAX_PLACEMENT_M};
pub use knee_manifest::MANIFEST_HEADER;
pub use ligament_import::{LigamentImport, SkippedBundle, bundle_group};
pub use osim_error::OsimError;
pub use osim_ligament::{OsimLigament, OsimPathPoint, OsimPathWrap, OsimWrapObject};
pub use osim_model::{
    ContactMesh, FrameKind, Joint, MAX_NUMBER_MAGNITUDE, MAX_OSIM_BYTES, MAX_XML_DEPTH, OsimModel,
};
pub use poser::MAX_OFFSET_CHAIN;
pub use spatial_transform::{SpatialTransform, TransformAxis};
pub use transform_function::TransformFunction;
