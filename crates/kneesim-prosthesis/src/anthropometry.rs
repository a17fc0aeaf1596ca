//! [`Anthropometry`]: segment lengths, masses and inertias of the three bodies.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{ProsthesisError, SegmentOverrides};

/// Standard gravity (m/s²), used to turn the body weight into a body mass.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Mass, centre of mass and principal inertia of one body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SegmentMass {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass as a fraction of the segment length from its proximal joint.
    pub com_fraction: f64,
    /// Principal moments of inertia about the centre of mass (kg·m²), about the body's
    /// x (flexion, medio-lateral), y (longitudinal) and z (antero-posterior) axes.
    pub inertia: Vector3<f64>,
}

impl SegmentMass {
    /// Inertia tensor about the centre of mass (kg·m²), body axes.
    pub fn inertia_tensor(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.inertia)
    }
}

/// Segment lengths and mass properties of the femur (thigh), tibia (shank) and patella.
///
/// Mass properties do not come from the component meshes (open articular surfaces have no
/// volume, and the bodies are whole leg segments). Defaults:
/// - lengths from the thesis, Table 3.7 (male mean): femur 0.4515 m, tibia 0.4146 m;
/// - thigh and shank from de Leva (1996), *Adjustments to Zatsiorsky–Seluyanov's segment
///   inertia parameters*, J. Biomech. 29(9):1223–1230, Table 4 (male): thigh 14.16 % of body
///   mass, centre of mass 40.95 % of the length from the hip, radii of gyration 32.9 %
///   (sagittal), 32.9 % (transverse), 14.9 % (longitudinal); shank 4.33 %, 44.59 % from the
///   knee, radii 25.5 %, 24.9 %, 10.3 %;
/// - body mass = body weight / g, with the thesis's 800 N;
/// - patella: 0.05 kg (bone plus button; no table gives it), inertia of a uniform ellipsoid
///   45 × 45 × 20 mm.
///
/// The femur's proximal joint is the hip, the tibia's the knee.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Anthropometry {
    /// Body weight (N).
    pub body_weight: f64,
    /// Femur segment length, knee centre to hip (m).
    pub femur_length: f64,
    /// Tibia segment length, plateau to ankle (m).
    pub tibia_length: f64,
    /// Patellar tendon length (m).
    pub patellar_tendon_length: f64,
    /// Thigh mass properties.
    pub femur: SegmentMass,
    /// Shank mass properties.
    pub tibia: SegmentMass,
    /// Patella mass properties.
    pub patella: SegmentMass,
}

impl Default for Anthropometry {
    fn default() -> Self {
        Self::from_overrides(&SegmentOverrides::default(), Path::new("(defaults)"))
            .expect("defaults are valid") // ok: constant input
    }
}

fn segment(
    mass: f64,
    length: f64,
    com_fraction: f64,
    r_sag: f64,
    r_long: f64,
    r_trans: f64,
) -> SegmentMass {
    let i = |r: f64| mass * (r * length).powi(2);
    // x = medio-lateral axis: rotation in the sagittal plane uses the sagittal radius;
    // z = antero-posterior axis: rotation in the frontal plane uses the transverse radius.
    SegmentMass {
        mass,
        com_fraction,
        inertia: Vector3::new(i(r_sag), i(r_long), i(r_trans)),
    }
}

impl Anthropometry {
    /// Defaults with the manifest's `(segments)` values applied; errors on non-positive or
    /// non-finite values.
    /// `origin` (the manifest) is named in errors.
    pub fn from_overrides(o: &SegmentOverrides, origin: &Path) -> Result<Self, ProsthesisError> {
        let check = |name: &'static str,
                     v: Option<f64>,
                     default: f64,
                     max: f64|
         -> Result<f64, ProsthesisError> {
            let v = v.unwrap_or(default);
            if !(v.is_finite() && v > 0.0 && v <= max) {
                return Err(ProsthesisError::Parameter {
                    path: origin.to_path_buf(),
                    name,
                    value: v,
                    reason: format!("must be in (0, {max}]"),
                });
            }
            Ok(v)
        };
        let body_weight = check("segments.body_weight_n", o.body_weight_n, 800.0, 1e4)?;
        let femur_length = check("segments.femur_length_m", o.femur_length_m, 0.4515, 1.0)?;
        let tibia_length = check("segments.tibia_length_m", o.tibia_length_m, 0.4146, 1.0)?;
        let patellar_tendon_length = check(
            "segments.patellar_tendon_length_m",
            o.patellar_tendon_length_m,
            0.1475 * tibia_length,
            0.2,
        )?;
        let body_mass = body_weight / STANDARD_GRAVITY;
        let fm = check(
            "segments.femur_mass_kg",
            o.femur_mass_kg,
            0.1416 * body_mass,
            100.0,
        )?;
        let tm = check(
            "segments.tibia_mass_kg",
            o.tibia_mass_kg,
            0.0433 * body_mass,
            100.0,
        )?;
        let pm = check("segments.patella_mass_kg", o.patella_mass_kg, 0.05, 5.0)?;
        let (a, b, c) = (0.0225, 0.0225, 0.010);
        let patella = SegmentMass {
            mass: pm,
            com_fraction: 0.5,
            inertia: Vector3::new(
                pm * (b * b + c * c) / 5.0,
                pm * (a * a + c * c) / 5.0,
                pm * (a * a + b * b) / 5.0,
            ),
        };
        Ok(Self {
            body_weight,
            femur_length,
            tibia_length,
            patellar_tendon_length,
            femur: segment(fm, femur_length, 0.4095, 0.329, 0.149, 0.329),
            tibia: segment(tm, tibia_length, 0.4459, 0.255, 0.103, 0.249),
            patella,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_masses_match_hand_values() {
        let a = Anthropometry::default();
        let body_mass = 800.0 / 9.80665; // 81.577 kg
        assert!((a.femur.mass - 0.1416 * body_mass).abs() < 1e-12);
        assert!((a.femur.mass - 11.551).abs() < 1e-3);
        assert!((a.tibia.mass - 3.532).abs() < 1e-3);
        // I_x of the thigh = m (0.329 L)² = 11.551 × (0.329 × 0.4515)² = 0.2551 kg·m².
        assert!((a.femur.inertia.x - 0.2551).abs() < 1e-3);
        assert!((a.patellar_tendon_length - 0.061154).abs() < 1e-5);
    }

    #[test]
    fn bad_override_is_a_typed_error() {
        let o = SegmentOverrides {
            body_weight_n: Some(0.0),
            ..Default::default()
        };
        assert!(matches!(
            Anthropometry::from_overrides(&o, Path::new("k.toml")),
            Err(ProsthesisError::Parameter { .. })
        ));
        let o = SegmentOverrides {
            femur_length_m: Some(f64::NAN),
            ..Default::default()
        };
        assert!(Anthropometry::from_overrides(&o, Path::new("k.toml")).is_err());
    }
}
