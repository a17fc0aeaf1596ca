//! [`LigamentsTable`]: the manifest's `[ligaments]` (bundles and wrap surfaces, in the file's
//! units and frame).

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::{
    Blankevoort1991Ligament, BundleModel, DEFAULT_DAMPING_COEFFICIENT, DEFAULT_TRANSITION_STRAIN,
    KneeBody, LigamentBundle, LigamentError, LigamentModel, PathPoint, SlackLength, WrapQuadrant,
    WrapShape, WrapSurface,
};

/// A manifest's ligaments: `[[ligaments.bundle]]` and `[[ligaments.wrap]]` entries. Lengths
/// and coordinates are in the manifest's `units` and `frame`, in the coordinates of their
/// body's STL (a component's `[placement.…]` applies to them, as to landmarks).
///
/// ```toml
/// [[ligaments.bundle]]
/// name = "PCLpm"                 # unique
/// group = "PCL"                  # results are summed per group (pcl_n …)
/// points = [ { body = "femur", at = [-8.0, 2.0, -6.0] },
///            { body = "tibia", at = [-4.0, -12.0, -22.0] } ]
/// linear_stiffness_n = 4000.0    # N per unit strain
/// reference_strain = -0.02       # at the seated pose; or slack_length = 38.5 (file units)
/// transition_strain = 0.06       # default 0.06
/// damping_coefficient_ns = 0.003 # default 0.003 (N per unit strain rate)
/// wrap = ["PCL_wrap"]            # optional
///
/// [[ligaments.wrap]]
/// name = "PCL_wrap"
/// body = "tibia"
/// shape = "cylinder"             # axis along its own z; or "ellipsoid" with radii = [a, b, c]
/// radius = 12.0                  # file units
/// translation = [0.0, -5.0, -20.0]      # file units, in the body's file coordinates
/// xyz_body_rotation = [0.0, 1.5708, 0.0] # rad, OpenSim's body-fixed XYZ
/// quadrant = "-y"                # optional: "all" (default), "+x", "-x", "+y" …
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LigamentsTable {
    /// `[[ligaments.bundle]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bundle: Vec<BundleEntry>,
    /// `[[ligaments.wrap]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub wrap: Vec<WrapEntry>,
}

/// A path point of a `[[ligaments.bundle]]` (file units and frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointEntry {
    /// The body it is fixed in.
    pub body: KneeBody,
    /// Its coordinates (file units, the body's STL coordinates).
    pub at: [f64; 3],
}

fn default_transition_strain() -> f64 {
    DEFAULT_TRANSITION_STRAIN
}

fn default_damping() -> f64 {
    DEFAULT_DAMPING_COEFFICIENT
}

/// One `[[ligaments.bundle]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BundleEntry {
    /// Unique name.
    pub name: String,
    /// Structure (`"PCL"`, `"MCL"` …).
    pub group: String,
    /// Origin to insertion, at least two.
    pub points: Vec<PointEntry>,
    /// Wrap surfaces (names of `[[ligaments.wrap]]`), tried in order (default: none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wrap: Vec<String>,
    /// Linear stiffness k (N per unit strain).
    pub linear_stiffness_n: f64,
    /// Slack length (file units); or give `reference_strain`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slack_length: Option<f64>,
    /// Strain at the seated pose that sets the slack length; or give `slack_length`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_strain: Option<f64>,
    /// Transition strain ε_t (default: 0.06).
    #[serde(default = "default_transition_strain")]
    pub transition_strain: f64,
    /// Damping coefficient c (N per unit strain rate; default: 0.003).
    #[serde(default = "default_damping")]
    pub damping_coefficient_ns: f64,
}

/// The shape keyword of a `[[ligaments.wrap]]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WrapShapeName {
    /// `shape = "cylinder"` with `radius`.
    Cylinder,
    /// `shape = "ellipsoid"` with `radii`.
    Ellipsoid,
}

/// One `[[ligaments.wrap]]` (file units and frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrapEntry {
    /// Unique name.
    pub name: String,
    /// The body it is fixed in.
    pub body: KneeBody,
    /// Cylinder (axis along its own z) or ellipsoid.
    pub shape: WrapShapeName,
    /// Cylinder radius (file units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Ellipsoid semi-axes (file units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radii: Option<[f64; 3]>,
    /// Its centre (file units, the body's STL coordinates; default: the origin).
    #[serde(default)]
    pub translation: [f64; 3],
    /// Its orientation (rad, OpenSim's body-fixed XYZ; default: none).
    #[serde(default)]
    pub xyz_body_rotation: [f64; 3],
    /// Allowed side (default: "all").
    #[serde(default)]
    pub quadrant: WrapQuadrant,
}

/// OpenSim's body-fixed X–Y–Z rotation: `Rx(a)·Ry(b)·Rz(c)`.
fn body_fixed_xyz(angles: [f64; 3]) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), angles[0])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), angles[1])
        * Rotation3::from_axis_angle(&Vector3::z_axis(), angles[2])
}

fn check(
    item: &str,
    key: &'static str,
    value: f64,
    ok: bool,
    fix: &'static str,
) -> Result<(), LigamentError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(LigamentError::BadValue {
            item: item.to_string(),
            key,
            value,
            fix,
        })
    }
}

impl LigamentsTable {
    /// Whether there is neither a bundle nor a wrap surface.
    pub fn is_empty(&self) -> bool {
        self.bundle.is_empty() && self.wrap.is_empty()
    }

    /// The model in metres in the bodies' model frames. `to_model(body)` maps a body's file
    /// coordinates, already multiplied by `scale` (file unit → m), to its model frame (the
    /// manifest's frame rotation and the component's placement).
    ///
    /// # Errors
    /// A [`LigamentError`] naming the bundle or surface: too few points, a bad number, both
    /// or neither slack length and reference strain, an unknown wrap, a duplicate name.
    pub fn resolve(
        &self,
        to_model: impl Fn(KneeBody) -> Isometry3<f64>,
        scale: f64,
    ) -> Result<LigamentModel, LigamentError> {
        let wrap_surfaces = self
            .wrap
            .iter()
            .map(|w| w.resolve(to_model(w.body), scale))
            .collect::<Result<Vec<_>, _>>()?;
        for (i, w) in self.wrap.iter().enumerate() {
            if self.wrap[..i].iter().any(|o| o.name == w.name) {
                return Err(LigamentError::DuplicateName {
                    kind: "wrap surfaces",
                    name: w.name.clone(),
                });
            }
        }
        let mut bundles = Vec::with_capacity(self.bundle.len());
        for (i, b) in self.bundle.iter().enumerate() {
            if self.bundle[..i].iter().any(|o| o.name == b.name) {
                return Err(LigamentError::DuplicateName {
                    kind: "bundles",
                    name: b.name.clone(),
                });
            }
            bundles.push(b.resolve(&self.wrap, &to_model, scale)?);
        }
        Ok(LigamentModel {
            bundles,
            wrap_surfaces,
        })
    }
}

impl WrapEntry {
    fn resolve(&self, body: Isometry3<f64>, scale: f64) -> Result<WrapSurface, LigamentError> {
        let name = &self.name;
        for (i, v) in self
            .translation
            .iter()
            .chain(&self.xyz_body_rotation)
            .enumerate()
        {
            let key = if i < 3 {
                "translation"
            } else {
                "xyz_body_rotation"
            };
            check(name, key, *v, true, "give finite numbers")?;
        }
        let shape = match self.shape {
            WrapShapeName::Cylinder => {
                let r = self.radius.unwrap_or(f64::NAN);
                check(
                    name,
                    "radius",
                    r,
                    r > 0.0,
                    "a cylinder needs `radius` > 0 (file units)",
                )?;
                WrapShape::Cylinder {
                    radius_m: r * scale,
                }
            }
            WrapShapeName::Ellipsoid => {
                let radii = self.radii.unwrap_or([f64::NAN; 3]);
                for r in radii {
                    check(
                        name,
                        "radii",
                        r,
                        r > 0.0,
                        "an ellipsoid needs `radii` = [a, b, c], each > 0 (file units)",
                    )?;
                }
                WrapShape::Ellipsoid {
                    radii_m: radii.map(|r| r * scale),
                }
            }
        };
        let own = Isometry3::from_parts(
            Translation3::from(Vector3::from(self.translation) * scale),
            UnitQuaternion::from_rotation_matrix(&body_fixed_xyz(self.xyz_body_rotation)),
        );
        Ok(WrapSurface {
            name: name.clone(),
            body: self.body,
            frame: body * own,
            shape,
            quadrant: self.quadrant,
        })
    }
}

impl BundleEntry {
    fn resolve(
        &self,
        wraps: &[WrapEntry],
        to_model: &impl Fn(KneeBody) -> Isometry3<f64>,
        scale: f64,
    ) -> Result<BundleModel, LigamentError> {
        self.check_numbers()?;
        let slack = self.slack(scale)?;
        let path = self
            .points
            .iter()
            .map(|p| {
                let at = Point3::from(Vector3::from(p.at) * scale);
                PathPoint::new(p.body, to_model(p.body) * at)
            })
            .collect();
        let law = Blankevoort1991Ligament {
            slack_length_m: match slack {
                SlackLength::Length(l) => l,
                SlackLength::ReferenceStrain(_) => f64::NAN,
            },
            linear_stiffness_n: self.linear_stiffness_n,
            transition_strain: self.transition_strain,
            damping_coefficient_ns: self.damping_coefficient_ns,
        };
        Ok(BundleModel {
            bundle: LigamentBundle {
                name: self.name.clone(),
                group: self.group.clone(),
                path,
                wraps: self.wrap_indices(wraps)?,
                law,
            },
            slack,
        })
    }

    /// At least two points, finite coordinates, a stiffness ≥ 0, a transition strain > 0 and
    /// a damping ≥ 0.
    fn check_numbers(&self) -> Result<(), LigamentError> {
        let name = &self.name;
        if self.points.len() < 2 {
            return Err(LigamentError::TooFewPoints {
                bundle: name.clone(),
                points: self.points.len(),
            });
        }
        for v in self.points.iter().flat_map(|p| p.at) {
            check(name, "points.at", v, true, "give finite coordinates")?;
        }
        let (k, et, c) = (
            self.linear_stiffness_n,
            self.transition_strain,
            self.damping_coefficient_ns,
        );
        check(
            name,
            "linear_stiffness_n",
            k,
            k >= 0.0,
            "give a stiffness ≥ 0 (N per unit strain)",
        )?;
        check(
            name,
            "transition_strain",
            et,
            et > 0.0,
            "give a transition strain > 0 (OpenSim's default is 0.06)",
        )?;
        check(
            name,
            "damping_coefficient_ns",
            c,
            c >= 0.0,
            "give a damping coefficient ≥ 0 (N per unit strain rate)",
        )
    }

    /// The slack length (m) or the reference strain: exactly one of the two keys.
    fn slack(&self, scale: f64) -> Result<SlackLength, LigamentError> {
        let name = &self.name;
        match (self.slack_length, self.reference_strain) {
            (Some(l), None) => {
                check(
                    name,
                    "slack_length",
                    l,
                    l > 0.0,
                    "give a slack length > 0 (file units)",
                )?;
                Ok(SlackLength::Length(l * scale))
            }
            (None, Some(e)) => {
                check(
                    name,
                    "reference_strain",
                    e,
                    e > -1.0,
                    "give a reference strain > −1",
                )?;
                Ok(SlackLength::ReferenceStrain(e))
            }
            _ => Err(LigamentError::SlackLength {
                bundle: name.clone(),
            }),
        }
    }

    /// The indices of the bundle's wrap surfaces among `wraps`.
    fn wrap_indices(&self, wraps: &[WrapEntry]) -> Result<Vec<usize>, LigamentError> {
        self.wrap
            .iter()
            .map(|w| {
                wraps
                    .iter()
                    .position(|o| &o.name == w)
                    .ok_or_else(|| LigamentError::UnknownWrap {
                        bundle: self.name.clone(),
                        wrap: w.clone(),
                        known: wraps
                            .iter()
                            .map(|o| o.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            })
            .collect()
    }
}
