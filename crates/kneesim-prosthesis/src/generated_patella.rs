//! [`GeneratedPatella`]: a standard dome button for a knee without a patellar component (the
//! manifest's `patella = { generate = "dome", … }`).

use kneesim_mesh::{RevolutionSolid, SurfaceMesh};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{FemurLandmarks, PATELLA_CENTRE_DEPTH, PATELLA_POLE_DISTANCE, PatellaLandmarks};

/// Shapes a patellar button can be generated in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PatellaShape {
    /// A spherical dome (cap) on a flat base, the commonest all-polyethylene button.
    Dome,
}

/// A patellar button generated instead of read from a file, for knees replaced without
/// resurfacing the patella or component sets without a button:
///
/// ```toml
/// [components]
/// femur = "femur.stl"
/// tibia = "insert.stl"
/// patella = { generate = "dome", diameter_mm = 35, thickness_mm = 9 }
/// ```
///
/// The dome is a spherical cap of base diameter `d` and height `h` (the button's thickness):
/// sphere radius `R = ((d/2)² + h²) / 2h` (21.5 mm for the defaults 35 mm × 9 mm, the middle
/// of common dome sizes). It is placed on the trochlea: its axis along the sagittal line from
/// the knee centre through the trochlear groove landmark, the apex
/// [`GeneratedPatella::CLEARANCE_M`] in front of the groove, facing it; the seating then moves
/// it to the trochlea at the initial flexion. Its landmarks are exact (no detection): apex on
/// the axis; patellar centre [`PATELLA_CENTRE_DEPTH`] in front of the base; poles
/// ±[`PATELLA_POLE_DISTANCE`] from the centre along the superior axis projected onto the base
/// plane — the conventions of the detected landmarks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratedPatella {
    /// The shape (`"dome"`).
    pub generate: PatellaShape,
    /// Base diameter (mm, at this file boundary); default 35.
    #[serde(default = "GeneratedPatella::default_diameter_mm")]
    pub diameter_mm: f64,
    /// Thickness, base to apex (mm); default 9.
    #[serde(default = "GeneratedPatella::default_thickness_mm")]
    pub thickness_mm: f64,
}

impl Default for GeneratedPatella {
    fn default() -> Self {
        Self {
            generate: PatellaShape::Dome,
            diameter_mm: Self::default_diameter_mm(),
            thickness_mm: Self::default_thickness_mm(),
        }
    }
}

/// A generated button: its mesh and exact landmarks (m, model frame).
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedButton {
    /// Closed, outward-oriented mesh.
    pub mesh: SurfaceMesh,
    /// Exact landmarks.
    pub landmarks: PatellaLandmarks,
}

impl GeneratedPatella {
    /// Gap between the generated dome's apex and the trochlear groove landmark (m); the
    /// seating closes it.
    pub const CLEARANCE_M: f64 = 1e-3;
    /// Target triangle edge length of the generated mesh (m).
    pub const EDGE_M: f64 = 1.5e-3;

    fn default_diameter_mm() -> f64 {
        35.0
    }

    fn default_thickness_mm() -> f64 {
        9.0
    }

    /// What is wrong with the sizes, if anything: diameter 20–60 mm, thickness above 0 and at
    /// most the base radius (a cap no deeper than a hemisphere).
    pub fn problem(&self) -> Option<String> {
        let (d, h) = (self.diameter_mm, self.thickness_mm);
        if !(d.is_finite() && (20.0..=60.0).contains(&d)) {
            return Some(format!(
                "components.patella.diameter_mm = {d}: a patellar button is 20–60 mm across"
            ));
        }
        if !(h.is_finite() && h > 0.0 && h <= 0.5 * d) {
            return Some(format!(
                "components.patella.thickness_mm = {h}: give a thickness above 0 and at most half the diameter ({:.1} mm)",
                0.5 * d
            ));
        }
        None
    }

    /// Radius of the dome's sphere (m).
    pub fn sphere_radius(&self) -> f64 {
        let (a, h) = (0.5e-3 * self.diameter_mm, 1e-3 * self.thickness_mm);
        (a * a + h * h) / (2.0 * h)
    }

    /// A short description for reports: `generated dome 35 × 9 mm`.
    pub fn describe(&self) -> String {
        format!(
            "generated dome {} × {} mm",
            self.diameter_mm, self.thickness_mm
        )
    }

    /// Builds the button on the femur's trochlea (see the type's documentation). Sizes must
    /// have passed [`Self::problem`].
    pub fn build(&self, femur: &FemurLandmarks) -> Result<GeneratedButton, String> {
        let (a, h) = (0.5e-3 * self.diameter_mm, 1e-3 * self.thickness_mm);
        let knee = femur.knee_centre();
        let mut u = femur.trochlear_groove - knee;
        u.x = 0.0;
        let u = u.try_normalize(1e-9).unwrap_or_else(Vector3::z);
        let apex = femur.trochlear_groove + u * Self::CLEARANCE_M;
        let base = apex + u * h;
        let r = self.sphere_radius();
        let rings = ((a / Self::EDGE_M).ceil() as usize).max(6);
        let profile: Vec<(f64, f64)> = (0..=rings)
            .map(|i| {
                let s = a * i as f64 / rings as f64;
                let t = if i == rings {
                    0.0
                } else {
                    (h - r + (r * r - s * s).sqrt()).max(0.0)
                };
                (s, t)
            })
            .collect();
        let segments = ((std::f64::consts::TAU * a / Self::EDGE_M).ceil() as usize).max(16);
        let mesh = RevolutionSolid {
            base_centre: base,
            axis: -u,
            profile,
        }
        .mesh(segments)?;
        let centre = base + u * PATELLA_CENTRE_DEPTH;
        let superior = (Vector3::y() - u * u.y)
            .try_normalize(1e-9)
            .unwrap_or_else(Vector3::y);
        let superior_pole: Point3<f64> = centre + superior * PATELLA_POLE_DISTANCE;
        let inferior_pole = centre - superior * PATELLA_POLE_DISTANCE;
        Ok(GeneratedButton {
            mesh,
            landmarks: PatellaLandmarks {
                superior_pole,
                inferior_pole,
                quadriceps_attachment: superior_pole,
                tendon_attachment: inferior_pole,
                dome_apex: apex,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn femur() -> FemurLandmarks {
        let p = Point3::origin;
        FemurLandmarks {
            medial_condyle: p(),
            lateral_condyle: p(),
            medial_condyle_centre: Point3::new(0.02, 0.0, 0.0),
            lateral_condyle_centre: Point3::new(-0.02, 0.0, 0.0),
            trochlear_groove: Point3::new(0.0, 0.01, 0.03),
            quadriceps_origin: p(),
            quadriceps_wrap: crate::WrapCylinder::none(),
            medial_epicondyle: p(),
            lateral_epicondyle: p(),
            hip: p(),
        }
    }

    #[test]
    fn default_dome_is_a_closed_cap_of_the_given_size_on_the_groove() {
        let g = GeneratedPatella::default();
        assert!(g.problem().is_none());
        // R = (17.5² + 9²) / 18 = 21.527… mm.
        assert!((g.sphere_radius() - (17.5f64.powi(2) + 81.0) / 18.0 * 1e-3).abs() < 1e-12);
        let b = g.build(&femur()).unwrap();
        assert!(b.mesh.is_closed());
        // Volume of a cap: π h² (3R − h) / 3, within the faceting error (< 1 %).
        let (h, r) = (9e-3, g.sphere_radius());
        let cap = std::f64::consts::PI * h * h * (3.0 * r - h) / 3.0;
        let v = b.mesh.signed_volume();
        assert!((v - cap).abs() < 0.01 * cap, "{v} vs {cap}");
        // The apex is 1 mm in front of the groove along the knee–groove line, facing it.
        let u = Vector3::new(0.0, 0.01, 0.03).normalize();
        let apex = b.landmarks.dome_apex;
        assert!((apex - (Point3::new(0.0, 0.01, 0.03) + u * 1e-3)).norm() < 1e-12);
        // Every vertex lies within the 9 mm slab in front of the apex, and the 17.5 mm radius.
        for v in &b.mesh.vertices {
            let t = (v - apex).dot(&u);
            let radial = ((v - apex) - u * t).norm();
            assert!(t > -1e-12 && t < 9e-3 + 1e-12 && radial < 17.5e-3 + 1e-12);
        }
        // Poles 44 mm apart, symmetric about the centre, superior one higher.
        let (s, i) = (b.landmarks.superior_pole, b.landmarks.inferior_pole);
        assert!(((s - i).norm() - 2.0 * PATELLA_POLE_DISTANCE).abs() < 1e-12);
        assert!(s.y > i.y);
        assert!((s - i).dot(&u).abs() < 1e-12, "poles lie in the base plane");
    }

    #[test]
    fn sizes_are_checked() {
        let too_deep = GeneratedPatella {
            thickness_mm: 20.0,
            ..GeneratedPatella::default()
        };
        assert!(too_deep.problem().unwrap().contains("thickness_mm"));
        let tiny = GeneratedPatella {
            diameter_mm: 5.0,
            ..GeneratedPatella::default()
        };
        assert!(tiny.problem().unwrap().contains("diameter_mm"));
    }

    #[test]
    fn parses_with_defaults() {
        let g: GeneratedPatella = toml::from_str("generate = \"dome\"").unwrap();
        assert_eq!(g, GeneratedPatella::default());
        let g: GeneratedPatella =
            toml::from_str("generate = \"dome\"\ndiameter_mm = 38\nthickness_mm = 10").unwrap();
        assert_eq!((g.diameter_mm, g.thickness_mm), (38.0, 10.0));
    }
}
