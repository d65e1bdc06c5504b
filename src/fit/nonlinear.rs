//! Nonlinear least squares for the contact power law on the linear scale:
//!
//!   minimise Σ_i ( P*_i - k (δ*_i)^n )²  over (k, n),
//!
//! given points (δ*_i, P*_i) with δ* > 0. Unlike the log-log fit (which weights every point's
//! relative error equally), this weights absolute errors, so the large-δ* points dominate.
//!
//! Method: Levenberg-Marquardt (Marquardt 1963, with the diagonal scaling λ diag(JᵀJ)),
//! started from the log-log fit. Confidence intervals: the asymptotic covariance
//! s² (JᵀJ)⁻¹ at the optimum, s² = SSE / (m - 2), with Student's t_{0.975, m-2}
//! (e.g. Seber & Wild 1989, §5.1).

use super::{power_law, t_quantile_975, PowerLaw};
use serde::{Deserialize, Serialize};

/// P* = k (δ*)^n fitted on the linear scale: the [`PowerLaw`] (k, n, their 95 % intervals,
/// R² on the linear scale, points) and what the iteration adds. Serialised flat (the keys of
/// [`PowerLaw`] beside `sse` and `iterations`); field access reads through to the law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NonlinearFit {
    #[serde(flatten)]
    pub law: PowerLaw,
    /// Sum of squared residuals on the linear scale.
    pub sse: f64,
    /// Levenberg-Marquardt iterations taken.
    pub iterations: usize,
}

impl std::ops::Deref for NonlinearFit {
    type Target = PowerLaw;
    fn deref(&self) -> &PowerLaw {
        &self.law
    }
}

/// Sum of squares, gradient-free pieces of one LM step: (JᵀJ, Jᵀr, SSE) at (k, n).
fn normal_equations(points: &[(f64, f64)], k: f64, n: f64) -> ([[f64; 2]; 2], [f64; 2], f64) {
    let mut a = [[0.0; 2]; 2];
    let mut g = [0.0; 2];
    let mut sse = 0.0;
    for &(x, y) in points {
        let xn = x.powf(n);
        let r = y - k * xn;
        let j = [xn, k * xn * x.ln()];
        for p in 0..2 {
            g[p] += j[p] * r;
            for q in 0..2 {
                a[p][q] += j[p] * j[q];
            }
        }
        sse += r * r;
    }
    (a, g, sse)
}

fn sse_at(points: &[(f64, f64)], k: f64, n: f64) -> f64 {
    points.iter().map(|&(x, y)| (y - k * x.powf(n)).powi(2)).sum()
}

fn solve2(a: [[f64; 2]; 2], b: [f64; 2]) -> Option<[f64; 2]> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    Some([(b[0] * a[1][1] - b[1] * a[0][1]) / det, (a[0][0] * b[1] - a[1][0] * b[0]) / det])
}

/// Fit y = k x^n by Levenberg-Marquardt on the linear scale. Points with x ≤ 0 or y ≤ 0 are
/// skipped (as in [`power_law`], which gives the start). `None` for fewer than 2 usable points
/// or a degenerate (all x equal) set.
pub fn power_law_nonlinear(points: &[(f64, f64)]) -> Option<NonlinearFit> {
    let pts: Vec<(f64, f64)> =
        points.iter().copied().filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite()).collect();
    let start = power_law(&pts)?;
    let (mut k, mut n) = (start.k, start.n);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let (mut a, mut g, mut sse) = normal_equations(&pts, k, n);
    for it in 1..=200 {
        iterations = it;
        let damped = [[a[0][0] * (1.0 + lambda), a[0][1]], [a[1][0], a[1][1] * (1.0 + lambda)]];
        let Some(step) = solve2(damped, g) else { break };
        let (k_try, n_try) = (k + step[0], n + step[1]);
        let sse_try = sse_at(&pts, k_try, n_try);
        if sse_try.is_finite() && k_try > 0.0 && sse_try <= sse {
            let small = step[0].abs() <= 1e-15 * k.abs() && step[1].abs() <= 1e-15 * n.abs().max(1.0);
            k = k_try;
            n = n_try;
            let prev = sse;
            (a, g, sse) = normal_equations(&pts, k, n);
            lambda = (lambda * 0.3).max(1e-12);
            if small || prev - sse <= 1e-15 * prev || sse == 0.0 {
                break;
            }
        } else {
            lambda *= 10.0;
            if lambda > 1e12 {
                break;
            }
        }
    }
    let m = pts.len();
    let dof = m.saturating_sub(2);
    let s2 = if dof > 0 { sse / dof as f64 } else { 0.0 };
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let (var_k, var_n) =
        if det.abs() > 0.0 { (s2 * a[1][1] / det, s2 * a[0][0] / det) } else { (f64::INFINITY, f64::INFINITY) };
    let t = t_quantile_975(dof);
    let (dk, dn) = (t * var_k.max(0.0).sqrt(), t * var_n.max(0.0).sqrt());
    let ym = pts.iter().map(|p| p.1).sum::<f64>() / m as f64;
    let sst: f64 = pts.iter().map(|p| (p.1 - ym).powi(2)).sum();
    let r2 = if sst > 0.0 { 1.0 - sse / sst } else { 1.0 };
    let law = PowerLaw { k, n, k_ci: [k - dk, k + dk], n_ci: [n - dn, n + dn], r2, points: m };
    Some(NonlinearFit { law, sse, iterations })
}
