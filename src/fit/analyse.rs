//! The full fit of a force curve P*(δ*) into a [`FitReport`]: the single power law
//! P* = k δ*^n over a fit window ([`super::window`]; log-log and linear-scale least squares,
//! 95 % intervals, R², residuals), the local exponent n_loc(δ*) = d ln P*/d ln δ* over the
//! whole curve, and the continuous piecewise power law. When the whole curve is not one law
//! (some n_loc outside its band: tolerance plus the noise of n_loc, [`super::noise`]), a
//! warning says so, with the range of n_loc. Every number of the report is finite: a fit
//! that is not (overflow on extreme data) is an error naming the curve, or, for the optional
//! parts (the linear-scale fit under `method = loglog`, the piecewise law under
//! `law = single`), left out with a warning.

use super::local::{local_exponent_gains, LocalExponent};
use super::noise::{bonferroni_z, noise_sigma, Noise, FALSE_ALARM};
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
    let logs: Vec<(f64, f64)> = pts.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let sigma = noise_sigma(&logs);
    let z = bonferroni_z(pts.len(), FALSE_ALARM);
    let nloc: Vec<LocalExponent> = local_exponent_gains(&pts, opts.smoothing)
        .into_iter()
        .zip(&pts)
        .map(|((n_loc, gain), p)| LocalExponent { delta_star: p.0, n_loc, se: sigma * gain })
        .collect();
    let nl: Vec<f64> = nloc.iter().map(|e| e.n_loc).collect();
    let band: Vec<f64> = nloc.iter().map(|e| opts.tolerance + z * e.se).collect();

    let (lo, hi) = window::select(opts.window, &rows, &nl, &band)?;
    let wpts = &pts[lo..=hi];
    let loglog = power_law(wpts).filter(finite_law).ok_or_else(|| Error::Numerical {
        context: "log-log fit".into(),
        detail: format!("degenerate or overflowing window (delta* in [{:e}, {:e}])", wpts[0].0, wpts[wpts.len() - 1].0),
    })?;
    let nonlinear = power_law_nonlinear(wpts);
    let nonlinear_ok = nonlinear.filter(|f| finite_law(&f.law) && f.sse.is_finite());
    let single = match (opts.method, nonlinear_ok) {
        (Method::Nonlinear, Some(f)) => f.law,
        (Method::Nonlinear, None) => {
            return Err(Error::NotConverged {
                method: "Levenberg-Marquardt".into(),
                detail: format!(
                    "no finite linear-scale fit of the curve (P* in [{:e}, {:e}]); use --method loglog",
                    wpts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
                    wpts.iter().map(|p| p.1).fold(0.0, f64::max)
                ),
            })
        }
        (Method::Loglog, _) => loglog,
    };
    if nonlinear.is_some() && nonlinear_ok.is_none() {
        warnings.push("the linear-scale (Levenberg-Marquardt) fit is not finite on this curve: left out".into());
    }
    let nonlinear = nonlinear_ok;
    let window = window::describe(opts.window, &rows, (lo, hi), opts.tolerance);
    let residuals: Vec<Residual> = rows[lo..=hi].iter().map(|r| residual(r, &single)).collect();
    warnings.extend(shape_warnings(&pts, &nl, &band, &window, &single, opts, sigma));
    let window_rms =
        (residuals.iter().map(|r| r.log_residual * r.log_residual).sum::<f64>() / residuals.len() as f64).sqrt();
    let noise = Noise {
        sigma_ln_force: sigma,
        window_rms,
        z,
        false_alarm: FALSE_ALARM,
        used_for: "n_loc agrees with one law n where |n_loc - n| <= tolerance + z*se, se = sigma*gain of the \
                   n_loc stencil (automatic window and the not-one-power-law warning)"
            .into(),
    };

    let piecewise = piecewise_power_law(&pts, opts.segments);
    let piecewise = match piecewise {
        Some(p) if !p.is_finite() => {
            let bad = p.segments.iter().enumerate().find(|(_, s)| !(s.k.is_finite() && s.k_ci[1].is_finite()));
            let msg = match bad {
                Some((i, s)) => format!(
                    "the piecewise law is left out: its segment {} (n = {:.4} over {} points) has an unbounded k \
                     (k = {:e}, 95 % interval up to {:e}), i.e. no determinable change of law there",
                    i + 1,
                    s.n,
                    s.points,
                    s.k,
                    s.k_ci[1]
                ),
                None => "the piecewise law is left out: a non-finite number (overflow)".to_string(),
            };
            if opts.law == Law::Piecewise {
                return Err(Error::param("segments", opts.segments, &msg));
            }
            warnings.push(msg);
            None
        }
        Some(p) => Some(p),
        None => {
            let msg = format!("{} points are too few for a {}-segment piecewise law", pts.len(), opts.segments);
            if opts.law == Law::Piecewise {
                return Err(Error::param("segments", opts.segments, &msg));
            }
            warnings.push(msg);
            None
        }
    };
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
        noise: Some(noise),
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

/// Every number of the law is finite (the 95 % intervals may be wide, not infinite).
fn finite_law(l: &PowerLaw) -> bool {
    [l.k, l.n, l.r2, l.k_ci[0], l.k_ci[1], l.n_ci[0], l.n_ci[1]].iter().all(|v| v.is_finite()) && l.k > 0.0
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

/// Warnings on the curve's shape: not one law over the whole curve (some n_loc outside its
/// band around the all-points slope); no automatic run long enough.
fn shape_warnings(
    pts: &[(f64, f64)],
    nl: &[f64],
    band: &[f64],
    w: &FitWindow,
    law: &PowerLaw,
    opts: &FitOptions,
    sigma: f64,
) -> Vec<String> {
    let mut warnings = Vec::new();
    if let Some(all) = power_law(pts) {
        let outside = nl.iter().zip(band).filter(|(v, b)| (*v - all.n).abs() > **b).count();
        if outside > 0 {
            let (nmin, nmax) = nl.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            warnings.push(format!(
                "the whole curve is not one power law: n_loc ranges from {nmin:.3} to {nmax:.3} and {outside} point(s) \
                 lie outside +/-({} + noise band) of one law (noise of ln P* {sigma:.2e}); one law over all points gives \
                 n = {:.4}, the window (steps {}-{}) n = {:.4}",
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
