//! [`OsimError`]: every way reading an OpenSim model for kneesim can fail.

use std::path::{Path, PathBuf};

use kneesim_mesh::MeshError;

/// A failure while importing an OpenSim model. Each message names the file, the element and
/// what to change.
///
/// Only [`OsimError::Io`] and [`OsimError::Xml`] have a [`source`](std::error::Error::source),
/// and their messages quote it; the others carry everything in their own message, so an error
/// chain printer (`anyhow`'s `{:#}`) prints each reason once.
#[derive(Debug, thiserror::Error)]
pub enum OsimError {
    /// The file could not be read or written.
    #[error("{}: {action}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// `cannot read`, `cannot write`.
        action: &'static str,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The model path (links followed) is a FIFO, a device, a socket or a directory: reading
    /// it could block forever (a FIFO) or never end (`/dev/zero`), so it is refused from its
    /// metadata before it is opened.
    #[error("{}: not a regular file but a {kind}: give the path of an OpenSim model (.osim)", path.display())]
    NotARegularFile {
        /// The model path.
        path: PathBuf,
        /// What it is instead (`FIFO (named pipe)`, `character device`, `directory` …).
        kind: &'static str,
    },
    /// The model file is larger than the limit ([`crate::MAX_OSIM_BYTES`] for
    /// [`crate::OsimModel::read`]).
    #[error(
        "{}: {bytes} bytes is more than the {limit}-byte limit for an OpenSim model (a full-body model with a knee and its ligaments is a few MB): remove the components the knee does not need, or read it with OsimModel::read_with_limit",
        path.display()
    )]
    TooLarge {
        /// The model file.
        path: PathBuf,
        /// Its size (bytes).
        bytes: u64,
        /// The limit (bytes).
        limit: u64,
    },
    /// The model file is not UTF-8 text.
    #[error(
        "{}: not UTF-8 text: byte {byte} (line {line}, column {column}) is not valid UTF-8: save the model as UTF-8 (OpenSim writes UTF-8)",
        path.display()
    )]
    NotUtf8 {
        /// The model file.
        path: PathBuf,
        /// Offset of the first invalid byte.
        byte: usize,
        /// Its line (1-based).
        line: usize,
        /// Its column (1-based, in bytes).
        column: usize,
    },
    /// The manifest would replace a file that is not an earlier import's manifest (an input
    /// of the import, a hand-written manifest): nothing is written.
    #[error("{}: {message}", path.display())]
    Output {
        /// The manifest path given.
        path: PathBuf,
        /// Why, and what to do.
        message: String,
    },
    /// The file is not well-formed XML.
    #[error("{}: not a well-formed XML file: {source}", path.display())]
    Xml {
        /// The file.
        path: PathBuf,
        /// The parser's message (with line and column).
        source: roxmltree::Error,
    },
    /// Elements nested deeper than [`crate::MAX_XML_DEPTH`] (OpenSim models nest about 15:
    /// thousands of nested `MultiplierFunction`s are not a model).
    #[error(
        "{}: line {line}: <{element}> is nested {depth} elements deep, deeper than the import's limit of {limit} (OpenSim models nest about 15): flatten the nested elements",
        path.display()
    )]
    TooDeep {
        /// The model file.
        path: PathBuf,
        /// The tag of the first element past the limit.
        element: String,
        /// Its line (1-based).
        line: u32,
        /// Its depth (the document's root element is 1).
        depth: usize,
        /// The limit.
        limit: usize,
    },
    /// A number of the model is not a number, not finite, or larger in magnitude than
    /// [`crate::MAX_NUMBER_MAGNITUDE`]; or a value computed from the model's numbers (a joint
    /// function at its coordinate's default, a placement) is.
    #[error("{}: {element} is `{value}`: {reason}", path.display())]
    InvalidNumber {
        /// The model file.
        path: PathBuf,
        /// The element (component path, property and line where known).
        element: String,
        /// The value as written, or as computed.
        value: String,
        /// Why it is refused, and what to give instead.
        reason: String,
    },
    /// A `PiecewiseLinearFunction`, `SimmSpline` or `NaturalCubicSpline` whose `<x>` and
    /// `<y>` lists differ in length, or are empty.
    #[error(
        "{}: {element}: <x> has {x} numbers and <y> has {y}: give one y for each x (at least one point)",
        path.display()
    )]
    PointCountMismatch {
        /// The function element (component path, tag and line).
        element: String,
        /// The model file.
        path: PathBuf,
        /// The number of abscissae.
        x: usize,
        /// The number of ordinates.
        y: usize,
    },
    /// A function's abscissae that do not strictly increase (an interval of zero width
    /// divides by zero).
    #[error(
        "{}: {element}: <x> must increase strictly, but x[{index}] = {next} follows {previous}: sort the points and drop repeated x",
        path.display()
    )]
    AbscissaeNotIncreasing {
        /// The model file.
        path: PathBuf,
        /// The function element (component path, tag and line).
        element: String,
        /// Index (0-based) of the abscissa that does not exceed the one before.
        index: usize,
        /// The one before.
        previous: f64,
        /// It.
        next: f64,
    },
    /// Two components of the model at one component path (two bodies named alike): OpenSim
    /// refuses such a model, and the import could not tell which is meant.
    #[error(
        "{}: two {kind} elements are named `{component}` (line {line} repeats it): give each its own name",
        path.display()
    )]
    DuplicateComponent {
        /// The model file.
        path: PathBuf,
        /// The component path both have (`/bodyset/tibia_r`).
        component: String,
        /// The element type (`Body`, `PhysicalOffsetFrame`).
        kind: String,
        /// The line of the second one.
        line: u32,
    },
    /// `PhysicalOffsetFrame`s whose parents lead back to themselves.
    #[error(
        "{}: the PhysicalOffsetFrames {} form a cycle (each is the parent of the next): give one of them a body or /ground as <socket_parent>",
        path.display(),
        frames.join(" → ")
    )]
    FrameCycle {
        /// The model file.
        path: PathBuf,
        /// The frames of the cycle, the first repeated at the end.
        frames: Vec<String>,
    },
    /// More than [`crate::MAX_OFFSET_CHAIN`] `PhysicalOffsetFrame`s between a frame and its
    /// body (no cycle).
    #[error(
        "{}: `{frame}` is {depth} PhysicalOffsetFrames away from its body `{body}`, more than the import's limit of {limit} (OpenSim models use one or two): attach the frame to the body directly",
        path.display()
    )]
    FrameChainTooDeep {
        /// The model file.
        path: PathBuf,
        /// The frame whose chain is too long.
        frame: String,
        /// The body (or ground) at the chain's end.
        body: String,
        /// The chain's length.
        depth: usize,
        /// The limit.
        limit: usize,
    },
    /// Joints whose parents lead back to a body already on the way to ground, or a chain of
    /// more than [`crate::MAX_OFFSET_CHAIN`] joints.
    #[error("{}: {message}", path.display())]
    JointTree {
        /// The model file.
        path: PathBuf,
        /// The bodies on the way, and how to fix it.
        message: String,
    },
    /// A contact mesh file that exists but cannot be read as an STL: a FIFO, a device or a
    /// directory, too large, or not an STL.
    #[error("{}: contact mesh {mesh}: {error}", path.display())]
    Mesh {
        /// The model file.
        path: PathBuf,
        /// The `Smith2018ContactMesh`'s component path.
        mesh: String,
        /// Why its file was refused (naming the file); boxed, as `MeshError` is large.
        error: Box<MeshError>,
    },
    /// Two of the knee's bodies whose contact meshes are the same file (the femur's STL given
    /// as the tibia's).
    #[error(
        "{}: the contact meshes {first} and {second} are the same file {}: give each body its own mesh file",
        path.display(),
        file.display()
    )]
    SameMeshFile {
        /// The model file.
        path: PathBuf,
        /// The first mesh (component path) and its body.
        first: String,
        /// The second mesh and its body.
        second: String,
        /// The file.
        file: PathBuf,
    },
    /// The insert's elastic layer (the tibial mesh's `elastic_modulus`, `poissons_ratio`,
    /// `thickness`) is not physical.
    #[error(
        "{}: contact mesh {mesh} (the insert, written as [contact]): {problem}: fix its <elastic_modulus>, <poissons_ratio> or <thickness>",
        path.display()
    )]
    InvalidMaterial {
        /// The model file.
        path: PathBuf,
        /// The tibial mesh's component path.
        mesh: String,
        /// What is wrong ([`kneesim_prosthesis::ContactMaterial::problem`]).
        problem: String,
    },
    /// The XML is not an OpenSim model, or lacks something the import needs.
    #[error("{}: {message}", path.display())]
    Model {
        /// The model file.
        path: PathBuf,
        /// What is missing or wrong, and how to fix it.
        message: String,
    },
}

impl OsimError {
    /// The model (or manifest) file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. }
            | Self::NotARegularFile { path, .. }
            | Self::TooLarge { path, .. }
            | Self::NotUtf8 { path, .. }
            | Self::Xml { path, .. }
            | Self::TooDeep { path, .. }
            | Self::InvalidNumber { path, .. }
            | Self::PointCountMismatch { path, .. }
            | Self::AbscissaeNotIncreasing { path, .. }
            | Self::DuplicateComponent { path, .. }
            | Self::FrameCycle { path, .. }
            | Self::FrameChainTooDeep { path, .. }
            | Self::JointTree { path, .. }
            | Self::Mesh { path, .. }
            | Self::SameMeshFile { path, .. }
            | Self::InvalidMaterial { path, .. }
            | Self::Output { path, .. }
            | Self::Model { path, .. } => path,
        }
    }

    /// The message without the leading file name (for notes that name the file once).
    pub fn detail(&self) -> String {
        let full = self.to_string();
        let prefix = format!("{}: ", self.path().display());
        full.strip_prefix(&prefix)
            .map(str::to_string)
            .unwrap_or(full)
    }
}
