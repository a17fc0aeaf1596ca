//! [`SlidingField`]: what the femoral surface did over every point of a compliant surface (an
//! insert compartment, the patellar button) along a run — the sums the wear laws need, on a
//! grid fixed in that surface's own body, where the wear is.

use nalgebra::{Isometry3, Point3};
use serde::{Deserialize, Serialize};

use crate::direction_bin::DirectionBins;
use crate::sparse_sliding_field::SparseSlidingField;
use crate::{NodeSums, SlidingDeposit};

/// Largest grid a field may have (nodes; 320 bytes each in memory): a 100 mm × 100 mm
/// surface at 0.1 mm spacing, the finest `sliding_grid_m` allowed. A field read from a file
/// beyond it is refused before anything is allocated; the contact coarsens a larger grid to
/// fit.
pub const MAX_SLIDING_NODES: usize = 1_000_000;

/// The sliding of the femoral surface over one compliant surface, accumulated along a run on
/// a square grid fixed in the compliant body ([`NodeSums`] per node): the record the wear laws
/// are evaluated on, written with the trajectory so that wear can be recomputed with other
/// coefficients without simulating again. Body frame, SI. Node `(i, j)` (index `j·nu + i`) is
/// at grid coordinates `(i·h, j·h)`, its surface point at height `heights_m` along the grid's
/// z axis.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(into = "SparseSlidingField", try_from = "SparseSlidingField")]
pub struct SlidingField {
    /// The surface: `"medial tibial"`, `"lateral tibial"` or `"patellar"`.
    pub surface: String,
    /// The grid frame's pose in the compliant body's frame (m): nodes in its xy plane, its z
    /// along the direction the surface faces.
    pub grid_in_body: Isometry3<f64>,
    /// Node spacing `h` (m).
    pub spacing_m: f64,
    /// Nodes along u and v.
    pub nodes: [usize; 2],
    /// The surface's height above each node (m, grid z; NaN off the surface or, after reading
    /// back, at nodes never loaded).
    pub heights_m: Vec<f64>,
    /// The time accumulated over (s): the run's, from the first contact evaluation.
    pub duration_s: f64,
    pub(crate) sums: Vec<NodeSums>,
    /// The deposit's bin finder (a table; not part of the record).
    bins: DirectionBins,
}

impl PartialEq for SlidingField {
    /// Equal grids, sums and durations, and heights equal or both missing (NaN).
    fn eq(&self, other: &Self) -> bool {
        self.surface == other.surface
            && self.grid_in_body == other.grid_in_body
            && self.spacing_m == other.spacing_m
            && self.nodes == other.nodes
            && self.duration_s == other.duration_s
            && self.sums == other.sums
            && self.heights_m.len() == other.heights_m.len()
            && self
                .heights_m
                .iter()
                .zip(&other.heights_m)
                .all(|(a, b)| a == b || (a.is_nan() && b.is_nan()))
    }
}

impl SlidingField {
    /// An empty field of `nodes` nodes at `spacing_m`, posed by `grid_in_body`, with the
    /// surface's `heights_m` per node (length `nu·nv`).
    ///
    /// # Panics
    /// If `heights_m` does not hold one height per node (a programming error).
    pub fn new(
        surface: &str,
        grid_in_body: Isometry3<f64>,
        spacing_m: f64,
        nodes: [usize; 2],
        heights_m: Vec<f64>,
    ) -> Self {
        assert_eq!(heights_m.len(), nodes[0] * nodes[1], "one height per node");
        Self {
            surface: surface.to_string(),
            grid_in_body,
            spacing_m,
            nodes,
            heights_m,
            duration_s: 0.0,
            sums: vec![NodeSums::default(); nodes[0] * nodes[1]],
            bins: DirectionBins::new(),
        }
    }

    /// The sums of every node, index `j·nu + i`.
    pub fn sums(&self) -> &[NodeSums] {
        &self.sums
    }

    /// The indices of the nodes ever loaded, in order.
    pub fn loaded_nodes(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.sums.len()).filter(|&k| !self.sums[k].is_empty())
    }

    /// The area a node stands for (m²): `h²`.
    pub fn node_area_m2(&self) -> f64 {
        self.spacing_m * self.spacing_m
    }

    /// Node `k`'s point on the surface in the compliant body's frame (m), if it has a height.
    pub fn node_point(&self, k: usize) -> Option<Point3<f64>> {
        let h = self.heights_m.get(k).copied().filter(|h| h.is_finite())?;
        let (i, j) = (k % self.nodes[0], k / self.nodes[0]);
        Some(
            self.grid_in_body
                * Point3::new(i as f64 * self.spacing_m, j as f64 * self.spacing_m, h),
        )
    }

    /// Adds `factor` times another record of the same grid (the next block of cycles of a
    /// rig, standing for `factor` cycles each): sums and duration. The heights stay this
    /// field's. Returns false, adding nothing, if the grids differ.
    pub fn add_scaled(&mut self, other: &SlidingField, factor: f64) -> bool {
        if other.nodes != self.nodes || other.spacing_m != self.spacing_m {
            return false;
        }
        for (a, b) in self.sums.iter_mut().zip(&other.sums) {
            a.pressure_sliding_pa_m += factor * b.pressure_sliding_pa_m;
            a.contact_sliding_m += factor * b.contact_sliding_m;
            a.contact_time_s += factor * b.contact_time_s;
            a.friction_work_j_m2 += factor * b.friction_work_j_m2;
            for (x, y) in a.direction_pa_m.iter_mut().zip(&b.direction_pa_m) {
                *x += factor * y;
            }
        }
        self.duration_s += factor * other.duration_s;
        true
    }

    /// An empty field on the same grid and surface (the sums zero).
    pub fn emptied(&self) -> SlidingField {
        SlidingField::new(
            &self.surface,
            self.grid_in_body,
            self.spacing_m,
            self.nodes,
            self.heights_m.clone(),
        )
    }

    /// Adds the time of one contact evaluation that loaded nothing (or the interval after the
    /// last deposit): the field's duration grows, no node's sums.
    pub fn advance(&mut self, dt_s: f64) {
        self.duration_s += dt_s;
    }

    /// Adds one element's deposit, spread over the four nodes around its point with bilinear
    /// weights (so that `Σ_nodes c·h² = A`: the field's totals are the elements' exactly). A
    /// point outside the grid deposits nothing.
    #[inline]
    pub fn deposit(&mut self, d: &SlidingDeposit) {
        let inverse = 1.0 / self.spacing_m;
        let (fu, fv) = (d.grid_uv[0] * inverse, d.grid_uv[1] * inverse);
        if !(fu >= 0.0 && fv >= 0.0) {
            return;
        }
        let (i, j) = (fu as i64 as usize, fv as i64 as usize);
        let [nu, nv] = self.nodes;
        if i + 1 >= nu || j + 1 >= nv {
            return;
        }
        let (s, t) = (fu - i as f64, fv - j as f64);
        let speed = d.sliding_m_s.norm();
        let sliding = speed * d.dt_s;
        let pressure_sliding = d.pressure_pa * sliding;
        let friction = d.friction_coefficient * pressure_sliding;
        let bin = self.bins.bin_of(d.sliding_m_s.x, d.sliding_m_s.y);
        let covered = d.area_m2 * inverse * inverse;
        let k = j * nu + i;
        for (node, w) in [
            (k, (1.0 - s) * (1.0 - t)),
            (k + 1, s * (1.0 - t)),
            (k + nu, (1.0 - s) * t),
            (k + nu + 1, s * t),
        ] {
            if w > 0.0 {
                self.sums[node].add_scaled(
                    w * covered,
                    pressure_sliding,
                    sliding,
                    d.dt_s,
                    friction,
                    bin,
                );
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::Vector3;
    /// An empty `n × n` field of 1 mm spacing on a flat surface at height 0 (also used by
    /// `sparse_sliding_field`'s tests).
    pub(crate) fn flat(n: usize) -> SlidingField {
        SlidingField::new(
            "test",
            Isometry3::identity(),
            1e-3,
            [n, n],
            vec![0.0; n * n],
        )
    }

    #[test]
    fn a_deposit_is_shared_so_that_the_totals_are_the_elements() {
        let mut f = flat(4);
        f.deposit(&SlidingDeposit {
            grid_uv: [1.3e-3, 1.6e-3],
            area_m2: 0.2e-6,
            pressure_pa: 5e6,
            sliding_m_s: Vector3::new(0.0, 0.02, 0.0),
            friction_coefficient: 0.05,
            dt_s: 1e-3,
        });
        let h2 = f.node_area_m2();
        let total: f64 = f.sums().iter().map(|s| s.pressure_sliding_pa_m * h2).sum();
        // p·A·ds = 5e6 · 0.2e-6 · 2e-5 N·m.
        assert!((total - 5e6 * 0.2e-6 * 2e-5).abs() < 1e-18, "{total}");
        let friction: f64 = f.sums().iter().map(|s| s.friction_work_j_m2 * h2).sum();
        assert!((friction - 0.05 * total).abs() < 1e-18);
        // Sliding along v: 90°, bin 18, and only there.
        let bins: f64 = f.sums().iter().map(|s| s.direction_pa_m[18] * h2).sum();
        assert!((bins - total).abs() < 1e-18);
        assert_eq!(f.loaded_nodes().count(), 4);
        // Node (1, 1) takes (1 − 0.3)(1 − 0.6) = 0.28 of it, node (2, 2) 0.3 · 0.6 = 0.18.
        let k = |i: usize, j: usize| j * 4 + i;
        assert!(f.sums()[k(1, 1)].contact_time_s > f.sums()[k(2, 2)].contact_time_s);
    }
}
