//! `roughcontact._core`: the compiled module behind the Python package `roughcontact`.
//! A thin front on the library's types, like the CLI: arguments are checked by the library's
//! own `validate()` and its errors become `ValueError` (bad input) or a `SolverError`
//! subclass (non-convergence, numerical or external failure).

use pyo3::prelude::*;

/// The compiled module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
