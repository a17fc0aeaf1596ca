//! [`LigamentChoice`]: which ligaments the squat models (`[squat] ligaments`).

use serde::{Deserialize, Deserializer, Serialize};

/// Which soft tissue the squat carries besides the quadriceps and the patellar tendon.
///
/// In a manifest's `[squat]` table: `ligaments = "none"`, `"collaterals"` or `"full"`;
/// `true` and `false` (the setting's earlier form) read as `"collaterals"` and `"none"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LigamentChoice {
    /// No ligament: the thesis's model (Fekete 2013 §4.2), no cruciates.
    #[default]
    None,
    /// The thesis's optional collaterals (4.2.2.1): one straight MCL and one LCL between the
    /// epicondyles and their tibial insertions, slack at the seated pose, stiffness
    /// `mcl_stiffness_n_per_mm` / `lcl_stiffness_n_per_mm`.
    Collaterals,
    /// Every bundle of the prosthesis's `[ligaments]` (cruciates, collaterals, capsule … as
    /// the manifest or an imported OpenSim-JAM model gives them) but the patellar tendon's
    /// (group [`crate::PATELLAR_TENDON_GROUP`]: the tendon stays the inextensible rope); none
    /// if it has none.
    Full,
}

impl LigamentChoice {
    /// Whether any ligament is modelled (`Collaterals` or `Full`).
    pub fn any(self) -> bool {
        self != Self::None
    }

    /// `"none"`, `"collaterals"` or `"full"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Collaterals => "collaterals",
            Self::Full => "full",
        }
    }
}

impl<'de> Deserialize<'de> for LigamentChoice {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            Flag(bool),
            Name(String),
        }
        match Form::deserialize(d)? {
            Form::Flag(true) => Ok(Self::Collaterals),
            Form::Flag(false) => Ok(Self::None),
            Form::Name(n) => match n.as_str() {
                "none" => Ok(Self::None),
                "collaterals" => Ok(Self::Collaterals),
                "full" => Ok(Self::Full),
                other => Err(serde::de::Error::custom(format!(
                    "ligaments = \"{other}\" is not a choice: use \"none\", \"collaterals\" or \"full\""
                ))),
            },
        }
    }
}
