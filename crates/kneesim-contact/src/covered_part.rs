//! [`CoveredPart`]: the part of a triangle pressed into the compliant layer when the depth
//! varies linearly across it.

use nalgebra::Vector3;

/// The part of a triangle where a depth `δ` that is linear across it (its vertex values) is
/// positive: its area as a fraction of the triangle's, the mean depth over it, and the
/// depth-weighted centroid (where a linear foundation's resultant acts). Exact for linear
/// `δ`: `∫δ₊ dA` and `∫δ₊·x dA` in closed form, with `∫φᵢφⱼ dA = A(1 + [i = j])/12` for the
/// triangle's linear shape functions and, for a clipped corner, the same on the corner
/// triangle cut off where `δ = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoveredPart {
    /// Covered area / triangle area (0–1].
    pub fraction: f64,
    /// Mean depth over the covered part (m, > 0).
    pub mean_depth_m: f64,
    /// `∫δ₊·x dA / ∫δ₊ dA`, in the vertices' frame (m).
    pub centroid: Vector3<f64>,
}

/// `∫δ₊ dA / A` and `∫δ₊·x dA / A` over the corner at vertex `p` (depth `dp > 0`) of a triangle
/// whose other vertices `q`, `r` have depths `dq, dr ≤ 0`, and the corner's area fraction.
fn corner(
    (p, dp): (&Vector3<f64>, f64),
    (q, dq): (&Vector3<f64>, f64),
    (r, dr): (&Vector3<f64>, f64),
) -> (f64, Vector3<f64>, f64) {
    let tq = dp / (dp - dq);
    let tr = dp / (dp - dr);
    let fraction = tq * tr;
    let q0 = p + (q - p) * tq;
    let r0 = p + (r - p) * tr;
    // Depth dp at p, 0 at q0 and r0: ∫δ = A'·dp/3, ∫δ·x = A'·dp·(2p + q0 + r0)/12.
    (
        fraction * dp / 3.0,
        (p * 2.0 + q0 + r0) * (fraction * dp / 12.0),
        fraction,
    )
}

impl CoveredPart {
    /// The covered part of the triangle with vertices `x` (any frame, m) and depths `depth`
    /// (m, > 0 inside); `None` if no part of it is inside.
    pub fn of_triangle(x: [Vector3<f64>; 3], depth: [f64; 3]) -> Option<Self> {
        let inside = depth.iter().filter(|&&d| d > 0.0).count();
        let whole = || {
            let sum: f64 = depth.iter().sum();
            let first =
                (x[0] * depth[0] + x[1] * depth[1] + x[2] * depth[2] + (x[0] + x[1] + x[2]) * sum)
                    / 12.0;
            (sum / 3.0, first)
        };
        let (zeroth, first, fraction) = match inside {
            0 => return None,
            3 => {
                let (z, f) = whole();
                (z, f, 1.0)
            }
            1 => {
                let p = depth.iter().position(|&d| d > 0.0).unwrap_or(0);
                let (q, r) = ((p + 1) % 3, (p + 2) % 3);
                corner((&x[p], depth[p]), (&x[q], depth[q]), (&x[r], depth[r]))
            }
            _ => {
                // The whole triangle's integrals plus those of (−δ)₊ over the corner outside.
                let n = depth.iter().position(|&d| !(d > 0.0)).unwrap_or(0);
                let (q, r) = ((n + 1) % 3, (n + 2) % 3);
                let (z, f) = whole();
                let (cz, cf, cfrac) =
                    corner((&x[n], -depth[n]), (&x[q], -depth[q]), (&x[r], -depth[r]));
                (z + cz, f + cf, 1.0 - cfrac)
            }
        };
        (zeroth > 0.0 && fraction > 0.0).then(|| CoveredPart {
            fraction,
            mean_depth_m: zeroth / fraction,
            centroid: first / zeroth,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> [Vector3<f64>; 3] {
        [
            Vector3::zeros(),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn a_wholly_pressed_triangle_is_its_mean_depth() {
        let c = CoveredPart::of_triangle(unit(), [1.0, 1.0, 1.0]).unwrap();
        assert_eq!(c.fraction, 1.0);
        assert!((c.mean_depth_m - 1.0).abs() < 1e-15);
        assert!((c.centroid - Vector3::new(1.0, 1.0, 0.0) / 3.0).norm() < 1e-15);
        // Depth growing along x: the resultant moves towards the deep side. δ = 1 + x over the
        // unit right triangle: ∫δ = 1/2 + 1/6, ∫δ·x = 1/6 + 1/12.
        let c = CoveredPart::of_triangle(unit(), [1.0, 2.0, 1.0]).unwrap();
        assert!((c.mean_depth_m - (0.5 + 1.0 / 6.0) / 0.5).abs() < 1e-15);
        assert!((c.centroid.x - (1.0 / 6.0 + 1.0 / 12.0) / (0.5 + 1.0 / 6.0)).abs() < 1e-15);
    }

    #[test]
    fn a_clipped_corner_by_hand() {
        // δ = 1 − 2x − 2y: positive on the corner x + y < 1/2, a quarter of the triangle.
        let c = CoveredPart::of_triangle(unit(), [1.0, -1.0, -1.0]).unwrap();
        assert!((c.fraction - 0.25).abs() < 1e-15);
        // Over that corner δ falls linearly from 1 to 0: mean 1/3; centroid (2p + q0 + r0)/4.
        assert!((c.mean_depth_m - 1.0 / 3.0).abs() < 1e-15);
        assert!((c.centroid - Vector3::new(0.125, 0.125, 0.0)).norm() < 1e-15);
        // Two vertices inside: the complement. δ = 2x + 2y − 1 is positive on three quarters.
        let c = CoveredPart::of_triangle(unit(), [-1.0, 1.0, 1.0]).unwrap();
        assert!((c.fraction - 0.75).abs() < 1e-15);
        // ∫δ₊ = ∫δ + ∫(−δ)₊ = (1/2)(1/3) + (1/2)(1/4)(1/3) = 5/24; mean = (5/24)/(3/8).
        assert!((c.mean_depth_m - (5.0 / 24.0) / 0.375).abs() < 1e-14);
        assert!(CoveredPart::of_triangle(unit(), [-1.0, -0.5, 0.0]).is_none());
    }

    #[test]
    fn the_covered_integral_is_continuous_as_a_vertex_crosses_the_surface() {
        // ∫δ₊ = A·fraction·mean changes smoothly as the whole triangle is pressed in.
        let integral = |shift: f64| {
            CoveredPart::of_triangle(unit(), [0.3 + shift, -0.2 + shift, -0.6 + shift])
                .map_or(0.0, |c| c.fraction * c.mean_depth_m)
        };
        for crossing in [-0.3, 0.2, 0.6] {
            let (below, above) = (integral(crossing - 1e-9), integral(crossing + 1e-9));
            assert!((above - below).abs() < 1e-8, "{crossing}: {below} {above}");
        }
        // Its slope is the covered fraction (d∫δ₊/dshift = covered area / A).
        let s = 0.1;
        let slope = (integral(s + 1e-7) - integral(s - 1e-7)) / 2e-7;
        let c = CoveredPart::of_triangle(unit(), [0.3 + s, -0.2 + s, -0.6 + s]).unwrap();
        assert!(
            (slope - c.fraction).abs() < 1e-6,
            "{slope} vs {}",
            c.fraction
        );
    }
}
