//! `kneesim._kneesim`: the native module of the `kneesim` Python package (PyO3, abi3 for
//! CPython ≥ 3.9). The package's `__init__.py` wraps it: tables become pandas DataFrames (or
//! dicts of numpy arrays), a stopped squat raises `kneesim.SquatStopped`.
//!
//! Units are the library's: SI and radians inside, and the output tables' column names carry
//! theirs (`flexion_deg`, `ftf_bw`, …). Every simulation runs with the GIL released, on a
//! worker thread the calling thread watches for Ctrl-C ([`interruptible`]).

mod analytic_call;
mod batch_call;
mod error_mapping;
mod interruptible;
mod osim_call;
mod prosthesis_choice;
mod reanalyse_call;
mod settings_overrides;
mod squat_call;
mod squat_result;

use pyo3::prelude::*;

/// The native module: `squat`, `batch`, `analytic`, `import_osim`, `reanalyse`, `designs`,
/// `write_design` and the `SquatResult` class.
#[pymodule]
fn _kneesim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(squat_call::squat, m)?)?;
    m.add_function(wrap_pyfunction!(batch_call::batch, m)?)?;
    m.add_function(wrap_pyfunction!(analytic_call::analytic, m)?)?;
    m.add_function(wrap_pyfunction!(osim_call::import_osim, m)?)?;
    m.add_function(wrap_pyfunction!(reanalyse_call::reanalyse, m)?)?;
    m.add_function(wrap_pyfunction!(prosthesis_choice::designs, m)?)?;
    m.add_function(wrap_pyfunction!(prosthesis_choice::write_design, m)?)?;
    m.add_class::<squat_result::SquatResult>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
