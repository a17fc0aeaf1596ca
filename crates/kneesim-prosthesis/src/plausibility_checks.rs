//! The plausibility checks of a loaded prosthesis: each component's size in its declared unit
//! ([`check_units`]); the components assembled — not overlapping as if each were in its own
//! implant frame, none far from the others ([`check_assembled`]); and the frame — femur and
//! tibia not swapped, the femur above the tibia, the patella in front of the femur, the femur
//! spanning both sides of the tibial mid-plane ([`check_plausible`]).

use std::path::Path;

use kneesim_mesh::SurfaceMesh;
use nalgebra::{Point3, Vector3};

use crate::{Component, ComponentKind, Manifest, ProsthesisError, STRAY_SHELL_GAP_RELATIVE, Units};

/// Errors when the components look as if each were still in its own implant frame: the
/// femur's bounding-box centre inside the tibia's box and the tibia's inside the femur's (both
/// around one origin; assembled, the femur's centre is above the whole insert), or a component farther from the others than [`STRAY_SHELL_GAP_RELATIVE`] of the
/// largest extent. An assembled knee, in whatever axis convention, has the femur resting on
/// the tibia and the patella on the trochlea.
pub(crate) fn check_assembled(
    femur: &Component,
    tibia: &Component,
    patella: Option<&Component>,
    path: &Path,
    manifest: &Manifest,
) -> Result<(), ProsthesisError> {
    let (Some(fb), Some(tb)) = (femur.mesh.aabb(), tibia.mesh.aabb()) else {
        return Ok(());
    };
    let inside =
        |p: Point3<f64>, b: &kneesim_mesh::Aabb| (0..3).all(|k| p[k] > b.min[k] && p[k] < b.max[k]);
    let err = |problem: String| ProsthesisError::Unassembled {
        path: path.to_path_buf(),
        problem,
    };
    if inside(fb.center(), &tb) && inside(tb.center(), &fb) {
        let (f, t) = (fb.center(), tb.center());
        return Err(err(format!(
            "the femoral and the tibial component overlap (bounding-box centres [{:.1}, {:.1}, {:.1}] and [{:.1}, {:.1}, {:.1}] mm, each inside the other's extent) instead of the femur resting on the tibia",
            f.x * 1e3,
            f.y * 1e3,
            f.z * 1e3,
            t.x * 1e3,
            t.y * 1e3,
            t.z * 1e3
        )));
    }
    let mut boxes = vec![("femur", fb), ("tibia", tb)];
    if let Some(pb) = patella.and_then(|p| p.mesh.aabb()) {
        boxes.push(("patella", pb));
    }
    let largest = boxes
        .iter()
        .map(|(_, b)| b.max_extent())
        .fold(0.0, f64::max);
    for (i, (name, b)) in boxes.iter().enumerate() {
        let nearest = boxes
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, (_, o))| box_gap(b, o))
            .fold(f64::INFINITY, f64::min);
        if nearest > STRAY_SHELL_GAP_RELATIVE * largest {
            return Err(err(format!(
                "the {name} is {:.1} mm from the other components (an assembled knee's components touch){}",
                nearest * 1e3,
                placement_hint(manifest, name)
            )));
        }
    }
    check_near_origin(&boxes, path, manifest)
}

/// The farthest a component's bounding-box centre may lie from the origin of the model frame:
/// 100 m. The contact's height lookups and the solver lose precision far out (an assembly
/// 10⁶ m out stopped at once with "kinetic energy grows"; at 10³ m it still ran); no scanner or
/// CAD frame puts a knee farther than a few metres from its origin.
pub const MAX_ASSEMBLY_DISTANCE_M: f64 = 100.0;

/// Errors if any component's bounding-box centre is farther than [`MAX_ASSEMBLY_DISTANCE_M`]
/// from the origin (units or placements wrong), naming it and its placement.
fn check_near_origin(
    boxes: &[(&str, kneesim_mesh::Aabb)],
    path: &Path,
    manifest: &Manifest,
) -> Result<(), ProsthesisError> {
    let Some((name, b)) = boxes.iter().max_by(|a, b| {
        a.1.center()
            .coords
            .norm()
            .total_cmp(&b.1.center().coords.norm())
    }) else {
        return Ok(());
    };
    let c = b.center();
    let distance = c.coords.norm();
    if distance <= MAX_ASSEMBLY_DISTANCE_M {
        return Ok(());
    }
    Err(ProsthesisError::Implausible {
        path: path.to_path_buf(),
        problem: format!(
            "the {name} lies {distance:.4e} m from the origin (its centre at [{:.4e}, {:.4e}, {:.4e}] m), farther than the {MAX_ASSEMBLY_DISTANCE_M} m the simulation keeps its precision in{}",
            c.x,
            c.y,
            c.z,
            placement_hint(manifest, name)
        ),
        fix: format!(
            "check the manifest's `units` (\"{}\": every coordinate and translation is read in it) and the [placement.…] translations, or move the meshes near the origin",
            manifest.units.name()
        ),
    })
}

/// "; [placement.name] translates it by […] unit" when the manifest moves that component, so
/// a refusal names the part that was moved and the unit its numbers were read in.
fn placement_hint(manifest: &Manifest, name: &str) -> String {
    let kind = ComponentKind::ALL.into_iter().find(|k| k.name() == name);
    match kind.and_then(|k| manifest.placement.of(k)) {
        Some(p) if p.translation != [0.0; 3] => format!(
            "; [placement.{name}] translates it by [{}, {}, {}] {} (the manifest's `units`)",
            p.translation[0],
            p.translation[1],
            p.translation[2],
            manifest.units.name()
        ),
        _ => String::new(),
    }
}

/// Gap between two bounding boxes (0 if they overlap).
fn box_gap(a: &kneesim_mesh::Aabb, b: &kneesim_mesh::Aabb) -> f64 {
    (0..3)
        .map(|k| (a.min[k] - b.max[k]).max(b.min[k] - a.max[k]).max(0.0))
        .map(|d| d * d)
        .sum::<f64>()
        .sqrt()
}

/// Errors if the component's size is implausible in its declared unit, naming the unit it
/// looks like.
pub(crate) fn check_units(
    mesh: &SurfaceMesh,
    kind: ComponentKind,
    units: Units,
    path: &Path,
    manifest: &Path,
) -> Result<(), ProsthesisError> {
    let extent = mesh.aabb().map_or(0.0, |b| b.max_extent());
    let (lo, hi) = kind.plausible_extent();
    let fits = |u: Units| {
        let e = extent * u.to_metres();
        e >= lo && e <= hi
    };
    if fits(units) {
        return Ok(());
    }
    let suggested = [Units::Mm, Units::M].into_iter().find(|u| fits(*u));
    match suggested {
        Some(s) => Err(ProsthesisError::Units {
            path: path.to_path_buf(),
            manifest: manifest.to_path_buf(),
            component: kind.name(),
            extent,
            declared: units.name(),
            suggested: s.name(),
        }),
        None => Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: format!(
                "the {} is {:.4} {} across, implausible in millimetres and in metres",
                kind.name(),
                extent,
                units.name()
            ),
            fix: format!(
                "check the export scale (expected {:.0}–{:.0} mm)",
                lo * 1e3,
                hi * 1e3
            ),
        }),
    }
}

/// Femur above tibia, patella in front of the femur, condyles on both sides of the tibial
/// mid-plane; otherwise the frame (or the files) are wrong.
pub(crate) fn check_plausible(
    femur: &Component,
    tibia: &Component,
    patella: Option<&Component>,
    path: &Path,
    manifest: &Manifest,
) -> Result<(), ProsthesisError> {
    let (f, t) = (centre(femur), centre(tibia));
    let p = patella.map(centre);
    let frame = FrameHint {
        frame: manifest.frame.describe(),
    };
    check_not_swapped((f, t, p), path, manifest)?;
    check_femur_above(f - t, path, &frame)?;
    check_patella_in_front(f, p, path, &frame)?;
    check_condyles_span(femur, t, path)
}

/// A component's bounding-box centre (the origin for an empty mesh).
fn centre(c: &Component) -> Point3<f64> {
    c.mesh
        .aabb()
        .map(|b| b.center())
        .unwrap_or_else(Point3::origin)
}

/// The fix of a frame error: which project axis a direction points along with the
/// manifest's `frame`.
struct FrameHint {
    /// The manifest's `frame`, described.
    frame: String,
}

impl FrameHint {
    /// "with frame = … the `what` points along ±axis of the project frame; set `frame` …".
    fn fix(&self, what: &str, dir: Vector3<f64>) -> String {
        let axis_name = |v: Vector3<f64>| {
            let i = v.iamax();
            let sign = if v[i] >= 0.0 { "+" } else { "-" };
            format!("{sign}{}", ["x", "y", "z"][i])
        };
        format!(
            "with frame = {} the {what} points along {} of the project frame; set `frame` in the manifest (\"kneesim\": x medio-lateral, y superior, z anterior; \"opensim\": x anterior, y superior, z right; or an explicit rotation)",
            self.frame,
            axis_name(dir)
        )
    }
}

/// The femur below the tibia with the patella at the height of the "tibia" (the real femur):
/// the two were swapped. (With the patella at the "femur", the whole input is upside down: a
/// frame error, reported by [`check_femur_above`].)
fn check_not_swapped(
    (f, t, p): (Point3<f64>, Point3<f64>, Option<Point3<f64>>),
    path: &Path,
    manifest: &Manifest,
) -> Result<(), ProsthesisError> {
    let up = f - t;
    if up.y < 0.0 && up.y.abs() >= up.x.abs() && up.y.abs() >= up.z.abs() * 0.5 {
        let fix = if manifest.components.is_some() {
            "swap the `femur` and `tibia` entries under [components] in the manifest".to_string()
        } else {
            "rename the solids so that `femur` is the upper and `tibia` the lower component"
                .to_string()
        };
        if p.is_some_and(|p| (p.y - t.y).abs() < (p.y - f.y).abs()) {
            return Err(ProsthesisError::ComponentsSwapped {
                path: path.to_path_buf(),
                first: "femur",
                second: "tibia",
                fix,
            });
        }
    }
    Ok(())
}

/// The femur's centre above the tibia's: `up` (tibia → femur) mostly superior.
fn check_femur_above(
    up: Vector3<f64>,
    path: &Path,
    frame: &FrameHint,
) -> Result<(), ProsthesisError> {
    if !(up.y > 0.0 && up.y.abs() >= up.x.abs() && up.y.abs() >= up.z.abs() * 0.5) {
        return Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: "the femoral component is not above the tibial component".into(),
            fix: frame.fix("direction from tibia to femur", up),
        });
    }
    Ok(())
}

/// The patella's centre (if a patella file was read) in front of the femur's: mostly anterior.
fn check_patella_in_front(
    f: Point3<f64>,
    p: Option<Point3<f64>>,
    path: &Path,
    frame: &FrameHint,
) -> Result<(), ProsthesisError> {
    if let Some(ant) = p.map(|p| p - f)
        && !(ant.z > 0.0 && ant.z.abs() >= ant.x.abs())
    {
        return Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: "the patellar component is not in front of the femoral component".into(),
            fix: frame.fix("direction from femur to patella", ant),
        });
    }
    Ok(())
}

/// The femoral component spans both sides of the tibial mid-plane `x = t.x` (a medial and a
/// lateral condyle).
fn check_condyles_span(
    femur: &Component,
    t: Point3<f64>,
    path: &Path,
) -> Result<(), ProsthesisError> {
    let fb = femur.mesh.aabb();
    if !fb.is_some_and(|b| b.min.x < t.x && b.max.x > t.x) {
        return Err(ProsthesisError::Implausible {
            path: path.to_path_buf(),
            problem: "the femoral component does not span both sides of the tibial mid-plane (no medial and lateral condyle)".into(),
            fix: "check that x is the medio-lateral axis (`frame`) and that the tibia file is the matching insert".into(),
        });
    }
    Ok(())
}
