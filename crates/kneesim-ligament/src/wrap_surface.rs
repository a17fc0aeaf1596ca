//! [`WrapSurface`]: a frictionless cylinder or ellipsoid fixed in a body that ligament paths
//! wrap over (OpenSim's `WrapCylinder` and `WrapEllipsoid`).

use nalgebra::{Isometry3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ellipsoid_path::EllipsoidPath;
use crate::wrap_section::{around_circle, segment_cuts_circle};
use crate::{KneeBody, KneeKinematics, WrapHint};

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
/// - **Ellipsoid:** the shortest path over the surface, a geodesic between two tangent
///   lines. It starts from the path in the plane through `P`, `S` and the centre (exact when
///   that plane is a principal plane or the ellipsoid a sphere) and is found by shooting
///   the geodesic from a tangent point of `P` until its end's tangent line meets `S`
///   (Newton's method on two residuals, RK4 along the geodesic; lengths agree with an
///   independent taut-string minimisation within 1.3·10⁻⁷). Off the principal planes it is
///   shorter than the planar path (by 1.1 % in `tests/ellipsoid_wrap.rs`). Where the
///   iteration does not converge the planar path is kept. On `lenhart2015`'s nine
///   ellipsoid-wrapped bundles the lengths equal OpenSim 4.6's `WrapEllipsoid` within 0.8 µm.
///   It costs 10–15 µs per wrapped segment (`cargo bench --bench ligaments`).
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
        self.wrap_from(p, s, knee, &mut WrapHint::default())
    }

    /// [`wrap`](Self::wrap), an ellipsoid's geodesic started from `hint` (the path this
    /// segment took at the previous evaluation) instead of the planar path, and `hint` set to
    /// this evaluation's path. The result is the same shortest path to the solver's tolerance
    /// (10⁻⁹ of the largest radius), reached in fewer Newton iterations when the bodies have
    /// moved little.
    pub fn wrap_from(
        &self,
        p: &Point3<f64>,
        s: &Point3<f64>,
        knee: &KneeKinematics,
        hint: &mut WrapHint,
    ) -> Option<Wrapping> {
        let to_world = knee.body(self.body).pose * self.frame;
        let (pl, sl) = (
            to_world.inverse_transform_point(p),
            to_world.inverse_transform_point(s),
        );
        let (t1, t2, arc) = match self.shape {
            WrapShape::Cylinder { radius_m } => self.around_cylinder(&pl, &sl, radius_m)?,
            WrapShape::Ellipsoid { radii_m } => self.around_ellipsoid(&pl, &sl, radii_m, hint)?,
        };
        Some(Wrapping {
            tangent_in: to_world * t1,
            tangent_out: to_world * t2,
            arc_length_m: arc,
        })
    }

    /// Of the two ways round, the allowed one (the shorter if both or neither are), given
    /// each one's length and its arc's middle point (surface frame).
    fn choose<T>(
        &self,
        paths: [T; 2],
        length: impl Fn(&T) -> f64,
        middle: impl Fn(&T) -> Vector3<f64>,
    ) -> T {
        let [a, b] = paths;
        let (ok_a, ok_b) = (
            self.quadrant.allows(&middle(&a)),
            self.quadrant.allows(&middle(&b)),
        );
        if ok_a != ok_b {
            return if ok_a { a } else { b };
        }
        if length(&a) <= length(&b) { a } else { b }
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
            [
                around_circle(&p, &s, r, 1.0),
                around_circle(&p, &s, r, -1.0),
            ],
            |c| c.length(&p, &s),
            |c| Vector3::new(c.middle.x, c.middle.y, z_mid),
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
        hint: &mut WrapHint,
    ) -> Option<(Point3<f64>, Point3<f64>, f64)> {
        let last = hint.0.take();
        if radii.iter().any(|r| !(*r > 0.0)) {
            return None;
        }
        let radii = Vector3::from(radii);
        let (p, s) = (pl.coords, sl.coords);
        let (pu, su) = (p.component_div(&radii), s.component_div(&radii));
        if pu.norm() <= 1.0 || su.norm() <= 1.0 || !segment_cuts_unit_sphere(&pu, &su) {
            return None;
        }
        let planar = self.choose(
            EllipsoidPath::planar(&radii, &p, &s),
            |e| e.length(&p, &s),
            |e| e.middle,
        );
        // The geodesic, if it is no longer than the planar path (it is the shortest on that
        // side; 10⁻⁹ allows for the quadrature) and stays on the planar path's side: started
        // from the last evaluation's path where that lies on the same side (its middle near
        // the planar one's), else from the planar path.
        let acceptable = |g: &EllipsoidPath| {
            g.length(&p, &s) <= planar.length(&p, &s) * (1.0 + 1e-9)
                && (self.quadrant.allows(&g.middle) || !self.quadrant.allows(&planar.middle))
        };
        let near = 0.5 * radii.min();
        let warm = last
            .filter(|(l, _)| (l.middle - planar.middle).norm() < near)
            .and_then(|(l, j)| EllipsoidPath::geodesic_from(&radii, &p, &s, &l, j))
            .filter(|(g, _)| acceptable(g) && (g.middle - planar.middle).norm() < near);
        let geodesic = warm.or_else(|| {
            EllipsoidPath::geodesic_from(&radii, &p, &s, &planar, None)
                .filter(|(g, _)| acceptable(g))
        });
        hint.0 = geodesic;
        let path = geodesic.map_or(planar, |(g, _)| g);
        Some((Point3::from(path.t1), Point3::from(path.t2), path.arc))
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
