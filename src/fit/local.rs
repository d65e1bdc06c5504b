//! The local exponent of a force curve,
//!
//!   n_loc(δ*) = d ln P* / d ln δ*,
//!
//! given points (δ*_i, P*_i) with δ* > 0, P* > 0 and δ* increasing (steps may be uneven).
//! For a pure power law P* = k δ*^n it equals n everywhere.
//!
//! Method: a local quadratic least-squares fit of ln P* against ln δ* over the 2h + 1 points
//! nearest in index (the stencil is shifted, not shrunk, at the ends), differentiated at the
//! point: a Savitzky-Golay derivative generalised to uneven abscissae. With h = 1 it is the
//! three-point nonuniform difference formula, second order on uneven steps (one-sided at the
//! ends); larger h averages noise. Exact (to round-off) for an exact power law, whatever h.

use serde::{Deserialize, Serialize};

/// n_loc at one point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LocalExponent {
    pub delta_star: f64,
    pub n_loc: f64,
}

/// n_loc at every point of `points` (already filtered to δ*, P* > 0 and sorted by δ*),
/// using stencils of 2 `half_width` + 1 points (`half_width` ≥ 1). Fewer than 2 points: empty.
pub fn local_exponent(points: &[(f64, f64)], half_width: usize) -> Vec<LocalExponent> {
    let m = points.len();
    if m < 2 {
        return Vec::new();
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let width = (2 * half_width.max(1) + 1).min(m);
    (0..m)
        .map(|i| {
            let lo = i.saturating_sub(width / 2).min(m - width);
            let stencil = &logs[lo..lo + width];
            LocalExponent { delta_star: points[i].0, n_loc: derivative_at(stencil, logs[i].0) }
        })
        .collect()
}

/// Derivative at `x0` of the least-squares polynomial (degree 2, or 1 for two points) through
/// `stencil`, with abscissae centred at x0 and scaled by their spread for conditioning.
fn derivative_at(stencil: &[(f64, f64)], x0: f64) -> f64 {
    let scale = stencil.iter().map(|p| (p.0 - x0).abs()).fold(0.0, f64::max);
    if scale.is_nan() || scale <= 0.0 {
        return 0.0;
    }
    let degree = if stencil.len() >= 3 { 2 } else { 1 };
    let dim = degree + 1;
    let y0 = stencil.iter().map(|p| p.1).sum::<f64>() / stencil.len() as f64;
    let mut a = nalgebra::DMatrix::<f64>::zeros(stencil.len(), dim);
    let mut b = nalgebra::DVector::<f64>::zeros(stencil.len());
    for (r, p) in stencil.iter().enumerate() {
        let t = (p.0 - x0) / scale;
        for c in 0..dim {
            a[(r, c)] = t.powi(c as i32);
        }
        b[r] = p.1 - y0;
    }
    match a.svd(true, true).solve(&b, 1e-14) {
        Ok(coef) => coef[1] / scale,
        Err(_) => 0.0,
    }
}
