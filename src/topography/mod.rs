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

use crate::error::{number, require, Result};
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

/// Smallest pixel size (m) a topography may have (see [`MAX_LENGTH`]).
pub const MIN_LENGTH: f64 = 1e-30;
/// Largest pixel size, extent and |height| (m) a topography may have. In
/// [`MIN_LENGTH`, `MAX_LENGTH`] the squares, inverses and fourth powers of lengths that the
/// statistics and the PSD form (dx², 1/dx², (dx dy)², z⁴ of scaled heights) stay finite and
/// normal; every instrument's range lies far inside.
pub const MAX_LENGTH: f64 = 1e30;
/// The admissible range of a pixel size, for messages.
pub const PIXEL_RANGE: &str = "a pixel size must lie in [1e-30, 1e30] m (its square and inverse stay finite)";

/// True when `d` is an admissible pixel size ([`MIN_LENGTH`] ≤ d ≤ [`MAX_LENGTH`]).
pub fn pixel_in_range(d: f64) -> bool {
    (MIN_LENGTH..=MAX_LENGTH).contains(&d)
}

impl Topography {
    /// A topography from its parts, checked: nx, ny ≥ 2, dx, dy and the extents nx dx, ny dy
    /// in [[`MIN_LENGTH`], [`MAX_LENGTH`]] m, nx ny heights, each NaN (missing) or finite
    /// with |z| ≤ [`MAX_LENGTH`] (an infinite height is an error, not a missing point).
    pub fn new(nx: usize, ny: usize, dx: f64, dy: f64, z: Vec<f64>) -> Result<Topography> {
        require(nx >= 2, "nx", nx, "a topography needs at least 2 points along x")?;
        require(ny >= 2, "ny", ny, "a topography needs at least 2 points along y")?;
        require(pixel_in_range(dx), "dx", number(dx), &format!("along x: {PIXEL_RANGE}"))?;
        require(pixel_in_range(dy), "dy", number(dy), &format!("along y: {PIXEL_RANGE}"))?;
        let (lx, ly) = (nx as f64 * dx, ny as f64 * dy);
        require(lx <= MAX_LENGTH, "width", number(lx), "the extent nx dx along x must be at most 1e30 m")?;
        require(ly <= MAX_LENGTH, "height", number(ly), "the extent ny dy along y must be at most 1e30 m")?;
        let count = nx.saturating_mul(ny);
        require(z.len() == count, "heights", z.len(), &format!("expected nx * ny = {nx} x {ny} heights"))?;
        if let Some((p, v)) = z.iter().enumerate().find(|(_, v)| !v.is_nan() && !(v.abs() <= MAX_LENGTH)) {
            let (i, j) = (p / ny, p % ny);
            return Err(crate::error::Error::param(
                "height",
                number(*v),
                &format!(
                    "at point ({i}, {j}): a height must be finite with |z| <= 1e30 m (only NaN marks a missing point)"
                ),
            ));
        }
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
