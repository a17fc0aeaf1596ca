//! [`RunSpec`]: one squat of a plan — a prosthesis and the settings it runs with.

use std::path::PathBuf;

use kneesim_prosthesis::SegmentOverrides;
use kneesim_squat::SquatSettings;
use serde::{Deserialize, Serialize};

use crate::toml_paths::deep_merge;

/// One swept parameter of a run: the study's key (`squat.quadriceps_stiffness_n_per_mm`,
/// `segments.femur_length_m`, `friction_ratio`) and its value here.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// The sweep key.
    pub key: String,
    /// Its value in this run.
    pub value: toml::Value,
}

/// One run of a [`Plan`](crate::Plan).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Position in the plan (0-based); decides the shard.
    pub index: usize,
    /// Unique id, also the output directory name: the file stem, then `__key=value` for each
    /// swept parameter (last segment of the key), then `__ligaments` when the run models them.
    pub id: String,
    /// The prosthesis input file.
    pub prosthesis: PathBuf,
    /// Its file stem.
    pub stem: String,
    /// Swept parameters, in the order of the study's sweep keys.
    pub parameters: Vec<Parameter>,
    /// Squat settings over the manifest's `[squat]`: the study's `[squat]` with the swept
    /// `squat.*` keys set.
    pub squat: toml::Table,
    /// Segment overrides over the manifest's `[segments]`.
    pub segments: SegmentOverrides,
    /// µs/µd ratio: when set, `dynamic_friction = static_friction / ratio`.
    pub friction_ratio: Option<f64>,
    /// Collateral ligaments forced on or off (`None`: as the settings say).
    pub ligaments: Option<bool>,
}

impl RunSpec {
    /// The settings this run simulates with: defaults, then the prosthesis manifest's
    /// `[squat]` table, then the run's [`squat`](Self::squat) table, the ligament switch and
    /// the friction ratio; validated. The error says which key is wrong.
    pub fn settings(&self, manifest_squat: Option<&toml::Table>) -> Result<SquatSettings, String> {
        let mut table =
            toml::Table::try_from(SquatSettings::default()).map_err(|e| e.to_string())?;
        if let Some(m) = manifest_squat {
            deep_merge(&mut table, m);
        }
        deep_merge(&mut table, &self.squat);
        if let Some(l) = self.ligaments {
            table.insert("ligaments".into(), toml::Value::Boolean(l));
        }
        let mut s = SquatSettings::from_toml_table(&table).map_err(|e| e.to_string())?;
        if let Some(r) = self.friction_ratio {
            if !(r.is_finite() && r >= 1.0) {
                return Err(format!(
                    "friction_ratio = {r}: µs/µd must be ≥ 1 (dynamic friction at most the static)"
                ));
            }
            s.dynamic_friction = s.static_friction / r;
        }
        s.validate().map_err(|e| e.to_string())?;
        Ok(s)
    }

    /// A short label of the swept values (`quadriceps_stiffness_n_per_mm=15, ligaments`), empty
    /// for a plain run.
    pub fn variant_label(&self) -> String {
        let mut parts: Vec<String> = self
            .parameters
            .iter()
            .map(|p| {
                format!(
                    "{}={}",
                    short_key(&p.key),
                    crate::toml_paths::display_value(&p.value)
                )
            })
            .collect();
        if self.ligaments == Some(true) {
            parts.push("ligaments".into());
        }
        parts.join(", ")
    }
}

/// The last segment of a dotted key.
pub(crate) fn short_key(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}
