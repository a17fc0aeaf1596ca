//! [`Study`]: a parameter study file, expanded into the runs of a [`Plan`].

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use kneesim_prosthesis::SegmentOverrides;
use serde::{Deserialize, Serialize};

use crate::run_spec::short_key;
use kneesim_squat::SquatSettings;

use crate::toml_paths::{deep_merge, display_value, set_path, value_order};
use crate::{
    AverageOptions, BatchError, LigamentMode, Parameter, Plan, ProsthesisSource, RunSpec,
    expand_inputs,
};

/// A study (TOML): which prostheses, the settings they share, and the parameters swept. The
/// plan runs every prosthesis with every combination of the swept values (their Cartesian
/// product) and, with `ligaments = "both"`, each without and with collateral ligaments.
///
/// ```toml
/// name = "quadriceps stiffness"
/// prostheses = ["../assets"]        # files or directories, relative to this file
/// ligaments = "off"                 # "off", "on", "both"; absent: as the settings say
/// [squat]                           # any SquatSettings key, over each manifest's [squat]
/// drive = { final_flexion_deg = 90.0 }
/// [segments]                        # any manifest [segments] key
/// body_weight_n = 800.0
/// [sweep]                           # key = list of values
/// "squat.quadriceps_stiffness_n_per_mm" = [15.0, 40.0, 83.0]
/// friction_ratio = [3.0, 10.0]      # µs/µd: dynamic = static / ratio
/// "segments.femur_length_m" = [0.4012, 0.4515]
/// [analysis]                        # χ post-processing (kneesim-slideroll Settings)
/// bin_width_deg = 5.0
/// [average]                         # AverageOptions
/// exclude = ["multi-radius-flat"]
/// ```
///
/// Sweep keys: `squat.<dotted path>` (e.g. `squat.drive.flexion_rate_deg_s`,
/// `squat.body_weight_n` — the load only), `segments.<field>` (e.g.
/// `segments.body_weight_n` — load and de Leva masses, `segments.tibia_length_m`), and
/// `friction_ratio`. Each is checked against the real settings before anything is expanded
/// (`squat.solver.dt` → "did you mean `squat.solver.dt_s`?").
///
/// **Size.** A study is counted before it is expanded: more than [`max_runs`](Self::max_runs)
/// runs (default [`DEFAULT_MAX_RUNS`]) is refused with the count, before any plan is built or
/// written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Study {
    /// Name shown in the report.
    pub name: String,
    /// Prosthesis files or directories (relative to the study file); empty: the caller's
    /// default (the five shipped stand-ins).
    pub prostheses: Vec<PathBuf>,
    /// Ligament runs.
    pub ligaments: Option<LigamentMode>,
    /// Squat settings shared by every run (over each manifest's `[squat]`).
    pub squat: toml::Table,
    /// Segment overrides shared by every run.
    pub segments: SegmentOverrides,
    /// Swept keys and their values.
    pub sweep: BTreeMap<String, Vec<toml::Value>>,
    /// χ post-processing settings.
    pub analysis: kneesim_slideroll::SlideRollSettings,
    /// Which runs enter the average.
    pub average: AverageOptions,
    /// Write each run's `trajectory.json` (large: ~130 MB for a full squat on a shipped mesh),
    /// for re-analysis without simulating.
    pub write_trajectory: bool,
    /// The most runs the study may expand to (refused above, with the count); raise it on
    /// purpose for a larger study (`batch --max-runs N`).
    pub max_runs: usize,
}

/// Default [`Study::max_runs`]: 10 000 runs, about 11 h of a 2-core machine even for coarse
/// 4-second squats and a ~13 MB `plan.json`; a real study (five prostheses, a few swept
/// values) has tens to hundreds.
pub const DEFAULT_MAX_RUNS: usize = 10_000;

/// Largest study file read (bytes): a study is a few hundred bytes; 1 MiB as for manifests.
pub const MAX_STUDY_BYTES: u64 = 1024 * 1024;

impl Default for Study {
    fn default() -> Self {
        Self {
            name: "batch".into(),
            prostheses: Vec::new(),
            ligaments: None,
            squat: toml::Table::new(),
            segments: SegmentOverrides::default(),
            sweep: BTreeMap::new(),
            analysis: kneesim_slideroll::SlideRollSettings::default(),
            average: AverageOptions::default(),
            write_trajectory: true,
            max_runs: DEFAULT_MAX_RUNS,
        }
    }
}

impl Study {
    /// Reads a study file; its relative prosthesis paths are made relative to its directory.
    pub fn read(path: &Path) -> Result<Self, BatchError> {
        let study_error = |message: String| BatchError::Study {
            path: path.to_path_buf(),
            message,
        };
        let bytes = kneesim_io::read_regular_file(path, MAX_STUDY_BYTES)
            .map_err(|e| study_error(format!("{e}")))?;
        let text = String::from_utf8(bytes)
            .map_err(|_| study_error("is not UTF-8 text: save it as UTF-8 TOML".into()))?;
        let mut s: Study = toml::from_str(&text)
            .map_err(|e| study_error(kneesim_io::with_key_suggestion(&e.to_string())))?;
        let base = path.parent().unwrap_or(Path::new("."));
        for p in &mut s.prostheses {
            if p.is_relative() {
                *p = base.join(&*p);
            }
        }
        Ok(s)
    }

    /// Expands the study into its plan; `origin` names the study in errors and
    /// `default_prostheses` is used when the study lists none. Every run's settings are
    /// checked against its prosthesis's manifest here, so a typo fails before any simulation.
    pub fn plan(&self, origin: &Path, default_prostheses: &[PathBuf]) -> Result<Plan, BatchError> {
        let err = |message: String| study_error(origin, message);
        let inputs = if self.prostheses.is_empty() {
            expand_inputs(default_prostheses)?
        } else {
            expand_inputs(&self.prostheses)?
        };
        if inputs.is_empty() {
            return Err(err(
                "no prosthesis to run: list some under `prostheses`".into()
            ));
        }
        self.analysis
            .validate()
            .map_err(|e| err(format!("[analysis]: {e}")))?;
        self.check_sweep_keys(origin)?;
        let ligament_variants: Vec<Option<bool>> = match self.ligaments {
            Some(m) => m.variants().iter().map(|&l| Some(l)).collect(),
            None => vec![None],
        };
        self.check_size(origin, inputs.len(), ligament_variants.len())?;
        let combos = self.sweep_combinations();
        let mut manifests: HashMap<PathBuf, Option<toml::Table>> = HashMap::new();
        let mut runs = Vec::new();
        for input in &inputs {
            let source = ProsthesisSource::new(input);
            let stem = source.stem();
            for combo in &combos {
                let (squat, segments, friction_ratio) = self.apply_combo(combo, origin)?;
                for &ligaments in &ligament_variants {
                    let spec = RunSpec {
                        index: 0,
                        id: run_id(&stem, combo, ligaments),
                        prosthesis: input.clone(),
                        stem: stem.clone(),
                        parameters: combo.clone(),
                        squat: squat.clone(),
                        segments: segments.clone(),
                        friction_ratio,
                        ligaments,
                    };
                    // Check the settings now, with the manifest's [squat] when it is readable
                    // (an unreadable prosthesis fails as its own run later).
                    let manifest_squat = manifests
                        .entry(input.clone())
                        .or_insert_with(|| source.manifest().ok().and_then(|(m, _)| m.squat));
                    spec.settings(manifest_squat.as_ref())
                        .map_err(|e| err(format!("run {}: {e}", spec.id)))?;
                    runs.push(spec);
                }
            }
        }
        sort_and_index(&mut runs, origin)?;
        Plan::new(self, runs)
    }

    /// Every `[sweep]` key has values and names a squat setting, a segment field or
    /// `friction_ratio`.
    fn check_sweep_keys(&self, origin: &Path) -> Result<(), BatchError> {
        for (key, values) in &self.sweep {
            if values.is_empty() {
                return Err(study_error(
                    origin,
                    format!("[sweep] `{key}` has no values"),
                ));
            }
            let known = key == "friction_ratio"
                || key.strip_prefix("squat.").is_some_and(|k| !k.is_empty())
                || key.strip_prefix("segments.").is_some_and(|k| !k.is_empty());
            if !known {
                let near = kneesim_io::nearest_name(key, ["friction_ratio"])
                    .map(|n| format!(" (did you mean `{n}`?)"))
                    .unwrap_or_default();
                return Err(study_error(
                    origin,
                    format!(
                        "[sweep] `{key}`: write `squat.<setting>`, `segments.<field>` or `friction_ratio`{near}"
                    ),
                ));
            }
        }
        self.check_sweep_names(origin)
    }

    /// Every swept `squat.*` and `segments.*` key names a real setting: the study's shared
    /// tables with only that key set to its first value must parse. An unknown key is named
    /// with the nearest valid one (`squat.solver.dt` → `squat.solver.dt_s`).
    fn check_sweep_names(&self, origin: &Path) -> Result<(), BatchError> {
        let err = |message: String| study_error(origin, message);
        let squat_with = |path: Option<(&str, &toml::Value)>| -> Result<(), String> {
            let mut table =
                toml::Table::try_from(SquatSettings::default()).map_err(|e| e.to_string())?;
            deep_merge(&mut table, &self.squat);
            if let Some((k, v)) = path {
                set_path(&mut table, k, v.clone())?;
            }
            SquatSettings::from_toml_table(&table)
                .map(|_| ())
                .map_err(|e| e.to_string())
        };
        squat_with(None).map_err(|e| err(format!("[squat]: {e}")))?;
        let segments =
            toml::Table::try_from(&self.segments).map_err(|e| err(format!("[segments]: {e}")))?;
        for (key, values) in &self.sweep {
            let first = &values[0];
            if key.starts_with("squat.contact.") {
                return Err(err(format!(
                    "[sweep] `{key}`: `squat.contact` is the contact model (\"elastic-foundation\" or \"rapier\"), and the elastic layer's material is the manifest's [contact] table, which a study does not sweep: make one manifest per material and list them in `prostheses`"
                )));
            }
            if let Some(k) = key.strip_prefix("squat.") {
                squat_with(Some((k, first))).map_err(|e| {
                    err(format!("[sweep] `{key}`: {}", qualify_suggestion(&e, key)))
                })?;
            } else if let Some(k) = key.strip_prefix("segments.") {
                let mut t = segments.clone();
                t.insert(k.to_string(), first.clone());
                toml::Value::Table(t)
                    .try_into::<SegmentOverrides>()
                    .map_err(|e| {
                        let m = kneesim_io::with_key_suggestion(&e.to_string());
                        err(format!("[sweep] `{key}`: {}", qualify_suggestion(&m, key)))
                    })?;
            }
        }
        Ok(())
    }

    /// The number of runs the study expands to (saturating: 10⁹⁰ does not overflow).
    pub fn run_count(&self, inputs: usize, ligament_variants: usize) -> u128 {
        self.sweep
            .values()
            .fold(inputs as u128 * ligament_variants as u128, |n, v| {
                n.saturating_mul(v.len() as u128)
            })
    }

    /// Refuses a study of more than `max_runs` runs, with the count and the product that
    /// makes it.
    fn check_size(
        &self,
        origin: &Path,
        inputs: usize,
        ligament_variants: usize,
    ) -> Result<(), BatchError> {
        let count = self.run_count(inputs, ligament_variants);
        if count <= self.max_runs as u128 {
            return Ok(());
        }
        let factors: Vec<String> = std::iter::once(format!("{inputs} prostheses"))
            .chain((ligament_variants > 1).then(|| "2 ligament variants".to_string()))
            .chain(
                self.sweep
                    .iter()
                    .map(|(k, v)| format!("{} values of `{k}`", v.len())),
            )
            .collect();
        Err(study_error(
            origin,
            format!(
                "expands to {count} runs ({}), more than the limit of {}: sweep fewer values, or raise the limit (`max_runs` in the study, `batch --max-runs N`)",
                factors.join(" × "),
                self.max_runs
            ),
        ))
    }

    /// The Cartesian product of the swept values, keys in sorted order.
    fn sweep_combinations(&self) -> Vec<Vec<Parameter>> {
        let mut combos: Vec<Vec<Parameter>> = vec![Vec::new()];
        for (key, values) in &self.sweep {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push(Parameter {
                            key: key.clone(),
                            value: v.clone(),
                        });
                        c
                    })
                })
                .collect();
        }
        combos
    }

    /// The study's `[squat]` and `[segments]` with one combination of swept values applied,
    /// and its friction ratio if swept.
    fn apply_combo(
        &self,
        combo: &[Parameter],
        origin: &Path,
    ) -> Result<(toml::Table, SegmentOverrides, Option<f64>), BatchError> {
        let err = |message: String| study_error(origin, message);
        let mut squat = self.squat.clone();
        let mut segments =
            toml::Table::try_from(&self.segments).map_err(|e| err(format!("[segments]: {e}")))?;
        let mut friction_ratio = None;
        for p in combo {
            if let Some(k) = p.key.strip_prefix("squat.") {
                set_path(&mut squat, k, p.value.clone())
                    .map_err(|e| err(format!("[sweep] {e}")))?;
            } else if let Some(k) = p.key.strip_prefix("segments.") {
                segments.insert(k.to_string(), p.value.clone());
            } else {
                let r = p
                    .value
                    .as_float()
                    .or_else(|| p.value.as_integer().map(|i| i as f64));
                friction_ratio = Some(r.ok_or_else(|| {
                    err(format!(
                        "[sweep] friction_ratio = {}: give numbers",
                        p.value
                    ))
                })?);
            }
        }
        let segments: SegmentOverrides = segments
            .try_into()
            .map_err(|e: toml::de::Error| err(format!("[segments] / segments.* sweep: {e}")))?;
        Ok((squat, segments, friction_ratio))
    }
}

/// A "did you mean `dt_s`?" turned into the whole sweep key: "did you mean
/// `squat.solver.dt_s`?" for the key `squat.solver.dt`.
fn qualify_suggestion(message: &str, key: &str) -> String {
    let marker = "did you mean `";
    let Some((before, after)) = message.split_once(marker) else {
        return message.to_string();
    };
    let prefix = key.rsplit_once('.').map_or("", |(p, _)| p);
    format!("{before}{marker}{prefix}.{after}")
}

fn study_error(origin: &Path, message: String) -> BatchError {
    BatchError::Study {
        path: origin.to_path_buf(),
        message,
    }
}

/// `stem__key=value…[__ligaments]`, with every character but `[A-Za-z0-9._=-+]` made `_`.
fn run_id(stem: &str, combo: &[Parameter], ligaments: Option<bool>) -> String {
    let mut id = stem.to_string();
    for p in combo {
        id.push_str(&format!(
            "__{}={}",
            short_key(&p.key),
            display_value(&p.value)
        ));
    }
    if ligaments == Some(true) {
        id.push_str("__ligaments");
    }
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=-+".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Puts the runs in the canonical order (stem, swept values, ligaments, path), refuses two
/// runs with one id, and numbers them.
fn sort_and_index(runs: &mut [RunSpec], origin: &Path) -> Result<(), BatchError> {
    runs.sort_by(|a, b| {
        a.stem
            .cmp(&b.stem)
            .then_with(|| {
                a.parameters
                    .iter()
                    .zip(&b.parameters)
                    .map(|(x, y)| value_order(&x.value, &y.value))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .then(a.ligaments.cmp(&b.ligaments))
            .then_with(|| a.prosthesis.cmp(&b.prosthesis))
    });
    for w in runs.windows(2) {
        if w[0].id == w[1].id {
            return Err(study_error(
                origin,
                format!(
                    "two runs are both named `{}` ({} and {}): give the prostheses different file names",
                    w[0].id,
                    w[0].prosthesis.display(),
                    w[1].prosthesis.display()
                ),
            ));
        }
    }
    for (i, r) in runs.iter_mut().enumerate() {
        r.index = i;
    }
    Ok(())
}
