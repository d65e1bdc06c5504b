//! Library errors as Python exceptions: bad input is a `ValueError` with the CLI's one-line
//! message (the field as the library names it, which is also the keyword argument's name);
//! non-convergence, numerical and external failures are `SolverError` subclasses that carry
//! the data the CLI prints; an interruption is `KeyboardInterrupt`.

use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use roughcontact::Error;

pyo3::create_exception!(
    _core,
    SolverError,
    PyRuntimeError,
    "A solve failed: did not converge, a numerical failure, or an external program failed."
);
pyo3::create_exception!(
    _core,
    NotConvergedError,
    SolverError,
    "An iterative method did not converge (`.method`, `.detail`)."
);
pyo3::create_exception!(_core, NumericalError, SolverError, "A numerical failure (`.context`, `.detail`).");
pyo3::create_exception!(
    _core,
    ExternalError,
    SolverError,
    "An external program failed (`.program`, `.command`, `.workdir`, `.status`, `.log_tail`)."
);

/// The one-line text the CLI prints after `error: ` (newlines of a log tail shown as ` | `).
fn line(e: &Error) -> String {
    e.to_string().replace('\n', " | ")
}

/// `e` as the Python exception a caller expects.
pub fn to_py(e: Error) -> PyErr {
    let msg = line(&e);
    Python::attach(|py| {
        let set = |err: &PyErr, pairs: &[(&str, String)]| {
            let v = err.value(py);
            for (k, val) in pairs {
                let _ = v.setattr(*k, val.as_str());
            }
        };
        match e.root() {
            Error::InvalidParameter { name, value, reason } => {
                let err = PyValueError::new_err(msg);
                set(&err, &[("name", name.clone()), ("value", value.clone()), ("reason", reason.clone())]);
                err
            }
            Error::MissingValue { .. }
            | Error::NotFound { .. }
            | Error::LengthMismatch { .. }
            | Error::Parse { .. }
            | Error::BadFile { .. } => PyValueError::new_err(msg),
            Error::Io { .. } => PyOSError::new_err(msg),
            Error::Interrupted { .. } => PyKeyboardInterrupt::new_err(msg),
            Error::NotConverged { method, detail } => {
                let err = NotConvergedError::new_err(msg);
                set(&err, &[("method", method.clone()), ("detail", detail.clone())]);
                err
            }
            Error::Numerical { context, detail } => {
                let err = NumericalError::new_err(msg);
                set(&err, &[("context", context.clone()), ("detail", detail.clone())]);
                err
            }
            Error::External { program, command, workdir, status, log_tail } => {
                let err = ExternalError::new_err(msg);
                set(
                    &err,
                    &[
                        ("program", program.clone()),
                        ("command", command.clone()),
                        ("workdir", workdir.display().to_string()),
                        ("status", status.clone()),
                        ("log_tail", log_tail.clone()),
                    ],
                );
                err
            }
            _ => SolverError::new_err(msg),
        }
    })
}

/// `Err(ValueError)` for argument `name` = `value`: the library's own message form.
pub fn bad(name: &str, value: impl std::fmt::Display, reason: &str) -> PyErr {
    to_py(Error::param(name, value, reason))
}

/// The `Result` of the library as a `PyResult`.
pub trait IntoPy<T> {
    fn py_err(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for roughcontact::Result<T> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}
