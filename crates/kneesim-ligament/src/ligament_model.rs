//! [`LigamentModel`]: a knee's ligament bundles before their slack lengths are set at a pose.

use serde::{Deserialize, Serialize};

use crate::{
    Blankevoort1991Ligament, KneeKinematics, LigamentBundle, LigamentSet, SlackLength, WrapSurface,
};

/// A bundle whose slack length may still depend on the reference pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BundleModel {
    /// The bundle, with `law.slack_length_m` a placeholder until [`LigamentModel::at_reference`]
    /// when [`slack`](Self::slack) is a reference strain.
    pub bundle: LigamentBundle,
    /// How the slack length is set.
    pub slack: SlackLength,
}

/// The ligament bundles of a prosthesis model (points and surfaces in metres, in the bodies'
/// model frames), as loaded from a manifest.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LigamentModel {
    /// The bundles, in the manifest's order.
    pub bundles: Vec<BundleModel>,
    /// The wrap surfaces the bundles refer to.
    pub wrap_surfaces: Vec<WrapSurface>,
}

impl LigamentModel {
    /// Whether there is no bundle.
    pub fn is_empty(&self) -> bool {
        self.bundles.is_empty()
    }

    /// The set with every slack length resolved, reference strains taken at `reference` (the
    /// seated pose): `l0 = l_ref/(1 + ε_ref)`.
    pub fn at_reference(&self, reference: &KneeKinematics) -> LigamentSet {
        let bundles = self
            .bundles
            .iter()
            .map(|b| {
                let mut bundle = b.bundle.clone();
                bundle.law.slack_length_m = match b.slack {
                    SlackLength::Length(l) => l,
                    SlackLength::ReferenceStrain(e) => {
                        Blankevoort1991Ligament::slack_length_from_reference_strain(
                            bundle.length_m(&self.wrap_surfaces, reference),
                            e,
                        )
                    }
                };
                bundle
            })
            .collect();
        LigamentSet {
            bundles,
            wrap_surfaces: self.wrap_surfaces.clone(),
        }
    }
}
