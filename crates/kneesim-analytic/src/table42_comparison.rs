//! A Table 4.2-style comparison of the models with the literature.

use serde::Serialize;

use crate::{
    Fekete2013Forces, Force, ForceValues, LiteratureEntry, Mason2008Forces, TABLE_4_2_LITERATURE,
    TABLE_4_2_PRINTED_MEAN, TABLE_4_2_PRINTED_PRESENT_MODEL, TABLE_4_2_PRINTED_SD,
};

/// The analytical-kinetical model at one angle (90° in the thesis) set against the literature
/// of Fekete 2013 thesis Table 4.2, built by [`crate::SquatComparison::table_4_2`].
///
/// Statistics over the literature are recomputed from [`TABLE_4_2_LITERATURE`] (sample
/// standard deviation, n − 1), and each model value is expressed as a z-score
/// `(value − mean)/SD`. Note the literature values are at 90° whatever angle is asked for.
#[derive(Debug, Clone, Serialize)]
pub struct Table42Comparison {
    /// Flexion angle of the model values (°).
    pub flexion_deg: f64,
    /// Fekete 2013 forces from the printed equations (BW).
    pub fekete: Fekete2013Forces,
    /// Mason et al. 2008 standard-squat forces from the Table 2.2 fits (BW) (Ftf: none).
    pub mason: Mason2008Forces,
    /// The literature rows (Table 4.2 as printed).
    pub literature: &'static [LiteratureEntry],
    /// Literature mean recomputed from the rows (BW).
    pub literature_mean: ForceValues,
    /// Literature sample SD recomputed from the rows (BW).
    pub literature_sd: ForceValues,
    /// Number of literature values per force.
    pub literature_count: [usize; 4],
    /// `(Fekete value − literature mean)/literature SD` (-).
    pub fekete_z: ForceValues,
    /// Table 4.2's printed "present model" row (BW).
    pub printed_present_model: ForceValues,
    /// `(printed present model − printed mean)/printed SD` (-) (the thesis says "0–1.85 SD";
    /// the largest is |Fq| = 0.90; 1.85 is the Fq difference in BW, 5.37 − 3.52).
    pub printed_present_model_z: ForceValues,
    /// Table 4.2's printed mean row (BW).
    pub printed_mean: ForceValues,
    /// Table 4.2's printed SD row (BW).
    pub printed_sd: ForceValues,
}

impl Table42Comparison {
    /// Assembles the comparison from already evaluated model forces.
    #[must_use]
    pub fn new(fekete: Fekete2013Forces, mason: Mason2008Forces) -> Self {
        let mut mean = ForceValues::default();
        let mut sd = ForceValues::default();
        let mut count = [0usize; 4];
        for (i, force) in Force::ALL.into_iter().enumerate() {
            let values: Vec<f64> = TABLE_4_2_LITERATURE
                .iter()
                .filter_map(|e| literature_value(e, force))
                .collect();
            count[i] = values.len();
            let n = values.len() as f64;
            let m = values.iter().sum::<f64>() / n;
            let var = values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
            mean.set(force, m);
            sd.set(force, var.sqrt());
        }
        let fv = fekete.values();
        let fekete_z = ForceValues::from_fn(|f| (fv.get(f) - mean.get(f)) / sd.get(f));
        let printed_present_model_z = ForceValues::from_fn(|f| {
            (TABLE_4_2_PRINTED_PRESENT_MODEL.get(f) - TABLE_4_2_PRINTED_MEAN.get(f))
                / TABLE_4_2_PRINTED_SD.get(f)
        });
        Self {
            flexion_deg: fekete.flexion_deg,
            fekete,
            mason,
            literature: &TABLE_4_2_LITERATURE,
            literature_mean: mean,
            literature_sd: sd,
            literature_count: count,
            fekete_z,
            printed_present_model: TABLE_4_2_PRINTED_PRESENT_MODEL,
            printed_present_model_z,
            printed_mean: TABLE_4_2_PRINTED_MEAN,
            printed_sd: TABLE_4_2_PRINTED_SD,
        }
    }
}

/// The value of `force` in a literature row, if given.
fn literature_value(entry: &LiteratureEntry, force: Force) -> Option<f64> {
    match force {
        Force::Quadriceps => entry.fq_bw,
        Force::PatellarTendon => entry.fpt_bw,
        Force::Patellofemoral => entry.fpf_bw,
        Force::Tibiofemoral => entry.ftf_bw,
    }
}
