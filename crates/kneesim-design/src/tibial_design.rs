//! [`TibialDesign`]: the tibial insert (or mobile bearings) of a parametric prosthesis.

use kneesim_mesh::SurfaceMesh;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::{CoronalProfile, DesignError, HeightfieldSolid};

/// Shape of one tibial dish (compartment).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DishDesign {
    /// Sagittal radius of the dish (m); conformity = femoral distal radius / this.
    pub sagittal_radius: f64,
    /// Coronal radius of the dish (m).
    pub coronal_radius: f64,
}

impl DishDesign {
    /// Rise of the dish above its lowest point at offsets `dx` (medio-lateral) and `dz`
    /// (antero-posterior) from it (m). Separable toroidal approximation:
    /// `R_s − √(R_s² − dz²) + R_c − √(R_c² − dx²)`.
    pub fn rise(&self, dx: f64, dz: f64) -> f64 {
        self.sagittal_rise(dz) + self.coronal_rise(dx)
    }

    /// Sagittal part of [`rise`](Self::rise) (m).
    pub fn sagittal_rise(&self, dz: f64) -> f64 {
        arc_rise(self.sagittal_radius, dz)
    }

    /// Coronal part of [`rise`](Self::rise) (m).
    pub fn coronal_rise(&self, dx: f64) -> f64 {
        arc_rise(self.coronal_radius, dx)
    }
}

/// Rise of a circle of radius `r` at distance `u` from its lowest point (clamped at `r`).
fn arc_rise(r: f64, u: f64) -> f64 {
    r - (r * r - (u * u).min(r * r)).sqrt()
}

/// Keeps an insert's coronal profile below the femoral component's: the coronal rise at `x`
/// never exceeds the femoral recess `−offset(x)` less `dx² / (2·radius)`, `dx` the distance from
/// the condyle crest, so in any flexion the femur touches at the crest line, not on the
/// flanks of the eminence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FemoralClearance {
    /// The femoral coronal profile the insert must clear.
    pub profile: CoronalProfile,
    /// Radius of the clearance parabola (m): larger is closer.
    pub radius: f64,
}

/// A tibial posterior-stabilising post: a block rising between the compartments.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PostDesign {
    /// Half-width along x (m).
    pub half_width: f64,
    /// Antero-posterior extent `[z_min, z_max]` (m).
    pub z_range: [f64; 2],
    /// Height of its top above the dwell level (m).
    pub height: f64,
}

/// How the tibial articular surfaces are carried.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum InsertLayout {
    /// One insert spanning both compartments with an intercondylar eminence.
    Total {
        /// Eminence height above the dwell level (m).
        eminence_height: f64,
        /// Half-width of the flat eminence top (m).
        eminence_half_width: f64,
    },
    /// Two separate bearings (unicompartmental designs), each spherical: only
    /// `sagittal_radius` of the dishes is used.
    Bearings {
        /// Half-width of each bearing along x (m).
        half_width: f64,
        /// Half-length of each bearing along z (m).
        half_length: f64,
    },
}

/// A tibial insert. Frame: origin at the dwell level on the sagittal mid-plane at the
/// antero-posterior centre of the insert; x medio-lateral, y superior along the tibial axis,
/// z anterior.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TibialDesign {
    /// Half of the medio-lateral width (m).
    pub half_width: f64,
    /// Half of the antero-posterior depth (m).
    pub half_depth: f64,
    /// Thickness below the dwell level (m).
    pub thickness: f64,
    /// Medio-lateral position of the dish centres (m, ±).
    pub condyle_offset: f64,
    /// Antero-posterior position of the dish bottoms (m; negative = posterior).
    pub dwell_z: f64,
    /// Highest rim above the dwell level (m); the dishes are cut off there.
    pub rim_height: f64,
    /// Dish on the +x side.
    pub dish_plus_x: DishDesign,
    /// Dish on the −x side.
    pub dish_minus_x: DishDesign,
    /// Insert layout.
    pub layout: InsertLayout,
    /// Posterior-stabilising post.
    pub post: Option<PostDesign>,
    /// Coronal clearance to the femoral component, for total inserts.
    pub femoral_clearance: Option<FemoralClearance>,
}

impl TibialDesign {
    /// Dwell point (lowest point of the dish) on the side of `sign` (±1), tibial frame (m).
    pub fn dwell(&self, sign: f64) -> Point3<f64> {
        Point3::new(sign * self.condyle_offset, 0.0, self.dwell_z)
    }

    /// Medio-lateral half-extent and antero-posterior range `[z_min, z_max]` of the insert
    /// or bearings (m).
    pub fn footprint(&self) -> (f64, [f64; 2]) {
        match self.layout {
            InsertLayout::Total { .. } => (self.half_width, [-self.half_depth, self.half_depth]),
            InsertLayout::Bearings {
                half_width,
                half_length,
            } => (
                self.condyle_offset + half_width,
                [self.dwell_z - half_length, self.dwell_z + half_length],
            ),
        }
    }

    /// Height of the top surface of a total insert at (x, z) (m).
    pub fn top_height(&self, x: f64, z: f64) -> f64 {
        let dish = if x >= 0.0 {
            &self.dish_plus_x
        } else {
            &self.dish_minus_x
        };
        let dx = x.abs() - self.condyle_offset;
        let mut coronal = dish.coronal_rise(dx);
        if let Some(c) = &self.femoral_clearance {
            coronal = coronal
                .min(-c.profile.offset(x) - dx * dx / (2.0 * c.radius))
                .max(0.0);
        }
        let rise = dish.sagittal_rise(z - self.dwell_z) + coronal;
        let cap = match self.layout {
            InsertLayout::Total {
                eminence_height,
                eminence_half_width,
            } => {
                let e0 = eminence_half_width;
                let e1 = self.condyle_offset * 0.6;
                let t = ((x.abs() - e0) / (e1 - e0).max(1e-9)).clamp(0.0, 1.0);
                let s = t * t * (3.0 - 2.0 * t);
                eminence_height + (self.rim_height - eminence_height) * s
            }
            InsertLayout::Bearings { .. } => self.rim_height,
        };
        rise.min(cap)
    }

    /// Insert shells as meshes (tibial frame, m), edges of about `edge` m: the insert (or
    /// the two bearings, +x first), then the post.
    pub fn meshes(&self, edge: f64) -> Result<Vec<SurfaceMesh>, DesignError> {
        let geo = |part: &str| {
            let part = part.to_string();
            move |m: String| DesignError::Geometry {
                part: part.clone(),
                message: m,
            }
        };
        let mut out = Vec::new();
        match self.layout {
            InsertLayout::Total { .. } => {
                let h = |x: f64, z: f64| self.top_height(x, z);
                let solid = HeightfieldSolid {
                    x_range: [-self.half_width, self.half_width],
                    z_range: [-self.half_depth, self.half_depth],
                    bottom_y: -self.thickness,
                    height: &h,
                };
                out.push(solid.mesh(edge).map_err(geo("tibial insert"))?);
            }
            InsertLayout::Bearings {
                half_width,
                half_length,
            } => {
                for sign in [1.0, -1.0] {
                    let dish = if sign > 0.0 {
                        self.dish_plus_x
                    } else {
                        self.dish_minus_x
                    };
                    let r = dish.sagittal_radius;
                    let cx = sign * self.condyle_offset;
                    let h = move |x: f64, z: f64| {
                        let d2 = (x - cx).powi(2) + (z - self.dwell_z).powi(2);
                        (r - (r * r - d2.min(r * r)).sqrt()).min(self.rim_height)
                    };
                    let solid = HeightfieldSolid {
                        x_range: [cx - half_width, cx + half_width],
                        z_range: [self.dwell_z - half_length, self.dwell_z + half_length],
                        bottom_y: -self.thickness,
                        height: &h,
                    };
                    out.push(solid.mesh(edge).map_err(geo("mobile bearing"))?);
                }
            }
        }
        if let Some(post) = &self.post {
            let h = |_: f64, _: f64| post.height;
            let solid = HeightfieldSolid {
                x_range: [-post.half_width, post.half_width],
                z_range: post.z_range,
                bottom_y: -self.thickness * 0.5,
                height: &h,
            };
            out.push(solid.mesh(edge).map_err(geo("tibial post"))?);
        }
        Ok(out)
    }
}
