//! Closed forms for the contact oscillator u'' + 2ζu' + g(u) = p(τ) (`docs/theory.md` §3).
//!
//! - [`u_max`]: the largest initial displacement (at rest) of a free undamped orbit that stays in
//!   contact, u_max = (n+1)^(1/n) - 1 (thesis eq. 3.42): the orbit through it touches u = -1.
//! - [`helmholtz_duffing_coefficient`]: the backbone of u'' + u + α₂u² + α₃u³ = 0,
//!   Ω₀ = 1 + κA² + O(A⁴), κ = 3α₃/8 - 5α₂²/12 (Lindstedt-Poincaré to second order; Nayfeh &
//!   Mook 1979, *Nonlinear Oscillations*, ch. 4: ω = ω₀ + (9α₃ω₀² - 10α₂²)a²/(24ω₀³)), where A is the half peak-to-peak
//!   amplitude (u_hi - u_lo)/2 of the asymmetric orbit (the first-harmonic amplitude to O(A³)).
//! - [`LinearOscillator`]: the damped linear oscillator u'' + 2ζu' + u = P cos(Ωτ) (n = 1, Model I
//!   with P = F̂): steady-state amplitude P/√((1-Ω²)² + (2ζΩ)²), phase atan2(2ζΩ, 1-Ω²), and the
//!   complete solution for any initial state (underdamped, ζ < 1).

/// u_max = (n+1)^(1/n) - 1 (thesis eq. 3.42), n > 0.
pub fn u_max(n: f64) -> f64 {
    // exp(ln(1+n)/n) - 1, written with ln_1p/exp_m1 so that it stays accurate as n → 0 or 1.
    (n.ln_1p() / n).exp_m1()
}

/// κ = 3α₃/8 - 5α₂²/12: (Ω₀ - 1)/A² → κ as A → 0 for u'' + u + α₂u² + α₃u³ = 0.
pub fn helmholtz_duffing_coefficient(alpha2: f64, alpha3: f64) -> f64 {
    3.0 * alpha3 / 8.0 - 5.0 * alpha2 * alpha2 / 12.0
}

/// u'' + 2ζu' + u = P cos(Ωτ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearOscillator {
    /// ζ, 0 ≤ ζ < 1.
    pub damping_ratio: f64,
    /// P (for Model I with n = 1, P = F̂).
    pub forcing_amplitude: f64,
    /// Ω > 0.
    pub omega: f64,
}

impl LinearOscillator {
    /// The steady-state amplitude X = P/√((1-Ω²)² + (2ζΩ)²).
    pub fn steady_amplitude(&self) -> f64 {
        let (z, w) = (self.damping_ratio, self.omega);
        self.forcing_amplitude / ((1.0 - w * w).powi(2) + (2.0 * z * w).powi(2)).sqrt()
    }
    /// The phase lag φ of u_ss = X cos(Ωτ - φ).
    pub fn phase(&self) -> f64 {
        let (z, w) = (self.damping_ratio, self.omega);
        (2.0 * z * w).atan2(1.0 - w * w)
    }
    /// The steady state (u, u') at τ.
    pub fn steady_state(&self, tau: f64) -> (f64, f64) {
        let (x, ph, w) = (self.steady_amplitude(), self.phase(), self.omega);
        let a = w * tau - ph;
        (x * a.cos(), -x * w * a.sin())
    }
    /// The complete solution (u, u') at τ from (u0, v0) at τ = 0 (requires ζ < 1).
    pub fn solution(&self, u0: f64, v0: f64, tau: f64) -> (f64, f64) {
        let z = self.damping_ratio;
        let wd = (1.0 - z * z).sqrt();
        let (us0, vs0) = self.steady_state(0.0);
        // Homogeneous part e^{-ζτ}(c1 cos ω_d τ + c2 sin ω_d τ) carrying the initial mismatch.
        let c1 = u0 - us0;
        let c2 = (v0 - vs0 + z * c1) / wd;
        let (s, c) = (wd * tau).sin_cos();
        let e = (-z * tau).exp();
        let uh = e * (c1 * c + c2 * s);
        let vh = e * (-z * (c1 * c + c2 * s) + wd * (-c1 * s + c2 * c));
        let (us, vs) = self.steady_state(tau);
        (us + uh, vs + vh)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_solution_satisfies_the_equation() {
        let l = LinearOscillator { damping_ratio: 0.07, forcing_amplitude: 0.3, omega: 1.3 };
        let (u0, v0) = (0.2, -0.4);
        assert!((l.solution(u0, v0, 0.0).0 - u0).abs() < 1e-15);
        assert!((l.solution(u0, v0, 0.0).1 - v0).abs() < 1e-15);
        let h = 1e-4;
        for tau in [0.5, 3.0, 11.0] {
            let (u, v) = l.solution(u0, v0, tau);
            let (up, vp) = l.solution(u0, v0, tau + h);
            let (um, vm) = l.solution(u0, v0, tau - h);
            assert!(((up - um) / (2.0 * h) - v).abs() < 1e-7);
            let acc = (vp - vm) / (2.0 * h);
            let rhs = 0.3 * (1.3 * tau).cos() - 0.14 * v - u;
            assert!((acc - rhs).abs() < 1e-7);
        }
    }

    #[test]
    fn u_max_limits() {
        // n → 0: (1+n)^(1/n) → e; n = 1: 1.
        assert!((u_max(1.0) - 1.0).abs() < 1e-15);
        assert!((u_max(1e-9) - (std::f64::consts::E - 1.0)).abs() < 1e-8);
    }
}
