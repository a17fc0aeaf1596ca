//! [`ElasticFoundationSettings`]: the numerical choices of the compliant contact.

use serde::{Deserialize, Serialize};

use crate::FoundationLaw;

/// How the elastic-foundation contact is discretised and damped (`[squat.elastic_foundation]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ElasticFoundationSettings {
    /// Pressure law of the layer. (default: `FoundationLaw::Nonlinear`)
    pub law: FoundationLaw,
    /// Spacing of the height-field grid of the compliant surface (m). (default: 2.5e-4 m)
    pub grid_cell_m: f64,
    /// Femoral triangles larger than twice this are split into query elements of at most this
    /// (m²), up to 8 × 8 per triangle, each within ½–1 of it (n² pieces, or n² halved where
    /// that is fewer: [`SurfaceElements`](crate::SurfaceElements)); a smaller triangle is one
    /// element (a scanned implant's irregular 0.25 mm² facets need no splitting: see
    /// `SurfaceElements`). The contact patch of a conforming knee at 800 N is a few tens of
    /// square millimetres; what sets the size is the ripple of the load as the lattice of
    /// elements slides through the patch ("cogging"). Elements straddling the patch's edge
    /// carry only their pressed part ([`CoveredPart`](crate::CoveredPart)), which halves that
    /// ripple, but the vibration of the leg it drives still grows with the size: on the
    /// default stand-in (2 mm triangles) the tibial centre of pressure vibrates 0.013 mm rms
    /// at 0.15 mm² (unsmoothed χ_path bins differing by a median 0.046), 0.020 mm at 0.3 mm²
    /// (0.066) and 0.044 mm at 0.6 mm² (0.098), for 1, 0.55 and 0.32 × the cost per step. (default: 0.15e-6 m²)
    pub max_element_area_m2: f64,
    /// The same for the femoral elements against the patellar button (m²). χ is measured on
    /// the tibial contacts only, and the patellofemoral patch (60–190 mm² on the default) is
    /// large against its elements: at 0.6 mm² the default squat's forces stay within 0.1 % of
    /// 0.15 mm² at 30/60/90/120° and its unsmoothed χ_path within run-to-run noise, with
    /// about a quarter of the patellar elements to evaluate. (default: 0.6e-6 m²)
    pub patellar_max_element_area_m2: f64,
    /// Elements within this gap of the compliant surface are kept as candidates; the set is
    /// rebuilt when the bodies have moved a third of it (of 1 mm at most) relative to each
    /// other (m). A cost setting: a larger margin keeps more candidates, and the loads stay
    /// the same. (default: 1e-3 m)
    pub search_margin_m: f64,
    /// Of the candidates, those whose deepest vertex is within this clearance of the surface
    /// are evaluated at every evaluation; any other is tested again once the bodies could have
    /// moved it three quarters of its clearance (m; at most `search_margin_m`). On the default
    /// squat the relative motion near the contact is 7–12 µm per 0.25 ms step, 30–50 µm between
    /// two contact updates 1 ms apart. (default: 2e-5 m)
    pub active_margin_m: f64,
    /// Hunt–Crossley damping `β` (s/m): each element's pressure is `p(δ)·(1 + β·δ̇)`, so the
    /// damping vanishes with the load. Linearised for the contact joint as `β·Σ pᵢAᵢ·gᵢgᵢᵀ`
    /// about its pivot ([`ContactLoad::pressure_tensor`](crate::ContactLoad::pressure_tensor)):
    /// `≈ β·F` along the normal, and on the tangential and tilt axes what the patch's normals
    /// make of it. (default: 30 s/m)
    pub damping_s_per_m: f64,
    /// An element loads the surface only if its normal opposes the surface's by at least this
    /// cosine, and the surface's triangles count only if they face its axis by this cosine. (default: 0.2)
    pub min_facing_cos: f64,
    /// Node spacing of the sliding record the wear laws read
    /// ([`SlidingField`](kneesim_trajectory::SlidingField), on each compliant surface; m):
    /// about two femoral elements per node, so that a node's share of the load is smooth
    /// from one contact update to the next. 0 records no sliding (and gives no wear).
    /// (default: 5e-4 m)
    pub sliding_grid_m: f64,
}

impl Default for ElasticFoundationSettings {
    fn default() -> Self {
        Self {
            law: FoundationLaw::Nonlinear,
            grid_cell_m: 2.5e-4,
            max_element_area_m2: 0.15e-6,
            patellar_max_element_area_m2: 0.6e-6,
            search_margin_m: 1.0e-3,
            active_margin_m: 2e-5,
            damping_s_per_m: 30.0,
            min_facing_cos: 0.2,
            sliding_grid_m: 5e-4,
        }
    }
}

impl ElasticFoundationSettings {
    /// Why the settings are invalid, if they are.
    pub fn problem(&self) -> Option<String> {
        let positive = [
            ("grid_cell_m", self.grid_cell_m),
            ("max_element_area_m2", self.max_element_area_m2),
            (
                "patellar_max_element_area_m2",
                self.patellar_max_element_area_m2,
            ),
            ("search_margin_m", self.search_margin_m),
            ("active_margin_m", self.active_margin_m),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Some(format!(
                    "elastic_foundation.{name} must be positive, got {value}"
                ));
            }
        }
        if !(self.grid_cell_m <= 2e-3) {
            return Some(format!(
                "elastic_foundation.grid_cell_m must be at most 0.002 m to resolve a contact patch, got {}",
                self.grid_cell_m
            ));
        }
        if !(self.sliding_grid_m == 0.0 || (1e-4..=5e-3).contains(&self.sliding_grid_m)) {
            return Some(format!(
                "elastic_foundation.sliding_grid_m must be 0 (no wear record) or within 0.0001–0.005 m, got {}",
                self.sliding_grid_m
            ));
        }
        if !(self.damping_s_per_m.is_finite() && self.damping_s_per_m >= 0.0) {
            return Some(format!(
                "elastic_foundation.damping_s_per_m must be ≥ 0, got {}",
                self.damping_s_per_m
            ));
        }
        if !(0.0..1.0).contains(&self.min_facing_cos) {
            return Some(format!(
                "elastic_foundation.min_facing_cos must be in [0, 1), got {}",
                self.min_facing_cos
            ));
        }
        None
    }
}
