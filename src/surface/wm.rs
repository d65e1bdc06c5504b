//! Weierstrass-Mandelbrot fractal surface in the Yan & Komvopoulos (1998) form
//! (thesis eq. 2.4, docs/theory.md §1):
//!
//!   z(x,y) = L (G/L)^(D-2) (ln γ / M)^(1/2)
//!            Σ_{m} Σ_{f=0..f_max} γ^((D-3) f) [ cos φ_{m,f} - cos( 2π γ^f (x cos α_m + y sin α_m)/L + φ_{m,f} ) ]
//!   α_m = π m / M,  f_max = floor( ln(L/L_s) / ln γ ),
//!
//! with m = 1..M (default) or m = 0..M (the thesis's printed sum). Given D, G, L, L_s, γ, M and
//! a seed, it computes heights on an N × N grid over [0, L]². One phase φ_{m,f} per (m, f),
//! uniform in [0, 2π), from ChaCha8 seeded with the seed (portable: the same on every machine).
//!
//! Method: cos(a x + b y + φ) = cos(a x + φ) cos(b y) - sin(a x + φ) sin(b y), so each plane
//! wave costs O(N) trigonometric calls and O(N²) multiply-adds (no atan anywhere).

use crate::error::{require, Result};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Which ridges the sum runs over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RidgeIndexing {
    /// m = 1..M (Yan & Komvopoulos; the default).
    FromOne,
    /// m = 0..M, as printed in the thesis (M + 1 ridges; α_0 = 0 and α_M = π coincide in direction).
    FromZero,
}

/// Parameters of the Weierstrass-Mandelbrot surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WmParams {
    /// Fractal dimension D, 2 < D < 3.
    pub fractal_dimension: f64,
    /// Fractal roughness G (m), > 0.
    pub roughness: f64,
    /// Sample length L (m), > L_s.
    pub length: f64,
    /// Cut-off length L_s (m), 0 < L_s < L.
    pub cutoff: f64,
    /// Frequency density γ, > 1.
    pub gamma: f64,
    /// Number of ridges M, ≥ 1.
    pub ridges: usize,
    pub indexing: RidgeIndexing,
    /// Seed of the random phases.
    pub seed: u64,
}

impl Default for WmParams {
    /// The thesis values (docs/theory.md, the W-M surface) with D = 2.4, G = 1.36e-11 m.
    fn default() -> Self {
        WmParams {
            fractal_dimension: 2.4,
            roughness: 1.36e-11,
            length: 1e-6,
            cutoff: 1.5e-7,
            gamma: 1.5,
            ridges: 1,
            indexing: RidgeIndexing::FromOne,
            seed: 1,
        }
    }
}

impl WmParams {
    pub fn validate(&self) -> Result<()> {
        let d = self.fractal_dimension;
        require(d > 2.0 && d < 3.0, "fractal_dimension", d, "fractal dimension D must satisfy 2 < D < 3")?;
        require(self.roughness.is_finite() && self.roughness > 0.0, "roughness", self.roughness, "G must be > 0 (m)")?;
        require(self.length.is_finite() && self.length > 0.0, "length", self.length, "L must be > 0 (m)")?;
        require(self.cutoff > 0.0, "cutoff", self.cutoff, "L_s must be > 0 (m)")?;
        require(self.cutoff < self.length, "cutoff", self.cutoff, &format!("L_s must be < L = {}", self.length))?;
        require(self.gamma.is_finite() && self.gamma > 1.0, "gamma", self.gamma, "γ must be > 1")?;
        require(self.ridges >= 1, "ridges", self.ridges, "M must be >= 1")?;
        Ok(())
    }

    /// f_max = floor(ln(L/L_s) / ln γ).
    pub fn f_max(&self) -> usize {
        // A small relative guard so that L/L_s = γ^k exactly gives k despite round-off.
        ((self.length / self.cutoff).ln() / self.gamma.ln() * (1.0 + 1e-12)).floor() as usize
    }

    /// The prefactor L (G/L)^(D-2) (ln γ / M)^(1/2) (m).
    pub fn prefactor(&self) -> f64 {
        let (l, d) = (self.length, self.fractal_dimension);
        l * (self.roughness / l).powf(d - 2.0) * (self.gamma.ln() / self.ridges as f64).sqrt()
    }

    fn ridge_indices(&self) -> std::ops::RangeInclusive<usize> {
        match self.indexing {
            RidgeIndexing::FromOne => 1..=self.ridges,
            RidgeIndexing::FromZero => 0..=self.ridges,
        }
    }
}

/// One plane-wave term: amplitude · [cos φ - cos(kx x + ky y + φ)].
#[derive(Debug, Clone, Copy)]
struct Wave {
    amplitude: f64,
    kx: f64,
    ky: f64,
    phase: f64,
}

/// A realised WM surface: its parameters and drawn phases, evaluable anywhere.
#[derive(Debug, Clone)]
pub struct WmSurface {
    pub params: WmParams,
    waves: Vec<Wave>,
}

/// (cos α, sin α) with the exact zeros of multiples of π/2 (sin π is 0, not 1.2e-16),
/// so that M = 1 gives a surface that varies in x only.
fn direction(alpha_num: usize, m_total: usize) -> (f64, f64) {
    // α = π m / M; exact cases where 2m/M is an integer.
    if (2 * alpha_num).is_multiple_of(m_total) {
        match (2 * alpha_num / m_total) % 4 {
            0 => return (1.0, 0.0),
            1 => return (0.0, 1.0),
            2 => return (-1.0, 0.0),
            _ => return (0.0, -1.0),
        }
    }
    let a = PI * alpha_num as f64 / m_total as f64;
    (a.cos(), a.sin())
}

impl WmSurface {
    pub fn new(params: &WmParams) -> Result<WmSurface> {
        params.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
        let c = params.prefactor();
        let f_max = params.f_max();
        let mut waves = Vec::new();
        for m in params.ridge_indices() {
            let (ca, sa) = direction(m, params.ridges);
            for f in 0..=f_max {
                // Uniform in [0, 1) from the top 53 bits.
                let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                let q = 2.0 * PI * params.gamma.powi(f as i32) / params.length;
                waves.push(Wave {
                    amplitude: c * params.gamma.powf((params.fractal_dimension - 3.0) * f as f64),
                    kx: q * ca,
                    ky: q * sa,
                    phase: 2.0 * PI * u,
                });
            }
        }
        Ok(WmSurface { params: params.clone(), waves })
    }

    /// The phases φ_{m,f} in drawing order (ridge-major).
    pub fn phases(&self) -> Vec<f64> {
        self.waves.iter().map(|w| w.phase).collect()
    }

    /// z(x, y) (m), by direct summation.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.waves.iter().map(|w| w.amplitude * (w.phase.cos() - (w.kx * x + w.ky * y + w.phase).cos())).sum()
    }

    /// Heights on the grid `xs × ys`, row-major `z[i * ys.len() + j] = z(xs[i], ys[j])`.
    /// Rows are computed in parallel on [`crate::runctl::threads`] threads; each row stays in
    /// cache while every wave is added to it, always in the same order, so the heights are the
    /// same bits whatever the thread count.
    pub fn grid(&self, xs: &[f64], ys: &[f64]) -> Vec<f64> {
        let (nx, ny) = (xs.len(), ys.len());
        let nw = self.waves.len();
        // Per wave: A cos(kx x + φ), A sin(kx x + φ) on x; cos(ky y), sin(ky y) on y.
        let mut cx = vec![0.0; nw * nx];
        let mut sx = vec![0.0; nw * nx];
        let mut cy = vec![0.0; nw * ny];
        let mut sy = vec![0.0; nw * ny];
        let mut constant = 0.0;
        for (w, wave) in self.waves.iter().enumerate() {
            constant += wave.amplitude * wave.phase.cos();
            for (i, &x) in xs.iter().enumerate() {
                let (s, c) = (wave.kx * x + wave.phase).sin_cos();
                cx[w * nx + i] = wave.amplitude * c;
                sx[w * nx + i] = wave.amplitude * s;
            }
            for (j, &y) in ys.iter().enumerate() {
                let (s, c) = (wave.ky * y).sin_cos();
                cy[w * ny + j] = c;
                sy[w * ny + j] = s;
            }
        }
        let mut z = vec![constant; nx * ny];
        let threads = crate::runctl::threads().min(nx.max(1));
        let rows_per = nx.div_ceil(threads).max(1);
        std::thread::scope(|scope| {
            for (chunk, block) in z.chunks_mut(rows_per * ny).enumerate() {
                let (cx, sx, cy, sy) = (&cx, &sx, &cy, &sy);
                scope.spawn(move || {
                    for (r, row) in block.chunks_mut(ny).enumerate() {
                        let i = chunk * rows_per + r;
                        for w in 0..nw {
                            // z -= A cos(kx x + φ + ky y) = A [cos(kx x+φ) cos(ky y) - sin(kx x+φ) sin(ky y)]
                            let (a, b) = (cx[w * nx + i], sx[w * nx + i]);
                            let (c, s) = (&cy[w * ny..(w + 1) * ny], &sy[w * ny..(w + 1) * ny]);
                            for j in 0..ny {
                                row[j] -= a * c[j] - b * s[j];
                            }
                        }
                    }
                });
            }
        });
        z
    }
}
