//! Splitting one STL into femur, tibia and patella by the position of its shells.

use std::path::Path;

use kneesim_mesh::SurfaceMesh;

use crate::ProsthesisError;

/// Shells of one file assigned to the three bodies: `[femur, tibia, patella]`.
pub type ClassifiedShells = [Vec<SurfaceMesh>; 3];

fn bbox_centre(m: &SurfaceMesh) -> nalgebra::Point3<f64> {
    m.aabb()
        .map(|b| b.center())
        .unwrap_or_else(nalgebra::Point3::origin)
}

/// Assigns connected shells (metres, project frame) to the three bodies by position:
/// 1. the patella is the most anterior shell (largest bounding-box centre z), together with
///    any shell whose centre lies inside its bounding box;
/// 2. the other shells split into the femur (upper) and the tibia (lower) at the largest gap
///    between their sorted bounding-box centre heights (y).
///
/// A shell whose bounding box is farther from every other shell's than this fraction of the
/// largest shell's extent belongs to no component. In an assembled knee every part touches or
/// nearly touches another (the femur sits on the tibia, the patella on the trochlea, a tray
/// under its insert): gaps are a few millimetres against components 40–80 mm across. Relative,
/// so that a file in the wrong unit is reported as such, not as stray shells.
pub const STRAY_SHELL_GAP_RELATIVE: f64 = 0.25;

/// Gap between two bounding boxes (m; 0 if they overlap).
fn box_gap(a: &kneesim_mesh::Aabb, b: &kneesim_mesh::Aabb) -> f64 {
    (0..3)
        .map(|k| (a.min[k] - b.max[k]).max(b.min[k] - a.max[k]).max(0.0))
        .map(|d| d * d)
        .sum::<f64>()
        .sqrt()
}

/// Errors when fewer than three shells are given, a shell lies farther than
/// [`STRAY_SHELL_GAP_RELATIVE`] × the largest shell extent from every other (a stray part or a
/// duplicate component), or a body would be empty.
pub fn classify_shells(
    shells: Vec<SurfaceMesh>,
    path: &Path,
) -> Result<ClassifiedShells, ProsthesisError> {
    if shells.len() < 3 {
        return Err(ProsthesisError::Components {
            path: path.to_path_buf(),
            message: format!(
                "found {} connected shell(s), but a prosthesis needs at least three (femur, tibia, patella): \
                 export all three components into the file, use named solids (`solid femur` …), or list one file \
                 per component under [components] in a manifest",
                shells.len()
            ),
        });
    }
    let boxes: Vec<_> = shells.iter().map(SurfaceMesh::aabb).collect();
    let largest = boxes
        .iter()
        .flatten()
        .map(|b| b.max_extent())
        .fold(0.0, f64::max);
    let stray_gap = STRAY_SHELL_GAP_RELATIVE * largest;
    for (i, bi) in boxes.iter().enumerate() {
        let Some(bi) = bi else { continue };
        let nearest = boxes
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .filter_map(|(_, b)| b.as_ref().map(|b| box_gap(bi, b)))
            .fold(f64::INFINITY, f64::min);
        if nearest > stray_gap {
            let c = bi.center();
            return Err(ProsthesisError::StrayShell {
                path: path.to_path_buf(),
                shell: i,
                shells: shells.len(),
                triangles: shells[i].triangle_count(),
                centre_mm: [c.x * 1e3, c.y * 1e3, c.z * 1e3],
                gap_mm: nearest * 1e3,
            });
        }
    }
    let centres: Vec<_> = shells.iter().map(bbox_centre).collect();
    let patella_idx = (0..shells.len())
        .max_by(|&a, &b| centres[a].z.total_cmp(&centres[b].z))
        .unwrap_or(0);
    let pbox = shells[patella_idx].aabb();
    let inside = |i: usize| {
        pbox.is_some_and(|b| {
            let c = centres[i];
            (0..3).all(|k| c[k] >= b.min[k] && c[k] <= b.max[k])
        })
    };
    let mut patella = Vec::new();
    let mut rest = Vec::new();
    for (i, s) in shells.into_iter().enumerate() {
        if i == patella_idx || inside(i) {
            patella.push(s)
        } else {
            rest.push((centres[i].y, s))
        }
    }
    if rest.len() < 2 {
        return Err(ProsthesisError::Components {
            path: path.to_path_buf(),
            message: "after taking the most anterior shell as the patella, fewer than two shells remain for the femur \
                      and tibia: check the file holds all three components"
                .into(),
        });
    }
    rest.sort_by(|a, b| a.0.total_cmp(&b.0));
    let split = (1..rest.len())
        .max_by(|&a, &b| (rest[a].0 - rest[a - 1].0).total_cmp(&(rest[b].0 - rest[b - 1].0)))
        .unwrap_or(1);
    let femur: Vec<_> = rest.split_off(split).into_iter().map(|(_, s)| s).collect();
    let tibia: Vec<_> = rest.into_iter().map(|(_, s)| s).collect();
    Ok([femur, tibia, patella])
}
