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
//! The estimate is linear in the ln P*_i, n_loc = Σ w_i ln P*_i, so with independent noise of
//! standard deviation σ in ln P* its standard error is σ‖w‖ (the `gain` ‖w‖ = √((G⁻¹)₁₁)/scale,
//! G the local normal matrix; Savitzky & Golay 1964, Anal. Chem. 36, 1627).

use serde::{Deserialize, Serialize};

/// n_loc at one point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LocalExponent {
    pub delta_star: f64,
    pub n_loc: f64,
    /// Standard error of n_loc from the noise of ln P* (σ‖w‖; 0 before it is estimated, and in
    /// fit reports written before it was recorded).
    #[serde(default)]
    pub se: f64,
}

/// n_loc at every point of `points` (already filtered to δ*, P* > 0 and sorted by δ*),
/// using stencils of 2 `half_width` + 1 points (`half_width` ≥ 1). Fewer than 2 points: empty.
/// `se` is left 0 (see [`local_exponent_gains`]).
pub fn local_exponent(points: &[(f64, f64)], half_width: usize) -> Vec<LocalExponent> {
    local_exponent_gains(points, half_width)
        .into_iter()
        .zip(points)
        .map(|((n_loc, _), p)| LocalExponent { delta_star: p.0, n_loc, se: 0.0 })
        .collect()
}

/// (n_loc, ‖w‖) at every point: the local exponent and its noise gain (standard error per unit
/// standard deviation of ln P*).
pub fn local_exponent_gains(points: &[(f64, f64)], half_width: usize) -> Vec<(f64, f64)> {
    let m = points.len();
    if m < 2 {
        return Vec::new();
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let width = (2 * half_width.max(1) + 1).min(m);
    (0..m)
        .map(|i| {
            let lo = i.saturating_sub(width / 2).min(m - width);
            derivative_at(&logs[lo..lo + width], logs[i].0)
        })
        .collect()
}

/// (derivative at `x0`, noise gain) of the least-squares polynomial (degree 2, or 1 for two
/// points) through `stencil`, with abscissae centred at x0 and scaled by their spread for
/// conditioning (the normal matrix of 1, t, t² with |t| ≤ 1 is well conditioned).
fn derivative_at(stencil: &[(f64, f64)], x0: f64) -> (f64, f64) {
    let scale = stencil.iter().map(|p| (p.0 - x0).abs()).fold(0.0, f64::max);
    if scale.is_nan() || scale <= 0.0 {
        return (0.0, 0.0);
    }
    let y0 = stencil.iter().map(|p| p.1).sum::<f64>() / stencil.len() as f64;
    let mut mom = [0.0f64; 5];
    let mut rhs = [0.0f64; 3];
    for p in stencil {
        let t = (p.0 - x0) / scale;
        let pw = [1.0, t, t * t, t * t * t, t * t * t * t];
        for k in 0..5 {
            mom[k] += pw[k];
        }
        for k in 0..3 {
            rhs[k] += pw[k] * (p.1 - y0);
        }
    }
    let inv = if stencil.len() >= 3 {
        nalgebra::Matrix3::new(mom[0], mom[1], mom[2], mom[1], mom[2], mom[3], mom[2], mom[3], mom[4]).try_inverse()
    } else {
        nalgebra::Matrix2::new(mom[0], mom[1], mom[1], mom[2])
            .try_inverse()
            .map(|i| nalgebra::Matrix3::new(i[(0, 0)], i[(0, 1)], 0.0, i[(1, 0)], i[(1, 1)], 0.0, 0.0, 0.0, 0.0))
    };
    match inv {
        Some(inv) => {
            let d = inv[(1, 0)] * rhs[0] + inv[(1, 1)] * rhs[1] + inv[(1, 2)] * rhs[2];
            (d / scale, inv[(1, 1)].max(0.0).sqrt() / scale)
        }
        None => (0.0, 0.0),
    }
}
