//! The options of a forced time history (the `response` command and the Python
//! `response()`): the initial state (u(0), u'(0)), how long the oscillator
//! u'' + 2ζu' + g(u) = f(τ) is integrated and what is recorded, the integrator's tolerance
//! (atol = rtol/100) and step limit, the Poincaré periodicity tolerance, and the Taylor
//! amplitude tolerance of `restoring = auto`. The defaults are declared here once; both
//! fronts build this type and turn it into the solver's [`ResponseOptions`].

use super::ode::Options;
use super::response::ResponseOptions;
use crate::error::{require, Result};

/// Everything of a `response` run besides the oscillator itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseSettings {
    /// Initial displacement u(0).
    pub u0: f64,
    /// Initial velocity u'(0).
    pub v0: f64,
    /// Forcing periods integrated.
    pub periods: u64,
    /// Last periods recorded (CSV, plots, arrays).
    pub record_periods: u64,
    /// Samples per forcing period recorded.
    pub samples_per_period: usize,
    /// Relative tolerance of the integrator, in [1e-13, 1e-2] (atol = rtol/100).
    pub rtol: f64,
    /// Most integrator steps before giving up with an error.
    pub max_steps: u64,
    /// `periodic` when the last two Poincaré points agree to this (max |Δu|, |Δu'|).
    pub periodic_tol: f64,
    /// `restoring = auto`: largest relative amplitude error of the Taylor model.
    pub tolerance: f64,
}

impl Default for ResponseSettings {
    fn default() -> Self {
        ResponseSettings {
            u0: 0.0,
            v0: 0.0,
            periods: 100,
            record_periods: 20,
            samples_per_period: 100,
            rtol: 1e-9,
            max_steps: 2_000_000,
            periodic_tol: 1e-6,
            tolerance: 0.01,
        }
    }
}

impl ResponseSettings {
    /// The integrator's tolerance in range: looser than 1e-2 the trajectory is not a
    /// solution; tighter than 1e-13 the steps stall at the rounding level of τ. (The other
    /// fields are checked by the solver.)
    pub fn validate(&self) -> Result<()> {
        require(
            self.rtol.is_finite() && (1e-13..=1e-2).contains(&self.rtol),
            "rtol",
            format!("{:e}", self.rtol),
            "the integrator's relative tolerance must be in [1e-13, 1e-2]",
        )
    }

    /// The solver's options (atol = rtol/100).
    pub fn options(&self) -> ResponseOptions {
        ResponseOptions {
            periods: self.periods,
            record_periods: self.record_periods,
            samples_per_period: self.samples_per_period,
            ode: Options { rtol: self.rtol, atol: self.rtol * 1e-2, max_steps: self.max_steps, ..Default::default() },
            periodic_tolerance: self.periodic_tol,
        }
    }
}
