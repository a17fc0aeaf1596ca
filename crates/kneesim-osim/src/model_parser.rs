//! [`ModelParser`]: reads the elements of an OpenSim model file — frames, joints and their
//! transforms, contact meshes, numbers and point lists — into an [`OsimModel`], refusing
//! hostile values with an [`OsimError`] naming the element.

use std::path::Path;

use kneesim_prosthesis::xyz_body_fixed;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::osim_model::{MAX_NUMBER_MAGNITUDE, child, component_path, line_of, resolve, text};
use crate::{
    ContactMesh, FrameKind, Joint, OsimError, OsimModel, SpatialTransform, TransformAxis,
    TransformFunction,
};

/// Reads the elements of one model file into the [`OsimModel`] it builds; `path` names the
/// file in errors.
pub(crate) struct ModelParser<'p> {
    pub(crate) path: &'p Path,
    pub(crate) model: OsimModel,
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
    pub(crate) fn element(&mut self, n: roxmltree::Node) -> Result<(), OsimError> {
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
