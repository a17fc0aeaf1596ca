//! [`OsimModel`]: the parts of an OpenSim 4 model (`.osim` XML) that place a knee's contact
//! meshes and ligaments — frames, joints with their default coordinates,
//! `Smith2018ContactMesh`es, `Blankevoort1991Ligament`s and wrap objects.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::Isometry3;

use crate::model_parser::ModelParser;
use crate::{OsimError, OsimLigament, OsimWrapObject, SpatialTransform};

/// A physical frame of the model.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameKind {
    /// The model's ground.
    Ground,
    /// A rigid body (posed by the joint whose child frame is on it).
    Body,
    /// A `PhysicalOffsetFrame`: fixed to its parent frame at `offset` (parent ← this).
    Offset {
        /// Absolute path of the parent frame.
        parent: String,
        /// Pose in the parent frame (m).
        offset: Isometry3<f64>,
    },
}

/// A joint between two frames, with its mobilities at the coordinates' default values.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name (`knee_r`).
    pub name: String,
    /// Element type (`CustomJoint`, `WeldJoint`, `PinJoint`).
    pub kind: String,
    /// Absolute path of the parent frame.
    pub parent_frame: String,
    /// Absolute path of the child frame.
    pub child_frame: String,
    /// Coordinates in order, with their default values (rad or m).
    pub coordinates: Vec<(String, f64)>,
    /// The child frame's motion in the parent frame as a function of the coordinates.
    pub transform: SpatialTransform,
}

/// A `Smith2018ContactMesh`: a contact surface fixed to a frame, with its elastic layer.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactMesh {
    /// Component name (`femur_component`).
    pub name: String,
    /// Absolute path (`/contactgeometryset/femur_component`).
    pub path: String,
    /// Absolute path of the frame it is fixed to.
    pub frame: String,
    /// Pose of the mesh in that frame (`location`, `orientation`).
    pub offset: Isometry3<f64>,
    /// The mesh file as written.
    pub mesh_file: String,
    /// `elastic_modulus` (Pa).
    pub elastic_modulus_pa: Option<f64>,
    /// `poissons_ratio`.
    pub poissons_ratio: Option<f64>,
    /// `thickness` (m).
    pub thickness_m: Option<f64>,
    /// `scale_factors`.
    pub scale_factors: [f64; 3],
}

/// What the import reads from an OpenSim model.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimModel {
    /// The file.
    pub path: PathBuf,
    /// The model's name.
    pub name: String,
    /// Every physical frame by absolute path (`/ground`, `/bodyset/femur_r`, …).
    pub frames: HashMap<String, FrameKind>,
    /// Body names in file order.
    pub bodies: Vec<String>,
    /// The joints in file order.
    pub joints: Vec<Joint>,
    /// The `Smith2018ContactMesh`es in file order.
    pub contact_meshes: Vec<ContactMesh>,
    /// Paths of the meshes an articular contact force uses (`socket_target_mesh`,
    /// `socket_casting_mesh`).
    pub meshes_in_contact: Vec<String>,
    /// The `Blankevoort1991Ligament`s in file order.
    pub ligaments: Vec<OsimLigament>,
    /// The wrap objects of every frame's `WrapObjectSet`, in file order.
    pub wrap_objects: Vec<OsimWrapObject>,
}

pub(crate) fn child<'a>(n: roxmltree::Node<'a, 'a>, tag: &str) -> Option<roxmltree::Node<'a, 'a>> {
    n.children().find(|c| c.has_tag_name(tag))
}

pub(crate) fn text<'a>(n: roxmltree::Node<'a, 'a>, tag: &str) -> Option<&'a str> {
    child(n, tag).and_then(|c| c.text()).map(str::trim)
}

/// Absolute component path of an element: the names of its named ancestors below the
/// `Model`, as OpenSim 4 forms them (`/bodyset/femur_r`, `/jointset/knee_r/femur_offset`).
pub(crate) fn component_path(n: roxmltree::Node) -> String {
    let mut names: Vec<&str> = n
        .ancestors()
        .take_while(|a| !a.has_tag_name("Model"))
        .filter(|a| a.is_element())
        .filter_map(|a| a.attribute("name"))
        .collect();
    names.reverse();
    format!("/{}", names.join("/"))
}

/// Resolves a socket's connectee path written in the component at `owner`: absolute, or
/// relative to the owner (`..` is the owner's parent).
pub(crate) fn resolve(owner: &str, socket: &str) -> String {
    if socket.starts_with('/') {
        return socket.trim_end_matches('/').to_string();
    }
    let mut parts: Vec<&str> = owner.split('/').filter(|s| !s.is_empty()).collect();
    for seg in socket.split('/') {
        match seg {
            "" | "." => {}
            ".." => {
                parts.pop();
            }
            s => parts.push(s),
        }
    }
    format!("/{}", parts.join("/"))
}

/// Largest model file [`OsimModel::read`] reads (bytes): 64 MiB. OpenSim-JAM's full-body
/// lenhart2015 model with every ligament bundle is about 1 MB; parsing takes roughly 17 bytes
/// of memory per byte of XML, so the limit keeps a model's tree near 1 GB.
pub const MAX_OSIM_BYTES: u64 = 64 * 1024 * 1024;

/// Deepest element nesting the import reads (the document's root element is at depth 1).
/// OpenSim models nest about 15 deep (`OpenSimDocument/Model/JointSet/objects/CustomJoint/
/// SpatialTransform/TransformAxis/MultiplierFunction/function/SimmSpline/x` is 11); the limit
/// leaves room for a few nested `MultiplierFunction`s (two levels each) and keeps both the
/// recursion of nested functions and the component paths of every element short, so reading
/// takes time linear in the file's size.
pub const MAX_XML_DEPTH: usize = 100;

/// Largest magnitude of a number the import accepts from a model: 1e12. Everything in an
/// OpenSim model is SI — lengths in metres, angles in radians, moduli in pascals (the stiffest
/// implant metal, CoCr, is 2.3e11 Pa), stiffnesses in newtons — so a larger number (1e308) is
/// a corrupt or hostile file, not a knee.
pub const MAX_NUMBER_MAGNITUDE: f64 = 1e12;

/// The line (1-based) of a node.
pub(crate) fn line_of(n: roxmltree::Node) -> u32 {
    n.document().text_pos_at(n.range().start).row
}

/// Line and column (1-based; the column in bytes) of byte offset `at` of `bytes`.
fn line_and_column(bytes: &[u8], at: usize) -> (usize, usize) {
    let before = &bytes[..at.min(bytes.len())];
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
    (line, column)
}

impl OsimModel {
    /// Reads and parses a `.osim` file of at most [`MAX_OSIM_BYTES`] ([`Self::read_with_limit`]).
    ///
    /// # Errors
    /// As [`Self::read_with_limit`].
    pub fn read(path: &Path) -> Result<Self, OsimError> {
        Self::read_with_limit(path, MAX_OSIM_BYTES)
    }

    /// Reads and parses a `.osim` file of at most `max_bytes`. The path (links followed)
    /// must be a regular file: a FIFO, device (a link to `/dev/zero`), socket or directory is
    /// refused from its metadata before it is opened, and a file that grows past the limit
    /// while it is read is refused too ([`kneesim_io::read_regular_file`], as for STL files
    /// and manifests).
    ///
    /// # Errors
    /// [`OsimError::NotARegularFile`], [`OsimError::TooLarge`], [`OsimError::Io`],
    /// [`OsimError::NotUtf8`] (with the first bad byte's line and column), otherwise as
    /// [`Self::parse`].
    pub fn read_with_limit(path: &Path, max_bytes: u64) -> Result<Self, OsimError> {
        let bytes = kneesim_io::read_regular_file(path, max_bytes).map_err(|r| {
            let path = path.to_path_buf();
            match r {
                kneesim_io::ReadRefusal::NotARegularFile(kind) => {
                    OsimError::NotARegularFile { path, kind }
                }
                kneesim_io::ReadRefusal::TooLarge(bytes, limit) => {
                    OsimError::TooLarge { path, bytes, limit }
                }
                kneesim_io::ReadRefusal::Io(source) => OsimError::Io {
                    path,
                    action: "cannot read",
                    source,
                },
            }
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let byte = e.utf8_error().valid_up_to();
            let (line, column) = line_and_column(e.as_bytes(), byte);
            OsimError::NotUtf8 {
                path: path.to_path_buf(),
                byte,
                line,
                column,
            }
        })?;
        Self::parse(&text, path)
    }

    /// Parses the XML text of a model; `path` names the file in errors.
    ///
    /// Stages: the XML is parsed, its nesting checked against [`MAX_XML_DEPTH`] (one pass
    /// over the tree), the `<Model>` found, and every element below it read by
    /// `ModelParser::element` in document order.
    ///
    /// # Errors
    /// [`OsimError::Xml`], [`OsimError::TooDeep`], and an error naming the element for
    /// every number that is not finite or beyond [`MAX_NUMBER_MAGNITUDE`]
    /// ([`OsimError::InvalidNumber`]), every function with unequal or unordered points,
    /// every repeated component and every element the import needs but cannot read.
    pub fn parse(xml: &str, path: &Path) -> Result<Self, OsimError> {
        let doc = roxmltree::Document::parse(xml).map_err(|e| OsimError::Xml {
            path: path.to_path_buf(),
            source: e,
        })?;
        Self::check_depth(&doc, path)?;
        let mut parser = ModelParser {
            path,
            model: Self {
                path: path.to_path_buf(),
                name: String::new(),
                frames: HashMap::new(),
                bodies: Vec::new(),
                joints: Vec::new(),
                contact_meshes: Vec::new(),
                meshes_in_contact: Vec::new(),
                ligaments: Vec::new(),
                wrap_objects: Vec::new(),
            },
        };
        let model = doc
            .descendants()
            .find(|n| n.has_tag_name("Model"))
            .ok_or_else(|| parser.err("no <Model> element: not an OpenSim model file".into()))?;
        parser.model.name = model.attribute("name").unwrap_or("model").to_string();
        parser
            .model
            .frames
            .insert("/ground".into(), FrameKind::Ground);
        for n in model.descendants().filter(|n| n.is_element()) {
            parser.element(n)?;
        }
        Ok(parser.model)
    }

    /// Refuses a document nested deeper than [`MAX_XML_DEPTH`]: one walk over the tree in
    /// document order, each element's depth one more than its parent's (looked up by node
    /// id, so the walk is linear however deep the tree).
    fn check_depth(doc: &roxmltree::Document, path: &Path) -> Result<(), OsimError> {
        let mut depth: Vec<u32> = Vec::new();
        for n in doc.descendants() {
            let id = n.id().get_usize();
            let here = n
                .parent()
                .and_then(|p| depth.get(p.id().get_usize()).copied())
                .unwrap_or(0)
                + u32::from(n.is_element());
            if depth.len() <= id {
                depth.resize(id + 1, 0);
            }
            depth[id] = here;
            if here as usize > MAX_XML_DEPTH {
                return Err(OsimError::TooDeep {
                    path: path.to_path_buf(),
                    element: n.tag_name().name().to_string(),
                    line: line_of(n),
                    depth: here as usize,
                    limit: MAX_XML_DEPTH,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_like_opensim() {
        assert_eq!(resolve("/bodyset/femur/geom", ".."), "/bodyset/femur");
        assert_eq!(
            resolve("/jointset/knee", "femur_offset"),
            "/jointset/knee/femur_offset"
        );
        assert_eq!(
            resolve("/jointset/knee", "/bodyset/tibia/"),
            "/bodyset/tibia"
        );
        assert_eq!(
            resolve("/jointset/knee/off", "../../../bodyset/x"),
            "/bodyset/x"
        );
    }
}
