//! The native module of the `etact` Python package (`etact._native`): the etact
//! libraries behind a Python class, NumPy arrays in and out. Nothing is computed here
//! that the libraries do not compute: this crate converts arguments, calls the facade
//! (`etact`), the exploration core (`etact-explore`) and the fitting (`etact-fit`) with
//! the GIL released, and converts the results to dicts and arrays with the keys of the
//! command's JSON.
//!
//! Errors: bad input (the command's exit code 2) raises `ValueError` with the
//! command's one-line message, naming the field; a failed computation raises
//! `etact.ComputationError` (a `RuntimeError`).

use pyo3::prelude::*;

mod convert;
mod design;
mod fit;
mod settings;
mod sweep;

pyo3::create_exception!(
    etact,
    ComputationError,
    pyo3::exceptions::PyRuntimeError,
    "A computation that failed (a solver that did not converge, a failed check): the command's exit code 1."
);

pyo3::create_exception!(
    etact,
    EtactWarning,
    pyo3::exceptions::PyUserWarning,
    "A result outside the model's range of validity, or an implausible input (the command's `etact: warning:` lines)."
);

/// Dynamics of V- and Z-shaped electrothermal MEMS microactuators (native module).
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<design::PyDesign>()?;
    m.add_function(wrap_pyfunction!(fit::fit_result, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_outputs, m)?)?;
    m.add("ComputationError", py.get_type::<ComputationError>())?;
    m.add("EtactWarning", py.get_type::<EtactWarning>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
