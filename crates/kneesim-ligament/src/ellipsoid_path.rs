//! [`EllipsoidPath`]: a path from `P` to `S` over an ellipsoid: the planar path through its
//! centre (the start), and the shortest path, found by shooting a surface geodesic from a
//! tangent point of `P` until its end's tangent line passes through `S`.

use nalgebra::{Matrix2, Vector2, Vector3};

use crate::wrap_section::around_circle;

/// RK4 steps along the geodesic for the residuals. On a sphere of radius `R` an arc of angle
/// `θ` in `n` steps is integrated with a phase error of about `n·(θ/n)⁵/120`: for `θ = π`,
/// 1.1·10⁻⁶ rad (27 nm on 25 mm), for `θ = 1`, 3.5·10⁻⁹ rad; the ellipsoid's is of the same
/// order with `θ` its total turning.
const FINE_STEPS: usize = 24;

/// RK4 steps for the finite-difference Jacobian that starts the iteration (Broyden's updates
/// from the fine residuals correct it).
const COARSE_STEPS: usize = 8;

/// Newton iterations before giving up (the caller keeps its planar path then).
const MAX_ITERATIONS: usize = 25;

/// A path over an ellipsoid with semi-axes `a` (m) about the origin of its frame: straight
/// from `P` to the tangent point `t1`, along the surface (`arc` long) to `t2`, straight to
/// `S`, both straight parts tangent to the surface (m, ellipsoid frame).
///
/// - [`planar`](Self::planar): in the plane through `P`, `S` and the centre, round the
///   ellipse it cuts. In coordinates scaled by `1/a` the ellipsoid is the unit sphere and
///   that ellipse a great circle, so the tangent points are the circle's (tangency and planes
///   through the centre are kept by the scaling); the arc is the ellipse's between them, by
///   Gauss–Legendre quadrature of `|a ∘ dû/dθ|` (4 × 8 nodes).
/// - [`geodesic_from`](Self::geodesic_from): the shortest path. The unknowns are `t1`'s place on the
///   horizon of `P` (the points whose tangent plane passes through `P`: in the scaled
///   coordinates a circle on the unit sphere), an angle `φ`, and the geodesic's length `s`.
///   From `t1` the geodesic starts along `t1 − P` (tangent by construction) and is integrated
///   (RK4, unit speed, `x'' = −(x'ᵀ D x' / |D x|²) D x` with `D = diag(1/a²)`) to its end
///   `X`, direction `V`. The two residuals (m) say whether `S` lies on the tangent line
///   `X + λV`: `r₁ = n(X)·(S − X)` (on the tangent plane, `n` the unit normal) and
///   `r₂ = (n × V)·(S − X)` (on the line). Newton's method from the planar path drives both
///   to zero. At the solution the length `|P − t1| + s + |S − X|` is stationary in `(φ, s)`
///   (the first variation of a geodesic whose ends continue into tangent lines), so errors
///   left in `(φ, s)` change it only to second order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EllipsoidPath {
    /// Where the path touches the surface coming from `P`.
    pub t1: Vector3<f64>,
    /// Where the path leaves the surface towards `S`.
    pub t2: Vector3<f64>,
    /// Length along the surface from `t1` to `t2` (m).
    pub arc: f64,
    /// A point of the surface halfway along the arc (for the quadrant test).
    pub middle: Vector3<f64>,
}

/// The horizon of `P`: in coordinates scaled by `1/a`, the circle of centre `p̂/|p̂|²` and radius
/// `√(1 − 1/|p̂|²)` in the plane normal to `p̂`.
struct Horizon {
    radii: Vector3<f64>,
    centre: Vector3<f64>,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    radius: f64,
}

impl Horizon {
    /// `None` when `p` is not outside the ellipsoid.
    fn new(radii: &Vector3<f64>, p: &Vector3<f64>) -> Option<Self> {
        let ph = p.component_div(radii);
        let d2 = ph.norm_squared();
        if !(d2 > 1.0) {
            return None;
        }
        let u = ph / d2.sqrt();
        let e1 = u.cross(&Vector3::ith(u.iamin(), 1.0)).normalize();
        Some(Self {
            radii: *radii,
            centre: ph / d2,
            e1,
            e2: u.cross(&e1),
            radius: (1.0 - 1.0 / d2).sqrt(),
        })
    }

    /// The horizon's point at angle `phi` (m, ellipsoid frame).
    fn point(&self, phi: f64) -> Vector3<f64> {
        let (sin, cos) = phi.sin_cos();
        (self.centre + (self.e1 * cos + self.e2 * sin) * self.radius).component_mul(&self.radii)
    }

    /// The angle of the horizon point nearest to `x` (m, ellipsoid frame).
    fn angle_of(&self, x: &Vector3<f64>) -> f64 {
        let w = x.component_div(&self.radii) - self.centre;
        w.dot(&self.e2).atan2(w.dot(&self.e1))
    }
}

/// Where a trial `(φ, s)` ends.
struct Shot {
    t1: Vector3<f64>,
    end: Vector3<f64>,
    direction: Vector3<f64>,
    middle: Vector3<f64>,
    residual: Vector2<f64>,
}

/// A geodesic's start (point, unit tangent) and length, and its end (point, unit tangent)
/// and middle point.
type Start = (Vector3<f64>, Vector3<f64>, f64);
type End = (Vector3<f64>, Vector3<f64>, Vector3<f64>);

/// The ellipsoid's surface for the geodesic equation: `D = diag(1/a²)`.
struct Surface {
    inv_sq: Vector3<f64>,
}

impl Surface {
    /// The geodesic's acceleration at `x` with velocity `v`: `−(vᵀ D v / |D x|²) D x`.
    fn acceleration(&self, x: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let g = x.component_mul(&self.inv_sq);
        -g * (v.dot(&v.component_mul(&self.inv_sq)) / g.norm_squared())
    }

    /// One RK4 step of `h` from `(x, v)`.
    #[inline(always)]
    fn step(&self, x: &Vector3<f64>, v: &Vector3<f64>, h: f64) -> (Vector3<f64>, Vector3<f64>) {
        let a1 = self.acceleration(x, v);
        let (x2, v2) = (x + v * (0.5 * h), v + a1 * (0.5 * h));
        let a2 = self.acceleration(&x2, &v2);
        let (x3, v3) = (x + v2 * (0.5 * h), v + a2 * (0.5 * h));
        let a3 = self.acceleration(&x3, &v3);
        let (x4, v4) = (x + v3 * h, v + a3 * h);
        let a4 = self.acceleration(&x4, &v4);
        (
            x + (v + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0),
            v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0),
        )
    }

    /// The geodesic from `x` along the unit tangent `v`, `length` long, in `steps` (even) RK4
    /// steps: its end point, end direction and middle point.
    fn integrate(&self, (x, v, length): Start, steps: usize) -> End {
        let h = length / steps as f64;
        let (mut x, mut v, mut middle) = (x, v, x);
        for i in 0..steps {
            if i == steps / 2 {
                middle = x;
            }
            (x, v) = self.step(&x, &v, h);
        }
        (x, v.normalize(), middle)
    }
}

impl EllipsoidPath {
    /// Total length with end points `p` and `s` (m).
    pub fn length(&self, p: &Vector3<f64>, s: &Vector3<f64>) -> f64 {
        (self.t1 - p).norm() + self.arc + (s - self.t2).norm()
    }

    /// The planar paths from `p` to `s` (m, ellipsoid frame, both outside) over the ellipsoid
    /// of semi-axes `radii` (m), one each way round.
    pub fn planar(radii: &Vector3<f64>, p: &Vector3<f64>, s: &Vector3<f64>) -> [Self; 2] {
        let (ph, sh) = (p.component_div(radii), s.component_div(radii));
        let e1 = ph.normalize();
        let mut normal = ph.cross(&sh);
        if normal.norm() < 1e-12 * ph.norm() * sh.norm() {
            // P, S and the centre in a line: any plane through it; the one with the axis
            // the line is most perpendicular to.
            normal = e1.cross(&Vector3::ith(e1.iamin(), 1.0));
        }
        let e2 = normal.cross(&e1).normalize();
        let lift = |v: &Vector2<f64>| (e1 * v.x + e2 * v.y).component_mul(radii);
        let (p2, s2) = (
            Vector2::new(ph.dot(&e1), 0.0),
            Vector2::new(sh.dot(&e1), sh.dot(&e2)),
        );
        [1.0, -1.0].map(|side| {
            let c = around_circle(&p2, &s2, 1.0, side);
            // On the unit circle the arc is the sweep; θ runs from t1's angle against the
            // side (clockwise for +1).
            let start = c.t1.y.atan2(c.t1.x);
            let speed = |tau: f64| {
                let (sin, cos) = (start - side * tau).sin_cos();
                (e2 * cos - e1 * sin).component_mul(radii).norm()
            };
            Self {
                t1: lift(&c.t1),
                t2: lift(&c.t2),
                arc: gauss_legendre(speed, c.arc),
                middle: lift(&c.middle),
            }
        })
    }

    /// The shortest path from `p` to `s` (m, ellipsoid frame) over the ellipsoid of semi-axes
    /// `radii` (m), by Newton's method from the nearby path `start` (the planar one on the
    /// same side, or the last step's path). The iteration's Jacobian in `(φ, s)` starts from
    /// `jacobian` (the last solve's, for a nearby `p` and `s`) if given, else from finite
    /// differences. Returns the path and the Jacobian it ended with (none if it converged at
    /// once without one); `None` when it does not converge or ends behind `s`: the caller
    /// keeps its start then.
    pub fn geodesic_from(
        radii: &Vector3<f64>,
        p: &Vector3<f64>,
        s: &Vector3<f64>,
        start: &Self,
        jacobian: Option<Matrix2<f64>>,
    ) -> Option<(Self, Option<Matrix2<f64>>)> {
        let horizon = Horizon::new(radii, p)?;
        let surface = Surface {
            inv_sq: radii.map(|r| 1.0 / (r * r)),
        };
        let scale = radii.max();
        let start_of = |phi: f64, length: f64| -> Start {
            let t1 = horizon.point(phi);
            (t1, (t1 - p).normalize(), length)
        };
        let shot_of = |(t1, _, _): Start, (end, direction, middle): End| -> Shot {
            let normal = end.component_mul(&surface.inv_sq).normalize();
            let to_s = s - end;
            Shot {
                t1,
                end,
                direction,
                middle,
                residual: Vector2::new(normal.dot(&to_s), normal.cross(&direction).dot(&to_s)),
            }
        };
        let shoot = |phi: f64, length: f64, steps: usize| {
            let start = start_of(phi, length);
            shot_of(start, surface.integrate(start, steps))
        };
        let mut x = Vector2::new(horizon.angle_of(&start.t1), start.arc.max(1e-6 * scale));
        let mut previous: Option<(Vector2<f64>, Vector2<f64>)> = None;
        let mut given = jacobian;
        let mut jacobian = Matrix2::zeros();
        let mut have_jacobian = false;
        for _ in 0..MAX_ITERATIONS {
            let shot = shoot(x.x, x.y, FINE_STEPS);
            let r = shot.residual;
            if r.norm() < 1e-9 * scale {
                // Converged at once: the caller's Jacobian is still the one to start from.
                let last = if have_jacobian { Some(jacobian) } else { given };
                return Self::accept(&shot, x.y, s).map(|path| (path, last));
            }
            have_jacobian = true;
            match (previous, given.take()) {
                // Broyden's update of the Jacobian with the last step, while the residual
                // at least halves.
                (Some((dx, r_old)), _) if r.norm() < 0.5 * r_old.norm() => {
                    jacobian += (r - r_old - jacobian * dx) * dx.transpose() / dx.norm_squared();
                }
                // The caller's, at the first iteration.
                (None, Some(j)) => jacobian = j,
                _ => jacobian = Self::jacobian(&shoot, &x, scale),
            }
            let step = jacobian.try_inverse()? * r;
            // A damped step: the angle by at most 0.3 rad; the length shrinks by at most
            // three quarters (it stays positive), and may grow as far as the step says.
            let damping = (0.3 / step.x.abs()).min(1.0);
            let next = Vector2::new(
                x.x - damping * step.x,
                (x.y - damping * step.y).max(0.25 * x.y),
            );
            previous = Some((next - x, r));
            x = next;
        }
        None
    }

    /// The residuals' Jacobian in `(φ, s)` at `x` by forward differences of coarse shots.
    fn jacobian(
        shoot: &impl Fn(f64, f64, usize) -> Shot,
        x: &Vector2<f64>,
        scale: f64,
    ) -> Matrix2<f64> {
        let (d_phi, d_length) = (1e-7, 1e-7 * scale);
        let base = shoot(x.x, x.y, COARSE_STEPS).residual;
        Matrix2::from_columns(&[
            (shoot(x.x + d_phi, x.y, COARSE_STEPS).residual - base) / d_phi,
            (shoot(x.x, x.y + d_length, COARSE_STEPS).residual - base) / d_length,
        ])
    }

    /// The converged shot, if `s` lies ahead of its end.
    fn accept(shot: &Shot, length: f64, s: &Vector3<f64>) -> Option<Self> {
        ((s - shot.end).dot(&shot.direction) > 0.0 && length > 0.0).then_some(Self {
            t1: shot.t1,
            t2: shot.end,
            arc: length,
            middle: shot.middle,
        })
    }
}

/// `∫₀^span f` by Gauss–Legendre quadrature, 8 nodes on each quarter of the span.
fn gauss_legendre(f: impl Fn(f64) -> f64, span: f64) -> f64 {
    const NODES: [(f64, f64); 4] = [
        (0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.525_532_409_916_329, 0.313_706_645_877_887_3),
        (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
        (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    ];
    let half = span / 8.0;
    (0..4)
        .map(|k| {
            let centre = half * (2 * k + 1) as f64;
            NODES
                .iter()
                .map(|&(x, w)| w * (f(centre - half * x) + f(centre + half * x)))
                .sum::<f64>()
                * half
        })
        .sum()
}
