//! Measured topographies: height maps as instruments write them (ISO 25178-72 X3P, Gwyddion
//! Simple Field GSF, plain height matrices, x y z tables), their missing points, resampling to
//! the square grid the solvers use, and their statistics (moments, power spectral density,
//! Hurst exponent, histogram).
//!
//! A [`Topography`] is a regular nx × ny grid of pixel size dx × dy (not necessarily square,
//! neither in pixels nor in extent), heights in metres, `NaN` where the instrument recorded no
//! value. Point (i, j) sits at x_i = x0 + i dx, y_j = y0 + j dy; storage is row-major with x the
//! slow index, `z[i * ny + j]`, the layout of [`HeightMap`]. The extent is taken, as in
//! SurfaceTopography (Pastewka et al.), as Lx = nx dx and Ly = ny dy (one pixel per point), so
//! that Fourier wavevectors are q = 2π k / (n d).
//!
//! This room sits above `surface`: it produces and consumes [`HeightMap`]. A HeightMap is a
//! square N × N grid, closed (spacing L / (N - 1)) or open (spacing L / N, the convention of
//! the files read here); a non-square topography becomes one through
//! [`resample::to_height_map`], which says what it did.

pub mod analysis;
pub mod convention;
pub mod detrend;
pub mod format;
pub mod gsf;
pub mod histogram;
pub mod hurst;
pub mod matrix;
pub mod missing;
pub mod moments;
pub mod prepare;
pub mod psd;
pub mod resample;
pub mod units;
pub mod vti;
pub mod x3p;
pub mod xyz;

use crate::error::{require, Result};
use crate::surface::HeightMap;
use serde::Serialize;

/// A height map on a regular grid of pixel size dx × dy; heights in metres, NaN = missing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Topography {
    /// Points along x.
    pub nx: usize,
    /// Points along y.
    pub ny: usize,
    /// Pixel size along x (m).
    pub dx: f64,
    /// Pixel size along y (m).
    pub dy: f64,
    /// Position of point (0, 0) (m).
    pub x0: f64,
    pub y0: f64,
    /// Heights (m), `z[i * ny + j] = z(x_i, y_j)`; NaN where missing.
    pub z: Vec<f64>,
}

impl Topography {
    /// A topography from its parts, checked: nx, ny ≥ 2, dx, dy > 0, nx ny heights.
    pub fn new(nx: usize, ny: usize, dx: f64, dy: f64, z: Vec<f64>) -> Result<Topography> {
        require(nx >= 2, "nx", nx, "a topography needs at least 2 points along x")?;
        require(ny >= 2, "ny", ny, "a topography needs at least 2 points along y")?;
        require(dx.is_finite() && dx > 0.0, "dx", dx, "the pixel size along x must be > 0 (m)")?;
        require(dy.is_finite() && dy > 0.0, "dy", dy, "the pixel size along y must be > 0 (m)")?;
        require(z.len() == nx * ny, "heights", z.len(), &format!("expected nx * ny = {} heights", nx * ny))?;
        Ok(Topography { nx, ny, dx, dy, x0: 0.0, y0: 0.0, z })
    }

    /// The grid of a [`HeightMap`] as it is: N × N points of its spacing (L / (N - 1) closed,
    /// L / N open).
    pub fn from_height_map(map: &HeightMap) -> Topography {
        let h = map.spacing();
        Topography { nx: map.n, ny: map.n, dx: h, dy: h, x0: 0.0, y0: 0.0, z: map.z.clone() }
    }

    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.z[i * self.ny + j]
    }

    /// Extent Lx = nx dx, Ly = ny dy (m): one pixel per point, SurfaceTopography's convention.
    pub fn physical_size(&self) -> (f64, f64) {
        (self.nx as f64 * self.dx, self.ny as f64 * self.dy)
    }

    /// Number of missing (non-finite) heights.
    pub fn missing(&self) -> usize {
        self.z.iter().filter(|v| !v.is_finite()).count()
    }

    /// True when the pixels are square to a relative 1e-9.
    pub fn square_pixels(&self) -> bool {
        (self.dx - self.dy).abs() <= 1e-9 * self.dx.max(self.dy)
    }

    /// Multiply every height by `factor` (unit conversion).
    pub fn scale_heights(&mut self, factor: f64) {
        self.z.iter_mut().for_each(|v| *v *= factor);
    }
}
