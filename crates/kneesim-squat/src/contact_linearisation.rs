//! [`ContactLinearisation`]: an elastic-foundation load linearised about the pose it was
//! evaluated at, in the axes of the joint that carries it.

#[cfg(doc)]
use kneesim_contact::ContactStiffness;
use kneesim_contact::{ContactLoad, StiffnessBlocks};
use nalgebra::{Isometry3, Matrix3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};

/// The frame's origin moves at most this far from the centre of pressure along the normal
/// (m): beyond it a patch is flat enough that the coupling does not matter.
const MAX_PIVOT_OFFSET_M: f64 = 0.2;

/// Index of the twist about the normal in joint coordinates, which no spring carries.
const TWIST: usize = 3;

/// A compliant contact's load linearised at its evaluation, in joint coordinates
/// `q = [u; θ]`: the femur's translation and rotation (`2·asin` of the relative rotation's
/// imaginary parts, rapier's angular joint coordinates) relative to the compliant body since
/// the evaluation, about the frame's origin `o` and along its axes `(n, t1, t2)` — `n` the
/// pressure resultant's direction, `t1` as close to the medio-lateral x axis as `n` allows.
/// Generalised forces are on the femur, along and about those axes (N, N·m).
///
/// The load at `q` is predicted as `Q(q) = Q₀ − K·q`, with `Q₀ = [F₀, 0, 0, 0, 0, 0]` (the
/// resultant passes through `o`) and `K` the material [`ContactStiffness`] about `o` in these
/// axes. [`springs`](Self::springs) is the part a joint carries implicitly, axis by axis: the
/// diagonal of `K` on the normal (`K_nn = Σ kᵢ·(nᵢ·n)²`: an element whose normal leans from
/// the resultant's is pressed less by an approach along `n` and pushes less along it), the
/// two tangents and the two tilts, nothing on the twist. [`coupling`](Self::coupling) is the rest of `K·q`, the
/// coupling between the axes.
///
/// **The origin** is on the normal through the centre of pressure, where the
/// antero-posterior translation and the flexion tilt uncouple
/// ([`ContactStiffness::sagittal_pivot`]): the centre of the sagittal curvature the patch
/// conforms to. About the centre of pressure that coupling is as large as it can be on a
/// conforming patch, so independent springs there resist rolling; about this origin rolling
/// and spinning of the condyle press nothing (`docs/notes/compliant-contact.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLinearisation {
    /// The frame at the evaluation (world): origin `o`, axes `(n, t1, t2)`.
    pub frame: Isometry3<f64>,
    /// The frame in the compliant body's frame.
    pub frame_on_compliant: Isometry3<f64>,
    /// The frame in the femur's frame.
    pub frame_on_femur: Isometry3<f64>,
    /// The pressure resultant `F₀` (N, along `n`).
    pub resultant_n: f64,
    /// The stiffness each axis carries on its own (N/m, N·m/rad), in joint coordinates order.
    pub springs: [f64; 6],
    /// The per-element Hunt–Crossley damping each axis carries on its own (N·s/m, N·m·s/rad):
    /// the diagonal of `β·Σ pᵢAᵢ·gᵢ·gᵢᵀ` about `o`, none on the twist.
    pub dampers: [f64; 6],
    /// `K` in joint coordinates.
    pub stiffness: Matrix6<f64>,
}

/// Unit tangent axes completing the normal `n` to a right-handed frame `(n, t1, t2)`, `t1` as
/// close to the medio-lateral x axis as the normal allows.
fn tangent_axes(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let seed = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::z()
    };
    let t1 = (seed - n * n.dot(&seed)).normalize();
    (t1, n.cross(&t1))
}

/// `Bᵀ·[K_uu K_uθ; K_uθᵀ K_θθ]·B`, `B = diag(basis, basis)`.
fn in_axes(k: &StiffnessBlocks, basis: &Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    let blocks = [
        (0, 0, k.translation),
        (0, 3, k.coupling),
        (3, 0, k.coupling.transpose()),
        (3, 3, k.rotation),
    ];
    for (r, c, block) in blocks {
        m.fixed_view_mut::<3, 3>(r, c)
            .copy_from(&(basis.transpose() * block * basis));
    }
    m
}

impl ContactLinearisation {
    /// The linearisation of `load`, evaluated with the compliant body at `compliant` and the
    /// femur at `femur` (world poses), with Hunt–Crossley damping `beta` (s/m); `None` for an
    /// unloaded contact.
    pub fn new(
        load: &ContactLoad,
        beta: f64,
        compliant: &Isometry3<f64>,
        femur: &Isometry3<f64>,
    ) -> Option<Self> {
        let force = load.pressure_force_n.norm();
        let k = load.normal_stiffness_n_per_m;
        if !(force > 0.0 && k > 0.0) {
            return None;
        }
        let n = load.pressure_force_n / force;
        let (t1, t2) = tangent_axes(&n);
        let pivot = load.stiffness.sagittal_pivot(
            &load.centre_of_pressure,
            &n,
            &t1,
            &t2,
            MAX_PIVOT_OFFSET_M,
        );
        let basis = Matrix3::from_columns(&[n, t1, t2]);
        let frame = Isometry3::from_parts(
            Translation3::from(pivot.coords),
            UnitQuaternion::from_matrix(&basis),
        );
        let stiffness = in_axes(&load.stiffness.about(&pivot), &basis);
        let damping = in_axes(&load.pressure_tensor.about(&pivot), &basis);
        let mut springs = [0.0; 6];
        let mut dampers = [0.0; 6];
        for i in (0..6).filter(|&i| i != TWIST) {
            springs[i] = stiffness[(i, i)].max(0.0);
            dampers[i] = beta * damping[(i, i)].max(0.0);
        }
        // The normal spring carries the resultant as its offset, so it must not vanish.
        if springs[0] <= 0.0 {
            springs[0] = k;
        }
        Some(Self {
            frame,
            frame_on_compliant: compliant.inverse() * frame,
            frame_on_femur: femur.inverse() * frame,
            resultant_n: force,
            springs,
            dampers,
            stiffness,
        })
    }

    /// The femur's displacement `q` since the evaluation, with the bodies now at `compliant`
    /// and `femur` (world poses).
    pub fn displacement(&self, compliant: &Isometry3<f64>, femur: &Isometry3<f64>) -> Vector6<f64> {
        let relative =
            (compliant * self.frame_on_compliant).inverse() * (femur * self.frame_on_femur);
        let u = relative.translation.vector;
        let quat = relative.rotation.quaternion();
        let sign = if quat.w < 0.0 { -1.0 } else { 1.0 };
        let angle = |v: f64| 2.0 * (sign * v).clamp(-1.0, 1.0).asin();
        Vector6::new(u.x, u.y, u.z, angle(quat.i), angle(quat.j), angle(quat.k))
    }

    /// What independent springs carry at `q`: `Q₀ᵢ − springᵢ·qᵢ` on each axis.
    pub fn carried_by_springs(&self, q: &Vector6<f64>) -> Vector6<f64> {
        let mut load = Vector6::from_fn(|i, _| -self.springs[i] * q[i]);
        load[0] += self.resultant_n;
        load
    }

    /// The coupling the springs leave out at `q`: `−Σⱼ≠ᵢ Kᵢⱼ·qⱼ` on each axis but the twist
    /// (which no spring carries and an evaluation leaves free too).
    pub fn coupling(&self, q: &Vector6<f64>) -> Vector6<f64> {
        let mut c = -(self.stiffness * q);
        for i in 0..6 {
            c[i] += self.stiffness[(i, i)] * q[i];
        }
        c[TWIST] = 0.0;
        c
    }

    /// A load evaluated afresh, with the bodies at `compliant` and `femur`, as a generalised
    /// force in these coordinates: its pressure resultant along the frame's axes as they are
    /// now on the compliant body, and the resultant's moment about the origin as it is now on
    /// the femur (the point the joint's forces act at).
    pub fn generalised(
        &self,
        load: &ContactLoad,
        compliant: &Isometry3<f64>,
        femur: &Isometry3<f64>,
    ) -> Vector6<f64> {
        let axes = (compliant * self.frame_on_compliant).rotation;
        let origin = (femur * self.frame_on_femur).translation.vector;
        let f = load.pressure_force_n;
        let m = (load.centre_of_pressure.coords - origin).cross(&f);
        let (f, m) = (axes.inverse() * f, axes.inverse() * m);
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }
}
