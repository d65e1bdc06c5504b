//! The contact oscillator's free vibration, forced time history and (Ω, F̂) map, as the `free`,
//! `response` and `map` commands compute them: the same library options types
//! ([`FreeOptions`], [`ResponseSettings`], [`MapSettings`]) with the same defaults, results as
//! the JSON text of the commands' `--json` output (same keys; no `files`, since nothing is
//! written) plus the recorded arrays.

use crate::args::no_extra;
use crate::errors::{bad, IntoPy};
use crate::run::solve;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use roughcontact::dynamics::free::orbit;
use roughcontact::dynamics::free_options::FreeOptions;
use roughcontact::dynamics::map::{compute_auto_map, compute_map, MapSettings};
use roughcontact::dynamics::model::{Excitation, Oscillator, Restoring};
use roughcontact::dynamics::response_options::ResponseSettings;
use roughcontact::dynamics::response_summary;
use roughcontact::reference::oscillator::u_max;
use serde_json::json;

fn json_text(v: &serde_json::Value) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| bad("result", "?", &e.to_string()))
}

/// The excitation from `model` and `force=F` (Model I) or `base=Z` (Model II), as the CLI's
/// `--model`, `--force`, `--base`.
pub fn excitation(model: &str, force: Option<f64>, base: Option<f64>) -> PyResult<Excitation> {
    Ok(match (model, force, base) {
        ("force", Some(f), None) => Excitation::Force { amplitude: f },
        ("base", None, Some(z)) => Excitation::Base { amplitude: z },
        ("base-thesis", None, Some(z)) => Excitation::BaseThesis { amplitude: z },
        ("force", _, _) => return Err(bad("force", "None", "model='force' takes force=F (not base=)")),
        ("base" | "base-thesis", _, _) => return Err(bad("base", "None", "model='base' takes base=Z (not force=)")),
        (m, _, _) => return Err(bad("model", m, "the model is force, base or base-thesis")),
    })
}

/// The restoring law and whether it is `auto` (Taylor where adequate, the exact law
/// otherwise; the library's drivers start from the exact law).
fn restoring_law(r: &str, auto_allowed: bool) -> PyResult<(Restoring, bool)> {
    match r {
        "exact" => Ok((Restoring::Exact, false)),
        "taylor" => Ok((Restoring::Taylor, false)),
        "auto" if auto_allowed => Ok((Restoring::Exact, true)),
        _ if auto_allowed => Err(bad("restoring", r, "the restoring law is exact, taylor or auto")),
        _ => Err(bad("restoring", r, "the restoring law is exact or taylor")),
    }
}

/// u_max and Ω₀(u₀) of the free undamped oscillator (the `free` command). `exponent` is one
/// value or a list (the JSON's `exponent` and `u_max` are then lists, as the CLI's).
#[pyfunction]
#[pyo3(signature = (*, exponent, u0=None, points=FreeOptions::default().points, restoring="exact", **kwargs))]
pub fn free(
    py: Python<'_>,
    exponent: Vec<f64>,
    u0: Option<Vec<f64>>,
    points: u64,
    restoring: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    no_extra("free", kwargs)?;
    if restoring != "exact" {
        return Err(bad("restoring", restoring, "free computes the exact law's orbits: restoring takes exact"));
    }
    if exponent.is_empty() {
        return Err(bad("exponent", "[]", "need at least one exponent"));
    }
    let opts = FreeOptions { u0, points };
    opts.validate().py_err()?;
    let ns = exponent.clone();
    let orbits = solve(py, None, move |_| {
        ns.iter()
            .map(|&n| opts.u0s(n).iter().map(|&u| orbit(n, u)).collect::<roughcontact::Result<Vec<_>>>())
            .collect::<roughcontact::Result<Vec<_>>>()
    })?;
    let u_maxes: Vec<f64> = exponent.iter().map(|&n| u_max(n)).collect();
    let points: Vec<serde_json::Value> = orbits
        .iter()
        .flatten()
        .map(|o| {
            json!({"exponent": o.exponent, "u0": o.u0, "omega0": o.omega0, "period": o.period,
                "contact_loss": o.contact_loss, "u_low": o.u_low, "u_high": o.u_high, "flight_time": o.flight_time})
        })
        .collect();
    let (exponent, u_max_json) =
        if exponent.len() == 1 { (json!(exponent[0]), json!(u_maxes[0])) } else { (json!(exponent), json!(u_maxes)) };
    json_text(&json!({"exponent": exponent, "u_max": u_max_json, "points": points}))
}

/// A forced time history (the `response` command). Returns its JSON text with the recorded
/// `tau`, `u`, `v` and the Poincaré points `poincare` ([τ, u, u'] per period).
#[pyfunction]
#[pyo3(signature = (*, exponent, damping, omega, force=None, base=None, model="force", restoring="exact",
    tolerance=ResponseSettings::default().tolerance, u0=ResponseSettings::default().u0,
    v0=ResponseSettings::default().v0, periods=ResponseSettings::default().periods,
    record_periods=ResponseSettings::default().record_periods,
    samples_per_period=ResponseSettings::default().samples_per_period, rtol=ResponseSettings::default().rtol,
    max_steps=ResponseSettings::default().max_steps, periodic_tol=ResponseSettings::default().periodic_tol,
    **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn response(
    py: Python<'_>,
    exponent: f64,
    damping: f64,
    omega: f64,
    force: Option<f64>,
    base: Option<f64>,
    model: &str,
    restoring: &str,
    tolerance: f64,
    u0: f64,
    v0: f64,
    periods: u64,
    record_periods: u64,
    samples_per_period: usize,
    rtol: f64,
    max_steps: u64,
    periodic_tol: f64,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    no_extra("response", kwargs)?;
    let excitation = excitation(model, force, base)?;
    let (law, auto) = restoring_law(restoring, true)?;
    let settings = ResponseSettings {
        u0,
        v0,
        periods,
        record_periods,
        samples_per_period,
        rtol,
        max_steps,
        periodic_tol,
        tolerance,
    };
    settings.validate().py_err()?;
    let osc = Oscillator { exponent, damping_ratio: damping, excitation, restoring: law, omega };
    osc.validate().py_err()?;
    let opts = settings.options();
    let ran = solve(py, None, move |_| response_summary::run(&osc, u0, v0, &opts, auto, tolerance))?;
    let th = &ran.history;
    let mut v = ran.summary(&osc, periods, tolerance);
    v["tau"] = json!(th.tau);
    v["u"] = json!(th.u);
    v["v"] = json!(th.v);
    v["poincare"] = json!(th.poincare);
    json_text(&v)
}

/// The (Ω, F̂) map (the `map` command): fold curves and cusps, the contact-loss, Taylor and
/// period-doubling curves. Returns its JSON text (the map's keys, `seconds`, `exponent`,
/// `damping`, `tolerance`, `restoring`).
#[pyfunction]
#[pyo3(signature = (*, exponent, damping, model="force", omega_min=MapSettings::default().omega_min,
    omega_max=MapSettings::default().omega_max, force_min=MapSettings::default().force_min,
    force_max=MapSettings::default().force_max, restoring="exact", tolerance=MapSettings::default().tolerance,
    max_step=MapSettings::default().frc_max_step, taylor_lines=MapSettings::default().taylor_lines,
    **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn map(
    py: Python<'_>,
    exponent: f64,
    damping: f64,
    model: &str,
    omega_min: f64,
    omega_max: f64,
    force_min: f64,
    force_max: f64,
    restoring: &str,
    tolerance: f64,
    max_step: f64,
    taylor_lines: usize,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    no_extra("map", kwargs)?;
    if !(max_step.is_finite() && max_step > 0.0) {
        return Err(bad("max_step", roughcontact::error::number(max_step), "must be finite and > 0"));
    }
    let excitation = match model {
        "force" => Excitation::Force { amplitude: force_max },
        "base" => Excitation::Base { amplitude: force_max },
        "base-thesis" => Excitation::BaseThesis { amplitude: force_max },
        m => return Err(bad("model", m, "the model is force, base or base-thesis")),
    };
    let (law, auto) = restoring_law(restoring, true)?;
    let osc = Oscillator { exponent, damping_ratio: damping, excitation, restoring: law, omega: 1.0 };
    osc.validate().py_err()?;
    let s = MapSettings {
        omega_min,
        omega_max,
        force_min,
        force_max,
        tolerance,
        frc_max_step: max_step,
        taylor_lines,
        ..Default::default()
    };
    let start = std::time::Instant::now();
    let m = solve(py, None, move |_| if auto { compute_auto_map(&osc, &s) } else { compute_map(&osc, &s) })?;
    let seconds = start.elapsed().as_secs_f64();
    let mut v = serde_json::to_value(&m).map_err(|e| bad("result", "?", &e.to_string()))?;
    v["seconds"] = json!(seconds);
    v["exponent"] = json!(exponent);
    v["damping"] = json!(damping);
    v["tolerance"] = json!(tolerance);
    v["restoring"] = json!(restoring);
    json_text(&v)
}
