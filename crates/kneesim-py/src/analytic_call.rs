//! `kneesim._kneesim.analytic`: the closed-form squat forces per body weight at given flexion
//! angles — Fekete 2013's non-standard squat (moving centre of gravity, thesis Eqs. 3.3–3.12)
//! and Mason et al. 2008's standard squat (Eqs. 2.6–2.10), both with the thesis's parameters.

use kneesim::analytic::{Fekete2013Squat, Mason2008StandardSquat};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Columns (name with unit, one value per angle) of the two models at `flexion_deg` (°,
/// each within the models' 0°–120°): `flexion_deg`; Fekete 2013 `fq_bw`, `fpt_bw`, `fpf_bw`,
/// `ftf_bw`; Mason 2008 `standard_fq_bw`, `standard_fpt_bw`, `standard_fpf_bw`.
#[pyfunction]
pub(crate) fn analytic(flexion_deg: Vec<f64>) -> PyResult<Vec<(String, Vec<f64>)>> {
    let fekete = Fekete2013Squat::default();
    let mason = Mason2008StandardSquat::default();
    let bad =
        |a: f64, e: &dyn std::fmt::Display| PyValueError::new_err(format!("flexion {a}°: {e}"));
    let mut columns: Vec<(String, Vec<f64>)> = [
        "flexion_deg",
        "fq_bw",
        "fpt_bw",
        "fpf_bw",
        "ftf_bw",
        "standard_fq_bw",
        "standard_fpt_bw",
        "standard_fpf_bw",
    ]
    .iter()
    .map(|n| (n.to_string(), Vec::with_capacity(flexion_deg.len())))
    .collect();
    for &a in &flexion_deg {
        let f = fekete.forces(a).map_err(|e| bad(a, &e))?;
        let m = mason.forces(a).map_err(|e| bad(a, &e))?;
        let row = [
            a, f.fq_bw, f.fpt_bw, f.fpf_bw, f.ftf_bw, m.fq_bw, m.fpt_bw, m.fpf_bw,
        ];
        for (column, value) in columns.iter_mut().zip(row) {
            column.1.push(value);
        }
    }
    Ok(columns)
}
