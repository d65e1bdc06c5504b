//! The contact oscillator models of `docs/theory.md` §3 (after the thesis "Dynamic Contact
//! Interactions of Rough Fractal Surfaces", ch. 3-4), in normalised form
//!
//! ```text
//! u'' + 2ζ u' + g(u) = p(τ)
//! ```
//!
//! with the restoring force g ([`crate::dynamics::restoring`]) either the exact power law with
//! contact loss, g(u) = (1/n)[(1+u)_+^n - 1] (contact lost for u < -1, where g = -1/n: only the
//! static load acts), or its cubic Taylor form g(u) = u + α₂u² + α₃u³, α₂ = (n-1)/2,
//! α₃ = (n-1)(n-2)/6 (thesis eq. 3.5). The forcing p(τ) is
//!
//! - Model I, force excitation (thesis eq. 3.4, corrected): p = (F̂/n) cos(Ωτ);
//! - Model II, consistent relative-displacement form (`docs/theory.md` §3): u is the relative
//!   displacement r = (z - y)/z_s and p = Z Ω² cos(Ωτ);
//! - Model II, thesis form (eq. 4.7): p = (1/n) Z^n cos^n(Ωτ) + 2ζ Z Ω sin(Ωτ), with the
//!   convention cos^n := sign(cos)|cos|^n (odd extension) where cos < 0 and n is not an integer.

pub use crate::dynamics::restoring::{taylor_coefficients, Restoring};
use crate::error::{require, Result};
use std::f64::consts::PI;

/// Largest normalised excitation frequency Ω = ω/ω_s accepted ([`Oscillator::validate`]).
pub const MAX_OMEGA: f64 = 1e4;

/// The excitation and its normalised amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Excitation {
    /// Model I: p(τ) = (F̂/n) cos(Ωτ); `amplitude` is F̂ = F/W (≥ 0).
    Force { amplitude: f64 },
    /// Model II, consistent form: u is the relative displacement, p(τ) = Z Ω² cos(Ωτ);
    /// `amplitude` is Z = Y/z_s (≥ 0).
    Base { amplitude: f64 },
    /// Model II, thesis eq. 4.7: p(τ) = (1/n) Z^n cos^n(Ωτ) + 2ζ Z Ω sin(Ωτ),
    /// cos^n := sign(cos)|cos|^n; `amplitude` is Z (≥ 0).
    BaseThesis { amplitude: f64 },
}

impl Excitation {
    /// The normalised amplitude (F̂ or Z).
    pub fn amplitude(&self) -> f64 {
        match *self {
            Excitation::Force { amplitude } | Excitation::Base { amplitude } | Excitation::BaseThesis { amplitude } => {
                amplitude
            }
        }
    }
}

/// The normalised oscillator u'' + 2ζu' + g(u) = p(τ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillator {
    /// Nonlinearity exponent n of the contact law P ∝ δ^n, > 0.
    pub exponent: f64,
    /// Damping ratio ζ = c/(2mω_s), ≥ 0.
    pub damping_ratio: f64,
    /// Excitation model and amplitude.
    pub excitation: Excitation,
    /// Restoring force law.
    pub restoring: Restoring,
    /// Normalised excitation frequency Ω = ω/ω_s, > 0.
    pub omega: f64,
}

impl Oscillator {
    /// Check every field; errors name the field and its value.
    pub fn validate(&self) -> Result<()> {
        let n = self.exponent;
        require(n.is_finite() && n > 0.0, "exponent", n, "the exponent n must be finite and > 0")?;
        let z = self.damping_ratio;
        require(z.is_finite() && z >= 0.0, "damping_ratio", z, "the damping ratio ζ must be finite and >= 0")?;
        let w = self.omega;
        require(w.is_finite() && w > 0.0, "omega", w, "the frequency Ω must be finite and > 0")?;
        require(
            w <= MAX_OMEGA,
            "omega",
            format!("{w:e}"),
            "Ω must be at most 1e4 (ω/ω_s): far above resonance the response is the high-frequency limit \
             u ≈ -p/Ω², below any meaningful integrator tolerance",
        )?;
        let a = self.excitation.amplitude();
        require(a.is_finite() && a >= 0.0, "amplitude", a, "the excitation amplitude must be finite and >= 0")?;
        Ok(())
    }

    /// g(u) ([`Restoring::force`]).
    pub fn restoring_force(&self, u: f64) -> f64 {
        self.restoring.force(self.exponent, u)
    }

    /// g'(u); 0 out of contact (u < -1). For n < 1 it grows without bound as u → -1⁺.
    pub fn restoring_stiffness(&self, u: f64) -> f64 {
        self.restoring.stiffness(self.exponent, u)
    }

    /// The forcing p(τ).
    pub fn forcing(&self, tau: f64) -> f64 {
        let n = self.exponent;
        let (s, c) = (self.omega * tau).sin_cos();
        match self.excitation {
            Excitation::Force { amplitude } => amplitude / n * c,
            Excitation::Base { amplitude } => amplitude * self.omega * self.omega * c,
            Excitation::BaseThesis { amplitude } => {
                let cos_n = c.signum() * c.abs().powf(n);
                amplitude.powf(n) / n * cos_n + 2.0 * self.damping_ratio * amplitude * self.omega * s
            }
        }
    }

    /// u'' = p(τ) - 2ζv - g(u).
    pub fn acceleration(&self, tau: f64, u: f64, v: f64) -> f64 {
        self.forcing(tau) - 2.0 * self.damping_ratio * v - self.restoring_force(u)
    }

    /// The forcing period 2π/Ω.
    pub fn forcing_period(&self) -> f64 {
        2.0 * PI / self.omega
    }

    /// The potential V(u) = ∫₀^u g, so that the undamped free energy u'²/2 + V(u) is conserved
    /// ([`Restoring::potential`]; out of contact it continues linearly with slope g = -1/n).
    pub fn potential(&self, u: f64) -> f64 {
        self.restoring.potential(self.exponent, u)
    }
}

/// The oscillator as a first-order system y = [u, u'] for the integrator.
impl crate::dynamics::ode::System for Oscillator {
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = self.acceleration(t, y[0], y[1]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_the_bad_field() {
        let osc = Oscillator {
            exponent: -1.0,
            damping_ratio: 0.0,
            excitation: Excitation::Force { amplitude: 0.1 },
            restoring: Restoring::Exact,
            omega: 1.0,
        };
        let e = osc.validate().unwrap_err().to_string();
        assert!(e.contains("exponent") && e.contains("-1"), "{e}");
        let e = Oscillator { exponent: 1.5, damping_ratio: -0.1, ..osc }.validate().unwrap_err().to_string();
        assert!(e.contains("damping_ratio"), "{e}");
        let e = Oscillator { exponent: 1.5, omega: 1e308, ..osc }.validate().unwrap_err().to_string();
        assert!(e.contains("omega") && e.contains("1e308"), "{e}");
    }

    #[test]
    fn restoring_force_and_stiffness_consistent() {
        for restoring in [Restoring::Exact, Restoring::Taylor] {
            for n in [0.6914, 1.0, 1.5372, 2.1092] {
                let osc = Oscillator {
                    exponent: n,
                    damping_ratio: 0.0,
                    excitation: Excitation::Force { amplitude: 0.0 },
                    restoring,
                    omega: 1.0,
                };
                for u in [-0.7, -0.2, 0.0, 0.4, 1.3] {
                    let h = 1e-6;
                    let fd = (osc.restoring_force(u + h) - osc.restoring_force(u - h)) / (2.0 * h);
                    assert!((fd - osc.restoring_stiffness(u)).abs() < 1e-7, "{restoring:?} n={n} u={u}");
                    let fdv = (osc.potential(u + h) - osc.potential(u - h)) / (2.0 * h);
                    assert!((fdv - osc.restoring_force(u)).abs() < 1e-7);
                }
            }
        }
        let osc = Oscillator {
            exponent: 0.6,
            damping_ratio: 0.0,
            excitation: Excitation::Force { amplitude: 0.0 },
            restoring: Restoring::Exact,
            omega: 1.0,
        };
        assert_eq!(osc.restoring_force(-1.5), -1.0 / 0.6);
        assert_eq!(osc.restoring_stiffness(-1.5), 0.0);
    }

    #[test]
    fn forcing_of_each_model() {
        let osc = Oscillator {
            exponent: 1.5,
            damping_ratio: 0.1,
            excitation: Excitation::Force { amplitude: 0.3 },
            restoring: Restoring::Exact,
            omega: 2.0,
        };
        let tau = 1.3; // Ωτ = 2.6 rad: cos < 0, sin > 0
        let (s, c) = (2.6f64).sin_cos();
        assert!((osc.forcing(tau) - 0.3 / 1.5 * c).abs() < 1e-15);
        let base = Oscillator { excitation: Excitation::Base { amplitude: 0.02 }, ..osc };
        assert!((base.forcing(tau) - 0.02 * 4.0 * c).abs() < 1e-15);
        // Thesis eq. 4.7 with cos^n := sign(cos)|cos|^n (odd, so the forcing keeps zero mean).
        let th = Oscillator { excitation: Excitation::BaseThesis { amplitude: 0.02 }, ..osc };
        let expected = 0.02f64.powf(1.5) / 1.5 * -(c.abs().powf(1.5)) + 2.0 * 0.1 * 0.02 * 2.0 * s;
        assert!((th.forcing(tau) - expected).abs() < 1e-15);
        assert!((osc.forcing_period() - std::f64::consts::PI).abs() < 1e-15);
        // u'' = p - 2ζv - g(u).
        let a = osc.acceleration(tau, 0.2, -0.3);
        assert!((a - (osc.forcing(tau) + 0.2 * 0.3 - osc.restoring_force(0.2))).abs() < 1e-15);
    }
}
