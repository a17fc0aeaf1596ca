//! Detecting landmarks on the component meshes, and merging them with manifest overrides.

use std::path::Path;

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector2, Vector3};

use crate::{
    Anthropometry, CircleFit, ComponentKind, FemurLandmarks, LandmarkOverrides, Landmarks,
    PatellaLandmarks, ProsthesisError, Side, TibiaLandmarks, WrapCylinder,
};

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
fn facets(mesh: &SurfaceMesh) -> Vec<(Point3<f64>, Vector3<f64>, f64)> {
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
fn extreme_patch(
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
    fn err(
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

    fn pick(&self, kind: ComponentKind, o: Option<[f64; 3]>) -> Option<Point3<f64>> {
        o.map(|p| (self.to_model)(kind, p))
    }

    /// The tibial sagittal mid-plane (x of the tibia's bounding-box centre, m) and the
    /// bounding box.
    fn tibia_box(&self, tibia: &SurfaceMesh) -> Result<kneesim_mesh::Aabb, ProsthesisError> {
        tibia
            .aabb()
            .ok_or_else(|| self.err("tibia", "medial_dwell", "empty mesh"))
    }

    /// Femur landmarks (m, model frame); `mid` is the tibial mid-plane's x.
    pub fn femur(&self, femur: &SurfaceMesh, mid: f64) -> Result<FemurLandmarks, ProsthesisError> {
        let ff = facets(femur);
        let fbox = femur
            .aabb()
            .ok_or_else(|| self.err("femur", "medial_condyle", "empty mesh"))?;
        let ms = self.side.medial_sign();
        let o = &self.overrides.femur;
        let pick = |v| self.pick(ComponentKind::Femur, v);
        let medial_condyle =
            self.femoral_condyle(&ff, mid, ms, o.medial_condyle, "medial_condyle")?;
        let lateral_condyle =
            self.femoral_condyle(&ff, mid, -ms, o.lateral_condyle, "lateral_condyle")?;
        let medial_condyle_centre = self.condyle_centre_of(
            &ff,
            medial_condyle,
            o.medial_condyle_centre,
            "medial_condyle_centre",
        )?;
        let lateral_condyle_centre = self.condyle_centre_of(
            &ff,
            lateral_condyle,
            o.lateral_condyle_centre,
            "lateral_condyle_centre",
        )?;
        let knee = nalgebra::center(&medial_condyle_centre, &lateral_condyle_centre);
        let trochlear_groove = self.trochlear_groove(&ff, mid, o.trochlear_groove)?;
        let epicondyle = |s: f64, c: Point3<f64>| {
            Point3::new(if s > 0.0 { fbox.max.x } else { fbox.min.x }, c.y, c.z)
        };
        let quadriceps_wrap = self.quadriceps_wrap(&ff, mid, knee)?;
        Ok(FemurLandmarks {
            medial_condyle,
            lateral_condyle,
            medial_condyle_centre,
            lateral_condyle_centre,
            trochlear_groove,
            quadriceps_origin: pick(o.quadriceps_origin).unwrap_or(
                knee + Vector3::new(0.0, QUADRICEPS_ORIGIN_HEIGHT, QUADRICEPS_ORIGIN_ANTERIOR),
            ),
            quadriceps_wrap,
            medial_epicondyle: pick(o.medial_epicondyle)
                .unwrap_or(epicondyle(ms, medial_condyle_centre)),
            lateral_epicondyle: pick(o.lateral_epicondyle)
                .unwrap_or(epicondyle(-ms, lateral_condyle_centre)),
            hip: pick(o.hip).unwrap_or(knee + Vector3::y() * self.anthropometry.femur_length),
        })
    }

    /// The distal point of the femoral condyle on side `s` of the tibial mid-plane `x = mid`
    /// (`s` > 0 towards +x; m, model frame): the manifest's point, or the lowest patch of
    /// downward-facing facets there.
    fn femoral_condyle(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        mid: f64,
        s: f64,
        given: Option<[f64; 3]>,
        name: &'static str,
    ) -> Result<Point3<f64>, ProsthesisError> {
        self.pick(ComponentKind::Femur, given)
            .or_else(|| {
                extreme_patch(
                    ff,
                    |c, n| n.y < -0.9 && (c.x - mid) * s > 0.0,
                    |c| c.y,
                    3e-4,
                )
            })
            .ok_or_else(|| {
                self.err(
                    "femur",
                    name,
                    "no downward-facing facet on that side of the tibial mid-plane",
                )
            })
    }

    /// The centre of the sagittal circle of the condyle through its distal point `p` (m,
    /// model frame): the manifest's point, or [`condyle_centre`] fitted to the distal facets.
    fn condyle_centre_of(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        p: Point3<f64>,
        given: Option<[f64; 3]>,
        name: &'static str,
    ) -> Result<Point3<f64>, ProsthesisError> {
        match self.pick(ComponentKind::Femur, given) {
            Some(c) => Ok(c),
            None => condyle_centre(ff, p).ok_or_else(|| {
                self.err(
                    "femur",
                    name,
                    "too few distal facets to fit the sagittal condyle circle",
                )
            }),
        }
    }

    /// The deepest point of the trochlear groove (m, model frame): the manifest's point, or
    /// the most anterior-facing facet within 2 mm of the mid-plane `x = mid`.
    fn trochlear_groove(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        mid: f64,
        given: Option<[f64; 3]>,
    ) -> Result<Point3<f64>, ProsthesisError> {
        match self.pick(ComponentKind::Femur, given) {
            Some(p) => Ok(p),
            None => ff
                .iter()
                .filter(|(c, n, _)| (c.x - mid).abs() < 2e-3 && n.z > 0.9)
                .max_by(|a, b| a.1.z.total_cmp(&b.1.z))
                .map(|(c, _, _)| *c)
                .ok_or_else(|| {
                    self.err(
                        "femur",
                        "trochlear_groove",
                        "no anterior-facing facet near the mid-plane",
                    )
                }),
        }
    }

    /// The quadriceps wrap cylinder (m, model frame): the manifest's
    /// `quadriceps_wrap_centre`/`quadriceps_wrap_radius` (both or neither), or
    /// [`trochlear_cylinder`] fitted to the femur.
    fn quadriceps_wrap(
        &self,
        ff: &[(Point3<f64>, Vector3<f64>, f64)],
        mid: f64,
        knee: Point3<f64>,
    ) -> Result<WrapCylinder, ProsthesisError> {
        let o = &self.overrides.femur;
        match (o.quadriceps_wrap_centre, o.quadriceps_wrap_radius) {
            (Some(c), Some(r)) if r.is_finite() && r >= 0.0 => {
                let centre = (self.to_model)(ComponentKind::Femur, c);
                // The model frame differs from the file's by a rigid motion and a scale.
                let rim = (self.to_model)(ComponentKind::Femur, [c[0] + r, c[1], c[2]]);
                Ok(WrapCylinder::new(centre, (rim - centre).norm()))
            }
            (None, None) => trochlear_cylinder(ff, mid, knee).ok_or_else(|| {
                self.err(
                    "femur",
                    "quadriceps_wrap_centre",
                    "too few anterior-distal facets near the mid-plane to fit the trochlear \
                     groove; give quadriceps_wrap_centre and quadriceps_wrap_radius (radius 0 \
                     for a straight quadriceps)",
                )
            }),
            _ => Err(self.err(
                "femur",
                "quadriceps_wrap_radius",
                "give quadriceps_wrap_centre and quadriceps_wrap_radius together (the radius \
                 finite and ≥ 0)",
            )),
        }
    }

    /// Tibia landmarks (m, model frame).
    pub fn tibia(&self, tibia: &SurfaceMesh) -> Result<TibiaLandmarks, ProsthesisError> {
        let tbox = self.tibia_box(tibia)?;
        let mid = tbox.center().x;
        let ms = self.side.medial_sign();
        let o = &self.overrides.tibia;
        let pick = |v| self.pick(ComponentKind::Tibia, v);
        let up = self.tibia_up;
        let boundary = boundary_vertices(tibia);
        let dwell = |s: f64, given: Option<[f64; 3]>, name: &'static str| {
            if let Some(p) = pick(given) {
                return Ok(p);
            }
            let on_side =
                |c: &Point3<f64>, n: &Vector3<f64>| n.dot(&up) > 0.9 && (c.x - mid) * s > 0.0;
            let Some(lowest) = lowest_patch(tibia, &on_side, &up, 3e-4) else {
                return Err(self.err(
                    "tibia",
                    name,
                    "no upward-facing facet on that side of the mid-plane",
                ));
            };
            if !boundary.is_empty() && patch_on_boundary(tibia, &on_side, &up, 3e-4, &boundary) {
                return Err(self.err(
                    "tibia",
                    name,
                    "the lowest upward-facing point on that side lies on the edge of the open surface, so it is not the bottom of a dish (the insert may be cut off there, or tilted in the file)",
                ));
            }
            Ok(lowest)
        };
        let medial_dwell = dwell(ms, o.medial_dwell, "medial_dwell")?;
        let lateral_dwell = dwell(-ms, o.lateral_dwell, "lateral_dwell")?;
        let plateau = nalgebra::center(&medial_dwell, &lateral_dwell);
        let half_width = 0.5 * tbox.extent().x;
        Ok(TibiaLandmarks {
            medial_dwell,
            lateral_dwell,
            tuberosity: pick(o.tuberosity).unwrap_or(Point3::new(
                mid,
                plateau.y - TUBEROSITY_DEPTH,
                tbox.max.z + TUBEROSITY_ANTERIOR,
            )),
            mcl_insertion: pick(o.mcl_insertion).unwrap_or(Point3::new(
                mid + ms * (half_width - 0.004),
                plateau.y - 0.055,
                tbox.center().z + 0.005,
            )),
            lcl_insertion: pick(o.lcl_insertion).unwrap_or(Point3::new(
                mid - ms * (half_width + 0.002),
                plateau.y - 0.025,
                tbox.center().z - 0.012,
            )),
            ankle: pick(o.ankle)
                .unwrap_or(plateau - Vector3::y() * self.anthropometry.tibia_length),
        })
    }

    /// Patella landmarks (m, model frame).
    pub fn patella(&self, patella: &SurfaceMesh) -> Result<PatellaLandmarks, ProsthesisError> {
        let o = &self.overrides.patella;
        let pick = |v| self.pick(ComponentKind::Patella, v);
        let pf = facets(patella);
        let mut base = extreme_patch(&pf, |_, n| n.z > 0.5, |c| -c.z, 1e-3);
        let mut base_normal = {
            let (mut acc, mut w) = (Vector3::zeros(), 0.0);
            for (_, n, a) in pf.iter().filter(|(_, n, _)| n.z > 0.5) {
                acc += n * *a;
                w += a;
            }
            (w > 0.0).then(|| acc.normalize())
        };
        if base.is_none() {
            // An open dome (the articular surface only): the base plane is the rim's,
            // perpendicular to the dome's axis.
            if let Some((b, n)) = open_dome_base(patella, &pf) {
                (base, base_normal) = (Some(b), Some(n));
            }
        }
        // The apex is the point farthest along the dome axis (opposite the base normal).
        let axis = base_normal.map_or(-Vector3::z(), |n| -n);
        let dome_apex = match pick(o.dome_apex) {
            Some(p) => p,
            None => patella
                .vertices
                .iter()
                .copied()
                .max_by(|a, b| a.coords.dot(&axis).total_cmp(&b.coords.dot(&axis)))
                .ok_or_else(|| self.err("patella", "dome_apex", "empty mesh"))?,
        };
        let axes = base.zip(base_normal).map(|(b, n)| {
            let sup = (Vector3::y() - n * n.y).normalize();
            (b + n * PATELLA_CENTRE_DEPTH, sup)
        });
        let pole = |given: Option<[f64; 3]>, sign: f64, name: &'static str| {
            pick(given)
                .or_else(|| axes.map(|(c, sup)| c + sup * (sign * PATELLA_POLE_DISTANCE)))
                .ok_or_else(|| {
                    self.err(
                        "patella",
                        name,
                        "the patellar mesh has no anterior-facing base and is not an open dome facing posteriorly (its mean normal must point at the femur, its rim bound it)",
                    )
                })
        };
        let superior_pole = pole(o.superior_pole, 1.0, "superior_pole")?;
        let inferior_pole = pole(o.inferior_pole, -1.0, "inferior_pole")?;
        Ok(PatellaLandmarks {
            superior_pole,
            inferior_pole,
            quadriceps_attachment: pick(o.quadriceps_attachment).unwrap_or(superior_pole),
            tendon_attachment: pick(o.tendon_attachment).unwrap_or(inferior_pole),
            dome_apex,
        })
    }

    /// The tibial mid-plane's x (m): the centre of the tibia's bounding box.
    pub fn mid_plane(&self, tibia: &SurfaceMesh) -> Result<f64, ProsthesisError> {
        Ok(self.tibia_box(tibia)?.center().x)
    }
}

/// Base of an open patellar dome (no base facets): the dome axis is the area-weighted mean
/// of the outward normals (towards the femur); the base plane is perpendicular to it through
/// the rim (boundary vertices), its centre the rim's centroid projected onto the axis through
/// the apex. Returns the base centre and the base normal (minus the axis, facing anterior);
/// `None` for a closed mesh, a dome not facing posteriorly, or no rim.
fn open_dome_base(
    patella: &SurfaceMesh,
    pf: &[(Point3<f64>, Vector3<f64>, f64)],
) -> Option<(Point3<f64>, Vector3<f64>)> {
    let mean: Vector3<f64> = pf.iter().map(|(_, n, a)| n * *a).sum();
    let axis = mean.try_normalize(1e-12)?;
    if !(axis.z < -0.5) {
        return None;
    }
    let rim = boundary_vertices(patella);
    if rim.is_empty() {
        return None;
    }
    let rim_centre = rim
        .iter()
        .map(|&v| patella.vertices[v as usize].coords)
        .sum::<Vector3<f64>>()
        / rim.len() as f64;
    let apex = patella
        .vertices
        .iter()
        .max_by(|a, b| a.coords.dot(&axis).total_cmp(&b.coords.dot(&axis)))?;
    let depth = (apex.coords - rim_centre).dot(&axis);
    Some((apex - axis * depth, -axis))
}

/// Vertices on the mesh's boundary (edges used by one triangle): empty for a closed mesh.
fn boundary_vertices(mesh: &SurfaceMesh) -> std::collections::HashSet<u32> {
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

/// The area-weighted centroid of the facets selected by `keep` within `band` of the lowest
/// one along `up` ([`extreme_patch`] with key `c·up`).
fn lowest_patch(
    mesh: &SurfaceMesh,
    keep: &dyn Fn(&Point3<f64>, &Vector3<f64>) -> bool,
    up: &Vector3<f64>,
    band: f64,
) -> Option<Point3<f64>> {
    let f = facets(mesh);
    extreme_patch(&f, |c, n| keep(c, n), |c| c.coords.dot(up), band)
}

/// Whether a facet of the lowest patch (as [`lowest_patch`]) has a vertex on the mesh
/// boundary.
fn patch_on_boundary(
    mesh: &SurfaceMesh,
    keep: &dyn Fn(&Point3<f64>, &Vector3<f64>) -> bool,
    up: &Vector3<f64>,
    band: f64,
    boundary: &std::collections::HashSet<u32>,
) -> bool {
    let sel: Vec<(usize, f64)> = (0..mesh.triangle_count())
        .filter_map(|i| {
            let an = mesh.triangle_area_normal(i);
            let n = an.try_normalize(0.0)?;
            let c = mesh.triangle_centroid(i);
            keep(&c, &n).then(|| (i, c.coords.dot(up)))
        })
        .collect();
    let min = sel.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    sel.iter()
        .filter(|s| s.1 <= min + band)
        .any(|(i, _)| mesh.triangles[*i].iter().any(|v| boundary.contains(v)))
}

/// Centre of the least-squares sagittal circle ([`CircleFit`]) through the femoral facets
/// within 1.5 mm of the condyle's x whose normals are within ±20° of distal.
fn condyle_centre(ff: &[(Point3<f64>, Vector3<f64>, f64)], p: Point3<f64>) -> Option<Point3<f64>> {
    let pts: Vec<Vector2<f64>> = ff
        .iter()
        .filter(|(c, n, _)| {
            let theta = (-n.z).atan2(-n.y);
            (c.x - p.x).abs() < 1.5e-3 && n.x.abs() < 0.3 && theta.abs() < 20f64.to_radians()
        })
        .map(|(c, _, _)| Vector2::new(c.y, c.z))
        .collect();
    let fit = CircleFit::fit(&pts)?;
    Some(Point3::new(p.x, fit.centre.x, fit.centre.y))
}

/// The cylinder the quadriceps wraps over (axis along x): a least-squares circle
/// ([`CircleFit`]) in the sagittal plane through the outward-facing femoral facets within
/// 3 mm of the mid-plane `mid` whose normals lie between anterior and distal (the trochlear
/// groove from the flange to the distal femur, the patella's track from extension to deep
/// flexion), its radius enlarged by [`QUADRICEPS_TENDON_HALF_THICKNESS`] so that the cylinder
/// carries the tendon's line of action. `knee` tells outward from inward (bone-side) facets. `None` with fewer than eight
/// such facets or a fit whose centre is more than 30 mm from the knee centre.
fn trochlear_cylinder(
    ff: &[(Point3<f64>, Vector3<f64>, f64)],
    mid: f64,
    knee: Point3<f64>,
) -> Option<WrapCylinder> {
    let pts: Vec<Vector2<f64>> = ff
        .iter()
        .filter(|(c, n, _)| {
            (c.x - mid).abs() < 3e-3
                && n.z > -0.1
                && n.y < 0.1
                && n.x.abs() < 0.5
                && (c - knee).dot(n) > 0.0
        })
        .map(|(c, _, _)| Vector2::new(c.y, c.z))
        .collect();
    if pts.len() < 8 {
        return None;
    }
    let fit = CircleFit::fit(&pts)?;
    let centre = Point3::new(mid, fit.centre.x, fit.centre.y);
    ((centre - knee).norm() < 0.03)
        .then(|| WrapCylinder::new(centre, fit.radius + QUADRICEPS_TENDON_HALF_THICKNESS))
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
/// - condyle centres: a least-squares circle ([`CircleFit`]) in the sagittal plane through the
///   femoral facets within 1.5 mm of the condyle's x whose normals are within ±20° of distal;
/// - trochlear groove: the most exactly anterior-facing femoral facet within 2 mm of the
///   mid-plane;
/// - quadriceps wrap: [`trochlear_cylinder`];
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
    use crate::GeneratedPatella;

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
