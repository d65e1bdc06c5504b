//! The full fit of a force curve P*(δ*) into a [`FitReport`]: the single power law
//! P* = k δ*^n over a fit window ([`super::window`]; log-log and linear-scale least squares,
//! 95 % intervals, R², residuals), the local exponent n_loc(δ*) = d ln P*/d ln δ* over the
//! whole curve, and the continuous piecewise power law. When the whole curve is not one law
//! within the n_loc tolerance, a warning says so, with the range of n_loc.

use super::local::local_exponent;
use super::nonlinear::power_law_nonlinear;
use super::options::{FitOptions, Law, Method, WindowChoice};
use super::piecewise::piecewise_power_law;
use super::report::{FitReport, Residual};
use super::window::{self, FitWindow, Row, MIN_WINDOW_POINTS};
use super::{power_law, PowerLaw};
use crate::error::{require, Error, Result};

/// Fit a force curve given as (δ*, P*) rows in step order. Rows with δ* ≤ 0 or P* ≤ 0 (no
/// contact yet) are left out, with a warning.
pub fn analyse(curve: &[(f64, f64)], opts: &FitOptions) -> Result<FitReport> {
    opts.validate()?;
    let mut warnings = Vec::new();
    let rows = usable_rows(curve, &mut warnings)?;
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.delta_star, r.force_star)).collect();
    let nloc = local_exponent(&pts, opts.smoothing);
    let nl: Vec<f64> = nloc.iter().map(|e| e.n_loc).collect();

    let (lo, hi) = window::select(opts.window, &rows, &nl, opts.tolerance)?;
    let wpts = &pts[lo..=hi];
    let loglog = power_law(wpts)
        .ok_or_else(|| Error::Numerical { context: "log-log fit".into(), detail: "degenerate window".into() })?;
    let nonlinear = power_law_nonlinear(wpts);
    let single = match (opts.method, nonlinear) {
        (Method::Nonlinear, Some(f)) => f.law,
        (Method::Nonlinear, None) => {
            return Err(Error::NotConverged { method: "Levenberg-Marquardt".into(), detail: "no fit".into() })
        }
        (Method::Loglog, _) => loglog,
    };
    let window = window::describe(opts.window, &rows, (lo, hi), opts.tolerance);
    let residuals = rows[lo..=hi].iter().map(|r| residual(r, &single)).collect();
    warnings.extend(shape_warnings(&pts, &nl, &window, &single, opts));

    let piecewise = piecewise_power_law(&pts, opts.segments);
    if piecewise.is_none() {
        let msg = format!("{} points are too few for a {}-segment piecewise law", pts.len(), opts.segments);
        if opts.law == Law::Piecewise {
            return Err(Error::param("segments", opts.segments, &msg));
        }
        warnings.push(msg);
    }
    let (segments, breakpoints, breakpoint_ci, piecewise_r2) = match piecewise {
        Some(p) => (p.segments, p.breakpoints, p.breakpoint_ci, Some(p.r2)),
        None => (vec![], vec![], vec![], None),
    };
    Ok(FitReport {
        law: opts.law,
        method: opts.method,
        single,
        window,
        loglog,
        nonlinear,
        residuals,
        local_exponent: nloc,
        smoothing: opts.smoothing,
        segments,
        breakpoints,
        breakpoint_ci,
        piecewise_r2,
        warnings,
    })
}

/// The rows with δ* > 0 and P* > 0 (a warning counts the others), checked: finite, at least
/// three, δ* increasing.
fn usable_rows(curve: &[(f64, f64)], warnings: &mut Vec<String>) -> Result<Vec<Row>> {
    for (i, p) in curve.iter().enumerate() {
        require(
            p.0.is_finite() && p.1.is_finite(),
            "curve",
            format!("row {}: ({}, {})", i + 1, p.0, p.1),
            "values must be finite",
        )?;
    }
    let rows: Vec<Row> = curve
        .iter()
        .enumerate()
        .filter(|(_, p)| p.0 > 0.0 && p.1 > 0.0)
        .map(|(i, p)| Row { step: i + 1, delta_star: p.0, force_star: p.1 })
        .collect();
    let skipped = curve.len() - rows.len();
    if skipped > 0 {
        warnings.push(format!("{skipped} row(s) with delta* <= 0 or P* <= 0 (no contact) left out of the fit"));
    }
    require(rows.len() >= 3, "curve", rows.len(), "need at least 3 points with delta* > 0 and P* > 0")?;
    for w in rows.windows(2) {
        require(
            w[1].delta_star > w[0].delta_star,
            "curve",
            format!("step {}: delta* = {}", w[1].step, w[1].delta_star),
            "delta* must increase from step to step",
        )?;
    }
    Ok(rows)
}

fn residual(r: &Row, law: &PowerLaw) -> Residual {
    let fitted = law.eval(r.delta_star);
    Residual {
        step: r.step,
        delta_star: r.delta_star,
        force_star: r.force_star,
        fitted,
        log_residual: r.force_star.ln() - fitted.ln(),
    }
}

/// Warnings on the curve's shape: not one law over the whole curve; no automatic run long
/// enough.
fn shape_warnings(pts: &[(f64, f64)], nl: &[f64], w: &FitWindow, law: &PowerLaw, opts: &FitOptions) -> Vec<String> {
    let mut warnings = Vec::new();
    if let Some(all) = power_law(pts) {
        let worst = nl.iter().map(|v| (v - all.n).abs()).fold(0.0, f64::max);
        if worst > opts.tolerance {
            let (nmin, nmax) = nl.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            warnings.push(format!(
                "the whole curve is not one power law: n_loc ranges from {nmin:.3} to {nmax:.3} (tolerance +/-{}); \
                 one law over all points gives n = {:.4}, the window (steps {}-{}) n = {:.4}",
                opts.tolerance, all.n, w.first_step, w.last_step, law.n
            ));
        }
    }
    if opts.window == WindowChoice::Auto && w.points < MIN_WINDOW_POINTS {
        warnings.push(format!(
            "no run of {MIN_WINDOW_POINTS} points follows one power law within the tolerance; window has {} points",
            w.points
        ));
    }
    warnings
}
