//! [`ProsthesisError`]: every way loading, checking or seating a prosthesis can fail.

use std::path::PathBuf;

use kneesim_mesh::MeshError;

use crate::{FrameError, ManifestProblem, PlacementError};

/// A failure while loading, checking or seating a prosthesis. Each message names the file
/// (where there is one) and says how to fix the input.
#[derive(Debug, thiserror::Error)]
pub enum ProsthesisError {
    /// The manifest's `[ligaments]` cannot be used.
    #[error("{}: [ligaments]: {cause}", path.display())]
    Ligaments {
        /// The manifest.
        path: PathBuf,
        /// What is wrong, naming the bundle or wrap surface.
        cause: kneesim_ligament::LigamentError,
    },
    /// The file could not be read.
    #[error("{}: cannot read: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        cause: std::io::Error,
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
    #[error("{}: invalid manifest ({problem}): {message}\n{}", path.display(), problem.fix())]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// What kind of mistake it is.
        problem: ManifestProblem,
        /// The parser's message (field, line, expected type).
        message: String,
    },
    /// A file named in the manifest does not exist.
    #[error(
        "{}: `{key}` names {}, which does not exist; correct the path (relative paths are relative to the manifest's directory)",
        manifest.display(),
        path.display()
    )]
    MissingFile {
        /// The manifest.
        manifest: PathBuf,
        /// The manifest key (`stl`, `components.femur`, …).
        key: &'static str,
        /// The missing file, as resolved.
        path: PathBuf,
    },
    /// A path in the manifest names a directory instead of an STL file.
    #[error(
        "{}: `{key}` names {}, which is a directory; give the path of the .stl file inside it",
        manifest.display(),
        path.display()
    )]
    ManifestPathIsDirectory {
        /// The manifest.
        manifest: PathBuf,
        /// The manifest key.
        key: &'static str,
        /// The directory, as resolved.
        path: PathBuf,
    },
    /// A number in the manifest (landmark coordinate, …) is NaN or infinite.
    #[error("{}: `{key}` is not a finite number ({value}); give a finite value or remove the key", path.display())]
    NonFiniteValue {
        /// The manifest.
        path: PathBuf,
        /// Dotted key, e.g. `landmarks.tibia.tuberosity`.
        key: String,
        /// The value as written.
        value: f64,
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
    #[error("{}: {cause}", path.display())]
    Frame {
        /// The manifest.
        path: PathBuf,
        /// What is wrong with the rotation.
        cause: FrameError,
    },
    /// A `[placement.…]` of the manifest is not a rigid motion.
    #[error("{}: [placement.{component}] {cause}", path.display())]
    Placement {
        /// The manifest.
        path: PathBuf,
        /// Component name.
        component: &'static str,
        /// What is wrong.
        cause: PlacementError,
    },
    /// The manifest asks for a generated patella with impossible sizes, or places it.
    #[error("{}: {problem}", path.display())]
    GeneratedPatella {
        /// The manifest.
        path: PathBuf,
        /// What is wrong and the valid range.
        problem: String,
    },
    /// The components are each in their own implant frame rather than assembled.
    #[error(
        "{}: the components look unassembled: {problem}; each STL is probably in its own implant frame: place them with [placement.femur], [placement.tibia] and [placement.patella] (translation, and matrix or xyz_body_rotation) in the manifest, or write the manifest from the OpenSim model with `import_osim`",
        path.display()
    )]
    Unassembled {
        /// The file.
        path: PathBuf,
        /// What looks unassembled.
        problem: String,
    },
    /// A component (or the whole file) has triangles, but every one of them has zero area.
    #[error(
        "{}: all {triangles} triangles of the {what} have zero area{}",
        path.display(),
        match stray_vertex {
            Some(v) => format!(
                " next to the mesh's size, because a stray vertex at {v} makes the mesh far larger than its surface; remove that vertex (or re-export the mesh from CAD)"
            ),
            None => " (all-zero or collapsed vertices), so there is no surface; re-export the mesh from CAD".to_string(),
        }
    )]
    DegenerateMesh {
        /// The file.
        path: PathBuf,
        /// `"file"` or the component name.
        what: &'static str,
        /// Triangles in the file before repair.
        triangles: usize,
        /// A vertex far from all the others (its coordinates, file unit), when one makes every
        /// triangle small next to the mesh's bounding box.
        stray_vertex: Option<String>,
    },
    /// A combined STL holds a shell far from every other: a stray part, a duplicate component
    /// or scanner debris, which would be glued to whichever body it is classified with.
    #[error(
        "{}: shell {shell} of {shells} ({triangles} triangles, centre at [{:.1}, {:.1}, {:.1}] mm in the project frame) is {gap_mm:.1} mm from every other shell, so it belongs to no component; delete it in CAD, or name the solids (`solid femur` …) or list one file per component under [components] in a manifest",
        path.display(), centre_mm[0], centre_mm[1], centre_mm[2]
    )]
    StrayShell {
        /// The file.
        path: PathBuf,
        /// 0-based index of the stray shell.
        shell: usize,
        /// Shells in the file.
        shells: usize,
        /// Its triangle count.
        triangles: usize,
        /// Its bounding-box centre (mm, project frame).
        centre_mm: [f64; 3],
        /// Gap between its bounding box and the nearest other shell's (mm).
        gap_mm: f64,
    },
    /// Two components sit where each other's should be: the files (or solid names) are
    /// swapped.
    #[error("{}: the {first} lies where the {second} should be and vice versa; {fix}", path.display())]
    ComponentsSwapped {
        /// The file (manifest or STL).
        path: PathBuf,
        /// One component.
        first: &'static str,
        /// The other.
        second: &'static str,
        /// How to fix it.
        fix: String,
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
        "{}: the {component} is {extent:.4} {declared} across, implausible for a knee component; it looks like {suggested}: set units = \"{suggested}\" in {} (the manifest, or the sidecar beside the STL)",
        path.display(), manifest.display()
    )]
    Units {
        /// The mesh file.
        path: PathBuf,
        /// The manifest that declares the unit (the sidecar `name.toml` for a bare STL, which
        /// may not exist yet).
        manifest: PathBuf,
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
    #[error("{}: invalid parameter {name} = {value}: {reason}", path.display())]
    Parameter {
        /// The manifest (or prosthesis) it came from.
        path: PathBuf,
        /// Parameter name with unit.
        name: &'static str,
        /// Given value.
        value: f64,
        /// Valid range or reason.
        reason: String,
    },
    /// The manifest's `[contact]` material is not physical.
    #[error("{}: {problem}", path.display())]
    ContactMaterial {
        /// The manifest.
        path: PathBuf,
        /// What is wrong and the valid range.
        problem: String,
    },
    /// A landmark could not be detected on the mesh.
    #[error("{}: cannot detect landmark {landmark}: {reason}; give it in the manifest under [landmarks.{component}] as `{landmark} = [x, y, z]` (the manifest's units and frame, in the {component} STL's coordinates)", path.display())]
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
