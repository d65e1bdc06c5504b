//! The power-law fit and the contact oscillator's frequency response, as the `fit` and `frc`
//! commands compute them; results as the JSON text of their `--json` output (same keys).

use crate::args::no_extra;
use crate::errors::{bad, IntoPy};
use crate::run::solve;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use roughcontact::dynamics::frc::{frequency_response, FrcSettings, Method};
use roughcontact::dynamics::model::{Oscillator, Restoring};
use roughcontact::fit::{analyse, FitOptions, Law, Method as FitMethod, WindowChoice};

fn json_text(v: &serde_json::Value) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| bad("result", "?", &e.to_string()))
}

/// Fit P* = k (δ*)^n to (δ*, P*) with the `fit` command's diagnostics. Returns its JSON text.
#[pyfunction]
#[pyo3(signature = (delta_star, force_star, *, law="single", window="auto", method="loglog",
    tolerance=FitOptions::default().tolerance, smoothing=FitOptions::default().smoothing,
    segments=FitOptions::default().segments, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn fit_power_law(
    delta_star: Vec<f64>,
    force_star: Vec<f64>,
    law: &str,
    window: &str,
    method: &str,
    tolerance: f64,
    smoothing: usize,
    segments: usize,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    no_extra("fit_power_law", kwargs)?;
    if delta_star.len() != force_star.len() {
        return Err(bad(
            "force_star",
            format!("{} values", force_star.len()),
            &format!("needs as many values as delta_star ({})", delta_star.len()),
        ));
    }
    let law = match law {
        "single" => Law::Single,
        "piecewise" => Law::Piecewise,
        l => return Err(bad("law", l, "the law is single or piecewise")),
    };
    let method = match method {
        "loglog" => FitMethod::Loglog,
        "nonlinear" => FitMethod::Nonlinear,
        m => return Err(bad("method", m, "the method is loglog or nonlinear")),
    };
    let window: WindowChoice = window.parse().py_err()?;
    let opts = FitOptions { law, method, window, tolerance, smoothing, segments };
    let curve: Vec<(f64, f64)> = delta_star.into_iter().zip(force_star).collect();
    let report = analyse(&curve, &opts).py_err()?;
    json_text(&roughcontact::study::fit_output::report_json(&report).py_err()?)
}

/// The frequency-response curve of the contact oscillator (the `frc` command, one exponent).
/// Returns its JSON text.
#[pyfunction]
#[pyo3(signature = (*, exponent, damping, force=None, base=None, model="force", omega_min=FrcSettings::default().omega_min,
    omega_max=FrcSettings::default().omega_max, method="continuation", restoring="exact", harmonics=None,
    max_step=FrcSettings::default().continuation.max_step, sweep_points=FrcSettings::default().sweep_points,
    progress=None, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn frc(
    py: Python<'_>,
    exponent: f64,
    damping: f64,
    force: Option<f64>,
    base: Option<f64>,
    model: &str,
    omega_min: f64,
    omega_max: f64,
    method: &str,
    restoring: &str,
    harmonics: Option<usize>,
    max_step: f64,
    sweep_points: usize,
    progress: Option<Py<PyAny>>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    no_extra("frc", kwargs)?;
    let excitation = crate::oscillator::excitation(model, force, base)?;
    let restoring = match restoring {
        "exact" => Restoring::Exact,
        "taylor" => Restoring::Taylor,
        r => return Err(bad("restoring", r, "the restoring law is exact or taylor")),
    };
    let method = match method {
        "continuation" => Method::Continuation,
        "hbm" => Method::Hbm,
        "sweep" => Method::Sweep,
        m => return Err(bad("method", m, "the method is continuation, hbm or sweep")),
    };
    if !(max_step.is_finite() && max_step > 0.0) {
        return Err(bad("max_step", roughcontact::error::number(max_step), "must be finite and > 0"));
    }
    let osc = Oscillator { exponent, damping_ratio: damping, excitation, restoring, omega: omega_min };
    osc.validate().py_err()?;
    let mut settings = FrcSettings { method, omega_min, omega_max, harmonics, sweep_points, ..Default::default() };
    settings.continuation.max_step = max_step;
    let curve = solve(py, progress, move |_| frequency_response(&osc, &settings))?;
    let v = serde_json::json!({
        "exponent": exponent,
        "points": curve.points,
        "folds": curve.folds,
        "period_doublings": curve.period_doublings,
        "jumps": curve.jumps,
        "jump_up": curve.jump_up,
        "jump_down": curve.jump_down,
        "harmonics": curve.harmonics,
        "notes": curve.notes,
        "method": method,
    });
    json_text(&v)
}
