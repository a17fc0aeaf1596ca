//! [`LigamentSet`]: the knee's ligament bundles and the wrap surfaces they share.

use serde::{Deserialize, Serialize};

use crate::{BundleState, KneeKinematics, LigamentBundle, PointLoad, WrapHints, WrapSurface};

/// Every ligament bundle of a knee model, with the wrap surfaces their paths refer to.
/// Points and surfaces are in their bodies' model frames (m).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LigamentSet {
    /// The bundles, in the manifest's order.
    pub bundles: Vec<LigamentBundle>,
    /// The wrap surfaces ([`LigamentBundle::wraps`] indexes this).
    pub wrap_surfaces: Vec<WrapSurface>,
}

/// The states of all bundles at one instant, with the loads they put on the bodies.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LigamentSetState {
    /// One per bundle, in the set's order.
    pub bundles: Vec<BundleState>,
    /// Forces on the bodies (world frame).
    pub loads: Vec<PointLoad>,
}

impl LigamentSet {
    /// Whether the set has no bundle.
    pub fn is_empty(&self) -> bool {
        self.bundles.is_empty()
    }

    /// The group names in order of first appearance (`["PCL", "MCL", …]`).
    pub fn groups(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for b in &self.bundles {
            if !out.contains(&b.group.as_str()) {
                out.push(&b.group);
            }
        }
        out
    }

    /// Every bundle's state and loads with the bodies where `knee` has them.
    pub fn evaluate(&self, knee: &KneeKinematics) -> LigamentSetState {
        self.evaluate_from(knee, &mut WrapHints::default())
    }

    /// [`evaluate`](Self::evaluate), each ellipsoid geodesic started from the path it took
    /// at the last evaluation with these `hints` (kept by the caller from step to step;
    /// empty at first), which are updated: the same lengths and forces to the geodesic
    /// solver's tolerance, in fewer iterations.
    pub fn evaluate_from(&self, knee: &KneeKinematics, hints: &mut WrapHints) -> LigamentSetState {
        let mut loads = Vec::with_capacity(4 * self.bundles.len());
        if hints.0.len() < self.bundles.len() {
            hints.0.resize(self.bundles.len(), Vec::new());
        }
        let bundles = self
            .bundles
            .iter()
            .zip(hints.0.iter_mut())
            .map(|(b, h)| b.evaluate_from(&self.wrap_surfaces, knee, &mut loads, h))
            .collect();
        LigamentSetState { bundles, loads }
    }

    /// Total tension (N) per group, in [`groups`](Self::groups) order.
    pub fn group_totals(&self, state: &LigamentSetState) -> Vec<f64> {
        let groups = self.groups();
        let mut totals = vec![0.0; groups.len()];
        for (b, s) in self.bundles.iter().zip(&state.bundles) {
            if let Some(i) = groups.iter().position(|g| *g == b.group) {
                totals[i] += s.tension.total_n;
            }
        }
        totals
    }
}
