//! [`JointCoordinateSystem`]: femoral and tibial anatomical frames from the landmarks, and the
//! Grood & Suntay joint coordinates.

use kneesim_anatomy::{Landmarks, Side};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::tolerances::MIN_FLOATING_AXIS_NORM;
use crate::{JointAngles, SlideRollError};

/// Anatomical frames of femur and tibia, each in its body's local (model) frame, and the leg
/// side. Columns of the axis matrices are (x: medio-lateral towards the subject's left,
/// y: long axis, proximal; z = x × y: anterior).
///
/// * Femur: origin = knee centre (midpoint of the condyle centres); y from the knee centre to
///   the hip; x along the condyle-centre line, orthogonalised against y.
/// * Tibia: origin = plateau centre (midpoint of the dwell points); y from the ankle to the
///   plateau centre; x along the lateral–medial dwell line, orthogonalised against y.
///
/// The medio-lateral lines are directed to +x whatever the side (lateral → medial times the
/// side's medial sign), so flexion is side-independent; ab/adduction, rotation and the
/// medio-lateral shift carry the medial sign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointCoordinateSystem {
    /// Femoral origin, femur local (m).
    pub femur_origin: Point3<f64>,
    /// Femoral axes (columns x, y, z), femur local.
    pub femur_axes: Matrix3<f64>,
    /// Tibial origin, tibia local (m).
    pub tibia_origin: Point3<f64>,
    /// Tibial axes (columns x, y, z), tibia local.
    pub tibia_axes: Matrix3<f64>,
    /// Leg side.
    pub side: Side,
}

fn frame(long: Vector3<f64>, ml: Vector3<f64>, what: &str) -> Result<Matrix3<f64>, SlideRollError> {
    let y = long
        .try_normalize(1e-9)
        .ok_or_else(|| SlideRollError::DegenerateLandmarks(format!("{what}: zero long axis")))?;
    let x = (ml - y * y.dot(&ml)).try_normalize(1e-9).ok_or_else(|| {
        SlideRollError::DegenerateLandmarks(format!(
            "{what}: medio-lateral line is zero or parallel to the long axis"
        ))
    })?;
    let z = x.cross(&y);
    Ok(Matrix3::from_columns(&[x, y, z]))
}

impl JointCoordinateSystem {
    /// Builds the frames from the landmarks (each in its body's model frame) and the side.
    pub fn from_landmarks(l: &Landmarks, side: Side) -> Result<Self, SlideRollError> {
        let ms = side.medial_sign();
        let f = &l.femur;
        let t = &l.tibia;
        let femur_origin = f.knee_centre();
        let tibia_origin = t.plateau_centre();
        let finite = [
            femur_origin,
            tibia_origin,
            f.hip,
            t.ankle,
            f.medial_condyle_centre,
            f.lateral_condyle_centre,
            t.medial_dwell,
            t.lateral_dwell,
        ]
        .iter()
        .all(|p| p.coords.iter().all(|c| c.is_finite()));
        if !finite {
            return Err(SlideRollError::DegenerateLandmarks(
                "non-finite landmark".into(),
            ));
        }
        let femur_axes = frame(
            f.hip - femur_origin,
            (f.medial_condyle_centre - f.lateral_condyle_centre) * ms,
            "femur",
        )?;
        let tibia_axes = frame(
            tibia_origin - t.ankle,
            (t.medial_dwell - t.lateral_dwell) * ms,
            "tibia",
        )?;
        Ok(Self {
            femur_origin,
            femur_axes,
            tibia_origin,
            tibia_axes,
            side,
        })
    }

    /// Femoral flexion axis e1 in femur local coordinates (unit, towards +x).
    pub fn femur_flexion_axis(&self) -> Vector3<f64> {
        self.femur_axes.column(0).into_owned()
    }

    /// Posterior direction of the tibia (−z of the tibial frame), tibia local (unit).
    pub fn tibia_posterior(&self) -> Vector3<f64> {
        -self.tibia_axes.column(2).into_owned()
    }

    /// Direction in which a femoral surface point `p` (femur local, m) is carried by a positive
    /// (flexion-wise) rotation of the contact about the femoral flexion axis: `e1 × (p − o)`.
    /// Not normalised (zero on the axis).
    pub fn femur_flexion_direction(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.femur_flexion_axis().cross(&(p - self.femur_origin))
    }

    /// Grood & Suntay joint coordinates for femur and tibia poses (model → world).
    ///
    /// `flexion = atan2(−e2·y_F, e2·z_F)`, `adduction = s·asin(−e1·e3)`,
    /// `internal_rotation = s·atan2((e2 × z_T)·e3, e2·z_T)` with s the medial sign; translations
    /// of H = tibial origin − femoral origin: `medial_shift = s·H·e1`, `anterior_drawer = H·e2`,
    /// `distraction = −H·e3`. For a relative rotation R_rel = Rx(α)·Rz(β)·Ry(γ) of the tibial frame
    /// in the femoral frame, a right knee gives (α, β, γ). At e1 ∥ e3 (gimbal lock) e2 falls back to
    /// the femoral anterior axis.
    pub fn angles(&self, femur: &Isometry3<f64>, tibia: &Isometry3<f64>) -> JointAngles {
        let s = self.side.medial_sign();
        let rf = femur.rotation.to_rotation_matrix().into_inner() * self.femur_axes;
        let rt = tibia.rotation.to_rotation_matrix().into_inner() * self.tibia_axes;
        let e1: Vector3<f64> = rf.column(0).into_owned();
        let yf: Vector3<f64> = rf.column(1).into_owned();
        let zf: Vector3<f64> = rf.column(2).into_owned();
        let e3: Vector3<f64> = rt.column(1).into_owned();
        let zt: Vector3<f64> = rt.column(2).into_owned();
        let e2 = e1
            .cross(&e3)
            .try_normalize(MIN_FLOATING_AXIS_NORM)
            .unwrap_or(zf);
        let h = tibia * self.tibia_origin - femur * self.femur_origin;
        JointAngles {
            flexion: (-e2.dot(&yf)).atan2(e2.dot(&zf)),
            adduction: s * (-e1.dot(&e3)).clamp(-1.0, 1.0).asin(),
            internal_rotation: s * e2.cross(&zt).dot(&e3).atan2(e2.dot(&zt)),
            medial_shift: s * h.dot(&e1),
            anterior_drawer: h.dot(&e2),
            distraction: -h.dot(&e3),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Translation3, UnitQuaternion};

    fn jcs(side: Side) -> JointCoordinateSystem {
        JointCoordinateSystem {
            femur_origin: Point3::origin(),
            femur_axes: Matrix3::identity(),
            tibia_origin: Point3::origin(),
            tibia_axes: Matrix3::identity(),
            side,
        }
    }

    #[test]
    fn recovers_cardan_x_z_y_rotation_for_both_sides() {
        for side in [Side::Right, Side::Left] {
            let j = jcs(side);
            let (a, b, g) = (0.9, 0.07, -0.21);
            let r = Rotation3::from_axis_angle(&Vector3::x_axis(), a)
                * Rotation3::from_axis_angle(&Vector3::z_axis(), b)
                * Rotation3::from_axis_angle(&Vector3::y_axis(), g);
            // Put the whole knee in an arbitrary world orientation: relative angles unchanged.
            let world = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -1.1, 0.4));
            let femur = Isometry3::from_parts(Translation3::new(0.1, 0.4, -0.2), world);
            let h = Vector3::new(0.003, -0.04, 0.006);
            let tibia = Isometry3::from_parts(
                Translation3::from(femur.translation.vector + world * h),
                world * UnitQuaternion::from_rotation_matrix(&r),
            );
            let q = j.angles(&femur, &tibia);
            let s = side.medial_sign();
            assert!((q.flexion - a).abs() < 1e-12, "{side:?} {q:?}");
            assert!((q.adduction - s * b).abs() < 1e-12, "{side:?} {q:?}");
            assert!(
                (q.internal_rotation - s * g).abs() < 1e-12,
                "{side:?} {q:?}"
            );
            // Translations along e1, e2, e3 in world = world * (x, R·..., R y).
            let e1 = world * Vector3::x();
            let e3 = world * (r * Vector3::y());
            let e2 = e1.cross(&e3).normalize();
            let hw = world * h;
            assert!((q.medial_shift - s * hw.dot(&e1)).abs() < 1e-12);
            assert!((q.anterior_drawer - hw.dot(&e2)).abs() < 1e-12);
            assert!((q.distraction + hw.dot(&e3)).abs() < 1e-12);
        }
    }

    #[test]
    fn pure_translation_reads_along_axes() {
        let j = jcs(Side::Right);
        let femur = Isometry3::identity();
        let tibia = Isometry3::translation(0.002, -0.03, 0.005);
        let q = j.angles(&femur, &tibia);
        assert!(q.flexion.abs() < 1e-15 && q.adduction.abs() < 1e-15);
        assert!((q.medial_shift - 0.002).abs() < 1e-15);
        assert!((q.anterior_drawer - 0.005).abs() < 1e-15);
        assert!((q.distraction - 0.03).abs() < 1e-15);
    }

    #[test]
    fn gimbal_lock_is_finite() {
        let j = jcs(Side::Right);
        let tibia = Isometry3::rotation(Vector3::z() * std::f64::consts::FRAC_PI_2);
        let q = j.angles(&Isometry3::identity(), &tibia);
        assert!(
            q.flexion.is_finite() && q.adduction.is_finite() && q.internal_rotation.is_finite()
        );
    }
}
