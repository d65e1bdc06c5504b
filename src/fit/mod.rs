//! Least-squares fits: straight lines y = a + b x with standard errors and 95 % confidence
//! intervals, and the contact power law P* = k (δ*)^n fitted as ln P* = ln k + n ln δ*
//! (ordinary least squares in log-log). Also used for observed convergence orders
//! (error = C h^p: fit ln e against ln h). Depends on nothing else in the crate.
//!
//! Confidence intervals: estimate ± t_{0.975, m-2} · standard error, Student's t quantile
//! computed from the regularised incomplete beta function (Numerical Recipes, 3rd ed., §6.4).
//!
//! Submodules: [`nonlinear`] (the power law by Levenberg-Marquardt on the linear scale),
//! [`local`] (the local exponent d ln P*/d ln δ*), [`piecewise`] (continuous piecewise power
//! law with least-squares breakpoints), [`options`] (the settings), [`window`] (the fit
//! window), [`analyse`](mod@analyse) (the full fit), [`report`] (its result), [`io`] (CSV in,
//! JSON out), [`operating`] (the law at the static operating point).

pub mod analyse;
pub mod io;
pub mod local;
pub mod nonlinear;
pub mod operating;
pub mod options;
pub mod piecewise;
pub mod report;
pub mod window;

pub use analyse::analyse;
pub use io::{read_curve_csv, read_fit};
pub use local::{local_exponent, LocalExponent};
pub use nonlinear::{power_law_nonlinear, NonlinearFit};
pub use operating::{operating_law, OperatingLaw, OperatingPoint};
pub use options::{FitOptions, Law, Method, WindowChoice};
pub use piecewise::{piecewise_power_law, segment_index, PiecewiseFit, Segment};
pub use report::{FitReport, LawAt, Residual};
pub use window::{FitWindow, MIN_WINDOW_POINTS};

use serde::{Deserialize, Serialize};

/// y = intercept + slope x, with standard errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LineFit {
    pub intercept: f64,
    pub slope: f64,
    pub intercept_se: f64,
    pub slope_se: f64,
    /// Coefficient of determination of the fitted (x, y).
    pub r2: f64,
    /// Number of points used.
    pub points: usize,
}

impl LineFit {
    /// Half-width of the 95 % confidence interval of the slope.
    pub fn slope_ci95(&self) -> f64 {
        t_quantile_975(self.points.saturating_sub(2)) * self.slope_se
    }
    pub fn intercept_ci95(&self) -> f64 {
        t_quantile_975(self.points.saturating_sub(2)) * self.intercept_se
    }
}

/// Ordinary least squares line through `(x, y)`; `None` for fewer than 2 points or
/// all x equal.
pub fn line(points: &[(f64, f64)]) -> Option<LineFit> {
    let m = points.len();
    if m < 2 {
        return None;
    }
    let mf = m as f64;
    let xm = points.iter().map(|p| p.0).sum::<f64>() / mf;
    let ym = points.iter().map(|p| p.1).sum::<f64>() / mf;
    let sxx: f64 = points.iter().map(|p| (p.0 - xm).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - xm) * (p.1 - ym)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - ym).powi(2)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = ym - slope * xm;
    let sse: f64 = points.iter().map(|p| (p.1 - intercept - slope * p.0).powi(2)).sum();
    let s2 = if m > 2 { sse / (mf - 2.0) } else { 0.0 };
    let slope_se = (s2 / sxx).sqrt();
    let intercept_se = (s2 * (1.0 / mf + xm * xm / sxx)).sqrt();
    let r2 = if syy > 0.0 { 1.0 - sse / syy } else { 1.0 };
    Some(LineFit { intercept, slope, intercept_se, slope_se, r2, points: m })
}

/// P* = k (δ*)^n: the one fit-result type (log-log and Levenberg-Marquardt fits, the
/// reported law of a [`FitReport`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerLaw {
    pub k: f64,
    pub n: f64,
    /// 95 % confidence interval of k, [lo, hi].
    pub k_ci: [f64; 2],
    /// 95 % confidence interval of n, [lo, hi].
    pub n_ci: [f64; 2],
    /// R² of the fitted problem (log-log for the log-log fit, linear scale for Levenberg-Marquardt).
    pub r2: f64,
    /// Points fitted (0 in fit reports written before it was recorded).
    #[serde(default)]
    pub points: usize,
}

impl PowerLaw {
    pub fn eval(&self, x: f64) -> f64 {
        self.k * x.powf(self.n)
    }
}

/// Fit y = k x^n by least squares on (ln x, ln y); points with x ≤ 0 or y ≤ 0 are skipped.
pub fn power_law(points: &[(f64, f64)]) -> Option<PowerLaw> {
    let logs: Vec<(f64, f64)> =
        points.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).map(|p| (p.0.ln(), p.1.ln())).collect();
    let f = line(&logs)?;
    let dn = f.slope_ci95();
    let da = f.intercept_ci95();
    Some(PowerLaw {
        k: f.intercept.exp(),
        n: f.slope,
        k_ci: [(f.intercept - da).exp(), (f.intercept + da).exp()],
        n_ci: [f.slope - dn, f.slope + dn],
        r2: f.r2,
        points: f.points,
    })
}

/// Observed convergence order p of error = C h^p from (h, error) pairs.
pub fn convergence_order(h_err: &[(f64, f64)]) -> Option<f64> {
    power_law(h_err).map(|p| p.n)
}

/// 0.975 quantile of Student's t with `dof` degrees of freedom (∞ for dof = 0).
pub fn t_quantile_975(dof: usize) -> f64 {
    if dof == 0 {
        return f64::INFINITY;
    }
    let nu = dof as f64;
    // Solve 1 - I_{nu/(nu+t²)}(nu/2, 1/2)/2 = 0.975 by bisection on t.
    let tail = |t: f64| 0.5 * inc_beta(0.5 * nu, 0.5, nu / (nu + t * t));
    let (mut lo, mut hi) = (0.0, 1000.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if tail(mid) > 0.025 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Regularised incomplete beta I_x(a, b) (continued fraction, Numerical Recipes §6.4).
pub fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let tiny = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9).
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.5203681218851,
        -1259.1392167224028,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507343278686905,
        -0.13857109526572012,
        9.984_369_578_019_572e-6,
        1.5056327351493116e-7,
    ];
    if x < 0.5 {
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_tables() {
        // Standard t-table values (e.g. Abramowitz & Stegun Table 26.10).
        assert!((t_quantile_975(1) - 12.7062).abs() < 1e-3);
        assert!((t_quantile_975(5) - 2.5706).abs() < 1e-4);
        assert!((t_quantile_975(30) - 2.0423).abs() < 1e-4);
    }

    #[test]
    fn exact_power_law_is_recovered() {
        let pts: Vec<(f64, f64)> = (1..=20)
            .map(|i| {
                let x = 1e-3 * i as f64;
                (x, 2.7927 * x.powf(1.5372))
            })
            .collect();
        let f = power_law(&pts).unwrap();
        assert!((f.k - 2.7927).abs() < 1e-9 * 2.7927);
        assert!((f.n - 1.5372).abs() < 1e-10);
        assert!((f.r2 - 1.0).abs() < 1e-12);
    }
}
