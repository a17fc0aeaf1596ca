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

impl OsimModel {
    /// Reads and parses a `.osim` file.
    pub fn read(path: &Path) -> Result<Self, OsimError> {
        let text = std::fs::read_to_string(path).map_err(|e| OsimError::Io {
            path: path.to_path_buf(),
            action: "cannot read",
            source: e,
        })?;
        Self::parse(&text, path)
    }

    /// Parses the XML text of a model; `path` names the file in errors.
    ///
    /// Stages: the XML is parsed, the `<Model>` found, and every element below it read by
    /// [`ModelParser::element`] in document order.
    pub fn parse(xml: &str, path: &Path) -> Result<Self, OsimError> {
        let doc = roxmltree::Document::parse(xml).map_err(|e| OsimError::Xml {
            path: path.to_path_buf(),
            source: e,
        })?;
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

    /// One OpenSim function element; `None` for an element that is not a known function.
    fn function(
        f: roxmltree::Node,
        nums: &dyn Fn(&str) -> Result<Vec<f64>, OsimError>,
    ) -> Result<Option<TransformFunction>, OsimError> {
        let list = |tag: &str| nums(text(f, tag).unwrap_or(""));
        Ok(Some(match f.tag_name().name() {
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
            "PiecewiseLinearFunction" => TransformFunction::PiecewiseLinear {
                x: list("x")?,
                y: list("y")?,
            },
            "SimmSpline" | "NaturalCubicSpline" => TransformFunction::NaturalCubic {
                x: list("x")?,
                y: list("y")?,
            },
            "PolynomialFunction" => TransformFunction::Polynomial(list("coefficients")?),
            "MultiplierFunction" => {
                let scale = list("scale")?.first().copied().unwrap_or(1.0);
                let inner = child(f, "function")
                    .into_iter()
                    .flat_map(|c| c.children())
                    .chain(f.children())
                    .filter(|c| c.is_element())
                    .find_map(|c| Self::function(c, nums).transpose())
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

    /// A number property; `what` names it in the error.
    pub(crate) fn number(&self, s: &str, what: &str) -> Result<f64, OsimError> {
        s.trim()
            .parse::<f64>()
            .map_err(|_| self.err(format!("{what} is `{s}`, not a number")))
    }

    /// A `Vec3` property (three numbers), `default` when absent; `what` names it in errors.
    pub(crate) fn vec3(
        &self,
        s: Option<&str>,
        what: &str,
        default: [f64; 3],
    ) -> Result<[f64; 3], OsimError> {
        let Some(s) = s else { return Ok(default) };
        let v: Vec<f64> = s
            .split_whitespace()
            .map(|t| self.number(t, what))
            .collect::<Result<_, _>>()?;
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
        let t = self.vec3(text(n, t), what, [0.0; 3])?;
        let r = self.vec3(text(n, r), what, [0.0; 3])?;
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
                self.model.frames.insert(here.clone(), FrameKind::Body);
                self.model
                    .bodies
                    .push(n.attribute("name").unwrap_or_default().to_string());
            }
            "PhysicalOffsetFrame" => {
                let frame = self.offset_frame(n, &here)?;
                self.model.frames.insert(here, frame);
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
            scale_factors: self.vec3(text(n, "scale_factors"), here, [1.0; 3])?,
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
        let nums = |s: &str| -> Result<Vec<f64>, OsimError> {
            s.split_whitespace()
                .map(|t| self.number(t, &what))
                .collect()
        };
        let axis = nums(text(ta, "axis").unwrap_or("0 0 0"))?;
        let axis = <[f64; 3]>::try_from(axis)
            .map_err(|_| self.err(format!("{what}: <axis> is not three numbers")))?;
        let coordinate = text(ta, "coordinates")
            .and_then(|s| s.split_whitespace().next())
            .map(str::to_string);
        let function = ta
            .children()
            .filter(|c| c.is_element() && !matches!(c.tag_name().name(), "coordinates" | "axis"))
            .find_map(|f| OsimModel::function(f, &nums).transpose())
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
