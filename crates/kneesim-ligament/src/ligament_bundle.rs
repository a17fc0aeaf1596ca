//! [`LigamentBundle`]: one ligament fibre bundle, its path and its force law.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{
    Blankevoort1991Ligament, KneeBody, KneeKinematics, LigamentTension, PathPoint, WrapHint,
    WrapSurface,
};

/// One bundle: a [`Blankevoort1991Ligament`] along an ordered path of points, each fixed in
/// one body, optionally over wrap surfaces (OpenSim's `Blankevoort1991Ligament` with its
/// `GeometryPath`). Its `group` names the structure it belongs to (`"PCL"`, `"MCL"` …) so
/// that results can be summed per structure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LigamentBundle {
    /// Bundle name (e.g. `"PCLpm1"`).
    pub name: String,
    /// Structure it belongs to (e.g. `"PCL"`).
    pub group: String,
    /// At least two points, from origin to insertion.
    pub path: Vec<PathPoint>,
    /// Indices into the set's wrap surfaces this path may wrap over, tried in order on each
    /// segment (the first that the straight segment enters wraps it).
    pub wraps: Vec<usize>,
    /// Force law, with the slack length resolved (m).
    pub law: Blankevoort1991Ligament,
}

/// A vertex of a bundle's current path: a path point or a tangent point on a wrap surface.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Vertex {
    body: KneeBody,
    at: Point3<f64>,
    /// Length along a wrap surface to the next vertex (on the same body), if this vertex
    /// starts an arc.
    arc_to_next: Option<f64>,
}

/// A force on one body at a point (N and m, world frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PointLoad {
    /// The body it acts on.
    pub body: KneeBody,
    /// Where it acts (m, world).
    pub point_m: Point3<f64>,
    /// The force (N, world).
    pub force_n: Vector3<f64>,
}

/// A bundle's state at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct BundleState {
    /// Path length (m).
    pub length_m: f64,
    /// Lengthening speed (m/s).
    pub lengthening_speed_m_s: f64,
    /// Strain and forces.
    pub tension: LigamentTension,
    /// Length of the path that lies on wrap surfaces (m); 0 for a straight path.
    pub wrapped_length_m: f64,
}

impl LigamentBundle {
    /// The current path's vertices in the world; `hints` (one per path segment, grown to
    /// fit) start each ellipsoid's geodesic from the last evaluation's path.
    fn vertices(
        &self,
        surfaces: &[WrapSurface],
        knee: &KneeKinematics,
        hints: &mut Vec<WrapHint>,
    ) -> Vec<Vertex> {
        if hints.len() < self.path.len() {
            hints.resize(self.path.len(), WrapHint::default());
        }
        let mut out = Vec::with_capacity(self.path.len() + 2);
        for (i, point) in self.path.iter().enumerate() {
            let at = point.world(knee);
            out.push(Vertex {
                body: point.body,
                at,
                arc_to_next: None,
            });
            let Some(next) = self.path.get(i + 1) else {
                break;
            };
            let next_at = next.world(knee);
            let hint = &mut hints[i];
            let wrapping = self
                .wraps
                .iter()
                .filter_map(|&w| surfaces.get(w))
                .find_map(|surface| {
                    surface
                        .wrap_from(&at, &next_at, knee, hint)
                        .map(|w| (surface.body, w))
                });
            if let Some((body, w)) = wrapping {
                out.push(Vertex {
                    body,
                    at: w.tangent_in,
                    arc_to_next: Some(w.arc_length_m),
                });
                out.push(Vertex {
                    body,
                    at: w.tangent_out,
                    arc_to_next: None,
                });
            }
        }
        out
    }

    /// Length (m) of the path with the bodies where `knee` has them.
    pub fn length_m(&self, surfaces: &[WrapSurface], knee: &KneeKinematics) -> f64 {
        let v = self.vertices(surfaces, knee, &mut Vec::new());
        v.windows(2)
            .map(|w| {
                w[0].arc_to_next
                    .unwrap_or_else(|| (w[1].at - w[0].at).norm())
            })
            .sum()
    }

    /// State and loads at `knee`: appends to `loads` the forces the tension puts on the
    /// bodies (at each straight segment's ends, along the segment; none between two points of
    /// one body, where they cancel), and returns length, speed and tension.
    ///
    /// The lengthening speed is Σ u·(v(B) − v(A)) over the straight segments A→B (u their
    /// unit directions, v the material velocities of their end points, tangent points moving
    /// with their surface's body): for a path that is locally shortest, the sliding of the
    /// tangent points over the surface changes the length only to second order.
    pub fn evaluate(
        &self,
        surfaces: &[WrapSurface],
        knee: &KneeKinematics,
        loads: &mut Vec<PointLoad>,
    ) -> BundleState {
        self.evaluate_from(surfaces, knee, loads, &mut Vec::new())
    }

    /// [`evaluate`](Self::evaluate) with each segment's ellipsoid geodesic started from its
    /// `hints` entry (the last evaluation's path; see [`WrapSurface::wrap_from`]) and the
    /// entries updated.
    pub fn evaluate_from(
        &self,
        surfaces: &[WrapSurface],
        knee: &KneeKinematics,
        loads: &mut Vec<PointLoad>,
        hints: &mut Vec<WrapHint>,
    ) -> BundleState {
        let v = self.vertices(surfaces, knee, hints);
        let (mut length, mut speed, mut wrapped) = (0.0, 0.0, 0.0);
        let mut segments: Vec<(usize, Vector3<f64>)> = Vec::with_capacity(v.len());
        for (k, w) in v.windows(2).enumerate() {
            if let Some(arc) = w[0].arc_to_next {
                length += arc;
                wrapped += arc;
                continue;
            }
            let d = w[1].at - w[0].at;
            let l = d.norm();
            length += l;
            if l <= f64::MIN_POSITIVE || w[0].body == w[1].body {
                continue;
            }
            let u = d / l;
            let va = knee.body(w[0].body).point_velocity(&w[0].at);
            let vb = knee.body(w[1].body).point_velocity(&w[1].at);
            speed += u.dot(&(vb - va));
            segments.push((k, u));
        }
        let tension = self.law.evaluate(length, speed);
        if tension.total_n > 0.0 {
            for (k, u) in segments {
                let f = u * tension.total_n;
                loads.push(PointLoad {
                    body: v[k].body,
                    point_m: v[k].at,
                    force_n: f,
                });
                loads.push(PointLoad {
                    body: v[k + 1].body,
                    point_m: v[k + 1].at,
                    force_n: -f,
                });
            }
        }
        BundleState {
            length_m: length,
            lengthening_speed_m_s: speed,
            tension,
            wrapped_length_m: wrapped,
        }
    }
}
