//! [`ContactSurfaces`]: the articular surfaces of a prosthesis, cropped and split into one
//! mesh per condyle and compartment, ready to become colliders.

use kneesim_mesh::{Aabb, SurfaceMesh};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{Compartment, Prosthesis, Side};

/// How the articular surfaces are cut out of the component meshes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CropSettings {
    /// Keep only articular triangles (true) or the whole component meshes (false). (default: `true`)
    pub crop: bool,
    /// Femur: keep triangles whose normal points away from the flexion axis by at least this
    /// cosine (drops the bone side, side walls and end caps). (default: 0.2)
    pub femur_min_cos: f64,
    /// Tibia: keep triangles whose normal has at least this upward (y) component. (default: 0.2)
    pub tibia_min_up: f64,
    /// Patella: keep triangles whose normal has at least this component along the dome axis. (default: 0.2)
    pub patella_min_cos: f64,
    /// A tibial or femoral shell that straddles the mid-plane and is narrower than this
    /// fraction of the component's width is intercondylar (post, cam) rather than split. (default: 0.4)
    pub intercondylar_width_fraction: f64,
}

impl Default for CropSettings {
    fn default() -> Self {
        Self {
            crop: true,
            femur_min_cos: 0.2,
            tibia_min_up: 0.2,
            patella_min_cos: 0.2,
            intercondylar_width_fraction: 0.4,
        }
    }
}

/// Articular surfaces (m, model frame): the femoral condyles and tibial compartments split at
/// the tibial sagittal mid-plane so medial and lateral contacts are separate collider pairs,
/// intercondylar parts (cam, post) on their own, and the patellar dome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactSurfaces {
    /// Medial half of the femoral component (condyle and its side of the trochlea).
    pub femur_medial: SurfaceMesh,
    /// Lateral half of the femoral component.
    pub femur_lateral: SurfaceMesh,
    /// Femoral cam (posterior-stabilised designs); empty otherwise.
    pub femur_intercondylar: SurfaceMesh,
    /// Medial tibial compartment.
    pub tibia_medial: SurfaceMesh,
    /// Lateral tibial compartment.
    pub tibia_lateral: SurfaceMesh,
    /// Tibial post; empty otherwise.
    pub tibia_intercondylar: SurfaceMesh,
    /// Patellar articular dome.
    pub patella: SurfaceMesh,
}

/// Whether a triangle (centroid, unit normal) is articular.
type TriangleTest<'a> = dyn Fn(Point3<f64>, Vector3<f64>) -> bool + 'a;
/// Whether a triangle (unit normal) of an intercondylar shell (bounding box) is kept whatever
/// [`TriangleTest`] says.
type ShellTest<'a> = dyn Fn(&Aabb, Vector3<f64>) -> bool + 'a;

/// Splits `shells` at the mid-plane `x = mid` into medial, lateral and intercondylar surfaces:
/// a shell straddling the mid-plane and narrower than `width_fraction` of all of them is
/// intercondylar and keeps the triangles `keep` or `whole` accept; the others are split by
/// triangle centroid and keep the triangles `keep` accepts.
fn split_shells(
    shells: &[SurfaceMesh],
    mid: f64,
    side: Side,
    width_fraction: f64,
    keep: &TriangleTest,
    whole: &ShellTest,
) -> (SurfaceMesh, SurfaceMesh, SurfaceMesh) {
    let (lo, hi) = shells
        .iter()
        .filter_map(|m| m.aabb())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, b| {
            (a.0.min(b.min.x), a.1.max(b.max.x))
        });
    let width = hi - lo;
    let (mut med, mut lat, mut inter) = (
        SurfaceMesh::default(),
        SurfaceMesh::default(),
        SurfaceMesh::default(),
    );
    for shell in shells {
        let Some(b) = shell.aabb() else { continue };
        let straddles = b.min.x < mid && b.max.x > mid;
        let narrow = b.extent().x < width_fraction * width;
        let normal = |i: usize| shell.triangle_area_normal(i).try_normalize(0.0);
        let kept = |i: usize| normal(i).is_some_and(|n| keep(shell.triangle_centroid(i), n));
        if straddles && narrow {
            inter.append(
                &shell.filter_triangles(|i| normal(i).is_some_and(|n| whole(&b, n)) || kept(i)),
            );
            continue;
        }
        let medial = |i: usize| side.is_medial(shell.triangle_centroid(i).x - mid);
        med.append(&shell.filter_triangles(|i| kept(i) && medial(i)));
        lat.append(&shell.filter_triangles(|i| kept(i) && !medial(i)));
    }
    (med, lat, inter)
}

impl ContactSurfaces {
    /// Cuts the surfaces out of a loaded prosthesis.
    pub fn new(p: &Prosthesis, s: &CropSettings) -> Self {
        let lm = &p.landmarks;
        let mid = lm.tibia.plateau_centre().x;
        let axis_point = lm.femur.knee_centre();
        let femur_keep = |c: Point3<f64>, n: Vector3<f64>| {
            let mut radial = c - axis_point;
            radial.x = 0.0;
            !s.crop
                || radial
                    .try_normalize(1e-12)
                    .is_some_and(|r| n.dot(&r) >= s.femur_min_cos)
        };
        let tibia_keep = |_: Point3<f64>, n: Vector3<f64>| !s.crop || n.y >= s.tibia_min_up;
        let dome_axis = {
            let apex = lm.patella.dome_apex;
            let centre = p.patella.mesh.aabb().map_or(apex, |b| b.center());
            (apex - centre)
                .try_normalize(1e-12)
                .unwrap_or(-Vector3::z())
        };
        let patella_keep =
            |_: Point3<f64>, n: Vector3<f64>| !s.crop || n.dot(&dome_axis) >= s.patella_min_cos;

        // A cam's and a post's working faces look along the tibia's antero-posterior axis, not
        // away from the flexion axis or upwards, so the crop above would drop them: a post
        // keeps every triangle not facing down, a cam (an intercondylar femoral part wholly
        // behind the knee centre) every triangle.
        let femur_whole = |b: &Aabb, _: Vector3<f64>| !s.crop || b.max.z < axis_point.z;
        let tibia_whole = |_: &Aabb, n: Vector3<f64>| !s.crop || n.y > -s.tibia_min_up;
        let split = |shells: &[SurfaceMesh], keep: &TriangleTest, whole: &ShellTest| {
            split_shells(
                shells,
                mid,
                p.side,
                s.intercondylar_width_fraction,
                keep,
                whole,
            )
        };
        let (femur_medial, femur_lateral, femur_intercondylar) =
            split(&p.femur.shells, &femur_keep, &femur_whole);
        let (tibia_medial, tibia_lateral, tibia_intercondylar) =
            split(&p.tibia.shells, &tibia_keep, &tibia_whole);
        let patella = p.patella.mesh.filter_triangles(|i| {
            let an = p.patella.mesh.triangle_area_normal(i);
            an.try_normalize(0.0)
                .is_some_and(|n| patella_keep(p.patella.mesh.triangle_centroid(i), n))
        });
        Self {
            femur_medial,
            femur_lateral,
            femur_intercondylar,
            tibia_medial,
            tibia_lateral,
            tibia_intercondylar,
            patella,
        }
    }

    /// Femoral surface of a compartment.
    pub fn femur(&self, c: Compartment) -> &SurfaceMesh {
        match c {
            Compartment::Medial => &self.femur_medial,
            Compartment::Lateral => &self.femur_lateral,
        }
    }

    /// Tibial surface of a compartment.
    pub fn tibia(&self, c: Compartment) -> &SurfaceMesh {
        match c {
            Compartment::Medial => &self.tibia_medial,
            Compartment::Lateral => &self.tibia_lateral,
        }
    }

    /// The whole femoral articular surface (both halves and the cam).
    pub fn femur_all(&self) -> SurfaceMesh {
        let mut m = self.femur_medial.clone();
        m.append(&self.femur_lateral);
        m.append(&self.femur_intercondylar);
        m
    }

    /// The whole tibial articular surface.
    pub fn tibia_all(&self) -> SurfaceMesh {
        let mut m = self.tibia_medial.clone();
        m.append(&self.tibia_lateral);
        m.append(&self.tibia_intercondylar);
        m
    }

    /// Total triangle count.
    pub fn triangle_count(&self) -> usize {
        [
            &self.femur_medial,
            &self.femur_lateral,
            &self.femur_intercondylar,
            &self.tibia_medial,
            &self.tibia_lateral,
            &self.tibia_intercondylar,
            &self.patella,
        ]
        .iter()
        .map(|m| m.triangle_count())
        .sum()
    }
}
