//! [`stand_in_ligaments`]: the shipped stand-ins' ligament bundles — a two-bundle posterior
//! cruciate (not for a posterior-stabilised design) and the collaterals.

use kneesim_ligament::{
    BundleEntry, DEFAULT_DAMPING_COEFFICIENT, DEFAULT_TRANSITION_STRAIN, KneeBody, LigamentsTable,
    PointEntry,
};
use kneesim_prosthesis::Side;

/// Parameters of one stand-in bundle, from OpenSim-JAM's `lenhart2015` natural knee
/// (Lenhart et al. 2015, *Prediction and validation of load-dependent behavior of the
/// tibiofemoral and patellofemoral joints during movement*, Ann. Biomed. Eng. 43:2675–2685;
/// model file `models/knee_healthy/lenhart2015/lenhart2015.osim` of
/// github.com/opensim-jam-org/jam-resources at bc766721): the structure's stiffness is the
/// sum of its fibre bundles' `linear_stiffness`, its reference strain the mean of the
/// bundles' strains `l/l0 − 1` at that model's default pose (full extension, knee
/// coordinates 0; straight lines femur → tibia).
struct StandInBundle {
    name: &'static str,
    group: &'static str,
    /// N per unit strain.
    linear_stiffness_n: f64,
    /// Strain at the seated start pose (taken from lenhart2015 at extension).
    reference_strain: f64,
}

/// PCL anterolateral bundle: 5 × 900 N; strains 0.03, −0.10, 0.03, −0.04, −0.02.
const PCL_AL: StandInBundle = StandInBundle {
    name: "PCLal",
    group: "PCL",
    linear_stiffness_n: 4500.0,
    reference_strain: -0.02,
};
/// PCL posteromedial bundle: 5 × 300 N; strains −0.05, −0.12, −0.08, −0.12, −0.10.
const PCL_PM: StandInBundle = StandInBundle {
    name: "PCLpm",
    group: "PCL",
    linear_stiffness_n: 1500.0,
    reference_strain: -0.09,
};
/// Superficial MCL: 6 × 500 N; strains 0.029–0.047 (mean 0.039) as straight lines.
const MCL: StandInBundle = StandInBundle {
    name: "MCL",
    group: "MCL",
    linear_stiffness_n: 3000.0,
    reference_strain: 0.04,
};
/// LCL: 4 × 600 N; strains 0.06 each.
const LCL: StandInBundle = StandInBundle {
    name: "LCL",
    group: "LCL",
    linear_stiffness_n: 2400.0,
    reference_strain: 0.06,
};

/// Offsets (mm, medial-positive x, y superior, z anterior) of the PCL's attachments, from
/// the same model. Femoral footprints (on the medial condyle's intercondylar wall) from the
/// flexion facet centre (the centre of curvature of the posterior condyles at 90°, about
/// which the femur turns in flexion, Freeman & Pinskerova 2005, J. Biomech. 38:197–208),
/// where that model's femoral origin lies: lenhart2015's PCLal femoral
/// points are 1–7 mm anterior, 1–5 mm inferior and 5–11 mm medial of it, its PCLpm points
/// 2–7 mm anterior, 5–8 mm inferior and 8–11 mm medial. Tibial footprints (posterior
/// intercondylar fossa) from the joint centre: 9–12 mm below the joint line and 10–15 mm
/// behind the dwell points (that model's PCL tibial points lie 10–17 mm behind its origin).
const PCL_AL_FEMUR_MM: [f64; 3] = [7.0, -3.0, 4.5];
const PCL_AL_TIBIA_MM: [f64; 3] = [-2.0, -9.0, -12.0];
const PCL_PM_FEMUR_MM: [f64; 3] = [9.5, -7.0, 4.0];
const PCL_PM_TIBIA_MM: [f64; 3] = [4.0, -12.0, -15.0];

/// Where the stand-in's bundles attach (mm, file frame).
pub(crate) struct Attachments {
    /// Midway between the tibial dwell points (mm).
    pub joint_centre: [f64; 3],
    /// The condyles' centre of curvature at 90° of flexion, midway between them (mm).
    pub flexion_facet_centre: [f64; 3],
    /// Medial and lateral epicondyles (mm).
    pub epicondyles: [[f64; 3]; 2],
    /// Tibial MCL and LCL insertions (mm).
    pub collateral_insertions: [[f64; 3]; 2],
}

fn bundle(b: &StandInBundle, femur: [f64; 3], tibia: [f64; 3]) -> BundleEntry {
    BundleEntry {
        name: b.name.into(),
        group: b.group.into(),
        points: vec![
            PointEntry {
                body: KneeBody::Femur,
                at: femur,
            },
            PointEntry {
                body: KneeBody::Tibia,
                at: tibia,
            },
        ],
        wrap: Vec::new(),
        linear_stiffness_n: b.linear_stiffness_n,
        slack_length: None,
        reference_strain: Some(b.reference_strain),
        transition_strain: DEFAULT_TRANSITION_STRAIN,
        damping_coefficient_ns: DEFAULT_DAMPING_COEFFICIENT,
    }
}

/// The stand-in's `[ligaments]` (mm): a two-bundle PCL (anterolateral, posteromedial) unless
/// `posterior_stabilised` (its cam and post replace the PCL), and the collaterals from the
/// epicondyles to their tibial insertions.
pub(crate) fn stand_in_ligaments(
    side: Side,
    at: &Attachments,
    posterior_stabilised: bool,
) -> LigamentsTable {
    let ms = side.medial_sign();
    let offset = |c: [f64; 3], o: [f64; 3]| {
        // Round to the micrometre like every other manifest number.
        let r = |v: f64| (v * 1e3).round() / 1e3;
        [r(c[0] + ms * o[0]), r(c[1] + o[1]), r(c[2] + o[2])]
    };
    let mut bundles = Vec::new();
    if !posterior_stabilised {
        bundles.push(bundle(
            &PCL_AL,
            offset(at.flexion_facet_centre, PCL_AL_FEMUR_MM),
            offset(at.joint_centre, PCL_AL_TIBIA_MM),
        ));
        bundles.push(bundle(
            &PCL_PM,
            offset(at.flexion_facet_centre, PCL_PM_FEMUR_MM),
            offset(at.joint_centre, PCL_PM_TIBIA_MM),
        ));
    }
    bundles.push(bundle(&MCL, at.epicondyles[0], at.collateral_insertions[0]));
    bundles.push(bundle(&LCL, at.epicondyles[1], at.collateral_insertions[1]));
    LigamentsTable {
        bundle: bundles,
        wrap: Vec::new(),
    }
}
