//! [`JCurve`]: the sagittal profile of a femoral condyle as tangent-continuous circular arcs.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// One circular arc of a [`JCurve`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JArc {
    /// Radius of curvature (m).
    pub radius: f64,
    /// Normal angle θ at which this arc ends (rad); see [`JCurve`] for the angle convention.
    pub end_angle: f64,
}

/// Sagittal profile of a femoral condyle ("J-curve"): tangent-continuous circular arcs.
///
/// Points are parametrised by the angle θ of the outward surface normal in the sagittal (y, z)
/// plane, measured from distal (−y) towards posterior (−z): `n(θ) = (−cos θ, −sin θ)` as
/// (y, z). θ = 0 is the most distal point, θ = 90° the most posterior, θ = −90° faces
/// anterior. In extension the femur touches the tibia at θ ≈ 0; at flexion α it touches near
/// θ = α. The arc that contains θ = 0 (the distal arc) is centred at the origin of the femoral
/// frame, so that origin is the centre of the distal condyle: the knee centre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JCurve {
    /// Normal angle where the first arc starts (rad), the anterior end.
    pub start_angle: f64,
    /// Arcs from anterior to posterior; each ends where the next starts.
    pub arcs: Vec<JArc>,
}

impl JCurve {
    /// A single-radius curve from `start_angle` to `end_angle` (rad).
    pub fn single(radius: f64, start_angle: f64, end_angle: f64) -> Self {
        Self {
            start_angle,
            arcs: vec![JArc { radius, end_angle }],
        }
    }

    /// Outward normal at θ, as a (y, z) vector.
    pub fn normal(theta: f64) -> Vector2<f64> {
        Vector2::new(-theta.cos(), -theta.sin())
    }

    /// The normal angle where the curve ends (rad).
    pub fn end_angle(&self) -> f64 {
        self.arcs.last().map_or(self.start_angle, |a| a.end_angle)
    }

    /// Start angle of arc `i`.
    fn arc_start(&self, i: usize) -> f64 {
        if i == 0 {
            self.start_angle
        } else {
            self.arcs[i - 1].end_angle
        }
    }

    /// Index of the arc containing θ = 0, or the nearest one.
    fn distal_index(&self) -> usize {
        // How far θ = 0 lies outside arc i (0 inside it).
        let distance = |i: usize| {
            let (a, b) = (self.arc_start(i), self.arcs[i].end_angle);
            if a > 0.0 {
                a
            } else if b < 0.0 {
                -b
            } else {
                0.0
            }
        };
        (0..self.arcs.len())
            .min_by(|&i, &j| distance(i).total_cmp(&distance(j)))
            .unwrap_or(0)
    }

    /// Centre of every arc (y, z), the distal arc's at the origin.
    pub fn centres(&self) -> Vec<Vector2<f64>> {
        let n = self.arcs.len();
        let mut c = vec![Vector2::zeros(); n];
        let k = self.distal_index();
        for i in k + 1..n {
            let b = self.arcs[i - 1].end_angle;
            c[i] = c[i - 1] + (self.arcs[i - 1].radius - self.arcs[i].radius) * Self::normal(b);
        }
        for i in (0..k).rev() {
            let b = self.arcs[i].end_angle;
            c[i] = c[i + 1] + (self.arcs[i + 1].radius - self.arcs[i].radius) * Self::normal(b);
        }
        c
    }

    /// Index of the arc containing θ (clamped to the ends).
    pub fn arc_index(&self, theta: f64) -> usize {
        (0..self.arcs.len())
            .find(|&i| theta <= self.arcs[i].end_angle)
            .unwrap_or(self.arcs.len().saturating_sub(1))
    }

    /// Radius of curvature at θ (m).
    pub fn radius_at(&self, theta: f64) -> f64 {
        self.arcs[self.arc_index(theta)].radius
    }

    /// Smallest radius of any arc (m).
    pub fn min_radius(&self) -> f64 {
        self.arcs
            .iter()
            .map(|a| a.radius)
            .fold(f64::INFINITY, f64::min)
    }

    /// Point of the curve at θ offset by `offset` along the outward normal, as (y, z), m.
    pub fn point(&self, centres: &[Vector2<f64>], theta: f64, offset: f64) -> Vector2<f64> {
        let i = self.arc_index(theta);
        centres[i] + (self.arcs[i].radius + offset) * Self::normal(theta)
    }

    /// Arc length of the curve from the start to the end (m).
    pub fn length(&self) -> f64 {
        (0..self.arcs.len())
            .map(|i| self.arcs[i].radius * (self.arcs[i].end_angle - self.arc_start(i)))
            .sum()
    }

    /// `count + 1` normal angles from start to end, evenly spaced in arc length.
    pub fn samples(&self, count: usize) -> Vec<f64> {
        let total = self.length();
        let count = count.max(1);
        let mut out = Vec::with_capacity(count + 1);
        for j in 0..=count {
            let mut s = total * j as f64 / count as f64;
            let mut theta = self.end_angle();
            for i in 0..self.arcs.len() {
                let a0 = self.arc_start(i);
                let len = self.arcs[i].radius * (self.arcs[i].end_angle - a0);
                if s <= len || i + 1 == self.arcs.len() {
                    theta = (a0 + s / self.arcs[i].radius).min(self.arcs[i].end_angle);
                    break;
                }
                s -= len;
            }
            out.push(theta);
        }
        out
    }

    /// Checks that the arcs are ordered and their radii positive.
    pub fn validate(&self) -> Result<(), String> {
        if self.arcs.is_empty() {
            return Err("J-curve has no arcs".into());
        }
        let mut prev = self.start_angle;
        for (i, a) in self.arcs.iter().enumerate() {
            if !(a.radius > 0.0 && a.radius.is_finite()) {
                return Err(format!("arc {i} radius {} m is not positive", a.radius));
            }
            if !(a.end_angle > prev) {
                return Err(format!(
                    "arc {i} ends at {:.1}° before it starts",
                    a.end_angle.to_degrees()
                ));
            }
            prev = a.end_angle;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_ending_before_the_distal_point_keeps_the_nearest_arc_at_the_origin() {
        // A trochlea-only curve (flange to −5°) shares its arcs with the full J-curve: the arc
        // nearest θ = 0 (the last, 38 mm) has its centre at the origin, so both curves lie on
        // each other.
        let arcs = |end: f64| {
            vec![
                JArc {
                    radius: 0.150,
                    end_angle: (-90f64).to_radians(),
                },
                JArc {
                    radius: 0.030,
                    end_angle: (-20f64).to_radians(),
                },
                JArc {
                    radius: 0.038,
                    end_angle: end.to_radians(),
                },
            ]
        };
        let start = (-100f64).to_radians();
        let full = JCurve {
            start_angle: start,
            arcs: arcs(45.0),
        };
        let partial = JCurve {
            start_angle: start,
            arcs: arcs(-5.0),
        };
        assert!(partial.centres()[2].norm() < 1e-15);
        for deg in [-95.0, -60.0, -10.0] {
            let t = f64::to_radians(deg);
            let (a, b) = (
                full.point(&full.centres(), t, 0.0),
                partial.point(&partial.centres(), t, 0.0),
            );
            assert!((a - b).norm() < 1e-12, "{deg}°: {a:?} vs {b:?}");
        }
    }

    #[test]
    fn multi_radius_curve_is_continuous_and_distal_centre_at_origin() {
        let c = JCurve {
            start_angle: (-100f64).to_radians(),
            arcs: vec![
                JArc {
                    radius: 0.030,
                    end_angle: (-10f64).to_radians(),
                },
                JArc {
                    radius: 0.038,
                    end_angle: 40f64.to_radians(),
                },
                JArc {
                    radius: 0.024,
                    end_angle: 100f64.to_radians(),
                },
                JArc {
                    radius: 0.016,
                    end_angle: 140f64.to_radians(),
                },
            ],
        };
        let centres = c.centres();
        assert!(centres[1].norm() < 1e-15);
        for i in 0..3 {
            let b = c.arcs[i].end_angle;
            let left = centres[i] + c.arcs[i].radius * JCurve::normal(b);
            let right = centres[i + 1] + c.arcs[i + 1].radius * JCurve::normal(b);
            assert!((left - right).norm() < 1e-12, "gap at arc boundary {i}");
        }
        // Distal point is straight below the centre at the distal radius.
        let p = c.point(&centres, 0.0, 0.0);
        assert!((p - Vector2::new(-0.038, 0.0)).norm() < 1e-15);
        let s = c.samples(100);
        assert_eq!(s.len(), 101);
        assert!((s[0] - c.start_angle).abs() < 1e-12 && (s[100] - c.end_angle()).abs() < 1e-12);
        assert!(s.windows(2).all(|w| w[1] > w[0]));
    }
}
