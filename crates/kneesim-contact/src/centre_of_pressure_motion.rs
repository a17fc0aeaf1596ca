//! [`CentreOfPressureMotion`]: how an elastic-foundation load's centre of pressure moves with
//! a small rigid motion of the rigid body, to first order.

use nalgebra::{Isometry3, Matrix3x6, Point3, Vector3, Vector6};

/// The sums of one evaluation that carry its centre of pressure to a nearby pose of the rigid
/// body, without visiting the elements again (grid frame of the compliant surface; m, N, N/m).
///
/// With the loaded elements' pressure forces `wᵢ = pᵢ·Aᵢ` at positions `xᵢ`, the centre of
/// pressure is `c = S/W`, `S = Σ wᵢ·xᵢ`, `W = Σ wᵢ`. A rigid motion `x ↦ R·x + t` of the rigid
/// body relative to the compliant one (`q = [t; θ]`, `θ` its rotation vector, about the grid
/// origin) carries every element with it and presses it further by `Δδᵢ = −nᵢ·(t + θ × xᵢ)`,
/// so its force changes by `−kᵢ·gᵢᵀ·q` to first order (`gᵢ = [nᵢ; xᵢ × nᵢ]`,
/// `kᵢ = (dp/dδ)ᵢ·Aᵢ`; the same terms as the [`ContactStiffness`](crate::ContactStiffness)) and
///
/// `c' = R·(S − (Σ kᵢ·xᵢ·gᵢᵀ)·q) / W' + t`, `W' = W − (Σ kᵢ·gᵢ)ᵀ·q`,
///
/// and the pressure-weighted mean depth `d = Σ wᵢ·δᵢ / W` becomes
/// `d' = (W·d − (Σ kᵢ·δᵢ·gᵢ + Σ wᵢ·gᵢ)ᵀ·q) / W'`.
///
/// Elements that enter or leave the patch are left out (a continuous law gives them no force
/// at its edge), and so are the changes of the surface normals under the motion: the error is
/// of second order in the motion, about the travel times twice the relative change of the
/// depth (a sphere rolled 0.1 mm on a flat layer while pressed 3 % deeper: 5.5 µm). At `q = 0`
/// it is the evaluation's own centre of pressure.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CentreOfPressureMotion {
    /// The rigid body's pose in the grid frame at the evaluation.
    pub rigid_in_grid: Isometry3<f64>,
    /// `W = Σ wᵢ` (N).
    pub weight_n: f64,
    /// `S = Σ wᵢ·xᵢ` (N·m).
    pub first_moment: Vector3<f64>,
    /// The pressure-weighted mean depth `Σ wᵢ·δᵢ / W` (m).
    pub mean_depth_m: f64,
    /// The direction of the pressure resultant (unit, grid frame).
    pub normal: Vector3<f64>,
    /// `Σ wᵢ·gᵢ` (N, N·m): the pressure resultant and its moment about the grid origin.
    pub pressure_sum: Vector6<f64>,
    /// `Σ kᵢ·δᵢ·gᵢ` (N, N·m).
    pub stiffness_depth_sum: Vector6<f64>,
    /// `Σ kᵢ·gᵢ` (N/m, N).
    pub stiffness_sum: Vector6<f64>,
    /// `Σ kᵢ·xᵢ·gᵢᵀ` (N, N·m).
    pub stiffness_first_moment: Matrix3x6<f64>,
}

/// Where [`CentreOfPressureMotion::carried`] puts the centre of pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarriedCentre {
    /// The centre of pressure (m, grid frame).
    pub centre: Point3<f64>,
    /// The pressure-weighted mean depth there (m).
    pub mean_depth_m: f64,
    /// The rigid body's motion since the evaluation (grid frame).
    pub motion: Isometry3<f64>,
}

/// The running sums `Σ kᵢ·gᵢ`, `Σ kᵢ·δᵢ·gᵢ` and `Σ kᵢ·xᵢ·gᵢᵀ` of one evaluation (grid
/// frame).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct CentreSums {
    g: [f64; 6],
    dg: [f64; 6],
    xg: [[f64; 6]; 3],
}

impl CentreSums {
    /// Adds an element of stiffness `k`, pressed by `depth`, at `x` with `g = [n; m]`,
    /// `m = x × n`.
    #[inline]
    pub(crate) fn add(
        &mut self,
        k: f64,
        depth: f64,
        x: &Vector3<f64>,
        n: &Vector3<f64>,
        m: &Vector3<f64>,
    ) {
        let g = [n.x, n.y, n.z, m.x, m.y, m.z];
        let kd = k * depth;
        for ((s, d), gi) in self.g.iter_mut().zip(&mut self.dg).zip(g) {
            *s += k * gi;
            *d += kd * gi;
        }
        for (row, xi) in self.xg.iter_mut().zip([x.x, x.y, x.z]) {
            let kx = k * xi;
            for (s, gj) in row.iter_mut().zip(g) {
                *s += kx * gj;
            }
        }
    }

    /// `Σ kᵢ·gᵢ`, `Σ kᵢ·δᵢ·gᵢ` and `Σ kᵢ·xᵢ·gᵢᵀ`.
    pub(crate) fn finish(&self) -> (Vector6<f64>, Vector6<f64>, Matrix3x6<f64>) {
        (
            Vector6::from_column_slice(&self.g),
            Vector6::from_column_slice(&self.dg),
            Matrix3x6::from_fn(|i, j| self.xg[i][j]),
        )
    }
}

impl CentreOfPressureMotion {
    /// The centre of pressure with the rigid body at `rigid_in_grid` (its pose in the grid
    /// frame now); `None` if the evaluation carried no load, or if the predicted load has
    /// fallen below a quarter of it (the patch is leaving, the first order no longer holds).
    pub fn carried(&self, rigid_in_grid: &Isometry3<f64>) -> Option<CarriedCentre> {
        if !(self.weight_n > 0.0) {
            return None;
        }
        let motion = rigid_in_grid * self.rigid_in_grid.inverse();
        let t = motion.translation.vector;
        let q = Vector6::new(
            t.x,
            t.y,
            t.z,
            motion.rotation.scaled_axis().x,
            motion.rotation.scaled_axis().y,
            motion.rotation.scaled_axis().z,
        );
        let weight = self.weight_n - self.stiffness_sum.dot(&q);
        if !(weight > 0.25 * self.weight_n) {
            return None;
        }
        // The elements keep their weights' first-order change where the motion takes them.
        let centre =
            motion * Point3::from((self.first_moment - self.stiffness_first_moment * q) / weight);
        let mean_depth_m = (self.weight_n * self.mean_depth_m
            - (self.stiffness_depth_sum + self.pressure_sum).dot(&q))
            / weight;
        (centre.coords.iter().all(|c| c.is_finite()) && mean_depth_m.is_finite()).then_some(
            CarriedCentre {
                centre,
                mean_depth_m,
                motion,
            },
        )
    }
}
