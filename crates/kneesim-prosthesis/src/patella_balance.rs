//! [`PatellaBalance`]: the sagittal statics of the patella as a three-force body.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// Statics of the patella in the sagittal (y–z) plane, per unit quadriceps force.
///
/// The patella carries three forces: the quadriceps pull `F_q·u_q` at its superior attachment
/// `a_q` (towards the quadriceps origin), the patellar tendon pull `F_pt·u_t` at its inferior
/// attachment `a_t` (towards the tibial tuberosity), and the frictionless patellofemoral
/// contact force `N·n` at the contact point `c` (normal `n` out of the femur). With
/// `F_q = 1`, force balance in the sagittal plane,
///
/// `ρ·u_t + ν·n = −u_q`,
///
/// gives the tendon-to-quadriceps ratio `ρ = F_pt/F_q` and the contact ratio `ν = N/F_q`; what
/// is left is the moment about the medio-lateral (x) axis through `c`,
///
/// `M = ((a_q − c) × u_q + ρ·(a_t − c) × u_t)·x`,
///
/// a length (moment per unit quadriceps force, m). The patella is balanced where `M = 0`: the
/// three force lines meet (the classical three-force condition of patellar mechanics, e.g. van
/// Eijden et al. 1986, J. Biomech. 19:219–229). Projections onto the sagittal plane make the
/// two symmetric flank contacts of a dome in a narrow groove act as one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PatellaBalance {
    /// Moment about the medio-lateral axis through the contact per unit quadriceps force (m);
    /// positive turns the patella about +x.
    pub moment_arm: f64,
    /// Patellar tendon force over quadriceps force, `F_pt/F_q` (dimensionless).
    pub tendon_ratio: f64,
    /// Patellofemoral contact force over quadriceps force, `N/F_q` (dimensionless).
    pub contact_ratio: f64,
}

/// The x-component of `a × b` for the sagittal parts of `a` and `b`.
fn cross_x(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.y * b.z - a.z * b.y
}

impl PatellaBalance {
    /// Statics from the attachments, the quadriceps origin (for a wrapping quadriceps, where
    /// its path leaves the femur: [`WrapPath::departure`](crate::WrapPath)), the tuberosity, and the contact
    /// point and normal (all in one frame, m; `normal` points out of the femur). A degenerate
    /// geometry (force lines parallel to the contact normal) gives non-finite ratios.
    pub fn of(
        quadriceps_attachment: Point3<f64>,
        quadriceps_origin: Point3<f64>,
        tendon_attachment: Point3<f64>,
        tuberosity: Point3<f64>,
        contact: Point3<f64>,
        normal: Vector3<f64>,
    ) -> Self {
        let sagittal = |v: Vector3<f64>| Vector3::new(0.0, v.y, v.z).normalize();
        let u_q = sagittal(quadriceps_origin - quadriceps_attachment);
        let u_t = sagittal(tuberosity - tendon_attachment);
        let n = sagittal(normal);
        // [u_t n]·[ρ ν]ᵀ = −u_q (Cramer's rule in y–z).
        let det = u_t.y * n.z - u_t.z * n.y;
        let rho = (-u_q.y * n.z + u_q.z * n.y) / det;
        let nu = (-u_t.y * u_q.z + u_t.z * u_q.y) / det;
        let moment_arm = cross_x(&(quadriceps_attachment - contact), &u_q)
            + rho * cross_x(&(tendon_attachment - contact), &u_t);
        Self {
            moment_arm,
            tendon_ratio: rho,
            contact_ratio: nu,
        }
    }

    /// Both the tendon and the contact carry load the way they can: the tendon in tension and
    /// the contact in compression, with finite values.
    pub fn is_physical(&self) -> bool {
        self.moment_arm.is_finite() && self.tendon_ratio > 0.0 && self.contact_ratio > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collinear_pulls_balance_on_a_contact_behind_them() {
        // Quadriceps straight up from (0, 0.02, 0.01), tendon straight down from (0, −0.02,
        // 0.01), contact behind at the origin pushing forward: ρ = 1, ν = 0, M = 0.
        let b = PatellaBalance::of(
            Point3::new(0.0, 0.02, 0.01),
            Point3::new(0.0, 0.3, 0.01),
            Point3::new(0.0, -0.02, 0.01),
            Point3::new(0.0, -0.08, 0.01),
            Point3::origin(),
            Vector3::z(),
        );
        assert!((b.tendon_ratio - 1.0).abs() < 1e-12);
        assert!(b.contact_ratio.abs() < 1e-12);
        assert!(b.moment_arm.abs() < 1e-12);
    }

    #[test]
    fn hand_computed_wedge() {
        // u_q = (0, 0.6, −0.8) at a_q = (0, 0.02, 0.01); u_t = (0, −1, 0) at a_t = (0, −0.02,
        // 0.01); n = z at the origin. Force balance: ρ = 0.6, ν = 0.8. Moment about x:
        // (0.02·(−0.8) − 0.01·0.6) + 0.6·(−0.02·0 − 0.01·(−1)) = −0.022 + 0.006 = −0.016 m.
        let aq = Point3::new(0.0, 0.02, 0.01);
        let b = PatellaBalance::of(
            aq,
            aq + Vector3::new(0.0, 0.6, -0.8) * 0.1,
            Point3::new(0.0, -0.02, 0.01),
            Point3::new(0.0, -0.08, 0.01),
            Point3::origin(),
            Vector3::z(),
        );
        assert!((b.tendon_ratio - 0.6).abs() < 1e-12, "{b:?}");
        assert!((b.contact_ratio - 0.8).abs() < 1e-12, "{b:?}");
        assert!((b.moment_arm + 0.016).abs() < 1e-12, "{b:?}");
        assert!(b.is_physical());
    }
}
