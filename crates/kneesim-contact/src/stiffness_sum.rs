//! [`StiffnessSum`]: a running sum `Σ wᵢ·gᵢ·gᵢᵀ` over elements, kept as the 21 distinct
//! entries of the symmetric 6 × 6 matrix, for the elastic foundation's inner loop.

use nalgebra::{Matrix3, Vector3};

use crate::ContactStiffness;

/// `Σ wᵢ·gᵢ·gᵢᵀ` with `gᵢ = [nᵢ; xᵢ × nᵢ]` (element normal `nᵢ`, position `xᵢ`, weight `wᵢ`):
/// a [`ContactStiffness`] about the origin of whatever frame `xᵢ` and `nᵢ` are given in,
/// accumulated as its upper triangle (21 multiply-adds per element instead of three full 3 × 3
/// outer products).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct StiffnessSum {
    upper: [f64; 21],
}

impl StiffnessSum {
    /// Adds `w·g·gᵀ` for `g = [n; m]`, `m = x × n` given by the caller (it is needed for the
    /// moment too).
    #[inline]
    pub(crate) fn add(&mut self, w: f64, n: &Vector3<f64>, m: &Vector3<f64>) {
        let g = [n.x, n.y, n.z, m.x, m.y, m.z];
        let mut k = 0;
        for i in 0..6 {
            let wi = w * g[i];
            for gj in &g[i..] {
                self.upper[k] += wi * gj;
                k += 1;
            }
        }
    }

    /// The full symmetric 6 × 6 entry `(i, j)`.
    fn entry(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        // Row i of the upper triangle starts after the 6 + 5 + … entries of the rows before.
        self.upper[i * (13 - i) / 2 + (j - i)]
    }

    /// The sum as a [`ContactStiffness`] about the frame's origin (same frame as the elements).
    pub(crate) fn stiffness(&self) -> ContactStiffness {
        let block = |r: usize, c: usize| Matrix3::from_fn(|i, j| self.entry(r + i, c + j));
        ContactStiffness {
            translation: block(0, 0),
            coupling: block(0, 3),
            rotation: block(3, 3),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_the_outer_product_sums() {
        let mut direct = ContactStiffness::default();
        let mut sum = StiffnessSum::default();
        for i in 0..7 {
            let f = i as f64;
            let x = Vector3::new(0.01 * f, -0.02 + 0.003 * f * f, 0.3 - 0.01 * f);
            let n = Vector3::new(0.1 * f.sin(), 1.0, 0.2 * f.cos()).normalize();
            let w = 1e6 * (1.0 + f);
            direct.add(w, &x, &n);
            sum.add(w, &n, &x.cross(&n));
        }
        let s = sum.stiffness();
        let scale = direct.translation.norm();
        assert!((s.translation - direct.translation).norm() < 1e-12 * scale);
        assert!((s.coupling - direct.coupling).norm() < 1e-12 * scale);
        assert!((s.rotation - direct.rotation).norm() < 1e-12 * scale);
    }
}
