//! [`ContactStiffness`]: the material stiffness of an elastic-foundation load for small rigid
//! motions of the rigid body, translation and rotation together.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// The material stiffness of an elastic-foundation contact: how the loaded elements' pressure
/// forces change when the rigid body moves by a small translation `u` and rotation `θ` about a
/// point `o` (N/m, N, N·m; world frame).
///
/// Element `i` (stiffness `kᵢ = (dp/dδ)ᵢ·Aᵢ`, centroid `xᵢ`, compliant-surface normal `nᵢ`)
/// is pressed further by `Δδᵢ = −nᵢ·(u + θ × (xᵢ − o))`, so with `gᵢ(o) = [nᵢ; (xᵢ − o) × nᵢ]`
/// the force and moment about `o` change by `−K(o)·[u; θ]`, `K(o) = Σ kᵢ·gᵢ·gᵢᵀ` — symmetric,
/// positive semi-definite, its blocks
/// `K_uu = Σ kᵢ·nᵢ·nᵢᵀ`, `K_uθ(o) = Σ kᵢ·nᵢ·((xᵢ − o) × nᵢ)ᵀ`, `K_θθ(o) = Σ kᵢ·((xᵢ − o) × nᵢ)(…)ᵀ`.
/// Stored about the world origin; [`about`](Self::about) moves them to any point. It is the
/// *material* part only: the changes of the elements' moment arms and normals under the motion
/// (the geometric stiffness, of order force × length) are left to the next evaluation.
///
/// On a sphere of radius `R` in a concentric spherical dish every `(xᵢ − o) × nᵢ` vanishes
/// about the common centre: turning the sphere there presses no element further, so the
/// coupling and rotation blocks about the centre are nil. On a conforming patch the
/// translation–rotation coupling about the centre of pressure is as large as it can be
/// (`K_uθ² ≈ K_uu·K_θθ`), which is why [`sagittal_pivot`](Self::sagittal_pivot) exists.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactStiffness {
    /// `K_uu = Σ kᵢ·nᵢ·nᵢᵀ` (N/m): the force change `−K_uu·u` of a translation `u`.
    pub translation: Matrix3<f64>,
    /// `K_uθ(0) = Σ kᵢ·nᵢ·(xᵢ × nᵢ)ᵀ` about the world origin (N): the force change `−K_uθ·θ`
    /// of a rotation `θ` about the origin.
    pub coupling: Matrix3<f64>,
    /// `K_θθ(0) = Σ kᵢ·(xᵢ × nᵢ)(xᵢ × nᵢ)ᵀ` about the world origin (N·m): the moment change
    /// `−K_θθ·θ` of a rotation `θ` about the origin.
    pub rotation: Matrix3<f64>,
}

/// The three blocks of a [`ContactStiffness`] about one point (N/m, N, N·m; world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessBlocks {
    /// `K_uu` (N/m).
    pub translation: Matrix3<f64>,
    /// `K_uθ(o)` (N).
    pub coupling: Matrix3<f64>,
    /// `K_θθ(o)` (N·m).
    pub rotation: Matrix3<f64>,
}

impl ContactStiffness {
    /// Adds an element of stiffness `k` (N/m) at `x` (m, world) with compliant-surface normal
    /// `n` (unit, world).
    #[inline]
    pub fn add(&mut self, k: f64, x: &Vector3<f64>, n: &Vector3<f64>) {
        let m = x.cross(n);
        self.translation += n * n.transpose() * k;
        self.coupling += n * m.transpose() * k;
        self.rotation += m * m.transpose() * k;
    }

    /// The blocks for rotations about `o` (m, world): with `[o]×` the cross-product matrix,
    /// `K_uθ(o) = K_uθ(0) + K_uu·[o]×` and
    /// `K_θθ(o) = K_θθ(0) + K_uθ(0)ᵀ·[o]× − [o]×·K_uθ(0) − [o]×·K_uu·[o]×`.
    pub fn about(&self, o: &Point3<f64>) -> StiffnessBlocks {
        let ox = o.coords.cross_matrix();
        StiffnessBlocks {
            translation: self.translation,
            coupling: self.coupling + self.translation * ox,
            rotation: self.rotation + self.coupling.transpose() * ox
                - ox * self.coupling
                - ox * self.translation * ox,
        }
    }

    /// The same stiffness in another frame: `self` is given in a frame whose pose in the new
    /// one is `pose` (positions `x' = R·x + t`, normals `n' = R·n`); the result is about the
    /// new frame's origin. It is the rotation of every block, then [`about`](Self::about) the
    /// point `−t`: `gᵢ' = [R·nᵢ; R·(xᵢ × nᵢ) + t × R·nᵢ]`.
    pub fn transformed(&self, pose: &Isometry3<f64>) -> ContactStiffness {
        let r = pose.rotation.to_rotation_matrix();
        let r = r.matrix();
        let rotated = ContactStiffness {
            translation: r * self.translation * r.transpose(),
            coupling: r * self.coupling * r.transpose(),
            rotation: r * self.rotation * r.transpose(),
        };
        let b = rotated.about(&Point3::from(-pose.translation.vector));
        ContactStiffness {
            translation: b.translation,
            coupling: b.coupling,
            rotation: b.rotation,
        }
    }

    /// The point `c + h·n` on the normal through `c` (m, world) about which a translation
    /// along `t2` and a rotation about `t1` are uncoupled (`t2ᵀ·K_uθ·t1 = 0`), for the
    /// right-handed unit frame `(n, t1, t2)`: `h = −t2ᵀ·K_uθ(c)·t1 / (t2ᵀ·K_uu·t2)`, limited to
    /// `|h| ≤ max_offset_m`. With `t1` the flexion axis this is the centre of the sagittal
    /// curvature the patch conforms to (the femoral condyle's centre for a sphere in a
    /// concentric dish); `h = 0` when the patch has no tangential stiffness (a flat contact,
    /// where nothing couples).
    pub fn sagittal_pivot(
        &self,
        c: &Point3<f64>,
        n: &Vector3<f64>,
        t1: &Vector3<f64>,
        t2: &Vector3<f64>,
        max_offset_m: f64,
    ) -> Point3<f64> {
        let blocks = self.about(c);
        let k_t2 = t2.dot(&(blocks.translation * t2));
        let k_normal = n.dot(&(blocks.translation * n));
        let coupling = t2.dot(&(blocks.coupling * t1));
        let h = if k_t2 > 1e-9 * k_normal.abs() && k_t2 > 0.0 {
            (-coupling / k_t2).clamp(-max_offset_m, max_offset_m)
        } else {
            0.0
        };
        c + n * h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Elements on a sphere of radius `r` about `centre`, normals radial (a sphere in a
    /// concentric dish), over a cap of half-angle `cap` around −y.
    fn concentric(centre: Vector3<f64>, r: f64, cap: f64) -> ContactStiffness {
        let mut s = ContactStiffness::default();
        for i in 0..9 {
            for j in 0..9 {
                let (a, b) = (cap * (i as f64 - 4.0) / 4.0, cap * (j as f64 - 4.0) / 4.0);
                let d = Vector3::new(a.sin(), -(a.cos() * b.cos()), b.sin() * a.cos()).normalize();
                s.add(1e7 * (1.0 + 0.1 * i as f64), &(centre + d * r), &(-d));
            }
        }
        s
    }

    #[test]
    fn turning_about_a_concentric_centre_presses_nothing() {
        let centre = Vector3::new(0.02, 0.3, -0.01);
        let s = concentric(centre, 0.038, 0.2);
        let b = s.about(&Point3::from(centre));
        let scale = s.translation.norm();
        assert!(b.coupling.norm() < 1e-9 * scale, "{}", b.coupling.norm());
        assert!(
            b.rotation.norm() < 1e-9 * scale * 0.038,
            "{}",
            b.rotation.norm()
        );
        // About the contact point they are not nil.
        let cop = centre - Vector3::y() * 0.038;
        assert!(s.about(&Point3::from(cop)).coupling.norm() > 1e-3 * scale);
    }

    #[test]
    fn the_sagittal_pivot_of_a_concentric_patch_is_the_centre() {
        let centre = Vector3::new(0.02, 0.3, -0.01);
        let s = concentric(centre, 0.038, 0.2);
        let cop = Point3::from(centre - Vector3::y() * 0.038);
        let (n, t1, t2) = (Vector3::y(), Vector3::x(), -Vector3::z());
        assert!((n.cross(&t1) - t2).norm() < 1e-15);
        let pivot = s.sagittal_pivot(&cop, &n, &t1, &t2, 0.2);
        assert!((pivot.coords - centre).norm() < 1e-9, "{pivot}");
        // Limited, and nothing to find on a flat patch.
        assert!((s.sagittal_pivot(&cop, &n, &t1, &t2, 0.01) - cop).norm() - 0.01 < 1e-15);
        let mut flat = ContactStiffness::default();
        flat.add(1e7, &cop.coords, &n);
        flat.add(1e7, &(cop.coords + Vector3::z() * 1e-3), &n);
        assert_eq!(flat.sagittal_pivot(&cop, &n, &t1, &t2, 0.2), cop);
    }

    #[test]
    fn a_transformed_sum_equals_the_sum_of_transformed_elements() {
        let pose = Isometry3::new(Vector3::new(0.1, -0.4, 0.25), Vector3::new(0.3, -1.1, 0.7));
        let (mut local, mut world) = (ContactStiffness::default(), ContactStiffness::default());
        for i in 0..6 {
            let f = i as f64;
            let x = Point3::new(0.01 * f, 0.02 - 0.004 * f * f, -0.01 * f);
            let n = Vector3::new(0.2 * f.cos(), 1.0, -0.1 * f).normalize();
            local.add(1e7 * (1.0 + f), &x.coords, &n);
            world.add(1e7 * (1.0 + f), &(pose * x).coords, &(pose * n));
        }
        let t = local.transformed(&pose);
        let scale = world.translation.norm();
        assert!((t.translation - world.translation).norm() < 1e-12 * scale);
        assert!((t.coupling - world.coupling).norm() < 1e-12 * scale);
        assert!((t.rotation - world.rotation).norm() < 1e-12 * scale);
    }

    #[test]
    fn moved_blocks_equal_the_sums_about_the_new_point() {
        let s = concentric(Vector3::new(0.0, 0.3, 0.0), 0.03, 0.3);
        let o = Point3::new(0.05, -0.1, 0.2);
        // The same elements summed directly about o (their positions taken from o).
        let direct = concentric(Vector3::new(0.0, 0.3, 0.0) - o.coords, 0.03, 0.3);
        let b = s.about(&o);
        let scale = s.translation.norm();
        assert!((b.translation - direct.translation).norm() < 1e-12 * scale);
        assert!((b.coupling - direct.coupling).norm() < 1e-9 * scale);
        assert!((b.rotation - direct.rotation).norm() < 1e-9 * scale);
        // K(o) is symmetric positive semi-definite: K_θθ symmetric, eigenvalues ≥ 0.
        assert!((b.rotation - b.rotation.transpose()).norm() < 1e-9 * scale);
        assert!(b.rotation.symmetric_eigenvalues().min() > -1e-9 * scale);
    }
}
