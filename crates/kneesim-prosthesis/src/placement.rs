//! [`Placement`]: where a component's own (implant) frame sits in the assembled prosthesis —
//! the manifest's `[placement.femur]`, `[placement.tibia]` and `[placement.patella]`.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::ComponentKind;

/// The pose of one component's mesh in the assembly, in the manifest's `units` and `frame`:
/// a point `p` of the component's STL (and of its `[landmarks.…]` overrides) lands at
/// `R · p + translation` of the assembled prosthesis, before the unit and frame conversion.
///
/// The rotation `R` is given as a row-major proper rotation `matrix`, or as `xyz_body_rotation`
/// `[a, b, c]` (rad): body-fixed X-Y-Z Euler angles, `R = Rx(a) · Ry(b) · Rz(c)`, the
/// convention of OpenSim's `orientation` properties (Simbody's `BodyRotationSequence` XYZ).
/// Neither gives the identity; both is an error.
///
/// ```toml
/// [placement.tibia]
/// translation = [0.0, 0.008, -0.02]        # file units
/// xyz_body_rotation = [0.0, 0.0, 0.0]      # rad
/// # matrix = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Placement {
    /// Translation (file units, file frame).
    pub translation: [f64; 3],
    /// Rotation as a row-major 3×3 proper rotation matrix.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub matrix: Option<[[f64; 3]; 3]>,
    /// Rotation as body-fixed X-Y-Z Euler angles (rad), OpenSim's convention.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub xyz_body_rotation: Option<[f64; 3]>,
}

/// `[placement]`: the placement of each component; a missing one leaves that mesh where its
/// file has it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Placements {
    /// `[placement.femur]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub femur: Option<Placement>,
    /// `[placement.tibia]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tibia: Option<Placement>,
    /// `[placement.patella]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patella: Option<Placement>,
}

/// Why a placement is not a rigid motion.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlacementError {
    /// Both `matrix` and `xyz_body_rotation` are given.
    #[error("gives both `matrix` and `xyz_body_rotation`: keep one")]
    TwoRotations,
    /// A number is NaN or infinite.
    #[error("has a non-finite number: give finite values")]
    NonFinite,
    /// An `xyz_body_rotation` angle is more than a full turn: almost surely degrees given
    /// where radians are expected (`[0, 0, 90]` meant 90°).
    #[error(
        "`xyz_body_rotation` holds {value}, more than a full turn (2π = 6.283 rad): the angles are radians; if you meant {value}°, write {radians:.6}"
    )]
    AngleBeyondFullTurn {
        /// The angle given.
        value: f64,
        /// That angle read as degrees, in radians.
        radians: f64,
    },
    /// The matrix is not a proper rotation.
    #[error(
        "`matrix` is not a proper rotation (|RᵀR − I| = {orthogonality_error:.3e}, det = {determinant:.4}): give orthonormal rows with determinant +1"
    )]
    NotARotation {
        /// Frobenius norm of RᵀR − I.
        orthogonality_error: f64,
        /// Determinant.
        determinant: f64,
    },
}

/// `R = Rx(a) · Ry(b) · Rz(c)`: body-fixed X-Y-Z Euler angles (rad), as OpenSim writes
/// `orientation` and Simbody's `Rotation(BodyRotationSequence, a, XAxis, b, YAxis, c, ZAxis)`.
pub fn xyz_body_fixed(angles: [f64; 3]) -> Rotation3<f64> {
    let [a, b, c] = angles;
    Rotation3::from_axis_angle(&Vector3::x_axis(), a)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), c)
}

impl Placement {
    /// The placement with rotation `r` (written as a matrix) and translation `t`.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let m = iso.rotation.to_rotation_matrix().into_inner();
        let t = iso.translation.vector;
        Self {
            translation: [t.x, t.y, t.z],
            matrix: Some([0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]])),
            xyz_body_rotation: None,
        }
    }

    /// The rotation `R` (identity if none is given).
    pub fn rotation(&self) -> Result<Rotation3<f64>, PlacementError> {
        match (self.matrix, self.xyz_body_rotation) {
            (Some(_), Some(_)) => Err(PlacementError::TwoRotations),
            (None, None) => Ok(Rotation3::identity()),
            (None, Some(e)) => {
                if !e.iter().all(|v| v.is_finite()) {
                    return Err(PlacementError::NonFinite);
                }
                if let Some(&value) = e.iter().find(|v| v.abs() > std::f64::consts::TAU) {
                    return Err(PlacementError::AngleBeyondFullTurn {
                        value,
                        radians: value.to_radians(),
                    });
                }
                Ok(xyz_body_fixed(e))
            }
            (Some(r), None) => {
                let m = Matrix3::from_fn(|i, j| r[i][j]);
                if m.iter().any(|v| !v.is_finite()) {
                    return Err(PlacementError::NonFinite);
                }
                let orthogonality_error = (m.transpose() * m - Matrix3::identity()).norm();
                let determinant = m.determinant();
                if orthogonality_error > 1e-6 || (determinant - 1.0).abs() > 1e-6 {
                    return Err(PlacementError::NotARotation {
                        orthogonality_error,
                        determinant,
                    });
                }
                Ok(Rotation3::from_matrix_unchecked(m))
            }
        }
    }

    /// The rigid motion `p ↦ R · p + translation` (file units and frame).
    pub fn isometry(&self) -> Result<Isometry3<f64>, PlacementError> {
        if self.translation.iter().any(|v| !v.is_finite()) {
            return Err(PlacementError::NonFinite);
        }
        let r = UnitQuaternion::from_rotation_matrix(&self.rotation()?);
        Ok(Isometry3::from_parts(
            Translation3::from(Vector3::from(self.translation)),
            r,
        ))
    }

    /// Applies the placement to a point (file units and frame).
    pub fn apply(&self, p: Point3<f64>) -> Result<Point3<f64>, PlacementError> {
        Ok(self.isometry()? * p)
    }
}

impl Placements {
    /// The placement of a component, if the manifest gives one.
    pub fn of(&self, kind: ComponentKind) -> Option<&Placement> {
        match kind {
            ComponentKind::Femur => self.femur.as_ref(),
            ComponentKind::Tibia => self.tibia.as_ref(),
            ComponentKind::Patella => self.patella.as_ref(),
        }
    }

    /// True when no component is placed.
    pub fn is_empty(&self) -> bool {
        self.femur.is_none() && self.tibia.is_none() && self.patella.is_none()
    }

    /// Each component's rigid motion (identity where none is given), `[femur, tibia, patella]`;
    /// errors name the component.
    pub fn isometries(&self) -> Result<[Isometry3<f64>; 3], (ComponentKind, PlacementError)> {
        let mut out = [Isometry3::identity(); 3];
        for (k, kind) in ComponentKind::ALL.into_iter().enumerate() {
            if let Some(p) = self.of(kind) {
                out[k] = p.isometry().map_err(|e| (kind, e))?;
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_fixed_xyz_is_rx_ry_rz() {
        // Rx(90°)·Ry(90°): z ↦ Rx(Ry z) = Rx(x) = x; y ↦ Rx(y) = z.
        let r = xyz_body_fixed([
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            0.0,
        ]);
        assert!((r * Vector3::z() - Vector3::x()).norm() < 1e-12);
        assert!((r * Vector3::y() - Vector3::z()).norm() < 1e-12);
        // A single angle is a plain rotation about its axis.
        let rz = xyz_body_fixed([0.0, 0.0, 0.3]);
        assert!((rz.angle() - 0.3).abs() < 1e-12 && (rz.axis().unwrap().z - 1.0).abs() < 1e-12);
    }

    #[test]
    fn translation_and_matrix_apply_in_order() {
        let p = Placement {
            translation: [1.0, 2.0, 3.0],
            matrix: Some([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
            xyz_body_rotation: None,
        };
        // R·(1, 0, 0) = (0, 1, 0), plus the translation.
        let q = p.apply(Point3::new(1.0, 0.0, 0.0)).unwrap();
        assert!((q - Point3::new(1.0, 3.0, 3.0)).norm() < 1e-12);
        let back = Placement::from_isometry(&p.isometry().unwrap());
        assert!(
            (back.apply(Point3::new(0.2, 0.1, 0.4)).unwrap()
                - p.apply(Point3::new(0.2, 0.1, 0.4)).unwrap())
            .norm()
                < 1e-12
        );
    }

    #[test]
    fn bad_rotations_are_refused() {
        let two = Placement {
            matrix: Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
            xyz_body_rotation: Some([0.0; 3]),
            ..Placement::default()
        };
        assert_eq!(two.rotation(), Err(PlacementError::TwoRotations));
        let mirror = Placement {
            matrix: Some([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
            ..Placement::default()
        };
        assert!(matches!(
            mirror.rotation(),
            Err(PlacementError::NotARotation { .. })
        ));
        let nan = Placement {
            translation: [f64::NAN, 0.0, 0.0],
            ..Placement::default()
        };
        assert_eq!(nan.isometry(), Err(PlacementError::NonFinite));
        // Degrees where radians are expected (issue 25: the insert turned round, "no
        // problems found"); a full turn is still allowed.
        let degrees = Placement {
            xyz_body_rotation: Some([0.0, 0.0, 90.0]),
            ..Placement::default()
        };
        let e = degrees.rotation().unwrap_err();
        assert_eq!(
            e,
            PlacementError::AngleBeyondFullTurn {
                value: 90.0,
                radians: 90f64.to_radians()
            }
        );
        assert!(e.to_string().contains("write 1.570796"), "{e}");
        let turn = Placement {
            xyz_body_rotation: Some([0.0, -std::f64::consts::TAU, 0.0]),
            ..Placement::default()
        };
        assert!(turn.rotation().is_ok());
    }

    #[test]
    fn parses_from_toml() {
        #[derive(Deserialize)]
        struct W {
            placement: Placements,
        }
        let w: W = toml::from_str(
            "[placement.tibia]\ntranslation = [0.0, 0.008, -0.02]\nxyz_body_rotation = [0.1, 0, 0]\n",
        )
        .unwrap();
        assert!(w.placement.femur.is_none());
        let t = w.placement.tibia.unwrap();
        assert_eq!(t.translation, [0.0, 0.008, -0.02]);
        assert_eq!(t.xyz_body_rotation, Some([0.1, 0.0, 0.0]));
    }
}
