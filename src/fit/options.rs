//! Settings of a fit ([`super::analyse()`]): which law is offered downstream, which least-squares
//! problem gives (k, n), how the window is chosen, and the tolerances. [`FitOptions`] is also
//! the `[fit]` table of a study file (every key optional; `window` written as a string).

use crate::error::{require, Error, Result};
use serde::{Deserialize, Serialize};

/// Which law the report offers downstream (`exponent_at`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Law {
    /// One power law over the fit window.
    #[default]
    Single,
    /// The continuous piecewise power law over the whole curve.
    Piecewise,
}

/// Which least-squares problem gives the reported (k, n).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Ordinary least squares on (ln δ*, ln P*) (relative errors weighted equally).
    #[default]
    Loglog,
    /// Levenberg-Marquardt on the linear scale (absolute errors weighted equally).
    Nonlinear,
}

/// How the fit window is chosen. Written (CLI `--window`, study `fit.window`) as `auto`, `all`,
/// `steps:FIRST,LAST` or `delta:LO,HI`; serialised in that form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(try_from = "String", into = "String")]
pub enum WindowChoice {
    /// The longest range where one power law holds within the n_loc tolerance.
    #[default]
    Auto,
    /// Every point.
    All,
    /// Steps `first..=last` (1-based rows of the curve).
    Steps { first: usize, last: usize },
    /// Points with lo ≤ δ* ≤ hi.
    Delta { lo: f64, hi: f64 },
}

impl WindowChoice {
    /// The rule's name: "auto", "all", "steps" or "delta".
    pub fn rule(&self) -> &'static str {
        match self {
            WindowChoice::Auto => "auto",
            WindowChoice::All => "all",
            WindowChoice::Steps { .. } => "steps",
            WindowChoice::Delta { .. } => "delta",
        }
    }
}

impl std::fmt::Display for WindowChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WindowChoice::Steps { first, last } => write!(f, "steps:{first},{last}"),
            WindowChoice::Delta { lo, hi } => write!(f, "delta:{lo},{hi}"),
            w => f.write_str(w.rule()),
        }
    }
}

impl std::str::FromStr for WindowChoice {
    type Err = Error;
    /// `auto`, `all`, `steps:FIRST,LAST` (1-based, inclusive) or `delta:LO,HI` (δ* bounds).
    fn from_str(s: &str) -> Result<WindowChoice> {
        let bad = || Error::param("window", s, "expected auto, all, steps:FIRST,LAST or delta:LO,HI");
        let two = |rest: &str| -> Result<(String, String)> {
            let (a, b) = rest.split_once(',').ok_or_else(bad)?;
            Ok((a.trim().to_string(), b.trim().to_string()))
        };
        match s.trim() {
            "auto" => Ok(WindowChoice::Auto),
            "all" => Ok(WindowChoice::All),
            t if t.starts_with("steps:") => {
                let (a, b) = two(&t[6..])?;
                let (first, last) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
                require(first >= 1 && last > first, "window", s, "need 1 <= FIRST < LAST")?;
                Ok(WindowChoice::Steps { first, last })
            }
            t if t.starts_with("delta:") => {
                let (a, b) = two(&t[6..])?;
                let (lo, hi): (f64, f64) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
                require(lo.is_finite() && hi.is_finite() && hi > lo, "window", s, "need LO < HI")?;
                Ok(WindowChoice::Delta { lo, hi })
            }
            _ => Err(bad()),
        }
    }
}

impl TryFrom<String> for WindowChoice {
    type Error = Error;
    fn try_from(s: String) -> Result<WindowChoice> {
        s.parse()
    }
}

impl From<WindowChoice> for String {
    fn from(w: WindowChoice) -> String {
        w.to_string()
    }
}

/// Settings of [`super::analyse()`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FitOptions {
    pub law: Law,
    pub method: Method,
    pub window: WindowChoice,
    /// Tolerance on n_loc for one power law to "hold" (automatic window, warnings), > 0.
    pub tolerance: f64,
    /// Half-width h of the n_loc stencil (2h + 1 points), ≥ 1.
    pub smoothing: usize,
    /// Number of segments of the piecewise law, ≥ 2.
    pub segments: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            law: Law::Single,
            method: Method::Loglog,
            window: WindowChoice::Auto,
            tolerance: 0.1,
            smoothing: 2,
            segments: 2,
        }
    }
}

impl FitOptions {
    /// Check the ranges (field names as in the struct).
    pub fn validate(&self) -> Result<()> {
        require(self.tolerance.is_finite() && self.tolerance > 0.0, "tolerance", self.tolerance, "must be > 0")?;
        require(self.smoothing >= 1, "smoothing", self.smoothing, "must be >= 1")?;
        require(self.segments >= 2, "segments", self.segments, "a piecewise law needs >= 2 segments")
    }
}
