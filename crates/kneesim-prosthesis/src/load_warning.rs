//! [`LoadWarning`]: what a prosthesis loads with but is probably a mistake — reported by
//! `verify` (as a problem), printed by the squat and the batch, and kept in `summary.json`.

use nalgebra::{Isometry3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{ComponentKind, Manifest};

/// Above this tilt (rad) of a component's own superior axis from the model's, its placement
/// has turned it upside down: 90°.
pub const UPSIDE_DOWN_TILT_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// A loaded prosthesis that is valid but probably not what the user meant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum LoadWarning {
    /// A `[placement.…]` turns the component's own superior axis (the superior axis of its
    /// file's frame, turned by the placement's rotation) more than [`UPSIDE_DOWN_TILT_RAD`]
    /// away from the model's superior axis: the insert's dishes face down, or the femur's
    /// condyles up. Right only for a file whose component is itself upside down in the
    /// manifest's frame.
    UpsideDown {
        /// The placed component.
        component: ComponentKind,
        /// Angle between its superior axis and the model's (rad).
        tilt_rad: f64,
        /// The placement's `xyz_body_rotation` (rad), when it was given as angles.
        xyz_body_rotation: Option<[f64; 3]>,
    },
}

impl LoadWarning {
    /// The warnings of a manifest's placements: `placements` are the components' poses (file
    /// units and frame) by `ComponentKind`, `frame` the manifest's file → project rotation.
    pub(crate) fn of_placements(
        manifest: &Manifest,
        placements: &[Isometry3<f64>; 3],
        frame: &Rotation3<f64>,
    ) -> Vec<Self> {
        ComponentKind::ALL
            .into_iter()
            .filter_map(|kind| {
                let placement = manifest.placement.of(kind)?;
                let up = own_superior_axis(&placements[kind as usize], frame);
                let tilt_rad = up.angle(&Vector3::y());
                (tilt_rad > UPSIDE_DOWN_TILT_RAD).then_some(Self::UpsideDown {
                    component: kind,
                    tilt_rad,
                    xyz_body_rotation: placement.xyz_body_rotation,
                })
            })
            .collect()
    }
}

/// A component's own superior axis in the model frame: the file frame's superior axis turned
/// by its placement, `R_frame · R_placement · R_frameᵀ · y` (exactly `y` without a placement
/// rotation).
pub(crate) fn own_superior_axis(
    placement: &Isometry3<f64>,
    frame: &Rotation3<f64>,
) -> Vector3<f64> {
    if placement.rotation == nalgebra::UnitQuaternion::identity() {
        return Vector3::y();
    }
    let r = placement.rotation.to_rotation_matrix();
    (frame * r * frame.inverse() * Vector3::y()).normalize()
}

impl std::fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::UpsideDown {
                component,
                tilt_rad,
                xyz_body_rotation,
            } => {
                let name = component.name();
                write!(
                    f,
                    "[placement.{name}] turns the {name}'s superior axis {:.1}° from the model's: the {name} is upside down in the assembly (right only if its file has it upside down)",
                    tilt_rad.to_degrees()
                )?;
                if let Some(a) = xyz_body_rotation {
                    let r = a.map(f64::to_radians);
                    write!(
                        f,
                        "; `xyz_body_rotation` is in radians: [{}, {}, {}]° would be [{:.6}, {:.6}, {:.6}]",
                        a[0], a[1], a[2], r[0], r[1], r[2]
                    )?;
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Placement;

    fn warnings_of(kind: ComponentKind, angles: [f64; 3]) -> Vec<LoadWarning> {
        let mut manifest = Manifest::default();
        let placement = Placement {
            xyz_body_rotation: Some(angles),
            ..Placement::default()
        };
        match kind {
            ComponentKind::Femur => manifest.placement.femur = Some(placement),
            ComponentKind::Tibia => manifest.placement.tibia = Some(placement),
            ComponentKind::Patella => manifest.placement.patella = Some(placement),
        }
        let isos = manifest.placement.isometries().unwrap();
        LoadWarning::of_placements(&manifest, &isos, &Rotation3::identity())
    }

    #[test]
    fn three_radians_about_z_turns_the_insert_upside_down_and_says_so() {
        // [0, 0, 3] meant as 3°: Rz(3 rad) takes y to (−sin 3, cos 3, 0), 180° − 171.887° away.
        let w = warnings_of(ComponentKind::Tibia, [0.0, 0.0, 3.0]);
        assert_eq!(w.len(), 1);
        let LoadWarning::UpsideDown { tilt_rad, .. } = &w[0];
        assert!((tilt_rad - 3.0).abs() < 1e-12, "{tilt_rad}");
        let text = w[0].to_string();
        assert!(text.contains("[placement.tibia]"), "{text}");
        assert!(text.contains("171.9°"), "{text}");
        assert!(
            text.contains("[0, 0, 3]° would be [0.000000, 0.000000, 0.052360]"),
            "{text}"
        );
    }

    #[test]
    fn a_tilt_below_a_right_angle_is_not_upside_down() {
        // A femur flexed 80° (about x) or a tibia with a 10° slope: no warning.
        assert!(warnings_of(ComponentKind::Femur, [80f64.to_radians(), 0.0, 0.0]).is_empty());
        assert!(warnings_of(ComponentKind::Tibia, [0.0, 0.0, 0.17]).is_empty());
        // About the superior axis itself: never upside down.
        assert!(warnings_of(ComponentKind::Tibia, [0.0, 3.0, 0.0]).is_empty());
        // 100° about x: the femur upside down.
        let w = warnings_of(ComponentKind::Femur, [100f64.to_radians(), 0.0, 0.0]);
        assert_eq!(w.len(), 1);
        assert!(w[0].to_string().contains("[placement.femur]"));
    }

    #[test]
    fn the_tilt_is_measured_in_the_files_frame() {
        // With frame = opensim-like rotation (file x → project z, file z → project −x) a
        // placement about the file's superior axis stays upright.
        let frame = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
        let placement = Isometry3::rotation(Vector3::y() * 3.0);
        assert!(own_superior_axis(&placement, &frame).angle(&Vector3::y()) < 1e-12);
        let tipped = Isometry3::rotation(Vector3::x() * 3.0);
        assert!((own_superior_axis(&tipped, &frame).angle(&Vector3::y()) - 3.0).abs() < 1e-12);
    }
}
