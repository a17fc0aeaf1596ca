//! [`OsimModel`]: the parts of an OpenSim 4 model (`.osim` XML) that place a knee's contact
//! meshes and ligaments — frames, joints with their default coordinates,
//! `Smith2018ContactMesh`es, `Blankevoort1991Ligament`s and wrap objects.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use kneesim_prosthesis::xyz_body_fixed;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::{
    OsimError, OsimLigament, OsimWrapObject, SpatialTransform, TransformAxis, TransformFunction,
};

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

/// Reads the elements of one model file into the [`OsimModel`] it builds; `path` names the
/// file in errors.
pub(crate) struct ModelParser<'p> {
    path: &'p Path,
    model: OsimModel,
}

impl ModelParser<'_> {
    /// A model error naming the file.
    pub(crate) fn err(&self, message: String) -> OsimError {
        OsimError::Model {
            path: self.path.to_path_buf(),
            message,
        }
    }

    /// A number property: finite and at most [`MAX_NUMBER_MAGNITUDE`] in magnitude; `what`
    /// names the element in the error ([`OsimError::InvalidNumber`], with the value as
    /// written).
    pub(crate) fn number(&self, s: &str, what: &str) -> Result<f64, OsimError> {
        let invalid = |reason: String| OsimError::InvalidNumber {
            path: self.path.to_path_buf(),
            element: what.to_string(),
            value: kneesim_io::elide(s.trim(), 100),
            reason,
        };
        let v = s
            .trim()
            .parse::<f64>()
            .map_err(|_| invalid("not a number".into()))?;
        if !v.is_finite() {
            return Err(invalid(
                "not a finite number (NaN and infinity, or a number beyond 1.8e308, mean nothing in a model): give the value in SI units".into(),
            ));
        }
        if v.abs() > MAX_NUMBER_MAGNITUDE {
            return Err(invalid(format!(
                "larger in magnitude than {MAX_NUMBER_MAGNITUDE:e}, the most the import accepts (everything in a model is SI: metres, radians, pascals, newtons): give the value in SI units"
            )));
        }
        Ok(v)
    }

    /// A list of numbers (whitespace-separated), each checked by [`Self::number`].
    pub(crate) fn numbers(&self, s: &str, what: &str) -> Result<Vec<f64>, OsimError> {
        s.split_whitespace().map(|t| self.number(t, what)).collect()
    }

    /// A `Vec3` property (three numbers), `default` when absent; `what` names it in errors.
    pub(crate) fn vec3(
        &self,
        s: Option<&str>,
        what: &str,
        default: [f64; 3],
    ) -> Result<[f64; 3], OsimError> {
        let Some(s) = s else { return Ok(default) };
        let v = self.numbers(s, what)?;
        <[f64; 3]>::try_from(v).map_err(|_| self.err(format!("{what} is `{s}`, not three numbers")))
    }

    /// A pose in the parent frame from node `n`'s translation property `t` (m) and orientation
    /// property `r` (body-fixed XYZ angles, rad); both zero when absent.
    fn pose(
        &self,
        n: roxmltree::Node,
        t: &str,
        r: &str,
        what: &str,
    ) -> Result<Isometry3<f64>, OsimError> {
        let t = self.vec3(text(n, t), &format!("{what} <{t}>"), [0.0; 3])?;
        let r = self.vec3(text(n, r), &format!("{what} <{r}>"), [0.0; 3])?;
        Ok(Isometry3::from_parts(
            Translation3::from(Vector3::from(t)),
            UnitQuaternion::from_rotation_matrix(&xyz_body_fixed(r)),
        ))
    }

    /// Reads one element into the model by its kind: a `Body`, a `PhysicalOffsetFrame`, a
    /// `Smith2018ContactMesh`, a `…ContactForce`'s meshes, a joint of a set, a
    /// `Blankevoort1991Ligament` or a wrap object of a `WrapObjectSet`; others are skipped.
    fn element(&mut self, n: roxmltree::Node) -> Result<(), OsimError> {
        let tag = n.tag_name().name();
        let here = component_path(n);
        match tag {
            "Body" => {
                self.new_frame(n, here, FrameKind::Body)?;
                self.model
                    .bodies
                    .push(n.attribute("name").unwrap_or_default().to_string());
            }
            "PhysicalOffsetFrame" => {
                let frame = self.offset_frame(n, &here)?;
                self.new_frame(n, here, frame)?;
            }
            "Smith2018ContactMesh" => {
                let mesh = self.contact_mesh(n, &here)?;
                self.model.contact_meshes.push(mesh);
            }
            t if t.ends_with("ContactForce") => {
                for s in ["socket_target_mesh", "socket_casting_mesh"] {
                    if let Some(p) = text(n, s) {
                        self.model.meshes_in_contact.push(resolve(&here, p));
                    }
                }
            }
            t if t.ends_with("Joint") && n.parent().is_some_and(|p| p.has_tag_name("objects")) => {
                let joint = self.joint(n, &here)?;
                self.model.joints.push(joint);
            }
            "Blankevoort1991Ligament" => {
                let ligament = self.ligament(n, &here)?;
                self.model.ligaments.push(ligament);
            }
            t if t.starts_with("Wrap") => {
                // objects ← WrapObjectSet ← the frame that owns it.
                let owner = n
                    .parent()
                    .filter(|o| o.has_tag_name("objects"))
                    .and_then(|o| o.parent())
                    .filter(|set| set.has_tag_name("WrapObjectSet"))
                    .and_then(|set| set.parent());
                if let Some(owner) = owner {
                    let wrap = self.wrap_object(n, component_path(owner))?;
                    self.model.wrap_objects.push(wrap);
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Adds the frame of element `n` at component path `here`; a second component at that
    /// path (two bodies named alike) is [`OsimError::DuplicateComponent`].
    fn new_frame(
        &mut self,
        n: roxmltree::Node,
        here: String,
        frame: FrameKind,
    ) -> Result<(), OsimError> {
        if self.model.frames.contains_key(&here) {
            return Err(OsimError::DuplicateComponent {
                path: self.path.to_path_buf(),
                component: here,
                kind: n.tag_name().name().to_string(),
                line: line_of(n),
            });
        }
        self.model.frames.insert(here, frame);
        Ok(())
    }

    /// One `PhysicalOffsetFrame` element at component path `here`: its parent and its pose
    /// there (m, rad).
    fn offset_frame(&self, n: roxmltree::Node, here: &str) -> Result<FrameKind, OsimError> {
        let parent = text(n, "socket_parent").ok_or_else(|| {
            self.err(format!(
                "{here}: PhysicalOffsetFrame without <socket_parent>"
            ))
        })?;
        Ok(FrameKind::Offset {
            parent: resolve(here, parent),
            offset: self.pose(n, "translation", "orientation", here)?,
        })
    }

    /// One `Smith2018ContactMesh` element at component path `here`.
    fn contact_mesh(&self, n: roxmltree::Node, here: &str) -> Result<ContactMesh, OsimError> {
        let frame = text(n, "socket_frame")
            .ok_or_else(|| self.err(format!("{here}: contact mesh without <socket_frame>")))?;
        let opt = |tag: &str| -> Result<Option<f64>, OsimError> {
            text(n, tag)
                .map(|s| self.number(s, &format!("{here} <{tag}>")))
                .transpose()
        };
        Ok(ContactMesh {
            name: n.attribute("name").unwrap_or_default().to_string(),
            path: here.to_string(),
            frame: resolve(here, frame),
            offset: self.pose(n, "location", "orientation", here)?,
            mesh_file: text(n, "mesh_file")
                .filter(|s| !s.is_empty())
                .ok_or_else(|| self.err(format!("{here}: contact mesh without <mesh_file>")))?
                .to_string(),
            elastic_modulus_pa: opt("elastic_modulus")?,
            poissons_ratio: opt("poissons_ratio")?,
            thickness_m: opt("thickness")?,
            scale_factors: self.vec3(
                text(n, "scale_factors"),
                &format!("{here} <scale_factors>"),
                [1.0; 3],
            )?,
        })
    }

    /// One joint element of a set at component path `here`: its frames, its coordinates at
    /// their default values and its `SpatialTransform` (`CustomJoint`, `WeldJoint`,
    /// `PinJoint`).
    fn joint(&self, n: roxmltree::Node, here: &str) -> Result<Joint, OsimError> {
        let socket = |tag: &str| {
            text(n, tag)
                .map(|s| resolve(here, s))
                .ok_or_else(|| self.err(format!("{here}: joint without <{tag}>")))
        };
        let mut coordinates = Vec::new();
        if let Some(cs) = child(n, "coordinates") {
            for c in cs.children().filter(|c| c.has_tag_name("Coordinate")) {
                let name = c.attribute("name").unwrap_or_default().to_string();
                let value = text(c, "default_value")
                    .map(|s| self.number(s, &format!("{here} coordinate {name} <default_value>")))
                    .transpose()?
                    .unwrap_or(0.0);
                coordinates.push((name, value));
            }
        }
        let kind = n.tag_name().name().to_string();
        let transform = match kind.as_str() {
            "CustomJoint" => {
                let st = child(n, "SpatialTransform").ok_or_else(|| {
                    self.err(format!("{here}: CustomJoint without <SpatialTransform>"))
                })?;
                let mut axes = Vec::new();
                for ta in st.children().filter(|c| c.has_tag_name("TransformAxis")) {
                    axes.push(self.transform_axis(ta, here)?);
                }
                SpatialTransform::custom(axes).map_err(|m| self.err(format!("{here}: {m}")))?
            }
            "WeldJoint" => SpatialTransform::custom(Vec::new())
                .map_err(|m| self.err(format!("{here}: {m}")))?,
            "PinJoint" => SpatialTransform::pin(coordinates.first().map(|c| c.0.clone())),
            other => {
                return Err(self.err(format!(
                    "{here}: joint type {other} is not supported by the import (CustomJoint, WeldJoint and PinJoint are)"
                )));
            }
        };
        Ok(Joint {
            name: n.attribute("name").unwrap_or_default().to_string(),
            kind,
            parent_frame: socket("socket_parent_frame")?,
            child_frame: socket("socket_child_frame")?,
            coordinates,
            transform,
        })
    }

    /// One `TransformAxis` of the `CustomJoint` at component path `here`: its axis, its
    /// coordinate and its function (a constant 0 when it lists none).
    fn transform_axis(&self, ta: roxmltree::Node, here: &str) -> Result<TransformAxis, OsimError> {
        let name = ta.attribute("name").unwrap_or_default().to_string();
        let what = format!("{here} TransformAxis {name}");
        let axis = self.numbers(
            text(ta, "axis").unwrap_or("0 0 0"),
            &format!("{what} <axis>"),
        )?;
        let axis = <[f64; 3]>::try_from(axis)
            .map_err(|_| self.err(format!("{what}: <axis> is not three numbers")))?;
        let coordinate = text(ta, "coordinates")
            .and_then(|s| s.split_whitespace().next())
            .map(str::to_string);
        let function = ta
            .children()
            .filter(|c| c.is_element() && !matches!(c.tag_name().name(), "coordinates" | "axis"))
            .find_map(|f| self.function(f, &what).transpose())
            .transpose()?;
        let function = match function {
            Some(f) => f,
            None => {
                let listed: Vec<_> = ta
                    .children()
                    .filter(|c| c.is_element())
                    .map(|c| c.tag_name().name().to_string())
                    .collect();
                if listed.iter().all(|t| t == "coordinates" || t == "axis") {
                    TransformFunction::Constant(0.0)
                } else {
                    return Err(self.err(format!(
                        "{what}: function {listed:?} is not supported (LinearFunction, Constant, PiecewiseLinearFunction, SimmSpline, NaturalCubicSpline, PolynomialFunction, MultiplierFunction are)"
                    )));
                }
            }
        };
        Ok(TransformAxis {
            name,
            coordinate,
            axis: Vector3::from(axis),
            function,
        })
    }

    /// One OpenSim function element of `owner` (a `TransformAxis`, or the
    /// `MultiplierFunction` around it); `None` for an element that is not a known function.
    /// Its numbers are checked ([`Self::number`]); the points of a piecewise-linear function
    /// or spline must pair up and their abscissae increase strictly. Nested
    /// `MultiplierFunction`s recurse at most [`MAX_XML_DEPTH`] / 2 deep (the document's depth
    /// is checked before).
    fn function(
        &self,
        f: roxmltree::Node,
        owner: &str,
    ) -> Result<Option<TransformFunction>, OsimError> {
        let tag = f.tag_name().name();
        let what = format!("{owner} <{tag}> (line {})", line_of(f));
        let list = |p: &str| self.numbers(text(f, p).unwrap_or(""), &format!("{what} <{p}>"));
        Ok(Some(match tag {
            "LinearFunction" => {
                let c = list("coefficients")?;
                TransformFunction::Linear {
                    slope: c.first().copied().unwrap_or(1.0),
                    intercept: c.get(1).copied().unwrap_or(0.0),
                }
            }
            "Constant" => {
                TransformFunction::Constant(list("value")?.first().copied().unwrap_or(0.0))
            }
            "PiecewiseLinearFunction" => {
                let (x, y) = self.points(list("x")?, list("y")?, &what)?;
                TransformFunction::PiecewiseLinear { x, y }
            }
            "SimmSpline" | "NaturalCubicSpline" => {
                let (x, y) = self.points(list("x")?, list("y")?, &what)?;
                TransformFunction::NaturalCubic { x, y }
            }
            "PolynomialFunction" => TransformFunction::Polynomial(list("coefficients")?),
            "MultiplierFunction" => {
                let scale = list("scale")?.first().copied().unwrap_or(1.0);
                let inner = child(f, "function")
                    .into_iter()
                    .flat_map(|c| c.children())
                    .chain(f.children())
                    .filter(|c| c.is_element())
                    .find_map(|c| self.function(c, &what).transpose())
                    .transpose()?;
                match inner {
                    Some(inner) => TransformFunction::Multiplier {
                        scale,
                        function: Box::new(inner),
                    },
                    None => return Ok(None),
                }
            }
            _ => return Ok(None),
        }))
    }

    /// The points of a piecewise-linear function or spline `what`: as many ordinates as
    /// abscissae (at least one), the abscissae strictly increasing.
    fn points(
        &self,
        x: Vec<f64>,
        y: Vec<f64>,
        what: &str,
    ) -> Result<(Vec<f64>, Vec<f64>), OsimError> {
        if x.len() != y.len() || x.is_empty() {
            return Err(OsimError::PointCountMismatch {
                path: self.path.to_path_buf(),
                element: what.to_string(),
                x: x.len(),
                y: y.len(),
            });
        }
        if let Some(i) = (1..x.len()).find(|&i| !(x[i] > x[i - 1])) {
            return Err(OsimError::AbscissaeNotIncreasing {
                path: self.path.to_path_buf(),
                element: what.to_string(),
                index: i,
                previous: x[i - 1],
                next: x[i],
            });
        }
        Ok((x, y))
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
