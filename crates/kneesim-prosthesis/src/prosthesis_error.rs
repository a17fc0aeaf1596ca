//! [`ProsthesisError`]: every way loading, checking or seating a prosthesis can fail.

use std::path::PathBuf;

use kneesim_mesh::MeshError;

use crate::FrameError;

/// A failure while loading, checking or seating a prosthesis. Each message names the file
/// (where there is one) and says how to fix the input.
#[derive(Debug, thiserror::Error)]
pub enum ProsthesisError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The input is a directory, not a file.
    #[error("{}: is a directory; give the path of a .stl or .toml file", path.display())]
    IsDirectory {
        /// The path.
        path: PathBuf,
    },
    /// The file extension is neither `.stl` nor `.toml`.
    #[error("{}: unknown input type; give a .stl (all three components) or a .toml manifest", path.display())]
    UnknownInputType {
        /// The path.
        path: PathBuf,
    },
    /// An STL file is malformed.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The manifest is not valid TOML or has a wrong field.
    #[error("{}: invalid manifest: {message}", path.display())]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// The parser's message (field, line, expected type).
        message: String,
    },
    /// The manifest names no meshes, or both forms.
    #[error("{}: {message}", path.display())]
    ManifestFiles {
        /// The manifest.
        path: PathBuf,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// The frame given in the manifest is not a rotation.
    #[error("{}: {source}", path.display())]
    Frame {
        /// The manifest.
        path: PathBuf,
        /// What is wrong with the rotation.
        source: FrameError,
    },
    /// The file(s) do not hold exactly one femur, one tibia and one patella.
    #[error("{}: {message}", path.display())]
    Components {
        /// The file.
        path: PathBuf,
        /// What was found and how to fix it.
        message: String,
    },
    /// A component's size does not fit its declared unit.
    #[error(
        "{}: the {component} is {extent:.4} {declared} across, implausible for a knee component; it looks like {suggested}: set units = \"{suggested}\" in the manifest or sidecar",
        path.display()
    )]
    Units {
        /// The file.
        path: PathBuf,
        /// Component name.
        component: &'static str,
        /// Largest extent in the declared unit.
        extent: f64,
        /// Declared unit name.
        declared: &'static str,
        /// The unit the size suggests.
        suggested: &'static str,
    },
    /// The components are not where a knee's are (wrong frame, swapped files).
    #[error("{}: {problem}; {fix}", path.display())]
    Implausible {
        /// The file.
        path: PathBuf,
        /// What is implausible.
        problem: String,
        /// How to fix it (usually which `frame` to set).
        fix: String,
    },
    /// A numeric parameter is out of its valid range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    Parameter {
        /// Parameter name with unit.
        name: &'static str,
        /// Given value.
        value: f64,
        /// Valid range or reason.
        reason: String,
    },
    /// A landmark could not be detected on the mesh.
    #[error("{}: cannot detect landmark {landmark}: {reason}; give it in the manifest under [landmarks.{component}]", path.display())]
    Landmark {
        /// The file.
        path: PathBuf,
        /// Component name.
        component: &'static str,
        /// Landmark name.
        landmark: &'static str,
        /// Why detection failed.
        reason: String,
    },
    /// The seating search failed.
    #[error("seating failed: {0}")]
    Seating(String),
}
