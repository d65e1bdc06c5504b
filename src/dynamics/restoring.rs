//! The restoring law of the normalised contact oscillator u'' + 2ζu' + g(u) = p(τ): the force
//! g(u), its stiffness g'(u) and its potential V(u) = ∫₀^u g, the one definition used by the
//! models ([`crate::dynamics::model`]) and the free vibration ([`crate::dynamics::free`]).
//!
//! - Exact power law with contact loss (thesis "Dynamic Contact Interactions of Rough Fractal
//!   Surfaces", eq. 3.4 with its misprint corrected; `docs/theory.md` §3):
//!   g(u) = (1/n)[(1+u)_+^n - 1], so g = -1/n out of contact (u < -1, only the static load acts);
//!   V(u) = [(1+u)^(n+1) - 1 - (n+1)u] / (n(n+1)) for u ≥ -1, continued linearly with slope
//!   -1/n below (V = 1/(n+1) - (u+1)/n). V is evaluated with the binomial series of
//!   (1+u)^m - 1 - m u for |u| < 1/8, so there is no cancellation near the equilibrium.
//! - Cubic Taylor form (thesis eq. 3.5): g(u) = u + α₂u² + α₃u³, α₂ = (n-1)/2,
//!   α₃ = (n-1)(n-2)/6 (small |u| only, no contact loss).

/// The restoring force law g(u).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Restoring {
    /// (1/n)[(1+u)_+^n - 1]: the exact power law, with contact loss for u < -1.
    Exact,
    /// u + α₂u² + α₃u³: the cubic Taylor form (small |u| only, no contact loss).
    Taylor,
}

/// α₂ = (n-1)/2 and α₃ = (n-1)(n-2)/6, the Taylor coefficients of g (thesis eq. 3.5).
pub fn taylor_coefficients(n: f64) -> (f64, f64) {
    ((n - 1.0) / 2.0, (n - 1.0) * (n - 2.0) / 6.0)
}

impl Restoring {
    /// g(u) for the exponent n.
    pub fn force(self, n: f64, u: f64) -> f64 {
        match self {
            Restoring::Exact => exact_force(n, u),
            Restoring::Taylor => {
                let (a2, a3) = taylor_coefficients(n);
                u + a2 * u * u + a3 * u * u * u
            }
        }
    }

    /// g'(u); 0 out of contact (u < -1). For n < 1 it grows without bound as u → -1⁺.
    pub fn stiffness(self, n: f64, u: f64) -> f64 {
        match self {
            Restoring::Exact => {
                let c = 1.0 + u;
                if c > 0.0 {
                    c.powf(n - 1.0)
                } else {
                    0.0
                }
            }
            Restoring::Taylor => {
                let (a2, a3) = taylor_coefficients(n);
                1.0 + 2.0 * a2 * u + 3.0 * a3 * u * u
            }
        }
    }

    /// V(u) = ∫₀^u g, so that the undamped free energy u'²/2 + V(u) is conserved.
    pub fn potential(self, n: f64, u: f64) -> f64 {
        match self {
            Restoring::Exact => exact_potential(n, u),
            Restoring::Taylor => {
                let (a2, a3) = taylor_coefficients(n);
                u * u / 2.0 + a2 * u * u * u / 3.0 + a3 * u.powi(4) / 4.0
            }
        }
    }
}

/// g(u) of the exact law: (1/n)[(1+u)_+^n - 1].
pub fn exact_force(n: f64, u: f64) -> f64 {
    let c = 1.0 + u;
    if c > 0.0 {
        (c.powf(n) - 1.0) / n
    } else {
        -1.0 / n
    }
}

/// V(u) of the exact law (series near u = 0, linear out of contact).
pub fn exact_potential(n: f64, u: f64) -> f64 {
    if u >= -1.0 {
        q(n + 1.0, u) / (n * (n + 1.0))
    } else {
        1.0 / (n + 1.0) - (u + 1.0) / n
    }
}

/// Q(u) = (1+u)^m - 1 - m u, accurate also for small |u| (series).
fn q(m: f64, u: f64) -> f64 {
    if u.abs() < 0.125 {
        // Σ_{k≥2} C(m,k) u^k; terms shrink by ≤ |u| |k-m|/(k+1).
        let mut term = m * (m - 1.0) / 2.0 * u * u;
        let mut sum = 0.0f64;
        let mut k = 2.0;
        while term.abs() > 1e-18 * sum.abs() && k < 60.0 {
            sum += term;
            term *= (m - k) / (k + 1.0) * u;
            k += 1.0;
        }
        sum
    } else {
        (1.0 + u).powf(m) - 1.0 - m * u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn q_series_matches_direct_form() {
        for m in [1.6914, 2.5372, 3.1092] {
            for u in [-0.124, -0.05, 0.03, 0.1249] {
                let direct = (1.0f64 + u).powf(m) - 1.0 - m * u;
                assert!((q(m, u) - direct).abs() < 1e-15, "m={m} u={u}");
            }
        }
    }
}
