//! [`OsimLigament`]: a `Blankevoort1991Ligament` of an OpenSim model as written — its path
//! points, its path wraps and its parameters — and the [`OsimWrapObject`]s paths wrap over.

use nalgebra::Point3;

use crate::OsimError;
use crate::model_parser::ModelParser;
use crate::osim_model::{child, component_path, resolve, text};

/// A point of a ligament's `GeometryPath/PathPointSet`.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimPathPoint {
    /// The point's name (`MCLd1-P1`).
    pub name: String,
    /// Element type: `PathPoint`, or one kneesim cannot hold (`ConditionalPathPoint`,
    /// `MovingPathPoint` …).
    pub kind: String,
    /// Absolute path of its `socket_parent_frame` (a body or a `PhysicalOffsetFrame`).
    pub frame: String,
    /// `location` in that frame (m; zero when absent, as for a `MovingPathPoint`).
    pub location_m: Point3<f64>,
}

/// A `PathWrap` of a ligament's `GeometryPath/PathWrapSet`.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimPathWrap {
    /// The `wrap_object` it names (a wrap object's name, looked up over all frames).
    pub wrap_object: String,
    /// `range`: the first and last path point (1-based) it applies between; `None` or
    /// `[-1, -1]` is the whole path.
    pub range: Option<[i64; 2]>,
}

/// A `Blankevoort1991Ligament` of the model's `ForceSet`, as written (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct OsimLigament {
    /// The force's name (`PCLal1`).
    pub name: String,
    /// `appliesForce` (default: true; false also when the old `isDisabled` is true).
    pub applies_force: bool,
    /// Path points, origin to insertion.
    pub points: Vec<OsimPathPoint>,
    /// Path wraps, in order.
    pub wraps: Vec<OsimPathWrap>,
    /// `linear_stiffness` (N per unit strain).
    pub linear_stiffness_n: Option<f64>,
    /// `slack_length` (m).
    pub slack_length_m: Option<f64>,
    /// `transition_strain` (OpenSim's default 0.06 where absent).
    pub transition_strain: Option<f64>,
    /// `damping_coefficient` (N·s; OpenSim's default 0.003 where absent).
    pub damping_coefficient_ns: Option<f64>,
}

/// A wrap object of a frame's `WrapObjectSet` (`WrapCylinder`, `WrapEllipsoid`, or a type
/// kneesim cannot hold, such as `WrapTorus` or `WrapSphere`).
#[derive(Debug, Clone, PartialEq)]
pub struct OsimWrapObject {
    /// Its name, which `PathWrap`s use.
    pub name: String,
    /// Element type (`WrapCylinder` …).
    pub kind: String,
    /// Absolute path of the frame (body or offset frame) whose set holds it.
    pub frame: String,
    /// `active` (default: true); an inactive object does not wrap.
    pub active: bool,
    /// `translation` in that frame (m).
    pub translation_m: [f64; 3],
    /// `xyz_body_rotation` (rad, body-fixed XYZ).
    pub xyz_body_rotation_rad: [f64; 3],
    /// `radius` (m) of a cylinder (or sphere).
    pub radius_m: Option<f64>,
    /// `dimensions` (m): an ellipsoid's semi-axes.
    pub dimensions_m: Option<[f64; 3]>,
    /// `quadrant` as written (default: `all`).
    pub quadrant: String,
}

impl ModelParser<'_> {
    /// One `Blankevoort1991Ligament` element at component path `here`.
    pub(crate) fn ligament(
        &self,
        n: roxmltree::Node,
        here: &str,
    ) -> Result<OsimLigament, OsimError> {
        let flag = |tag: &str| text(n, tag).map(|s| s.eq_ignore_ascii_case("true"));
        let path = child(n, "GeometryPath");
        let set = |tag: &str| {
            path.and_then(|p| child(p, tag))
                .and_then(|s| child(s, "objects"))
                .into_iter()
                .flat_map(|o| o.children())
                .filter(|c| c.is_element())
        };
        let mut points = Vec::new();
        for p in set("PathPointSet") {
            points.push(self.path_point(p, here)?);
        }
        let mut wraps = Vec::new();
        for w in set("PathWrapSet").filter(|w| w.has_tag_name("PathWrap")) {
            let what = format!("{here} PathWrap <range>");
            let range = match text(w, "range") {
                Some(s) => {
                    let v: Vec<i64> = s
                        .split_whitespace()
                        .map(|t| t.parse::<i64>())
                        .collect::<Result<_, _>>()
                        .map_err(|_| self.err(format!("{what} is `{s}`, not two integers")))?;
                    Some(
                        <[i64; 2]>::try_from(v)
                            .map_err(|_| self.err(format!("{what} is `{s}`, not two integers")))?,
                    )
                }
                None => None,
            };
            wraps.push(OsimPathWrap {
                wrap_object: text(w, "wrap_object").unwrap_or_default().to_string(),
                range,
            });
        }
        let opt = |tag: &str| -> Result<Option<f64>, OsimError> {
            text(n, tag)
                .map(|s| self.number(s, &format!("{here} <{tag}>")))
                .transpose()
        };
        Ok(OsimLigament {
            name: n.attribute("name").unwrap_or_default().to_string(),
            applies_force: flag("appliesForce").unwrap_or(true)
                && !flag("isDisabled").unwrap_or(false),
            points,
            wraps,
            linear_stiffness_n: opt("linear_stiffness")?,
            slack_length_m: opt("slack_length")?,
            transition_strain: opt("transition_strain")?,
            damping_coefficient_ns: opt("damping_coefficient")?,
        })
    }

    /// One element of a `PathPointSet` of the ligament at `ligament`.
    fn path_point(&self, p: roxmltree::Node, ligament: &str) -> Result<OsimPathPoint, OsimError> {
        let name = p.attribute("name").unwrap_or_default().to_string();
        let here = format!("{ligament} path point {name}");
        let frame = text(p, "socket_parent_frame")
            .map(|s| resolve(&component_path(p), s))
            .ok_or_else(|| self.err(format!("{here}: no <socket_parent_frame>")))?;
        let location = self.vec3(text(p, "location"), &format!("{here} <location>"), [0.0; 3])?;
        Ok(OsimPathPoint {
            name,
            kind: p.tag_name().name().to_string(),
            frame,
            location_m: Point3::from(location),
        })
    }

    /// One element of a `WrapObjectSet`; `frame` is the absolute path of the frame that owns
    /// the set.
    pub(crate) fn wrap_object(
        &self,
        n: roxmltree::Node,
        frame: String,
    ) -> Result<OsimWrapObject, OsimError> {
        let name = n.attribute("name").unwrap_or_default().to_string();
        let here = format!("{frame} wrap object {name}");
        let radius = text(n, "radius")
            .map(|s| self.number(s, &format!("{here} <radius>")))
            .transpose()?;
        let dimensions = match text(n, "dimensions") {
            Some(s) => Some(self.vec3(Some(s), &format!("{here} <dimensions>"), [0.0; 3])?),
            None => None,
        };
        Ok(OsimWrapObject {
            kind: n.tag_name().name().to_string(),
            active: text(n, "active").is_none_or(|s| s.eq_ignore_ascii_case("true")),
            translation_m: self.vec3(
                text(n, "translation"),
                &format!("{here} <translation>"),
                [0.0; 3],
            )?,
            xyz_body_rotation_rad: self.vec3(
                text(n, "xyz_body_rotation"),
                &format!("{here} <xyz_body_rotation>"),
                [0.0; 3],
            )?,
            radius_m: radius,
            dimensions_m: dimensions,
            quadrant: text(n, "quadrant").unwrap_or("all").to_string(),
            name,
            frame,
        })
    }
}
