//! [`CoronalProfile`]: the medio-lateral shape of a femoral component across its width.

use serde::{Deserialize, Serialize};

/// Coronal (medio-lateral) profile of a femoral component: two convex condyles with a concave
/// groove between them, the same at every point of the J-curve.
///
/// `offset(x)` is the distance (m, ≤ 0) of the surface from the J-curve along its outward
/// normal at medio-lateral position `x`: 0 on the condyle crests at `x = ±condyle_offset`,
/// negative elsewhere. Each condyle is a flat band of half-width `flat_half_width` rounded on
/// both sides by circles of radius `coronal_radius` (`flat_half_width = 0` gives a toroidal
/// condyle; `coronal_radius` equal to a single J-curve radius gives a sphere). Between the
/// condyles a concave circle of radius `groove_radius`, tangent to both, forms the trochlear
/// groove and intercondylar region on which the patella rides.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoronalProfile {
    /// Distance of each condyle crest from the mid-plane (m).
    pub condyle_offset: f64,
    /// Half-width of the flat crest band of each condyle (m).
    pub flat_half_width: f64,
    /// Coronal radius of the condyle flanks (m).
    pub coronal_radius: f64,
    /// Radius of the concave groove between the condyles (m).
    pub groove_radius: f64,
}

impl CoronalProfile {
    /// Distance from the mid-plane to the inner edge of the flat band (m).
    fn inner_edge(&self) -> f64 {
        self.condyle_offset - self.flat_half_width
    }

    /// Height of the groove circle's centre above the crest level (m).
    fn groove_centre(&self) -> f64 {
        let e = self.inner_edge();
        ((self.coronal_radius + self.groove_radius).powi(2) - e * e).sqrt() - self.coronal_radius
    }

    /// |x| at which the groove meets the condyle flank (m).
    pub fn groove_tangent_x(&self) -> f64 {
        self.inner_edge() * self.groove_radius / (self.coronal_radius + self.groove_radius)
    }

    /// Groove depth below the crests at the mid-plane (m, positive).
    pub fn groove_depth(&self) -> f64 {
        self.groove_radius - self.groove_centre()
    }

    /// Outward offset of the surface at medio-lateral position `x` (m, ≤ 0).
    pub fn offset(&self, x: f64) -> f64 {
        let ax = x.abs();
        let rc = self.coronal_radius;
        let flank = |u: f64| -(rc - (rc * rc - (u * u).min(rc * rc)).sqrt());
        if ax < self.groove_tangent_x() {
            self.groove_centre() - (self.groove_radius.powi(2) - ax * ax).max(0.0).sqrt()
        } else if ax < self.inner_edge() {
            flank(self.inner_edge() - ax)
        } else if ax <= self.condyle_offset + self.flat_half_width {
            0.0
        } else {
            flank(ax - self.condyle_offset - self.flat_half_width)
        }
    }

    /// Checks the profile is well formed over `|x| ≤ half_width`.
    pub fn validate(&self, half_width: f64) -> Result<(), String> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(self.condyle_offset) && ok(self.coronal_radius) && ok(self.groove_radius)) {
            return Err("condyle offset, coronal and groove radii must be positive".into());
        }
        if !(self.flat_half_width >= 0.0 && self.flat_half_width < self.condyle_offset) {
            return Err("flat band must be narrower than the condyle offset".into());
        }
        if self.coronal_radius + self.groove_radius <= self.inner_edge() {
            return Err("groove and condyle circles cannot meet: increase the radii".into());
        }
        if half_width - self.condyle_offset - self.flat_half_width >= self.coronal_radius {
            return Err("component wider than the coronal radius allows".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profile() -> CoronalProfile {
        CoronalProfile {
            condyle_offset: 0.025,
            flat_half_width: 0.0,
            coronal_radius: 0.030,
            groove_radius: 0.024,
        }
    }

    #[test]
    fn crests_are_zero_and_groove_depth_matches_hand_value() {
        let p = profile();
        assert_eq!(p.offset(0.025), 0.0);
        assert_eq!(p.offset(-0.025), 0.0);
        // hc = sqrt(0.054² − 0.025²) − 0.030; depth = 0.024 − hc = 6.136 mm.
        let hand = 0.024 - ((0.054f64.powi(2) - 0.025f64.powi(2)).sqrt() - 0.030);
        assert!((p.groove_depth() - hand).abs() < 1e-15);
        assert!((p.offset(0.0) + hand).abs() < 1e-15);
    }

    #[test]
    fn profile_is_continuous_at_the_tangent_point() {
        let p = profile();
        let xt = p.groove_tangent_x();
        assert!((p.offset(xt - 1e-9) - p.offset(xt + 1e-9)).abs() < 1e-8);
        let slope = |x: f64| (p.offset(x + 1e-7) - p.offset(x - 1e-7)) / 2e-7;
        assert!(
            (slope(xt - 1e-6) - slope(xt + 1e-6)).abs() < 1e-3,
            "slopes differ: tangency"
        );
    }
}
