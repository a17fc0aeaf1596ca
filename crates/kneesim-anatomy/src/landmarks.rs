//! [`Landmarks`]: the named anatomical points of the three bodies.

use nalgebra::{Isometry3, Point3};
use serde::{Deserialize, Serialize};

use crate::{WrapCylinder, WrapPath};

/// Landmarks of the femur (femoral component plus femur segment), metres, model frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FemurLandmarks {
    /// Most distal point of the medial condyle at the as-loaded pose.
    pub medial_condyle: Point3<f64>,
    /// Most distal point of the lateral condyle at the as-loaded pose.
    pub lateral_condyle: Point3<f64>,
    /// Centre of the sagittal circle fitted to the distal–posterior medial condyle (its line
    /// with the lateral one is the geometric flexion axis).
    pub medial_condyle_centre: Point3<f64>,
    /// Centre of the sagittal circle fitted to the distal–posterior lateral condyle.
    pub lateral_condyle_centre: Point3<f64>,
    /// Deepest point of the trochlear groove (patellar track) on the anterior flange.
    pub trochlear_groove: Point3<f64>,
    /// Femoral end of the quadriceps (rectus femoris) path, on the anterior femur above the
    /// trochlea (see `QUADRICEPS_ORIGIN_HEIGHT`); the path runs from here over
    /// [`quadriceps_wrap`](Self::quadriceps_wrap) to the patella.
    pub quadriceps_origin: Point3<f64>,
    /// The cylinder (axis medio-lateral) the quadriceps path wraps over in flexion, fitted to
    /// the trochlear groove's sagittal profile; radius 0 for a straight quadriceps (older
    /// trajectories, which did not record it).
    #[serde(default = "WrapCylinder::none")]
    pub quadriceps_wrap: WrapCylinder,
    /// Medial epicondyle (origin of the medial collateral ligament).
    pub medial_epicondyle: Point3<f64>,
    /// Lateral epicondyle (origin of the lateral collateral ligament).
    pub lateral_epicondyle: Point3<f64>,
    /// Hip point: the proximal end of the femur segment, one femur length above the knee
    /// centre; it carries the body-weight load and slides on a vertical line.
    pub hip: Point3<f64>,
}

/// Landmarks of the tibia (tray, insert and shank), metres, model frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TibiaLandmarks {
    /// Lowest point of the medial dish of the insert (the dwell point).
    pub medial_dwell: Point3<f64>,
    /// Lowest point of the lateral dish of the insert.
    pub lateral_dwell: Point3<f64>,
    /// Tibial tuberosity: distal insertion of the patellar tendon.
    pub tuberosity: Point3<f64>,
    /// Tibial insertion of the medial collateral ligament.
    pub mcl_insertion: Point3<f64>,
    /// Insertion of the lateral collateral ligament on the fibular head (the fibula is taken
    /// as part of the tibia body).
    pub lcl_insertion: Point3<f64>,
    /// Ankle centre, one tibia length below the plateau; the spherical joint to ground.
    pub ankle: Point3<f64>,
}

/// Landmarks of the patella (button plus bone), metres, model frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PatellaLandmarks {
    /// Superior pole.
    pub superior_pole: Point3<f64>,
    /// Inferior pole.
    pub inferior_pole: Point3<f64>,
    /// Attachment of the quadriceps spring (superior, on the anterior bone).
    pub quadriceps_attachment: Point3<f64>,
    /// Proximal attachment of the patellar tendon (inferior pole).
    pub tendon_attachment: Point3<f64>,
    /// Apex of the articular dome (the point that rides in the trochlear groove).
    pub dome_apex: Point3<f64>,
}

/// All landmarks of a prosthesis model, in metres, in the model frame of the loaded files
/// (project axes: x medio-lateral, y superior, z anterior).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Landmarks {
    /// Femur landmarks.
    pub femur: FemurLandmarks,
    /// Tibia landmarks.
    pub tibia: TibiaLandmarks,
    /// Patella landmarks.
    pub patella: PatellaLandmarks,
}

impl FemurLandmarks {
    /// Knee centre: midpoint of the two condyle centres (origin of the femoral flexion axis).
    pub fn knee_centre(&self) -> Point3<f64> {
        nalgebra::center(&self.medial_condyle_centre, &self.lateral_condyle_centre)
    }
}

impl Landmarks {
    /// The quadriceps path from [`FemurLandmarks::quadriceps_origin`] over the wrap cylinder to
    /// [`PatellaLandmarks::quadriceps_attachment`], with the femur and patella at the given
    /// poses (model frame → world); the result is in the femur's model frame (m).
    pub fn quadriceps_path(&self, femur: &Isometry3<f64>, patella: &Isometry3<f64>) -> WrapPath {
        let insertion =
            femur.inverse_transform_point(&(patella * self.patella.quadriceps_attachment));
        self.femur
            .quadriceps_wrap
            .path(&self.femur.quadriceps_origin, &insertion)
    }
}

impl TibiaLandmarks {
    /// Plateau centre: midpoint of the two dwell points.
    pub fn plateau_centre(&self) -> Point3<f64> {
        nalgebra::center(&self.medial_dwell, &self.lateral_dwell)
    }
}
