//! [`WrapSurface`]: a frictionless cylinder or ellipsoid fixed in a body that ligament paths
//! wrap over (OpenSim's `WrapCylinder` and `WrapEllipsoid`).

use nalgebra::{Isometry3, Point3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::wrap_section::{
    ELLIPSE_VERTICES, SectionPath, around_circle, around_polygon, segment_cuts_circle,
};
use crate::{KneeBody, KneeKinematics};

/// The shape of a [`WrapSurface`], in its own frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum WrapShape {
    /// An infinite circular cylinder about the frame's z axis (OpenSim's `WrapCylinder`,
    /// whose `length` only draws it).
    Cylinder {
        /// Radius (m).
        radius_m: f64,
    },
    /// An ellipsoid with semi-axes along the frame's x, y, z (OpenSim's `WrapEllipsoid`).
    Ellipsoid {
        /// Semi-axes (m).
        radii_m: [f64; 3],
    },
}

/// Which side of the surface a path may wrap on: OpenSim's `quadrant` (`"all"`, `"+x"`,
/// `"-x"`, `"+y"`, `"-y"`, `"+z"`, `"-z"`), in the surface's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum WrapQuadrant {
    /// Either side: the shorter path.
    #[default]
    #[serde(rename = "all")]
    All,
    /// Only where the surface frame's coordinate `axis` (0 = x, 1 = y, 2 = z) is positive
    /// (`"+x"`…).
    #[serde(rename = "+x")]
    PlusX,
    /// `"-x"`.
    #[serde(rename = "-x")]
    MinusX,
    /// `"+y"`.
    #[serde(rename = "+y")]
    PlusY,
    /// `"-y"`.
    #[serde(rename = "-y")]
    MinusY,
    /// `"+z"`.
    #[serde(rename = "+z")]
    PlusZ,
    /// `"-z"`.
    #[serde(rename = "-z")]
    MinusZ,
}

impl WrapQuadrant {
    /// Parses OpenSim's spelling (`"all"`, `"+x"`, `"x"` = `"+x"`, `"-y"`…).
    pub fn parse(text: &str) -> Option<Self> {
        Some(match text.trim() {
            "all" | "" => Self::All,
            "+x" | "x" => Self::PlusX,
            "-x" => Self::MinusX,
            "+y" | "y" => Self::PlusY,
            "-y" => Self::MinusY,
            "+z" | "z" => Self::PlusZ,
            "-z" => Self::MinusZ,
            _ => return None,
        })
    }

    /// Whether a point at `local` (surface frame) is on the allowed side.
    fn allows(self, local: &Vector3<f64>) -> bool {
        match self {
            Self::All => true,
            Self::PlusX => local.x >= 0.0,
            Self::MinusX => local.x <= 0.0,
            Self::PlusY => local.y >= 0.0,
            Self::MinusY => local.y <= 0.0,
            Self::PlusZ => local.z >= 0.0,
            Self::MinusZ => local.z <= 0.0,
        }
    }
}

/// A frictionless wrapping surface fixed in `body`.
///
/// A path segment from `P` to `S` whose straight line enters the surface (both ends outside
/// it) is replaced by the shortest path around it: straight to a tangent point `T₁`, along
/// the surface to `T₂`, straight to `S` (the obstacle-set method, Garner & Pandy 2000,
/// Comput. Methods Biomech. Biomed. Eng. 3:1–30, as OpenSim's wrap objects apply it).
/// - **Cylinder:** exact. In the cross-section the path is two tangents and a circular arc;
///   along the axis the coordinate varies linearly with the projected length (a helix, the
///   geodesic of the unrolled cylinder), so `L = √(L₂² + Δz²)`.
/// - **Ellipsoid:** the path lies in the plane through `P`, `S` and the ellipsoid's centre,
///   around the ellipse that plane cuts, drawn as a polygon of 360 vertices (arc-length error
///   ≈ 1.3·10⁻⁵ of the arc). This is not the 3-D geodesic when `P` and `S` are off a
///   principal plane; OpenSim's `WrapEllipsoid` corrects its planar start iteratively.
///
/// The [`quadrant`](Self::quadrant) restricts the side: of the two ways round, the one whose
/// mid-arc point lies on the allowed side (the shorter if both or neither do).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WrapSurface {
    /// Name (as in the OpenSim model), referred to by bundles.
    pub name: String,
    /// The body it is fixed in.
    pub body: KneeBody,
    /// Surface frame → body model frame (m).
    pub frame: Isometry3<f64>,
    /// Cylinder or ellipsoid.
    #[serde(flatten)]
    pub shape: WrapShape,
    /// Allowed side (default: all).
    #[serde(default)]
    pub quadrant: WrapQuadrant,
}

/// Where a path goes round a [`WrapSurface`] (m, world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrapping {
    /// Where the path touches the surface coming from `P`.
    pub tangent_in: Point3<f64>,
    /// Where the path leaves the surface towards `S`.
    pub tangent_out: Point3<f64>,
    /// Length along the surface from `tangent_in` to `tangent_out` (m).
    pub arc_length_m: f64,
}

impl WrapSurface {
    /// How the segment from `p` to `s` (m, world) goes round this surface with the bodies
    /// where `knee` has them; `None` when the straight line does not enter it, or an end
    /// lies inside it.
    pub fn wrap(
        &self,
        p: &Point3<f64>,
        s: &Point3<f64>,
        knee: &KneeKinematics,
    ) -> Option<Wrapping> {
        let to_world = knee.body(self.body).pose * self.frame;
        let (pl, sl) = (
            to_world.inverse_transform_point(p),
            to_world.inverse_transform_point(s),
        );
        let (t1, t2, arc) = match self.shape {
            WrapShape::Cylinder { radius_m } => self.around_cylinder(&pl, &sl, radius_m)?,
            WrapShape::Ellipsoid { radii_m } => self.around_ellipsoid(&pl, &sl, radii_m)?,
        };
        Some(Wrapping {
            tangent_in: to_world * t1,
            tangent_out: to_world * t2,
            arc_length_m: arc,
        })
    }

    /// Of the two ways round, the allowed (or shorter) one.
    fn choose(
        &self,
        p: &Vector2<f64>,
        s: &Vector2<f64>,
        paths: [SectionPath; 2],
        lift: impl Fn(&Vector2<f64>) -> Vector3<f64>,
    ) -> SectionPath {
        let [a, b] = paths;
        let (ok_a, ok_b) = (
            self.quadrant.allows(&lift(&a.middle)),
            self.quadrant.allows(&lift(&b.middle)),
        );
        if ok_a != ok_b {
            return if ok_a { a } else { b };
        }
        if a.length(p, s) <= b.length(p, s) {
            a
        } else {
            b
        }
    }

    fn around_cylinder(
        &self,
        pl: &Point3<f64>,
        sl: &Point3<f64>,
        r: f64,
    ) -> Option<(Point3<f64>, Point3<f64>, f64)> {
        let (p, s) = (pl.xy().coords, sl.xy().coords);
        if !(r > 0.0) || p.norm() <= r || s.norm() <= r || !segment_cuts_circle(&p, &s, r) {
            return None;
        }
        let z_mid = 0.5 * (pl.z + sl.z);
        let path = self.choose(
            &p,
            &s,
            [
                around_circle(&p, &s, r, 1.0),
                around_circle(&p, &s, r, -1.0),
            ],
            |m| Vector3::new(m.x, m.y, z_mid),
        );
        let projected = path.length(&p, &s);
        let dz = sl.z - pl.z;
        let stretch = (1.0 + (dz / projected).powi(2)).sqrt();
        let first = (path.t1 - p).norm();
        let z1 = pl.z + dz * first / projected;
        let z2 = pl.z + dz * (first + path.arc) / projected;
        Some((
            Point3::new(path.t1.x, path.t1.y, z1),
            Point3::new(path.t2.x, path.t2.y, z2),
            path.arc * stretch,
        ))
    }

    fn around_ellipsoid(
        &self,
        pl: &Point3<f64>,
        sl: &Point3<f64>,
        radii: [f64; 3],
    ) -> Option<(Point3<f64>, Point3<f64>, f64)> {
        if radii.iter().any(|r| !(*r > 0.0)) {
            return None;
        }
        let inv = Vector3::new(1.0 / radii[0], 1.0 / radii[1], 1.0 / radii[2]);
        let (pu, su) = (pl.coords.component_mul(&inv), sl.coords.component_mul(&inv));
        if pu.norm() <= 1.0 || su.norm() <= 1.0 || !segment_cuts_unit_sphere(&pu, &su) {
            return None;
        }
        // The plane through P, S and the centre; basis e1 along P.
        let e1 = pl.coords.normalize();
        let mut normal = pl.coords.cross(&sl.coords);
        if normal.norm() < 1e-12 * pl.coords.norm() * sl.coords.norm() {
            // P, S and the centre in a line: any plane through it; the one with the axis
            // the line is most perpendicular to.
            let axis = Vector3::ith(e1.iamin(), 1.0);
            normal = e1.cross(&axis);
        }
        let e2 = normal.cross(&e1).normalize();
        let polygon: Vec<Vector2<f64>> = (0..ELLIPSE_VERTICES)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / ELLIPSE_VERTICES as f64;
                let d = e1 * a.cos() + e2 * a.sin();
                let r = 1.0 / d.component_mul(&inv).norm();
                Vector2::new(a.cos(), a.sin()) * r
            })
            .collect();
        let to2 = |q: &Point3<f64>| Vector2::new(q.coords.dot(&e1), q.coords.dot(&e2));
        let (p, s) = (to2(pl), to2(sl));
        let lift = |m: &Vector2<f64>| e1 * m.x + e2 * m.y;
        let path = self.choose(
            &p,
            &s,
            [
                around_polygon(&p, &s, &polygon, 1.0),
                around_polygon(&p, &s, &polygon, -1.0),
            ],
            lift,
        );
        Some((
            Point3::from(lift(&path.t1)),
            Point3::from(lift(&path.t2)),
            path.arc,
        ))
    }
}

/// Whether the segment `a`–`b` passes strictly inside the unit sphere.
fn segment_cuts_unit_sphere(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    let d = b - a;
    let len2 = d.norm_squared();
    if len2 == 0.0 {
        return false;
    }
    let t = (-a.dot(&d) / len2).clamp(0.0, 1.0);
    (a + d * t).norm() < 1.0
}
