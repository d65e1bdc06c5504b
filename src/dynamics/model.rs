//! The contact oscillator models of SPEC.md §3, in normalised form
//!
//!     u'' + 2ζ u' + g(u) = p(τ)
//!
//! with the restoring force either the exact power law with contact loss,
//! g(u) = (1/n)[(1+u)_+^n - 1] (contact lost for u < -1, where g = -1/n: only the static load
//! acts), or its cubic Taylor form g(u) = u + α₂u² + α₃u³, α₂ = (n-1)/2, α₃ = (n-1)(n-2)/6
//! (thesis eq. 3.5). The forcing p(τ) is
//!
//! - Model I, force excitation (thesis eq. 3.4, corrected): p = (F̂/n) cos(Ωτ);
//! - Model II, consistent relative-displacement form (SPEC §3): u is the relative displacement
//!   r = (z - y)/z_s and p = Z Ω² cos(Ωτ);
//! - Model II, thesis form (eq. 4.7): p = (1/n) Z^n cos^n(Ωτ) + 2ζ Z Ω sin(Ωτ), with the
//!   convention cos^n := sign(cos)|cos|^n (odd extension) where cos < 0 and n is not an integer.
//!
//! [`DimensionalOscillator`] is the dimensional model m z'' + c z' + k_d (z+z_s)_+^n - W =
//! F cos(ωt) (or base motion y = Y cos(ωt)), with k_d = A_0 E' k / L^n and
//! z_s = (W/k_d)^(1/n), and converts to and from the normalised form with the scales
//! ω_s² = n k_d z_s^(n-1)/m, u = z/z_s, τ = ω_s t, Ω = ω/ω_s, ζ = c/(2mω_s), F̂ = F/W,
//! Z = Y/z_s. The static load W = m g + preload.

use crate::error::{require, Error, Result};
use std::f64::consts::PI;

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
    /// The same kind of excitation with another amplitude.
    pub fn with_amplitude(&self, amplitude: f64) -> Excitation {
        match self {
            Excitation::Force { .. } => Excitation::Force { amplitude },
            Excitation::Base { .. } => Excitation::Base { amplitude },
            Excitation::BaseThesis { .. } => Excitation::BaseThesis { amplitude },
        }
    }
}

/// The restoring force law g(u).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Restoring {
    /// (1/n)[(1+u)_+^n - 1]: the exact power law, with contact loss for u < -1.
    Exact,
    /// u + α₂u² + α₃u³: the cubic Taylor form (small |u| only, no contact loss).
    Taylor,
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

/// α₂ = (n-1)/2 and α₃ = (n-1)(n-2)/6, the Taylor coefficients of g (thesis eq. 3.5).
pub fn taylor_coefficients(n: f64) -> (f64, f64) {
    ((n - 1.0) / 2.0, (n - 1.0) * (n - 2.0) / 6.0)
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
        let a = self.excitation.amplitude();
        require(a.is_finite() && a >= 0.0, "amplitude", a, "the excitation amplitude must be finite and >= 0")?;
        Ok(())
    }

    /// g(u).
    pub fn restoring_force(&self, u: f64) -> f64 {
        let n = self.exponent;
        match self.restoring {
            Restoring::Exact => {
                let c = 1.0 + u;
                if c > 0.0 {
                    (c.powf(n) - 1.0) / n
                } else {
                    -1.0 / n
                }
            }
            Restoring::Taylor => {
                let (a2, a3) = taylor_coefficients(n);
                u + a2 * u * u + a3 * u * u * u
            }
        }
    }

    /// g'(u); 0 out of contact (u < -1). For n < 1 it grows without bound as u → -1⁺.
    pub fn restoring_stiffness(&self, u: f64) -> f64 {
        let n = self.exponent;
        match self.restoring {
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

    /// The potential V(u) = ∫₀^u g, so that the undamped free energy u'²/2 + V(u) is conserved.
    /// Exact law in contact: [(1+u)^(n+1) - 1]/(n(n+1)) - u/n; out of contact it continues
    /// linearly with slope g = -1/n.
    pub fn potential(&self, u: f64) -> f64 {
        let n = self.exponent;
        match self.restoring {
            Restoring::Exact => {
                let c = (1.0 + u).max(0.0);
                (c.powf(n + 1.0) - 1.0) / (n * (n + 1.0)) - u / n
            }
            Restoring::Taylor => {
                let (a2, a3) = taylor_coefficients(n);
                u * u / 2.0 + a2 * u * u * u / 3.0 + a3 * u.powi(4) / 4.0
            }
        }
    }
}

/// The oscillator as a first-order system y = [u, u'] for the integrator.
impl crate::dynamics::ode::System for Oscillator {
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = self.acceleration(t, y[0], y[1]);
    }
}

/// Standard gravity (m/s²), the default of [`DimensionalOscillator::gravity`].
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Dimensional excitation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DimensionalExcitation {
    /// Force F cos(ωt) on the mass; F in N.
    Force { amplitude: f64 },
    /// Base motion y = Y cos(ωt), consistent relative-displacement model; Y in m.
    Base { amplitude: f64 },
    /// Base motion y = Y cos(ωt), thesis eq. 4.5-4.7 form; Y in m.
    BaseThesis { amplitude: f64 },
}

/// The dimensional oscillator m z'' + c z' + k_d (z+z_s)_+^n - W = F cos(ωt).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DimensionalOscillator {
    /// Nonlinear stiffness k of the fit P* = k (δ*)^n (dimensionless), > 0.
    pub stiffness: f64,
    /// Exponent n of the fit, > 0.
    pub exponent: f64,
    /// Nominal contact area A_0 (m²), > 0.
    pub nominal_area: f64,
    /// Effective modulus E' = E/(1-ν²) (Pa), > 0.
    pub effective_modulus: f64,
    /// Sample length L (m) normalising δ* = δ/L, > 0.
    pub length: f64,
    /// Mass m (kg), > 0.
    pub mass: f64,
    /// Gravitational acceleration g (m/s²), ≥ 0; W = m g + preload.
    pub gravity: f64,
    /// External static preload (N) added to the weight; W must be > 0.
    pub preload: f64,
    /// Viscous damping c (N s/m), ≥ 0.
    pub damping: f64,
    /// Excitation (force in N or base amplitude in m).
    pub excitation: DimensionalExcitation,
    /// Excitation circular frequency ω (rad/s), > 0.
    pub frequency: f64,
    /// Restoring force law used for the normalised model.
    pub restoring: Restoring,
}

/// The scales of the normalisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// k_d = A_0 E' k / L^n (N/m^n).
    pub contact_stiffness: f64,
    /// W (N).
    pub static_load: f64,
    /// z_s = (W/k_d)^(1/n) (m): the static compression, the displacement scale.
    pub static_compression: f64,
    /// ω_s = sqrt(n k_d z_s^(n-1)/m) (rad/s): the linearised natural frequency, the time scale 1/ω_s.
    pub natural_frequency: f64,
}

impl Scales {
    /// z = u z_s.
    pub fn displacement(&self, u: f64) -> f64 {
        u * self.static_compression
    }
    /// t = τ/ω_s.
    pub fn time(&self, tau: f64) -> f64 {
        tau / self.natural_frequency
    }
}

impl DimensionalOscillator {
    /// W = m g + preload.
    pub fn static_load(&self) -> f64 {
        self.mass * self.gravity + self.preload
    }

    pub fn validate(&self) -> Result<()> {
        let pos = [
            ("stiffness", self.stiffness),
            ("exponent", self.exponent),
            ("nominal_area", self.nominal_area),
            ("effective_modulus", self.effective_modulus),
            ("length", self.length),
            ("mass", self.mass),
            ("frequency", self.frequency),
        ];
        for (name, v) in pos {
            require(v.is_finite() && v > 0.0, name, v, "must be finite and > 0")?;
        }
        require(self.gravity.is_finite() && self.gravity >= 0.0, "gravity", self.gravity, "must be finite and >= 0")?;
        require(self.damping.is_finite() && self.damping >= 0.0, "damping", self.damping, "must be finite and >= 0")?;
        let w = self.static_load();
        require(w.is_finite() && w > 0.0, "static_load", w, "W = m g + preload must be > 0")?;
        let a = self.excitation_amplitude();
        require(a.is_finite() && a >= 0.0, "excitation amplitude", a, "must be finite and >= 0")?;
        Ok(())
    }

    fn excitation_amplitude(&self) -> f64 {
        match self.excitation {
            DimensionalExcitation::Force { amplitude }
            | DimensionalExcitation::Base { amplitude }
            | DimensionalExcitation::BaseThesis { amplitude } => amplitude,
        }
    }

    /// The scales k_d, W, z_s, ω_s.
    pub fn scales(&self) -> Result<Scales> {
        self.validate()?;
        let n = self.exponent;
        let k_d = self.nominal_area * self.effective_modulus * self.stiffness / self.length.powf(n);
        let w = self.static_load();
        let z_s = (w / k_d).powf(1.0 / n);
        let omega_s = (n * k_d * z_s.powf(n - 1.0) / self.mass).sqrt();
        let s = Scales { contact_stiffness: k_d, static_load: w, static_compression: z_s, natural_frequency: omega_s };
        for (name, v) in [("contact_stiffness", k_d), ("static_compression", z_s), ("natural_frequency", omega_s)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Numerical {
                    context: format!("scales: {name}"),
                    detail: format!("{v} (over/underflow)"),
                });
            }
        }
        Ok(s)
    }

    /// The normalised oscillator.
    pub fn normalise(&self) -> Result<Oscillator> {
        let s = self.scales()?;
        let excitation = match self.excitation {
            DimensionalExcitation::Force { amplitude } => Excitation::Force { amplitude: amplitude / s.static_load },
            DimensionalExcitation::Base { amplitude } => {
                Excitation::Base { amplitude: amplitude / s.static_compression }
            }
            DimensionalExcitation::BaseThesis { amplitude } => {
                Excitation::BaseThesis { amplitude: amplitude / s.static_compression }
            }
        };
        let osc = Oscillator {
            exponent: self.exponent,
            damping_ratio: self.damping / (2.0 * self.mass * s.natural_frequency),
            excitation,
            restoring: self.restoring,
            omega: self.frequency / s.natural_frequency,
        };
        osc.validate()?;
        Ok(osc)
    }

    /// The inverse of [`normalise`](Self::normalise): keep this oscillator's contact, mass and
    /// load, and take damping, excitation, frequency and restoring law from `osc` (whose exponent
    /// must equal this one's).
    pub fn with_normalised(&self, osc: &Oscillator) -> Result<DimensionalOscillator> {
        osc.validate()?;
        require(
            osc.exponent == self.exponent,
            "exponent",
            osc.exponent,
            "must equal the dimensional model's exponent",
        )?;
        let s = self.scales()?;
        let excitation = match osc.excitation {
            Excitation::Force { amplitude } => DimensionalExcitation::Force { amplitude: amplitude * s.static_load },
            Excitation::Base { amplitude } => {
                DimensionalExcitation::Base { amplitude: amplitude * s.static_compression }
            }
            Excitation::BaseThesis { amplitude } => {
                DimensionalExcitation::BaseThesis { amplitude: amplitude * s.static_compression }
            }
        };
        Ok(DimensionalOscillator {
            damping: osc.damping_ratio * 2.0 * self.mass * s.natural_frequency,
            excitation,
            frequency: osc.omega * s.natural_frequency,
            restoring: osc.restoring,
            ..*self
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> DimensionalOscillator {
        // D = 2.4, G = 1.36e-11 m elastic fit of thesis Table 2.1 (k = 2.7927, n = 1.5372),
        // 1 µm cube, E' = 200 GPa/(1-0.3²), a 1 mg mass with a 1 mN preload.
        DimensionalOscillator {
            stiffness: 2.7927,
            exponent: 1.5372,
            nominal_area: 1e-12,
            effective_modulus: 200e9 / (1.0 - 0.09),
            length: 1e-6,
            mass: 1e-6,
            gravity: STANDARD_GRAVITY,
            preload: 1e-3,
            damping: 3e-4,
            excitation: DimensionalExcitation::Force { amplitude: 2e-4 },
            frequency: 1e5,
            restoring: Restoring::Exact,
        }
    }

    #[test]
    fn round_trip_dimensional_normalised() {
        for exc in [
            DimensionalExcitation::Force { amplitude: 2e-4 },
            DimensionalExcitation::Base { amplitude: 1e-10 },
            DimensionalExcitation::BaseThesis { amplitude: 1e-10 },
        ] {
            let d = DimensionalOscillator { excitation: exc, ..sample() };
            let s = d.scales().unwrap();
            // The static equilibrium: k_d z_s^n = W.
            assert!((s.contact_stiffness * s.static_compression.powf(d.exponent) / s.static_load - 1.0).abs() < 1e-13);
            let osc = d.normalise().unwrap();
            let back = d.with_normalised(&osc).unwrap();
            assert!((back.damping / d.damping - 1.0).abs() < 1e-13);
            assert!((back.frequency / d.frequency - 1.0).abs() < 1e-13);
            assert!((back.excitation_amplitude() / d.excitation_amplitude() - 1.0).abs() < 1e-13);
            assert_eq!(std::mem::discriminant(&back.excitation), std::mem::discriminant(&d.excitation));
        }
    }

    #[test]
    fn normalised_equation_matches_dimensional() {
        // m z'' = F cos(ωt) - c z' - k_d(z+z_s)^n + W at one state, versus z_s ω_s² u''(τ).
        let d = sample();
        let s = d.scales().unwrap();
        let osc = d.normalise().unwrap();
        let (u, v, tau) = (0.3, -0.2, 1.7);
        let (z, zdot, t) = (s.displacement(u), v * s.static_compression * s.natural_frequency, s.time(tau));
        let zdd = (2e-4 * (d.frequency * t).cos()
            - d.damping * zdot
            - s.contact_stiffness * (z + s.static_compression).powf(d.exponent)
            + s.static_load)
            / d.mass;
        let udd = osc.acceleration(tau, u, v);
        assert!((zdd / (s.static_compression * s.natural_frequency.powi(2)) - udd).abs() < 1e-10 * udd.abs().max(1.0));
    }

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
