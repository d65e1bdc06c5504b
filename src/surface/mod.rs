//! Rough surfaces: the Weierstrass-Mandelbrot fractal ([`wm`]), spectral self-affine surfaces
//! ([`spectral`]) and analytic test surfaces
//! (a paraboloidal asperity for Hertz, a flat top), sampled as a [`HeightMap`] on an N × N
//! grid over [0, L]², with statistics, CSV/VTK input and output, and estimators of D.

pub mod estimate;
pub mod io;
pub mod spectral;
pub mod wm;

pub use spectral::{SpectralAmplitude, SpectralParams};
pub use wm::{RidgeIndexing, WmParams, WmSurface};

use crate::error::{require, Result};
use serde::{Deserialize, Serialize};

/// Default apex radius R (m) of the paraboloid test surface (CLI `--radius`, Python `radius=`).
pub const DEFAULT_RADIUS: f64 = 1e-5;

/// Which surface to build.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum SurfaceKind {
    /// Weierstrass-Mandelbrot fractal.
    Wm(WmParams),
    /// One paraboloidal asperity z = -r²/(2R), r measured from the block centre (L/2, L/2):
    /// its apex (z = 0) is the highest point. For Hertz checks.
    Paraboloid {
        /// Radius of curvature R at the apex (m), > 0.
        radius: f64,
        /// Block edge L (m).
        length: f64,
    },
    /// A flat top z = 0.
    Flat { length: f64 },
    /// Isotropic self-affine surface from a PSD with random phases, periodic with period L.
    Spectral(SpectralParams),
}

impl SurfaceKind {
    pub fn length(&self) -> f64 {
        match self {
            SurfaceKind::Wm(p) => p.length,
            SurfaceKind::Paraboloid { length, .. } | SurfaceKind::Flat { length } => *length,
            SurfaceKind::Spectral(p) => p.length,
        }
    }
    pub fn validate(&self) -> Result<()> {
        match self {
            SurfaceKind::Wm(p) => p.validate(),
            SurfaceKind::Paraboloid { radius, length } => {
                require(radius.is_finite() && *radius > 0.0, "radius", radius, "paraboloid radius must be > 0 (m)")?;
                require(length.is_finite() && *length > 0.0, "length", length, "L must be > 0 (m)")
            }
            SurfaceKind::Flat { length } => {
                require(length.is_finite() && *length > 0.0, "length", length, "L must be > 0 (m)")
            }
            SurfaceKind::Spectral(p) => p.validate(),
        }
    }
}

/// Heights z (m) on the grid x_i = i L/(N-1), y_j = j L/(N-1), i, j = 0..N-1.
/// Storage is row-major with x the slow index: `z[i * n + j] = z(x_i, y_j)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeightMap {
    /// Block edge L (m).
    pub length: f64,
    /// Grid points per side N, ≥ 2.
    pub n: usize,
    pub z: Vec<f64>,
    /// What made it (None for a height map read from a file).
    pub source: Option<SurfaceKind>,
}

/// Height statistics (all in metres; slope dimensionless).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceStats {
    pub mean: f64,
    /// Root-mean-square height about the mean, Rq.
    pub rq: f64,
    /// Mean absolute height about the mean, Ra.
    pub ra: f64,
    /// Highest point above the mean, z_max - mean.
    pub peak: f64,
    /// Lowest point relative to the mean (negative), z_min - mean.
    pub valley: f64,
    /// rms slope sqrt(<(∂z/∂x)²> + <(∂z/∂y)²>), forward differences on the grid.
    pub rms_slope: f64,
    pub z_max: f64,
    pub z_min: f64,
}

impl HeightMap {
    /// Sample `kind` on an N × N grid.
    pub fn generate(kind: &SurfaceKind, n: usize) -> Result<HeightMap> {
        kind.validate()?;
        require(n >= 2, "grid", n, "the grid needs N >= 2 points per side")?;
        let length = kind.length();
        let xs = grid_coords(length, n);
        let z = match kind {
            SurfaceKind::Wm(p) => WmSurface::new(p)?.grid(&xs, &xs),
            SurfaceKind::Paraboloid { radius, .. } => {
                let c = 0.5 * length;
                let mut z = Vec::with_capacity(n * n);
                for &x in &xs {
                    for &y in &xs {
                        z.push(-((x - c).powi(2) + (y - c).powi(2)) / (2.0 * radius));
                    }
                }
                z
            }
            SurfaceKind::Flat { .. } => vec![0.0; n * n],
            SurfaceKind::Spectral(p) => spectral::generate(p, n)?,
        };
        if let Some(bad) = z.iter().find(|v| !v.is_finite()) {
            let (name, value) = match kind {
                SurfaceKind::Wm(p) => ("roughness", p.roughness),
                SurfaceKind::Paraboloid { radius, .. } => ("radius", *radius),
                SurfaceKind::Flat { length } => ("length", *length),
                SurfaceKind::Spectral(p) => ("length", p.length),
            };
            return Err(crate::error::Error::param(
                name,
                format!("{value:e}"),
                &format!(
                    "the heights overflow (a height is {bad}); the surface cannot be represented in double precision"
                ),
            ));
        }
        Ok(HeightMap { length, n, z, source: Some(kind.clone()) })
    }

    /// Grid coordinates x_i = i L / (N-1).
    pub fn coords(&self) -> Vec<f64> {
        grid_coords(self.length, self.n)
    }

    /// Grid spacing L / (N-1).
    pub fn spacing(&self) -> f64 {
        self.length / (self.n - 1) as f64
    }

    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.z[i * self.n + j]
    }

    pub fn stats(&self) -> SurfaceStats {
        let m = self.z.len() as f64;
        let mean = self.z.iter().sum::<f64>() / m;
        let rq = (self.z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / m).sqrt();
        let ra = self.z.iter().map(|v| (v - mean).abs()).sum::<f64>() / m;
        let z_max = self.z.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let z_min = self.z.iter().cloned().fold(f64::INFINITY, f64::min);
        let h = self.spacing();
        let n = self.n;
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                if i + 1 < n {
                    sx += ((self.at(i + 1, j) - self.at(i, j)) / h).powi(2);
                }
                if j + 1 < n {
                    sy += ((self.at(i, j + 1) - self.at(i, j)) / h).powi(2);
                }
            }
        }
        let pairs = (n * (n - 1)) as f64;
        let rms_slope = (sx / pairs + sy / pairs).sqrt();
        SurfaceStats { mean, rq, ra, peak: z_max - mean, valley: z_min - mean, rms_slope, z_max, z_min }
    }

    /// The largest variation along y of any x-row, relative to the whole height range.
    /// Zero (to round-off) when the surface varies in x only (an extruded profile).
    pub fn y_variation(&self) -> f64 {
        let range = self.stats().z_max - self.stats().z_min;
        let mut worst: f64 = 0.0;
        for i in 0..self.n {
            let row = &self.z[i * self.n..(i + 1) * self.n];
            let hi = row.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let lo = row.iter().cloned().fold(f64::INFINITY, f64::min);
            worst = worst.max(hi - lo);
        }
        if range > 0.0 {
            worst / range
        } else {
            0.0
        }
    }

    /// True when the surface varies in x only, to a relative tolerance of 1e-12 of its range
    /// (then a plane-strain model in the x-z plane describes it exactly).
    pub fn is_extruded_in_y(&self) -> bool {
        self.y_variation() <= 1e-12
    }

    /// The profile z(x_i) at y index `j`.
    pub fn profile_x(&self, j: usize) -> Vec<f64> {
        (0..self.n).map(|i| self.at(i, j)).collect()
    }
}

fn grid_coords(length: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect()
}
