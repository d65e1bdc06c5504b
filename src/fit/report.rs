//! The full fit of a force curve P*(δ*): the single power law P* = k δ*^n over a fit window
//! (log-log and linear-scale least squares, 95 % intervals, R², residuals), the local exponent
//! n_loc(δ*) = d ln P*/d ln δ* over the whole curve, the automatic window, and the continuous
//! piecewise power law. [`FitReport`] is what `roughcontact fit` writes as `fit.json` and
//! what the dynamics read back with `--from-fit` ([`read_fit`], [`FitReport::law_at`]).
//!
//! Automatic window: the longest run of consecutive points (at least [`MIN_WINDOW_POINTS`])
//! over which every n_loc lies within ± `tolerance` of the run's own log-log slope; among
//! runs of equal length the one with the smallest largest deviation. When the whole curve is
//! not such a run, a warning says so, with the range of n_loc.

use super::local::{local_exponent, LocalExponent};
use super::nonlinear::{power_law_nonlinear, NonlinearFit};
use super::piecewise::{piecewise_power_law, Segment};
use super::{power_law, PowerLaw};
use crate::error::{require, Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Fewest points an automatic window may hold.
pub const MIN_WINDOW_POINTS: usize = 5;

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

/// How the fit window is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase", tag = "rule")]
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

/// Settings of [`analyse`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

/// The window actually used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitWindow {
    /// "auto", "all", "steps" or "delta".
    pub rule: String,
    /// First and last step (1-based rows of the input curve) in the window.
    pub first_step: usize,
    pub last_step: usize,
    /// δ* of the first and last point in the window.
    pub delta_star: [f64; 2],
    pub points: usize,
    /// The n_loc tolerance (auto rule).
    pub tolerance: Option<f64>,
    /// Whether the window holds every usable point.
    pub whole_curve: bool,
}

/// One point of the fit window with its fitted value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Residual {
    pub step: usize,
    pub delta_star: f64,
    pub force_star: f64,
    /// k δ*^n of the reported single law.
    pub fitted: f64,
    /// ln P* - ln(k δ*^n).
    pub log_residual: f64,
}

/// The law valid at an operating point, for the dynamics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperatingLaw {
    pub k: f64,
    pub n: f64,
    /// Which law was taken and why, e.g. "piecewise segment 2 of 2 (δ* in [..])".
    pub source: String,
}

/// Everything `roughcontact fit` reports (and writes to fit.json).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    pub law: Law,
    pub method: Method,
    /// The single power law P* = k δ*^n over the window, by `method`.
    pub k: f64,
    pub n: f64,
    pub k_ci: [f64; 2],
    pub n_ci: [f64; 2],
    pub r2: f64,
    pub window: FitWindow,
    /// Both single-law fits over the window.
    pub loglog: PowerLaw,
    pub nonlinear: Option<NonlinearFit>,
    pub residuals: Vec<Residual>,
    /// n_loc at every usable point of the curve.
    pub local_exponent: Vec<LocalExponent>,
    /// Stencil half-width used for n_loc.
    pub smoothing: usize,
    /// The piecewise law over the whole curve (empty when the curve is too short).
    pub segments: Vec<Segment>,
    pub breakpoints: Vec<f64>,
    pub breakpoint_ci: Vec<[f64; 2]>,
    pub piecewise_r2: Option<f64>,
    pub warnings: Vec<String>,
}

impl FitReport {
    /// The law valid at δ*: the piecewise segment holding δ* (law = piecewise), else the
    /// single law (noting when δ* lies outside its window).
    pub fn law_at(&self, delta_star: f64) -> OperatingLaw {
        if self.law == Law::Piecewise && !self.segments.is_empty() {
            let i = self.breakpoints.iter().filter(|&&c| delta_star > c).count();
            let s = &self.segments[i];
            return OperatingLaw {
                k: s.k,
                n: s.n,
                source: format!(
                    "piecewise segment {} of {} (delta* in [{:.4e}, {:.4e}]) at delta* = {:.4e}",
                    i + 1,
                    self.segments.len(),
                    s.delta_star[0],
                    s.delta_star[1],
                    delta_star
                ),
            };
        }
        let w = &self.window;
        let inside = delta_star >= w.delta_star[0] * (1.0 - 1e-12) && delta_star <= w.delta_star[1] * (1.0 + 1e-12);
        OperatingLaw {
            k: self.k,
            n: self.n,
            source: format!(
                "single power law over steps {}-{} (delta* in [{:.4e}, {:.4e}]){}",
                w.first_step,
                w.last_step,
                w.delta_star[0],
                w.delta_star[1],
                if inside { String::new() } else { format!("; delta* = {delta_star:.4e} is OUTSIDE the fit window") }
            ),
        }
    }
    /// The exponent n valid at the static operating point δ* (see [`FitReport::law_at`]).
    pub fn exponent_at(&self, delta_star: f64) -> f64 {
        self.law_at(delta_star).n
    }
}

/// Fit a force curve given as (δ*, P*) rows in step order. Rows with δ* ≤ 0 or P* ≤ 0 (no
/// contact yet) are left out, with a warning.
pub fn analyse(curve: &[(f64, f64)], opts: &FitOptions) -> Result<FitReport> {
    require(opts.tolerance.is_finite() && opts.tolerance > 0.0, "tolerance", opts.tolerance, "must be > 0")?;
    require(opts.smoothing >= 1, "smoothing", opts.smoothing, "must be >= 1")?;
    require(opts.segments >= 2, "segments", opts.segments, "a piecewise law needs >= 2 segments")?;
    for (i, p) in curve.iter().enumerate() {
        require(
            p.0.is_finite() && p.1.is_finite(),
            "curve",
            format!("row {}: ({}, {})", i + 1, p.0, p.1),
            "values must be finite",
        )?;
    }
    let mut warnings = Vec::new();
    // (step, δ*, P*) of the usable rows.
    let rows: Vec<(usize, f64, f64)> =
        curve.iter().enumerate().filter(|(_, p)| p.0 > 0.0 && p.1 > 0.0).map(|(i, p)| (i + 1, p.0, p.1)).collect();
    let skipped = curve.len() - rows.len();
    if skipped > 0 {
        warnings.push(format!("{skipped} row(s) with delta* <= 0 or P* <= 0 (no contact) left out of the fit"));
    }
    require(rows.len() >= 3, "curve", rows.len(), "need at least 3 points with delta* > 0 and P* > 0")?;
    for w in rows.windows(2) {
        require(
            w[1].1 > w[0].1,
            "curve",
            format!("step {}: delta* = {}", w[1].0, w[1].1),
            "delta* must increase from step to step",
        )?;
    }
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.1, r.2)).collect();
    let m = pts.len();
    let nloc = local_exponent(&pts, opts.smoothing);
    let nl: Vec<f64> = nloc.iter().map(|e| e.n_loc).collect();

    let (lo, hi) = match opts.window {
        WindowChoice::All => (0, m - 1),
        WindowChoice::Auto => auto_window(&pts, &nl, opts.tolerance),
        WindowChoice::Steps { first, last } => {
            let idx: Vec<usize> = (0..m).filter(|&i| rows[i].0 >= first && rows[i].0 <= last).collect();
            require(idx.len() >= 3, "window", format!("steps:{first},{last}"), "holds fewer than 3 usable points")?;
            (idx[0], idx[idx.len() - 1])
        }
        WindowChoice::Delta { lo, hi } => {
            let idx: Vec<usize> = (0..m).filter(|&i| pts[i].0 >= lo && pts[i].0 <= hi).collect();
            require(idx.len() >= 3, "window", format!("delta:{lo},{hi}"), "holds fewer than 3 usable points")?;
            (idx[0], idx[idx.len() - 1])
        }
    };
    let wpts = &pts[lo..=hi];
    let loglog = power_law(wpts)
        .ok_or_else(|| Error::Numerical { context: "log-log fit".into(), detail: "degenerate window".into() })?;
    let nonlinear = power_law_nonlinear(wpts);
    let (k, n, k_ci, n_ci, r2) = match (opts.method, nonlinear) {
        (Method::Nonlinear, Some(f)) => (f.k, f.n, f.k_ci, f.n_ci, f.r2),
        (Method::Nonlinear, None) => {
            return Err(Error::NotConverged { method: "Levenberg-Marquardt".into(), detail: "no fit".into() })
        }
        (Method::Loglog, _) => (loglog.k, loglog.n, loglog.k_ci, loglog.n_ci, loglog.r2),
    };
    let window = FitWindow {
        rule: match opts.window {
            WindowChoice::Auto => "auto",
            WindowChoice::All => "all",
            WindowChoice::Steps { .. } => "steps",
            WindowChoice::Delta { .. } => "delta",
        }
        .into(),
        first_step: rows[lo].0,
        last_step: rows[hi].0,
        delta_star: [pts[lo].0, pts[hi].0],
        points: hi - lo + 1,
        tolerance: (opts.window == WindowChoice::Auto).then_some(opts.tolerance),
        whole_curve: lo == 0 && hi == m - 1,
    };
    let residuals = rows[lo..=hi]
        .iter()
        .map(|&(step, x, y)| {
            let fitted = k * x.powf(n);
            Residual { step, delta_star: x, force_star: y, fitted, log_residual: y.ln() - fitted.ln() }
        })
        .collect();

    // Is the whole curve one law?
    if let Some(all) = power_law(&pts) {
        let worst = nl.iter().map(|v| (v - all.n).abs()).fold(0.0, f64::max);
        if worst > opts.tolerance {
            let (nmin, nmax) = nl.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            warnings.push(format!(
                "the whole curve is not one power law: n_loc ranges from {nmin:.3} to {nmax:.3} (tolerance +/-{}); \
                 one law over all points gives n = {:.4}, the window (steps {}-{}) n = {:.4}",
                opts.tolerance, all.n, window.first_step, window.last_step, n
            ));
        }
    }
    if opts.window == WindowChoice::Auto && window.points < MIN_WINDOW_POINTS {
        warnings.push(format!(
            "no run of {MIN_WINDOW_POINTS} points follows one power law within the tolerance; window has {} points",
            window.points
        ));
    }
    let piecewise = piecewise_power_law(&pts, opts.segments);
    if piecewise.is_none() {
        let msg = format!("{m} points are too few for a {}-segment piecewise law", opts.segments);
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
        k,
        n,
        k_ci,
        n_ci,
        r2,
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

/// The automatic window (indices into `pts`, inclusive); see the module doc.
fn auto_window(pts: &[(f64, f64)], nloc: &[f64], tol: f64) -> (usize, usize) {
    let m = pts.len();
    let logs: Vec<(f64, f64)> = pts.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let min_len = MIN_WINDOW_POINTS.min(m);
    for len in (min_len..=m).rev() {
        let mut best: Option<(usize, f64)> = None;
        for lo in 0..=m - len {
            let hi = lo + len - 1;
            let Some(f) = super::line(&logs[lo..=hi]) else { continue };
            let worst = nloc[lo..=hi].iter().map(|v| (v - f.slope).abs()).fold(0.0, f64::max);
            if worst <= tol && best.is_none_or(|b| worst < b.1) {
                best = Some((lo, worst));
            }
        }
        if let Some((lo, _)) = best {
            return (lo, lo + len - 1);
        }
    }
    // Nothing holds: the shortest window with the smallest deviation.
    let len = min_len;
    let mut best = (0, f64::INFINITY);
    for lo in 0..=m - len {
        if let Some(f) = super::line(&logs[lo..lo + len]) {
            let worst = nloc[lo..lo + len].iter().map(|v| (v - f.slope).abs()).fold(0.0, f64::max);
            if worst < best.1 {
                best = (lo, worst);
            }
        }
    }
    (best.0, best.0 + len - 1)
}

/// Read (δ*, P*) rows from a CSV with (at least) columns `delta_star` and `force_star`, such as
/// the `force.csv` written by `roughcontact static`. A malformed row is an error naming its line.
pub fn read_curve_csv(path: &Path) -> Result<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read force curve", path, e))?;
    let perr = |line: usize, message: String| Error::Parse { path: path.to_path_buf(), line, message };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (hline, header) = lines.next().ok_or_else(|| perr(1, "empty file".into()))?;
    let cols: Vec<String> = header.split(',').map(|c| c.trim().to_lowercase()).collect();
    let find = |name: &str| {
        cols.iter()
            .position(|c| c == name)
            .ok_or_else(|| perr(hline + 1, format!("missing column '{name}' in header '{header}'")))
    };
    let (ix, iy) = (find("delta_star")?, find("force_star")?);
    let mut rows = Vec::new();
    for (k, l) in lines {
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != cols.len() {
            return Err(perr(k + 1, format!("expected {} columns, found {}", cols.len(), f.len())));
        }
        let get = |c: usize| -> Result<f64> {
            let s = f[c].trim();
            let v: f64 =
                s.parse().map_err(|_| perr(k + 1, format!("'{s}' in column '{}' is not a number", cols[c])))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(perr(k + 1, format!("non-finite value '{s}' in column '{}'", cols[c])))
            }
        };
        rows.push((get(ix)?, get(iy)?));
    }
    if rows.is_empty() {
        return Err(perr(hline + 1, "no data rows".into()));
    }
    Ok(rows)
}

/// Read a fit report written by `roughcontact fit` (fit.json).
pub fn read_fit(path: impl AsRef<Path>) -> Result<FitReport> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read fit file", path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        line: e.line(),
        message: format!("not a fit report: {e}"),
    })
}
