//! Isotropic self-affine surfaces synthesised from a power spectral density with random phases
//! (Persson, Albohr, Tartaglino, Volokitin & Tosatti 2005, "On the nature of surface roughness
//! with application to contact mechanics", J. Phys.: Condens. Matter 17, eq. 2; Jacobs, Junge
//! & Pastewka 2017, "Quantitative characterization of surface topography using spectral
//! analysis", Surf. Topogr. 5, §2):
//!
//!   C(q) = C₀                      for q_L ≤ q < q_r   (roll-off),
//!   C(q) = C₀ (q / q_r)^(-2(1+H))  for q_r ≤ q ≤ q_s,  0 above q_s,
//!   z(x) = Σ_q (2π/L) C(q)^(1/2) e^{i(q·x + φ_q)},  q = 2π k / L,  k ∈ Z², k ≠ 0,
//!
//! with H = 3 - D the Hurst exponent, q_L = 2π/L, q_r = 2π/λ_r, q_s = 2π/λ_s, and phases φ_q
//! uniform in [0, 2π) from ChaCha8 (Hermitian pairs share one phase, so z is real). The
//! surface is periodic with period L by construction and sampled on the field's grid of one
//! period: N distinct samples x_i = i L/N per side (an open grid, FFT size N, no repeated
//! edge). Modes at the Nyquist wave number are left out.
//! Given an rms height, C₀ is chosen so that the realised Rq is exactly that value (the
//! variance Σ |ẑ_q|² does not depend on the phases); the continuous moments
//!   Rq² = 2π ∫ q C dq,   ⟨|∇z|²⟩ = 2π ∫ q³ C dq
//! are given in closed form for checks ([`SpectralParams::rq_integral`],
//! [`SpectralParams::slope_integral`]).

use crate::error::{require, Result};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How the amplitude is fixed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "by", content = "value", rename_all = "lowercase")]
pub enum SpectralAmplitude {
    /// Rms height Rq of the realised surface (m), > 0.
    Rq(f64),
    /// The PSD plateau C₀ (m⁴), > 0.
    Prefactor(f64),
}

/// The admissible rms heights (m) of [`SpectralAmplitude::Rq`]: the surface is synthesised
/// with unit Rq and multiplied by Rq, which keeps Rq exactly (to rounding) in this range.
pub const RQ_RANGE: [f64; 2] = [1e-100, 1e100];

/// Parameters of an isotropic spectral surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectralParams {
    /// Hurst exponent H = 3 - D, 0 < H < 1.
    pub hurst: f64,
    /// Period and sample length L (m), > 0.
    pub length: f64,
    /// Roll-off wavelength λ_r (m), λ_s < λ_r ≤ L.
    pub rolloff: f64,
    /// Short-wavelength cut λ_s (m), > 0.
    pub cutoff: f64,
    pub amplitude: SpectralAmplitude,
    /// Seed of the random phases.
    pub seed: u64,
}

impl SpectralParams {
    pub fn validate(&self) -> Result<()> {
        require(self.hurst > 0.0 && self.hurst < 1.0, "hurst", self.hurst, "H must satisfy 0 < H < 1 (D = 3 - H)")?;
        require(
            (1e-100..=1e100).contains(&self.length),
            "length",
            crate::error::number(self.length),
            "L must lie in [1e-100, 1e100] m (its wave number 2π/L and its square stay finite)",
        )?;
        require(self.cutoff > 0.0, "cutoff", self.cutoff, "λ_s must be > 0 (m)")?;
        require(
            self.rolloff <= self.length && self.rolloff > self.cutoff,
            "rolloff",
            self.rolloff,
            &format!("λ_r must satisfy λ_s = {} < λ_r <= L = {}", self.cutoff, self.length),
        )?;
        let (name, v) = match self.amplitude {
            SpectralAmplitude::Rq(v) => ("rq", v),
            SpectralAmplitude::Prefactor(v) => ("prefactor", v),
        };
        require(v.is_finite() && v > 0.0, name, v, "the amplitude must be > 0")?;
        if let SpectralAmplitude::Rq(rq) = self.amplitude {
            require(
                (RQ_RANGE[0]..=RQ_RANGE[1]).contains(&rq),
                "rq",
                crate::error::number(rq),
                "Rq must lie in [1e-100, 1e100] m: there the scaled heights and their squares are normal numbers, so the realised Rq is the one asked for",
            )?;
        }
        Ok(())
    }

    /// C(q) / C₀.
    pub fn shape(&self, q: f64) -> f64 {
        let (ql, qr, qs) = self.wave_numbers();
        if q < ql * (1.0 - 1e-12) || q > qs * (1.0 + 1e-12) {
            0.0
        } else if q < qr {
            1.0
        } else {
            (q / qr).powf(-2.0 * (1.0 + self.hurst))
        }
    }

    /// (q_L, q_r, q_s) = 2π (1/L, 1/λ_r, 1/λ_s).
    pub fn wave_numbers(&self) -> (f64, f64, f64) {
        (2.0 * PI / self.length, 2.0 * PI / self.rolloff, 2.0 * PI / self.cutoff)
    }

    /// Σ over the modes of an m-periodic grid of C(q)/C₀ (2π/L)²: Rq² per unit C₀.
    fn discrete_variance(&self, m: usize) -> f64 {
        let dq = 2.0 * PI / self.length;
        let mut s = 0.0;
        for_each_mode(m, |kr, kc| s += self.shape(dq * ((kr * kr + kc * kc) as f64).sqrt()) * dq * dq);
        s
    }

    /// C₀ for a grid of N points per side (m⁴).
    pub fn prefactor(&self, n: usize) -> f64 {
        match self.amplitude {
            SpectralAmplitude::Prefactor(c) => c,
            SpectralAmplitude::Rq(rq) => rq * rq / self.discrete_variance(n),
        }
    }

    /// 2π ∫ q C(q) dq over [q_L, q_s] with plateau C₀: the continuous Rq².
    pub fn rq_integral(&self, c0: f64) -> f64 {
        let (ql, qr, qs, h) = (self.wave_numbers().0, self.wave_numbers().1, self.wave_numbers().2, self.hurst);
        2.0 * PI
            * c0
            * ((qr * qr - ql * ql) / 2.0 + qr.powf(2.0 + 2.0 * h) * (qr.powf(-2.0 * h) - qs.powf(-2.0 * h)) / (2.0 * h))
    }

    /// 2π ∫ q³ C(q) dq: the continuous mean squared gradient ⟨|∇z|²⟩.
    pub fn slope_integral(&self, c0: f64) -> f64 {
        let (ql, qr, qs) = self.wave_numbers();
        let h = self.hurst;
        2.0 * PI
            * c0
            * ((qr.powi(4) - ql.powi(4)) / 4.0
                + qr.powf(2.0 + 2.0 * h) * (qs.powf(2.0 - 2.0 * h) - qr.powf(2.0 - 2.0 * h)) / (2.0 - 2.0 * h))
    }
}

/// Calls f(kr, kc) for every signed mode of an m-periodic grid except 0 and the Nyquist modes.
fn for_each_mode(m: usize, mut f: impl FnMut(i64, i64)) {
    let m = m as i64;
    let lo = -(m - 1) / 2;
    let hi = (m - 1) / 2;
    for kr in lo..=hi {
        for kc in lo..=hi {
            if kr != 0 || kc != 0 {
                f(kr, kc);
            }
        }
    }
}

/// Heights on the N × N samples x_i = i L/N of one period (row-major, FFT size N).
pub fn generate(params: &SpectralParams, n: usize) -> Result<Vec<f64>> {
    params.validate()?;
    require(n >= 3, "grid", n, "a spectral surface needs N >= 3 points per side")?;
    let m = n;
    let dq = 2.0 * PI / params.length;
    // Synthesised at unit amplitude (mode amplitudes (C/C₀)^(1/2) / Σ(C/C₀)^(1/2) for a
    // given Rq, where L cancels), then scaled once: no amplitude underflows or overflows
    // on the way for any Rq of RQ_RANGE.
    let (unit, scale) = match params.amplitude {
        SpectralAmplitude::Rq(rq) => (1.0 / (params.discrete_variance(m) / (dq * dq)), rq),
        SpectralAmplitude::Prefactor(c0) => (1.0, dq * c0.sqrt()),
    };
    require(
        scale.is_finite() && scale > 0.0 && unit.is_finite(),
        "prefactor",
        crate::error::number(scale),
        "the amplitude dq C₀^(1/2) of the modes is not a finite, nonzero number",
    )?;
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    // Full complex spectrum (m × m), filled on one half-plane and mirrored (Hermitian).
    let mut spec = vec![Complex::new(0.0, 0.0); m * m];
    let idx = |k: i64| k.rem_euclid(m as i64) as usize;
    let hi = (m as i64 - 1) / 2;
    for kr in -hi..=hi {
        for kc in 0..=hi {
            if kc == 0 && kr <= 0 {
                continue;
            }
            let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            let amp = (unit * params.shape(dq * ((kr * kr + kc * kc) as f64).sqrt())).sqrt();
            let z = Complex::from_polar(amp, 2.0 * PI * u);
            spec[idx(kr) * m + idx(kc)] = z;
            spec[idx(-kr) * m + idx(-kc)] = z.conj();
        }
    }
    // z(x) = Σ ẑ_k e^{+i q·x}: unnormalised inverse transforms along rows, then columns.
    let inv = FftPlanner::<f64>::new().plan_fft_inverse(m);
    for row in spec.chunks_mut(m) {
        inv.process(row);
    }
    let mut col = vec![Complex::new(0.0, 0.0); m];
    for c in 0..m {
        for r in 0..m {
            col[r] = spec[r * m + c];
        }
        inv.process(&mut col);
        for r in 0..m {
            spec[r * m + c] = col[r];
        }
    }
    Ok(spec.iter().map(|c| c.re * scale).collect())
}
