//! The library's error type. Every variant carries the data a user needs to fix the problem:
//! the parameter and its value, the file and line, the command and the tail of its log.

use std::path::PathBuf;

/// Result alias used across the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter outside its admissible range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter { name: String, value: String, reason: String },

    /// A value required by the rest of the input is absent.
    #[error("missing value `{name}` ({reason})")]
    MissingValue { name: String, reason: String },

    /// A name that refers to nothing, e.g. a case's surface.
    #[error("no {what} named '{name}'")]
    NotFound { what: &'static str, name: String },

    /// Two results that must match in length do not (e.g. two solvers' curves).
    #[error("{left} returned {left_len} {items}, {right} returned {right_len}")]
    LengthMismatch { items: &'static str, left: String, left_len: usize, right: String, right_len: usize },

    /// Serialising a result failed.
    #[error("cannot serialise {what}: {detail}")]
    Serialise { what: String, detail: serde_json::Error },

    /// An error of one item of a larger run (a study case, a realisation), keeping the typed
    /// error underneath (shown in the message, so not a `source`: the chain prints it once).
    #[error("{context}: {inner}")]
    In { context: String, inner: Box<Error> },

    /// Reading or writing a file failed.
    #[error("{action} {path}: {source}")]
    Io {
        action: &'static str,
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// A file's content is malformed.
    #[error("{path}:{line}: {message}")]
    Parse { path: PathBuf, line: usize, message: String },

    /// A data file (a measured topography) that cannot be used: what is wrong with it.
    #[error("{path}: {message}")]
    BadFile { path: PathBuf, message: String },

    /// An iterative method did not converge.
    #[error("{method} did not converge: {detail}")]
    NotConverged { method: String, detail: String },

    /// A numerical failure (singular matrix, NaN, ...).
    #[error("numerical failure in {context}: {detail}")]
    Numerical { context: String, detail: String },

    /// An external program failed. `log_tail` holds the last lines of its stderr/stdout.
    #[error("{program} failed ({status}); command: {command}; work dir: {workdir}\n--- log tail ---\n{log_tail}")]
    External { program: String, command: String, workdir: PathBuf, status: String, log_tail: String },

    /// The run was interrupted ([`crate::runctl::interrupted`]: SIGINT, SIGTERM, or a caller's
    /// [`crate::runctl::request_interrupt`], e.g. Ctrl-C in Python) while `during` ran.
    #[error("interrupted by {} during {during}", crate::runctl::signal_name(*signal))]
    Interrupted { signal: i32, during: String },

    /// Anything else, with an explanation.
    #[error("{0}")]
    Other(String),
}

impl Error {
    /// Convenience constructor for [`Error::InvalidParameter`].
    /// A number in `value` whose plain form is unreadably long (`1e308` as 309 digits)
    /// prints in scientific form ([`number`]).
    pub fn param(name: &str, value: impl std::fmt::Display, reason: &str) -> Error {
        let value = value.to_string();
        let value = match value.parse::<f64>() {
            Ok(v) if value.len() > 16 => number(v),
            _ => value,
        };
        Error::InvalidParameter { name: name.to_string(), value, reason: reason.to_string() }
    }
    /// Convenience constructor for [`Error::BadFile`].
    pub fn bad_file(path: impl Into<PathBuf>, message: impl Into<String>) -> Error {
        Error::BadFile { path: path.into(), message: message.into() }
    }
    /// This error as part of `context` ([`Error::In`]).
    pub fn within(self, context: impl Into<String>) -> Error {
        Error::In { context: context.into(), inner: Box::new(self) }
    }
    /// The innermost error under any [`Error::In`] layers.
    pub fn root(&self) -> &Error {
        match self {
            Error::In { inner, .. } => inner.root(),
            e => e,
        }
    }
    /// Convenience constructor for [`Error::Io`].
    pub fn io(action: &'static str, path: impl Into<PathBuf>, source: std::io::Error) -> Error {
        Error::Io { action, path: path.into(), source }
    }
}

/// A float for a message: the shorter of its plain and scientific forms (`0.3`, `1.36e-11`,
/// `1e308`, never 309 digits).
pub fn number(v: f64) -> String {
    let (plain, sci) = (format!("{v}"), format!("{v:e}"));
    if plain.len() <= sci.len() {
        plain
    } else {
        sci
    }
}

/// Check a condition on a parameter, returning [`Error::InvalidParameter`] when it fails.
pub fn require(ok: bool, name: &str, value: impl std::fmt::Display, reason: &str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::param(name, value, reason))
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_print_in_their_shorter_form() {
        assert_eq!(super::number(0.3), "0.3");
        assert_eq!(super::number(1.36e-11), "1.36e-11");
        assert_eq!(super::number(1e308), "1e308");
        assert_eq!(super::Error::param("young", 1e308, "x").to_string(), "invalid parameter young = 1e308: x");
        assert_eq!(super::Error::param("grid", 100000, "x").to_string(), "invalid parameter grid = 100000: x");
        assert_eq!(super::Error::param("g", 1e-20, "x").to_string(), "invalid parameter g = 1e-20: x");
    }
}
