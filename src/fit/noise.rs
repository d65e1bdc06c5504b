//! The noise level of a force curve and when a change of the local exponent is significant.
//!
//! Given the points (u_i, v_i) = (ln δ*_i, ln P*_i), the standard deviation σ of independent
//! noise in ln P* (i.e. the relative noise of P*) is estimated without a model of the curve by
//! the pseudo-residuals of Gasser, Sroka & Jennen-Steinmetz (1986, Biometrika 73, 625, eq. 3):
//! ε̃_i = (a_i v_{i-1} + b_i v_{i+1} - v_i)/√(a_i² + b_i² + 1), a_i = (u_{i+1}-u_i)/(u_{i+1}-u_{i-1}),
//! b_i = 1 - a_i, σ̂² = mean ε̃², unbiased for noise on any curve whose second differences are
//! small against it (and tiny, of the order of the curvature, on a noise-free curve).
//!
//! The local exponent n_loc_i has the standard error σ̂‖w_i‖ ([`super::local`]). One law with
//! exponent n "holds" at point i when |n_loc_i - n| ≤ tolerance + z·se_i, with z the two-sided
//! Bonferroni normal quantile Φ⁻¹(1 - α/(2m)) over the m points, α = 0.05: on a pure power law
//! with independent Gaussian noise, the chance that any point of the curve falls outside is at
//! most α (union bound), so the warning "not one power law" and the automatic window react to
//! changes of the law, not to noise. The tolerance stays the practical threshold (a noise-free
//! curve has σ̂ ≈ 0 and the bands are the tolerance alone).

use serde::{Deserialize, Serialize};

/// Family-wise false-alarm probability of the "one law holds" test over the whole curve.
pub const FALSE_ALARM: f64 = 0.05;

/// The noise of a curve and how the fit used it (reported in fit.json as `noise`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    /// σ̂: the noise standard deviation of ln P* (relative noise of P*), by the pseudo-residuals
    /// of Gasser, Sroka & Jennen-Steinmetz (1986).
    pub sigma_ln_force: f64,
    /// Root mean square of ln P* - ln(k δ*^n) over the fit window (noise plus lack of fit).
    pub window_rms: f64,
    /// z of the bands |n_loc - n| ≤ tolerance + z·se: Φ⁻¹(1 - α/(2m)), α = `false_alarm`.
    pub z: f64,
    /// α: the chance that a pure power law with this noise is flagged as not one law.
    pub false_alarm: f64,
    /// How σ̂ is used.
    pub used_for: String,
}

/// σ̂ of the noise in v over u (module doc); 0 for fewer than 3 points.
pub fn noise_sigma(logs: &[(f64, f64)]) -> f64 {
    if logs.len() < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    for w in logs.windows(3) {
        let ((u0, v0), (u1, v1), (u2, v2)) = (w[0], w[1], w[2]);
        let a = (u2 - u1) / (u2 - u0);
        let b = 1.0 - a;
        let e = (a * v0 + b * v2 - v1) / (a * a + b * b + 1.0).sqrt();
        sum += e * e;
    }
    (sum / (logs.len() - 2) as f64).sqrt()
}

/// The two-sided Bonferroni quantile z = Φ⁻¹(1 - α/(2m)) for m points.
pub fn bonferroni_z(m: usize, alpha: f64) -> f64 {
    normal_upper_quantile(alpha / (2.0 * m.max(1) as f64))
}

/// z with P(Z > z) = p for a standard normal Z (0 < p < 1/2), by bisection on erfc.
pub fn normal_upper_quantile(p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 40.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if 0.5 * erfc(mid / std::f64::consts::SQRT_2) > p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// erfc(x) for x ≥ 0, fractional error below 1.2e-7 (Numerical Recipes, 3rd ed., §6.2.2,
/// Chebyshev fit `erfccheb`'s predecessor `erfcc`).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.26551223
        + t * (1.00002368
            + t * (0.37409196
                + t * (0.09678418
                    + t * (-0.18628806
                        + t * (0.27886807
                            + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantiles_match_tables() {
        // Abramowitz & Stegun Table 26.5: z_{0.025} = 1.959964, z_{0.0005} = 3.290527.
        assert!((normal_upper_quantile(0.025) - 1.959964).abs() < 1e-5);
        assert!((normal_upper_quantile(0.0005) - 3.290527).abs() < 1e-5);
    }

    #[test]
    fn noise_of_a_straight_line_is_zero_and_of_alternating_noise_is_known() {
        let line: Vec<(f64, f64)> = (0..20).map(|i| (i as f64 * 0.1, 2.0 + 1.5 * i as f64 * 0.1)).collect();
        assert!(noise_sigma(&line) < 1e-14);
        // ±s alternating on even steps: ε̃ = (s/2 + s/2 + s)/√1.5 in magnitude, σ̂ = 2s/√1.5.
        let s = 0.01;
        let alt: Vec<(f64, f64)> = (0..20).map(|i| (i as f64, if i % 2 == 0 { s } else { -s })).collect();
        assert!((noise_sigma(&alt) - 2.0 * s / 1.5f64.sqrt()).abs() < 1e-15);
    }
}
