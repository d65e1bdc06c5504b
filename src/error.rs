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

    /// A solver-specific option given to a solver that does not use it
    /// ([`crate::solvers::options`]).
    #[error("{option} is not used by the {solver} solver (it is used by {used_by})")]
    UnusedOption { option: String, solver: String, used_by: String },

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

    /// The run was interrupted (SIGINT, SIGTERM, or a caller's request, e.g. Ctrl-C in
    /// Python) while `during` ran.
    #[error("interrupted by {} during {during}", signal_name(*signal))]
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

/// `text` with every plain decimal number longer than 16 characters (a bound of 1e308
/// formatted with `{}` is 309 digits) in its shorter form ([`number`]). A number is a run of
/// digits with at most one '.', optionally signed, not touching a letter, digit or '_' on
/// either side (so hashes and names are left as they are).
pub fn shorten_numbers(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let word = |c: char| c.is_alphanumeric() || c == '_';
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let start = i;
        let signed = chars[i] == '-' && chars.get(i + 1).is_some_and(|c| c.is_ascii_digit());
        let begins = (chars[i].is_ascii_digit() || signed) && (start == 0 || !word(chars[start - 1]));
        if begins {
            let mut j = if signed { i + 1 } else { i };
            let mut dots = 0;
            while j < chars.len() && (chars[j].is_ascii_digit() || (chars[j] == '.' && dots == 0)) {
                dots += (chars[j] == '.') as usize;
                j += 1;
            }
            // A trailing '.' ends a sentence, not the number.
            let end = if j > start && chars[j - 1] == '.' { j - 1 } else { j };
            let token: String = chars[start..end].iter().collect();
            if end - start > 16 && (end == chars.len() || !word(chars[end])) {
                if let Ok(v) = token.parse::<f64>() {
                    out.push_str(&number(v));
                    i = end;
                    continue;
                }
            }
            out.push_str(&token);
            i = end.max(start + 1);
            continue;
        }
        out.push(chars[i]);
        i += 1;
    }
    out
}

/// Check a condition on a parameter, returning [`Error::InvalidParameter`] when it fails.
pub fn require(ok: bool, name: &str, value: impl std::fmt::Display, reason: &str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::param(name, value, reason))
    }
}

/// The name of a signal number in messages: SIGINT, SIGTERM, else "signal N".
pub fn signal_name(sig: i32) -> String {
    match sig {
        libc::SIGINT => "SIGINT".into(),
        libc::SIGTERM => "SIGTERM".into(),
        s => format!("signal {s}"),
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
        let long = format!("t_end = {}, at t = 19122002.33297625.", 1e308);
        assert_eq!(super::shorten_numbers(&long), "t_end = 1e308, at t = 19122002.33297625.");
        let kept = "md5 8f00b204e9800998ecf8427e12345678901234567 run-12345678901234567890x";
        assert_eq!(super::shorten_numbers(kept), kept);
        assert_eq!(super::shorten_numbers("x -0.30000000000000004441 y"), "x -0.30000000000000004 y");
    }
}
