//! `roughcontact._core`: the compiled module behind the Python package `roughcontact`.
//! A thin front on the library's types, like the CLI: arguments are checked by the library's
//! own `validate()` and its errors become `ValueError` (bad input) or a `SolverError`
//! subclass (non-convergence, numerical or external failure); long solves run with the GIL
//! released on a pool built for the call ([`run`]).

mod args;
mod contact;
mod dynamics;
mod errors;
mod oscillator;
mod run;
mod study;
mod surface;

use pyo3::prelude::*;

/// Use `n` threads in the solves (0: all cores); `ROUGHCONTACT_THREADS` as in the CLI.
#[pyfunction]
fn set_num_threads(n: i64) -> PyResult<()> {
    if !(0..=4096).contains(&n) {
        return Err(errors::bad("n", n, "the thread count is 0 (all cores) to 4096"));
    }
    roughcontact::runctl::set_threads(n as usize);
    Ok(())
}

/// The number of threads a solve uses.
#[pyfunction]
fn get_num_threads() -> usize {
    roughcontact::runctl::threads()
}

/// The compiled module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SolverError", py.get_type::<errors::SolverError>())?;
    m.add("NotConvergedError", py.get_type::<errors::NotConvergedError>())?;
    m.add("NumericalError", py.get_type::<errors::NumericalError>())?;
    m.add("ExternalError", py.get_type::<errors::ExternalError>())?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(get_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(surface::wm, m)?)?;
    m.add_function(wrap_pyfunction!(surface::spectral, m)?)?;
    m.add_function(wrap_pyfunction!(surface::paraboloid, m)?)?;
    m.add_function(wrap_pyfunction!(surface::flat, m)?)?;
    m.add_function(wrap_pyfunction!(surface::read_topography, m)?)?;
    m.add_function(wrap_pyfunction!(surface::analyse, m)?)?;
    m.add_function(wrap_pyfunction!(surface::write_topography, m)?)?;
    m.add_function(wrap_pyfunction!(contact::bem, m)?)?;
    m.add_function(wrap_pyfunction!(contact::static_curve, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::fit_power_law, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::frc, m)?)?;
    m.add_function(wrap_pyfunction!(oscillator::free, m)?)?;
    m.add_function(wrap_pyfunction!(oscillator::response, m)?)?;
    m.add_function(wrap_pyfunction!(oscillator::map, m)?)?;
    m.add_function(wrap_pyfunction!(study::compare, m)?)?;
    m.add_function(wrap_pyfunction!(study::study, m)?)?;
    if let Ok(v) = std::env::var("ROUGHCONTACT_THREADS") {
        if let Ok(n) = v.trim().parse::<usize>() {
            roughcontact::runctl::set_threads(n);
        }
    }
    Ok(())
}
