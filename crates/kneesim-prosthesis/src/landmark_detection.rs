//! Detecting landmarks on the component meshes, and merging them with manifest overrides.

use std::path::Path;

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

use crate::{Anthropometry, ComponentKind, LandmarkOverrides, Landmarks, ProsthesisError, Side};

/// Height of the tibial tuberosity below the dwell level (m).
pub const TUBEROSITY_DEPTH: f64 = 0.035;
/// Distance of the tuberosity in front of the insert's anterior edge (m).
pub const TUBEROSITY_ANTERIOR: f64 = 0.005;
/// Height of the quadriceps origin above the knee centre along the femoral axis (m).
///
/// The quadriceps path starts 60 mm above and 45 mm in front of the knee centre, where the
/// quadriceps tendon runs on the anterior distal femur; above it the muscle runs along the
/// femoral axis, a segment of constant length that, collinear with its own force, adds no
/// moment. From there the path wraps over the trochlear cylinder
/// ([`FemurLandmarks::quadriceps_wrap`](crate::FemurLandmarks)) to the patella's superior
/// pole, so in deep flexion the pull on the patella stays tangent to the trochlea. (A straight
/// spring from this point pulled the patella distally beyond ~105°, F_pt/F_q fell to 0.23 and
/// F_q reached 30 BW at 120°; one from the femoral shaft, 200 mm up, passed through the femoral
/// component beyond ~60°: `docs/notes/squat-simulation.md`.)
pub const QUADRICEPS_ORIGIN_HEIGHT: f64 = 0.060;
/// Anterior offset of the quadriceps origin from the knee centre (m); see
/// [`QUADRICEPS_ORIGIN_HEIGHT`].
pub const QUADRICEPS_ORIGIN_ANTERIOR: f64 = 0.045;
/// Distance of each patellar pole from the patellar centre along its superior axis (m): half
/// of a 44 mm patella.
pub const PATELLA_POLE_DISTANCE: f64 = 0.022;
/// How far the quadriceps tendon's line of action lies outside the trochlear surface (m): half
/// of a tendon about 7 mm thick, an assumed typical adult value (give
/// `quadriceps_wrap_radius` in the manifest to change it). The wrap cylinder's radius is the
/// trochlear groove's fitted radius plus this.
pub const QUADRICEPS_TENDON_HALF_THICKNESS: f64 = 0.0035;
/// Depth of the patellar centre in front of the button's base (m): half of a 12 mm bone.
pub const PATELLA_CENTRE_DEPTH: f64 = 0.006;

/// Triangles of `mesh` as (centroid, unit normal, area).
pub(crate) fn facets(mesh: &SurfaceMesh) -> Vec<(Point3<f64>, Vector3<f64>, f64)> {
    (0..mesh.triangle_count())
        .filter_map(|i| {
            let an = mesh.triangle_area_normal(i);
            let a = an.norm();
            (a > 0.0).then(|| (mesh.triangle_centroid(i), an / a, 0.5 * a))
        })
        .collect()
}

/// Area-weighted centroid of the facets selected by `keep` that lie within `band` of the
/// extreme value of `key` (minimum).
pub(crate) fn extreme_patch(
    f: &[(Point3<f64>, Vector3<f64>, f64)],
    keep: impl Fn(&Point3<f64>, &Vector3<f64>) -> bool,
    key: impl Fn(&Point3<f64>) -> f64,
    band: f64,
) -> Option<Point3<f64>> {
    let sel: Vec<_> = f.iter().filter(|(c, n, _)| keep(c, n)).collect();
    let min = sel
        .iter()
        .map(|(c, _, _)| key(c))
        .fold(f64::INFINITY, f64::min);
    let (mut acc, mut w) = (Vector3::zeros(), 0.0);
    for (c, _, a) in sel.iter().filter(|(c, _, _)| key(c) <= min + band) {
        acc += c.coords * *a;
        w += a;
    }
    (w > 0.0).then(|| Point3::from(acc / w))
}

/// Converts a manifest coordinate of a component (file units and frame, the component STL's
/// coordinates) to the model frame (m): the component's placement, then units and frame.
pub type ToModel<'a> = &'a dyn Fn(ComponentKind, [f64; 3]) -> Point3<f64>;

/// What landmark detection needs besides the meshes.
pub struct LandmarkInputs<'a> {
    /// Leg side (which side of the tibial mid-plane is medial).
    pub side: Side,
    /// Segment lengths (hip and ankle).
    pub anthropometry: &'a Anthropometry,
    /// Landmarks given in the manifest (they replace detected ones).
    pub overrides: &'a LandmarkOverrides,
    /// Manifest coordinates to the model frame.
    pub to_model: ToModel<'a>,
    /// The file named in errors.
    pub path: &'a Path,
    /// The tibia's own superior axis in the model frame (unit): `y`, turned by the tibia's
    /// `[placement.tibia]` rotation. Dwell points are the lowest points along it.
    pub tibia_up: Vector3<f64>,
}

impl LandmarkInputs<'_> {
    pub(crate) fn err(
        &self,
        component: &'static str,
        landmark: &'static str,
        reason: &str,
    ) -> ProsthesisError {
        ProsthesisError::Landmark {
            path: self.path.to_path_buf(),
            component,
            landmark,
            reason: reason.into(),
        }
    }

    pub(crate) fn pick(&self, kind: ComponentKind, o: Option<[f64; 3]>) -> Option<Point3<f64>> {
        o.map(|p| (self.to_model)(kind, p))
    }
}

/// Vertices on the mesh's boundary (edges used by one triangle): empty for a closed mesh.
pub(crate) fn boundary_vertices(mesh: &SurfaceMesh) -> std::collections::HashSet<u32> {
    let mut count: std::collections::HashMap<(u32, u32), u32> = std::collections::HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    count
        .into_iter()
        .filter(|(_, n)| *n == 1)
        .flat_map(|((a, b), _)| [a, b])
        .collect()
}

/// Detects every landmark not given in `inputs.overrides` and returns the full set (m, model
/// frame): [`LandmarkInputs::tibia`], then [`LandmarkInputs::femur`] (which needs the tibial
/// mid-plane), then [`LandmarkInputs::patella`].
///
/// Detection (all on the repaired meshes):
/// - tibial mid-plane: the centre of the tibia's bounding box in x; medial is the side given
///   by `side`;
/// - dwell points: per side, the area-weighted centroid of the upward-facing tibial facets
///   (n_y > 0.9) within 0.3 mm of the lowest one;
/// - condyles: per side, the same for downward-facing femoral facets (most distal points);
/// - condyle centres: a least-squares circle ([`CircleFit`](crate::CircleFit)) in the sagittal plane through the
///   femoral facets within 1.5 mm of the condyle's x whose normals are within ±20° of distal;
/// - trochlear groove: the most exactly anterior-facing femoral facet within 2 mm of the
///   mid-plane;
/// - quadriceps wrap: the trochlear cylinder (`trochlear_cylinder`: a sagittal circle through the
///   outward femoral facets near the mid-plane facing between anterior and distal);
/// - epicondyles: the femur's medio-lateral extremes at the condyle-centre height;
/// - patella: base = the facets facing most anterior; dome apex = the vertex farthest along
///   minus the base normal; centre [`PATELLA_CENTRE_DEPTH`] in front of the base; poles ±[`PATELLA_POLE_DISTANCE`]
///   along the superior axis projected onto the base plane;
/// - tuberosity, ligament insertions, quadriceps origin: fixed offsets documented on the
///   constants of this module; hip and ankle: one segment length along ±y from the knee centre
///   and the plateau centre.
pub fn resolve_landmarks(
    femur: &SurfaceMesh,
    tibia: &SurfaceMesh,
    patella: &SurfaceMesh,
    inputs: &LandmarkInputs<'_>,
) -> Result<Landmarks, ProsthesisError> {
    let tibia_lm = inputs.tibia(tibia)?;
    let femur_lm = inputs.femur(femur, inputs.mid_plane(tibia)?)?;
    let patella_lm = inputs.patella(patella)?;
    Ok(Landmarks {
        femur: femur_lm,
        tibia: tibia_lm,
        patella: patella_lm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FemurLandmarks, GeneratedPatella};

    fn with_inputs<R>(f: impl FnOnce(&LandmarkInputs<'_>) -> R) -> R {
        let anthropometry = Anthropometry::default();
        let overrides = LandmarkOverrides::default();
        let to_model = |_: ComponentKind, p: [f64; 3]| Point3::from(p);
        f(&LandmarkInputs {
            side: Side::Right,
            anthropometry: &anthropometry,
            overrides: &overrides,
            to_model: &to_model,
            path: Path::new("test.toml"),
            tibia_up: Vector3::y(),
        })
    }

    #[test]
    fn an_open_dome_gets_the_landmarks_of_the_closed_button() {
        // A default dome facing straight back (groove straight in front of the knee centre).
        let p = Point3::origin;
        let femur = FemurLandmarks {
            medial_condyle: p(),
            lateral_condyle: p(),
            medial_condyle_centre: Point3::new(0.02, 0.0, 0.0),
            lateral_condyle_centre: Point3::new(-0.02, 0.0, 0.0),
            trochlear_groove: Point3::new(0.0, 0.0, 0.03),
            quadriceps_origin: p(),
            quadriceps_wrap: crate::WrapCylinder::none(),
            medial_epicondyle: p(),
            lateral_epicondyle: p(),
            hip: p(),
        };
        let button = GeneratedPatella::default().build(&femur).unwrap();
        let closed = &button.mesh;
        let open = closed.filter_triangles(|i| closed.triangle_unit_normal(i).z < 0.5);
        assert!(open.triangle_count() < closed.triangle_count() && !open.is_closed());
        let exact = button.landmarks;
        for mesh in [closed, &open] {
            let lm = with_inputs(|i| i.patella(mesh)).unwrap();
            for (a, b) in [
                (lm.superior_pole, exact.superior_pole),
                (lm.inferior_pole, exact.inferior_pole),
                (lm.dome_apex, exact.dome_apex),
            ] {
                assert!((a - b).norm() < 1e-9, "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn a_surface_lowest_at_its_edge_has_no_dwell_point() {
        // An open plateau falling away to both sides, y = −0.1·|x|: its lowest points are on
        // its medio-lateral edges, not in a dish.
        let (n, w) = (12, 0.03);
        let mut mesh = SurfaceMesh::default();
        for i in 0..=n {
            for k in 0..=n {
                let x = -w + 2.0 * w * i as f64 / n as f64;
                let z = -0.02 + 0.04 * k as f64 / n as f64;
                mesh.vertices.push(Point3::new(x, -0.1 * x.abs(), z));
            }
        }
        let id = |i: usize, k: usize| (i * (n + 1) + k) as u32;
        for i in 0..n {
            for k in 0..n {
                mesh.triangles.push([id(i, k), id(i, k + 1), id(i + 1, k)]);
                mesh.triangles
                    .push([id(i + 1, k), id(i, k + 1), id(i + 1, k + 1)]);
            }
        }
        assert!(mesh.triangle_unit_normal(0).y > 0.9, "normals point up");
        let e = with_inputs(|i| i.tibia(&mesh)).unwrap_err().to_string();
        assert!(
            e.contains("medial_dwell") && e.contains("edge of the open surface"),
            "{e}"
        );
        assert!(
            e.contains("[landmarks.tibia]") && e.contains("medial_dwell = [x, y, z]"),
            "{e}"
        );
    }
}
