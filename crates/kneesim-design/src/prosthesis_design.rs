//! [`ProsthesisDesign`]: a complete parametric prosthesis, the five shipped families, and
//! their generation into meshes and a sidecar manifest.

use std::f64::consts::PI;

use kneesim_prosthesis::{
    FemurLandmarkOverrides, LandmarkOverrides, Manifest, PATELLA_CENTRE_DEPTH,
    PATELLA_POLE_DISTANCE, PatellaLandmarkOverrides, QUADRICEPS_ORIGIN_ANTERIOR,
    QUADRICEPS_ORIGIN_HEIGHT, Side, TUBEROSITY_ANTERIOR, TUBEROSITY_DEPTH, TibiaLandmarkOverrides,
    Units,
};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::stand_in_ligaments::{Attachments, stand_in_ligaments};
use crate::{
    CamDesign, CoronalProfile, DesignError, DishDesign, FemoralClearance, FemoralDesign,
    FemoralShell, GeneratedProsthesis, InsertLayout, JArc, JCurve, PatellarDesign, PostDesign,
    Resolution, TibialDesign,
};

/// Metres per millimetre (the unit of the shipped files).
pub(crate) const MM: f64 = 1e-3;

fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

/// The five prosthesis families of the thesis (`docs/model.md` §1), as parametric stand-ins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Single-radius femur on a moderately conforming insert; stands in for thesis
    /// prosthesis 1, the SZIU non-commercial prototype.
    SingleRadiusPrototype,
    /// Multi-radius J-curve, conforming cruciate-retaining insert; stands in for prosthesis 2,
    /// Biotech TP Primary.
    MultiRadiusPrimary,
    /// The primary's condyles beside an open intercondylar box with a cam, on a flatter insert
    /// with a tall post; stands in for prosthesis 3, Biotech TP P/S.
    PosteriorStabilised,
    /// Spherical unicondylar components on congruent bearings; stands in for prosthesis 4,
    /// BioMet Oxford Partial.
    SphericalUnicondylar,
    /// Multi-radius femur with a flat coronal band on a flat, low-conformity insert; stands in
    /// for prosthesis 5, DePuy PFC.
    MultiRadiusFlat,
}

/// A complete parametric prosthesis: femoral component, tibial insert, patellar button, and
/// where they sit in the assembled model frame (x medio-lateral, y superior, z anterior,
/// metres, tibial dwell level at y = 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProsthesisDesign {
    /// File name stem of the shipped asset.
    pub name: String,
    /// Family.
    pub family: Family,
    /// Which thesis prosthesis it stands in for, and how it differs.
    pub description: String,
    /// Leg side (right: medial is +x).
    pub side: Side,
    /// Femoral component.
    pub femur: FemoralDesign,
    /// Tibial insert.
    pub tibia: TibialDesign,
    /// Patellar button.
    pub patella: PatellarDesign,
    /// Clearance between the components in the assembled file (m); the loader seats them.
    pub assembly_gap: f64,
    /// Normal angle of the trochlea at which the patella sits in the file (rad).
    pub patella_angle: f64,
}

fn standard_patella() -> PatellarDesign {
    PatellarDesign {
        radius: 19.0 * MM,
        height: 9.4 * MM,
        dome_radius: 19.0 * MM,
        edge_height: 2.0 * MM,
    }
}

fn total_insert(
    femur: &CoronalProfile,
    dish_medial: DishDesign,
    dish_lateral: DishDesign,
    post: Option<PostDesign>,
) -> TibialDesign {
    // Right knee: medial is +x.
    TibialDesign {
        half_width: 37.0 * MM,
        half_depth: 23.5 * MM,
        thickness: 10.0 * MM,
        condyle_offset: femur.condyle_offset,
        dwell_z: -6.0 * MM,
        rim_height: 12.0 * MM,
        dish_plus_x: dish_medial,
        dish_minus_x: dish_lateral,
        layout: InsertLayout::Total {
            eminence_height: 4.0 * MM,
            eminence_half_width: 4.0 * MM,
        },
        post,
        femoral_clearance: Some(FemoralClearance {
            profile: *femur,
            radius: 150.0 * MM,
        }),
    }
}

fn total_femur(
    curve: JCurve,
    profile: CoronalProfile,
    half_width: f64,
    cam: Option<CamDesign>,
) -> FemoralDesign {
    FemoralDesign {
        condyle_offset: profile.condyle_offset,
        shells: vec![FemoralShell {
            curve,
            profile,
            x_range: [-half_width, half_width],
            inner_depth: 10.0 * MM,
        }],
        cam,
    }
}

fn arcs(start_deg: f64, list: &[(f64, f64)]) -> JCurve {
    JCurve {
        start_angle: deg(start_deg),
        arcs: list
            .iter()
            .map(|&(r_mm, end)| JArc {
                radius: r_mm * MM,
                end_angle: deg(end),
            })
            .collect(),
    }
}

impl ProsthesisDesign {
    /// The five shipped stand-ins, in thesis order.
    pub fn shipped() -> Vec<ProsthesisDesign> {
        vec![
            Self::single_radius_prototype(),
            Self::multi_radius_primary(),
            Self::posterior_stabilised(),
            Self::spherical_unicondylar(),
            Self::multi_radius_flat(),
        ]
    }

    /// The default prosthesis of `cargo run --example squat`: the multi-radius primary.
    pub fn default_name() -> &'static str {
        "multi-radius-primary"
    }

    /// Family 1 (SZIU prototype stand-in): one 38 mm sagittal radius from −90° to 140° below a straight-ish anterior flange (R 150 mm),
    /// toroidal condyles (coronal R 30 mm) 48 mm apart, insert conformity 0.8 sagittally.
    pub fn single_radius_prototype() -> Self {
        let profile = CoronalProfile {
            condyle_offset: 24.0 * MM,
            flat_half_width: 0.0,
            coronal_radius: 30.0 * MM,
            groove_radius: 22.0 * MM,
        };
        let dish = DishDesign {
            sagittal_radius: 47.5 * MM,
            coronal_radius: 36.0 * MM,
        };
        let tibia = total_insert(&profile, dish, dish, None);
        Self {
            name: "single-radius-prototype".into(),
            family: Family::SingleRadiusPrototype,
            description: "Stand-in for thesis prosthesis 1 (SZIU prototype): single-radius J-curve (38 mm), toroidal condyles, symmetric insert of sagittal conformity 0.80".into(),
            side: Side::Right,
            femur: total_femur(arcs(-100.0, &[(150.0, -90.0), (38.0, 140.0)]), profile, 34.0 * MM, None),
            tibia,
            patella: standard_patella(),
            assembly_gap: 1.0 * MM,
            patella_angle: deg(-88.0),
        }
    }

    /// Family 2 (Biotech TP Primary stand-in): anterior 30 mm, distal 38 mm (−20°…45°),
    /// posterior 31 → 24 → 18 mm; near-spherical coronal profile (R 36 mm); conforming insert,
    /// medial sagittal R 40 mm (conformity 0.95), lateral 45 mm.
    pub fn multi_radius_primary() -> Self {
        let curve = arcs(
            -100.0,
            &[
                (150.0, -90.0),
                (30.0, -20.0),
                (38.0, 45.0),
                (31.0, 75.0),
                (24.0, 105.0),
                (18.0, 140.0),
            ],
        );
        let profile = CoronalProfile {
            condyle_offset: 25.0 * MM,
            flat_half_width: 0.0,
            coronal_radius: 36.0 * MM,
            groove_radius: 24.0 * MM,
        };
        Self {
            name: "multi-radius-primary".into(),
            family: Family::MultiRadiusPrimary,
            description: "Stand-in for thesis prosthesis 2 (Biotech TP Primary): multi-radius J-curve 38/31/24/18 mm, near-spherical coronal profile, conforming insert (medial 0.95, lateral 0.84)".into(),
            side: Side::Right,
            femur: total_femur(curve, profile, 35.0 * MM, None),
            tibia: total_insert(
                &profile,
                DishDesign { sagittal_radius: 40.0 * MM, coronal_radius: 38.0 * MM },
                DishDesign { sagittal_radius: 45.0 * MM, coronal_radius: 38.0 * MM },
                None,
            ),
            patella: standard_patella(),
            assembly_gap: 1.0 * MM,
            patella_angle: deg(-88.0),
        }
    }

    /// Family 3 (Biotech TP P/S stand-in): the primary's J-curve and condyles (coronal R 36 mm)
    /// either side of an open intercondylar box 18 mm wide; the trochlea (groove R 12 mm)
    /// bridges the box from the flange to −15°, so the distal and posterior box is open. A cam
    /// (R 5 mm over its middle 9 mm, a 3 mm bar to the condyles) spans the box between the
    /// posterior condyles at 105°, its axis 8.5 mm inside the crest line. The insert is flatter
    /// (sagittal R 55 mm, coronal R 40 mm) with a post 12 mm wide, 10 mm deep
    /// (z −10…0 mm) and 16 mm above the dwell level, 3 mm clear of the box walls. Turned about the
    /// knee centre the cam meets the post's posterior face from about 65°; in the squat, with
    /// the femur rolling back, from about 85°.
    pub fn posterior_stabilised() -> Self {
        let mut d = Self::multi_radius_primary();
        d.name = "posterior-stabilised".into();
        d.family = Family::PosteriorStabilised;
        d.description = "Stand-in for thesis prosthesis 3 (Biotech TP P/S): the primary's condyles beside an open intercondylar box, a femoral cam across the box meeting the posterior face of a tall tibial post, flatter insert".into();
        let mut profile = d.femur.shells[0].profile;
        profile.groove_radius = 12.0 * MM;
        let curve = d.femur.shells[0].curve.clone();
        let half_width = 35.0 * MM;
        let box_half_width = 9.0 * MM;
        let condyle = |x_range: [f64; 2]| FemoralShell {
            curve: curve.clone(),
            profile,
            x_range,
            inner_depth: 10.0 * MM,
        };
        // The trochlea: the same curve, ending where the box opens.
        let mut trochlea_curve = curve.clone();
        let bridge_end = deg(-15.0);
        trochlea_curve.arcs.retain(|a| a.end_angle < bridge_end);
        trochlea_curve.arcs.push(JArc {
            radius: curve.radius_at(bridge_end),
            end_angle: bridge_end,
        });
        d.femur = FemoralDesign {
            condyle_offset: profile.condyle_offset,
            shells: vec![
                condyle([box_half_width, half_width]),
                condyle([-half_width, -box_half_width]),
                FemoralShell {
                    curve: trochlea_curve,
                    profile,
                    // 10 µm short of the condyles' walls, so the file keeps it a shell of
                    // its own (coincident walls would weld the three together).
                    x_range: [-box_half_width + 0.01 * MM, box_half_width - 0.01 * MM],
                    inner_depth: 10.0 * MM,
                },
            ],
            cam: Some(CamDesign {
                angle: deg(105.0),
                radius: 5.0 * MM,
                axis_depth: 8.5 * MM,
                half_length: box_half_width + 0.5 * MM,
                contact_half_length: 4.5 * MM,
                bar_radius: 3.0 * MM,
            }),
        };
        let dish = DishDesign {
            sagittal_radius: 55.0 * MM,
            coronal_radius: 40.0 * MM,
        };
        d.tibia = total_insert(
            &profile,
            dish,
            dish,
            Some(PostDesign {
                half_width: 6.0 * MM,
                z_range: [-10.0 * MM, 0.0],
                height: 16.0 * MM,
            }),
        );
        d
    }

    /// Family 4 (BioMet Oxford Partial stand-in): two spherical condyles (R 23 mm) at ±22 mm
    /// on congruent spherical bearings (R 23.5 mm), plus a trochlear shell for the patella
    /// (sagittal radius 23 mm round the distal end, flush with the condyles: with 20 mm the
    /// inner edges of the two condyle shells — at x = ±11 mm a circle of 20.2 mm — stood
    /// proud of the groove, and from ~85° the patellar dome, wider than the 21 mm shell,
    /// wedged on those sharp edges; with compliant contact the patella jammed there at 101°,
    /// the tendon carrying 17 kN).
    /// The bearings are fixed to the tibia (the thesis model has three bodies; a mobile
    /// bearing would be a fourth).
    pub fn spherical_unicondylar() -> Self {
        let r = 23.0 * MM;
        let d = 22.0 * MM;
        let condyle = |sign: f64| FemoralShell {
            curve: JCurve::single(r, deg(-30.0), deg(140.0)),
            profile: CoronalProfile {
                condyle_offset: d,
                flat_half_width: 0.0,
                coronal_radius: r,
                groove_radius: 10.0 * MM,
            },
            x_range: if sign > 0.0 {
                [d - 11.0 * MM, d + 11.0 * MM]
            } else {
                [-d - 11.0 * MM, -d + 11.0 * MM]
            },
            inner_depth: 9.0 * MM,
        };
        let trochlea = FemoralShell {
            curve: arcs(-100.0, &[(150.0, -90.0), (23.0, 35.0)]),
            profile: CoronalProfile {
                condyle_offset: 16.0 * MM,
                flat_half_width: 0.0,
                coronal_radius: 20.0 * MM,
                groove_radius: 20.0 * MM,
            },
            x_range: [-10.5 * MM, 10.5 * MM],
            inner_depth: 8.0 * MM,
        };
        let bearing = DishDesign {
            sagittal_radius: 23.5 * MM,
            coronal_radius: 23.5 * MM,
        };
        Self {
            name: "spherical-unicondylar".into(),
            family: Family::SphericalUnicondylar,
            description: "Stand-in for thesis prosthesis 4 (BioMet Oxford Partial): spherical condyles (23 mm) on congruent spherical bearings fixed to the tibia, separate trochlear shell".into(),
            side: Side::Right,
            femur: FemoralDesign { shells: vec![condyle(1.0), condyle(-1.0), trochlea], condyle_offset: d, cam: None },
            tibia: TibialDesign {
                half_width: 35.0 * MM,
                half_depth: 22.0 * MM,
                thickness: 8.0 * MM,
                condyle_offset: d,
                dwell_z: -3.0 * MM,
                rim_height: 8.0 * MM,
                dish_plus_x: bearing,
                dish_minus_x: bearing,
                layout: InsertLayout::Bearings { half_width: 10.5 * MM, half_length: 16.0 * MM },
                post: None,
                femoral_clearance: None,
            },
            patella: standard_patella(),
            assembly_gap: 1.0 * MM,
            patella_angle: deg(-88.0),
        }
    }

    /// Family 5 (DePuy PFC stand-in): multi-radius J-curve 36 → 31 → 27 → 24 → 16 mm, a flat
    /// coronal band 15 mm wide, on a low-conformity insert (sagittal R 58 mm, conformity 0.62).
    pub fn multi_radius_flat() -> Self {
        let curve = arcs(
            -100.0,
            &[
                (150.0, -90.0),
                (30.0, -20.0),
                (36.0, 15.0),
                (31.0, 40.0),
                (27.0, 65.0),
                (24.0, 100.0),
                (16.0, 140.0),
            ],
        );
        let profile = CoronalProfile {
            condyle_offset: 24.0 * MM,
            flat_half_width: 7.5 * MM,
            coronal_radius: 22.0 * MM,
            groove_radius: 20.0 * MM,
        };
        let dish = DishDesign {
            sagittal_radius: 58.0 * MM,
            coronal_radius: 60.0 * MM,
        };
        let tibia = total_insert(&profile, dish, dish, None);
        Self {
            name: "multi-radius-flat".into(),
            family: Family::MultiRadiusFlat,
            description: "Stand-in for thesis prosthesis 5 (DePuy PFC): multi-radius J-curve 36/31/27/24/16 mm with a flat 15 mm coronal band, low-conformity insert (0.62)".into(),
            side: Side::Right,
            femur: total_femur(curve, profile, 36.0 * MM, None),
            tibia,
            patella: standard_patella(),
            assembly_gap: 1.0 * MM,
            patella_angle: deg(-88.0),
        }
    }

    /// Translation of the femoral frame in the assembled model: the distal crests one
    /// `assembly_gap` above the tibial dwell points (m).
    pub fn femur_offset(&self) -> Vector3<f64> {
        let r = self.femur.condyles().curve.radius_at(0.0);
        Vector3::new(0.0, r + self.assembly_gap, self.tibia.dwell_z)
    }

    /// Generates meshes and the sidecar manifest.
    pub fn generate(&self, resolution: Resolution) -> Result<GeneratedProsthesis, DesignError> {
        let edge = resolution.edge_length()?;
        let f = self.femur_offset();
        let mut femur = self.femur.meshes(edge)?;
        for m in &mut femur {
            m.transform(&nalgebra::Isometry3::translation(f.x, f.y, f.z));
        }
        let tibia = self.tibia.meshes(edge)?;
        let n = FemoralDesign::normal(self.patella_angle);
        let apex = self.femur.groove_point(self.patella_angle) + f + n * self.assembly_gap;
        let base = apex + n * self.patella.height;
        let patella = vec![self.patella.mesh(base, -n, edge)?];
        let manifest = self.manifest(f, apex, base, n);
        Ok(GeneratedProsthesis {
            name: self.name.clone(),
            femur,
            tibia,
            patella,
            manifest,
        })
    }

    fn manifest(
        &self,
        f: Vector3<f64>,
        apex: Point3<f64>,
        base: Point3<f64>,
        n: Vector3<f64>,
    ) -> Manifest {
        let mm = manifest_mm;
        let ms = self.side.medial_sign();
        let d = self.femur.condyle_offset;
        let hw = self.femur.half_width();
        let fem = FemurLandmarkOverrides {
            medial_condyle: mm(self.femur.crest_point(ms * d, 0.0) + f),
            lateral_condyle: mm(self.femur.crest_point(-ms * d, 0.0) + f),
            medial_condyle_centre: mm(self.femur.crest_centre(ms * d, 0.0) + f),
            lateral_condyle_centre: mm(self.femur.crest_centre(-ms * d, 0.0) + f),
            trochlear_groove: mm(self.femur.groove_point(deg(-90.0)) + f),
            quadriceps_origin: mm(Point3::new(
                0.0,
                QUADRICEPS_ORIGIN_HEIGHT,
                QUADRICEPS_ORIGIN_ANTERIOR,
            ) + f),
            // Fitted to the generated trochlea by the loader.
            quadriceps_wrap_centre: None,
            quadriceps_wrap_radius: None,
            medial_epicondyle: mm(Point3::new(ms * hw, 0.0, 0.0) + f),
            lateral_epicondyle: mm(Point3::new(-ms * hw, 0.0, 0.0) + f),
            hip: None,
        };
        let tibia = self.tibia_landmarks();
        let ligaments = self.ligaments(&fem, &tibia);
        Manifest {
            name: Some(self.name.clone()),
            description: Some(self.description.clone()),
            units: Units::Mm,
            side: self.side,
            stl: Some(format!("{}.stl", self.name).into()),
            landmarks: LandmarkOverrides {
                femur: fem,
                tibia,
                patella: self.patella_landmarks(apex, base, n),
            },
            ligaments,
            ..Manifest::default()
        }
    }

    /// The condyles' centre of curvature at 90° of flexion, x midway (mm, file frame).
    fn flexion_facet_centre_mm(&self) -> [f64; 3] {
        let c = self.femur.crest_centre(0.0, deg(90.0)) + self.femur_offset();
        manifest_mm(c).unwrap_or_default()
    }

    /// The stand-in's ligament bundles (mm): [`stand_in_ligaments`] at this design's dwell
    /// points, epicondyles and collateral insertions.
    fn ligaments(
        &self,
        fem: &FemurLandmarkOverrides,
        tibia: &TibiaLandmarkOverrides,
    ) -> kneesim_ligament::LigamentsTable {
        let (Some(m), Some(l)) = (tibia.medial_dwell, tibia.lateral_dwell) else {
            return Default::default();
        };
        let points = (
            fem.medial_epicondyle,
            fem.lateral_epicondyle,
            tibia.mcl_insertion,
            tibia.lcl_insertion,
        );
        let (Some(me), Some(le), Some(mi), Some(li)) = points else {
            return Default::default();
        };
        let at = Attachments {
            joint_centre: [
                0.5 * (m[0] + l[0]),
                0.5 * (m[1] + l[1]),
                0.5 * (m[2] + l[2]),
            ],
            flexion_facet_centre: self.flexion_facet_centre_mm(),
            epicondyles: [me, le],
            collateral_insertions: [mi, li],
        };
        stand_in_ligaments(self.side, &at, self.family == Family::PosteriorStabilised)
    }

    /// The tibia's landmarks for the manifest (mm): the dwell points and the same offsets
    /// for the tuberosity and ligament insertions as kneesim-prosthesis's landmark detection.
    fn tibia_landmarks(&self) -> TibiaLandmarkOverrides {
        let mm = manifest_mm;
        let ms = self.side.medial_sign();
        let t = &self.tibia;
        let (thw, [z0, z1]) = t.footprint();
        let zc = 0.5 * (z0 + z1);
        TibiaLandmarkOverrides {
            medial_dwell: mm(t.dwell(ms)),
            lateral_dwell: mm(t.dwell(-ms)),
            tuberosity: mm(Point3::new(
                0.0,
                -TUBEROSITY_DEPTH,
                z1 + TUBEROSITY_ANTERIOR,
            )),
            mcl_insertion: mm(Point3::new(
                ms * (thw - 4.0 * MM),
                -55.0 * MM,
                zc + 5.0 * MM,
            )),
            lcl_insertion: mm(Point3::new(
                -ms * (thw + 2.0 * MM),
                -25.0 * MM,
                zc - 12.0 * MM,
            )),
            ankle: None,
        }
    }

    /// The patella's landmarks for the manifest (mm), from the dome's apex, its base centre
    /// and its axis `n` (m, model frame).
    fn patella_landmarks(
        &self,
        apex: Point3<f64>,
        base: Point3<f64>,
        n: Vector3<f64>,
    ) -> PatellaLandmarkOverrides {
        let mm = manifest_mm;
        // Superior direction of the patella: the J-curve tangent pointing up the trochlea.
        let th = self.patella_angle;
        let sup = Vector3::new(0.0, -th.sin(), th.cos());
        let centre = base + n * PATELLA_CENTRE_DEPTH;
        PatellaLandmarkOverrides {
            superior_pole: mm(centre + sup * PATELLA_POLE_DISTANCE),
            inferior_pole: mm(centre - sup * PATELLA_POLE_DISTANCE),
            quadriceps_attachment: mm(centre + sup * PATELLA_POLE_DISTANCE),
            tendon_attachment: mm(centre - sup * PATELLA_POLE_DISTANCE),
            dome_apex: mm(apex),
        }
    }
}

/// A point (m) as the manifest writes it: millimetres rounded to 1e-6 mm.
fn manifest_mm(p: Point3<f64>) -> Option<[f64; 3]> {
    let r = |v: f64| (v / MM * 1e6).round() / 1e6;
    Some([r(p.x), r(p.y), r(p.z)])
}
