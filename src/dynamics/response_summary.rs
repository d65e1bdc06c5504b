//! One forced time history of u'' + 2ζu' + g(u) = p(τ) as both fronts run and report it: the
//! `exact` or `taylor` law as asked, or `auto` (the Taylor model where its measured amplitude
//! error is within the tolerance, [`crate::dynamics::map::auto`]), and the summary keys of the
//! `response` command's JSON, which `roughcontact.response` returns too.

use crate::dynamics::map::auto::{auto_response, AutoChoice};
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::dynamics::response::{time_history, ResponseOptions, TimeHistory};
use crate::error::Result;
use serde_json::{json, Value};

/// A computed time history with the law that answered.
#[derive(Debug, Clone)]
pub struct ResponseRun {
    pub history: TimeHistory,
    /// The `auto` choice, when `auto` was asked.
    pub auto: Option<AutoChoice>,
    /// The law used: "exact" or "taylor".
    pub restoring: &'static str,
}

/// Integrates `osc` from (u₀, u'₀); with `auto`, the law of `osc` is chosen by the Taylor
/// model's error against `tolerance`.
pub fn run(
    osc: &Oscillator,
    u0: f64,
    v0: f64,
    opts: &ResponseOptions,
    auto: bool,
    tolerance: f64,
) -> Result<ResponseRun> {
    if auto {
        let (history, choice) = auto_response(osc, u0, v0, opts, tolerance)?;
        Ok(ResponseRun { history, restoring: choice.restoring, auto: Some(choice) })
    } else {
        let restoring = if osc.restoring == Restoring::Exact { "exact" } else { "taylor" };
        Ok(ResponseRun { history: time_history(osc, u0, v0, opts)?, auto: None, restoring })
    }
}

/// The model's name as the CLI's `--model` spells it.
pub fn model_name(e: &Excitation) -> &'static str {
    match e {
        Excitation::Force { .. } => "force",
        Excitation::Base { .. } => "base",
        Excitation::BaseThesis { .. } => "base-thesis",
    }
}

impl ResponseRun {
    /// The summary keys (no samples): the oscillator, the law, and over the last forcing
    /// period max, min, amplitude and contact loss, with periodicity and the work done; with
    /// `auto`, `restoring_requested`, `tolerance` and `taylor_error` too.
    pub fn summary(&self, osc: &Oscillator, periods: u64, tolerance: f64) -> Value {
        let th = &self.history;
        let mut v = json!({
            "model": model_name(&osc.excitation),
            "exponent": osc.exponent,
            "damping": osc.damping_ratio,
            "excitation_amplitude": osc.excitation.amplitude(),
            "omega": osc.omega,
            "restoring": self.restoring,
            "periods": periods,
            "max": th.max,
            "min": th.min,
            "amplitude": th.amplitude,
            "contact_loss": th.contact_loss,
            "contact_losses": th.contact_losses,
            "periodic": th.periodic,
            "poincare_mismatch": th.poincare_mismatch,
            "rhs_evaluations": th.stats.rhs_evaluations,
        });
        if let Some(c) = &self.auto {
            v["restoring_requested"] = json!("auto");
            v["tolerance"] = json!(tolerance);
            v["taylor_error"] = json!(c.taylor_error);
        }
        v
    }
}
