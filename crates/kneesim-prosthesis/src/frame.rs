//! [`Frame`]: the axis convention of an input file, and its rotation into the project frame.

use nalgebra::{Matrix3, Rotation3};
use serde::{Deserialize, Serialize};

/// Named axis conventions a manifest can give as `frame = "…"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NamedFrame {
    /// The project frame: x medio-lateral (flexion axis, +x = the subject's left),
    /// y superior, z anterior.
    Kneesim,
    /// OpenSim's ground/body convention: x anterior, y superior, z to the subject's right.
    Opensim,
}

/// The axis convention of the coordinates in an input file.
///
/// Written in a manifest as `frame = "kneesim"`, `frame = "opensim"`, or an explicit rotation
/// `frame = { rotation = [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]] }` whose rows are
/// the project axes (x medio-lateral, y superior, z anterior) expressed in file coordinates, so
/// that `p_project = R · p_file`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Frame {
    /// A named convention.
    Named(NamedFrame),
    /// An explicit proper rotation matrix (row-major), `p_project = R · p_file`.
    Rotation {
        /// Row-major 3×3 proper rotation.
        rotation: [[f64; 3]; 3],
    },
}

impl Default for Frame {
    fn default() -> Self {
        Frame::Named(NamedFrame::Kneesim)
    }
}

/// Why a frame specification is not a rotation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "frame rotation is not a proper rotation (|RᵀR − I| = {orthogonality_error:.3e}, det = {determinant:.4}): give orthonormal rows with determinant +1"
)]
pub struct FrameError {
    /// Frobenius norm of RᵀR − I.
    pub orthogonality_error: f64,
    /// Determinant of R.
    pub determinant: f64,
}

impl Frame {
    /// The rotation taking file coordinates to project coordinates.
    pub fn rotation(&self) -> Result<Rotation3<f64>, FrameError> {
        let m = match self {
            Frame::Named(NamedFrame::Kneesim) => Matrix3::identity(),
            // project x (subject's left) = −file z (right); y = file y; z (anterior) = file x.
            Frame::Named(NamedFrame::Opensim) => {
                Matrix3::new(0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0)
            }
            Frame::Rotation { rotation: r } => Matrix3::new(
                r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
            ),
        };
        let orthogonality_error = (m.transpose() * m - Matrix3::identity()).norm();
        let determinant = m.determinant();
        if !orthogonality_error.is_finite()
            || orthogonality_error > 1e-6
            || (determinant - 1.0).abs() > 1e-6
        {
            return Err(FrameError {
                orthogonality_error,
                determinant,
            });
        }
        Ok(Rotation3::from_matrix_unchecked(m))
    }

    /// A short human name for messages.
    pub fn describe(&self) -> String {
        match self {
            Frame::Named(NamedFrame::Kneesim) => {
                "kneesim (x medio-lateral, y superior, z anterior)".into()
            }
            Frame::Named(NamedFrame::Opensim) => "opensim (x anterior, y superior, z right)".into(),
            Frame::Rotation { rotation } => format!("explicit rotation {rotation:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn opensim_anterior_maps_to_project_z() {
        let r = Frame::Named(NamedFrame::Opensim).rotation().unwrap();
        // OpenSim x (anterior) → project z; OpenSim z (right) → project −x.
        assert!((r * Vector3::x() - Vector3::z()).norm() < 1e-12);
        assert!((r * Vector3::z() + Vector3::x()).norm() < 1e-12);
        assert!((r * Vector3::y() - Vector3::y()).norm() < 1e-12);
    }

    #[test]
    fn reflection_is_rejected() {
        let f = Frame::Rotation {
            rotation: [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        };
        assert!(f.rotation().is_err());
    }

    #[test]
    fn parses_from_toml() {
        #[derive(Deserialize)]
        struct W {
            frame: Frame,
        }
        let w: W = toml::from_str("frame = \"opensim\"").unwrap();
        assert_eq!(w.frame, Frame::Named(NamedFrame::Opensim));
        let w: W = toml::from_str("frame = { rotation = [[1,0,0],[0,1,0],[0,0,1]] }").unwrap();
        assert!(matches!(w.frame, Frame::Rotation { .. }));
    }
}
