//! Rough surfaces: the Weierstrass-Mandelbrot fractal ([`wm`]), spectral self-affine surfaces
//! ([`spectral`]) and analytic test surfaces
//! (a paraboloidal asperity for Hertz, a flat top), sampled as a [`HeightMap`] on an N × N
//! grid of one of two conventions ([`Grid`]: closed, N points over [0, L]; open, N distinct
//! samples of spacing L/N), with statistics, CSV/VTK input and output, and estimators of D.

pub mod estimate;
pub mod io;
pub mod spectral;
pub mod tag;
pub mod wm;

pub use spectral::{SpectralAmplitude, SpectralParams};
pub use wm::{RidgeIndexing, WmParams, WmSurface};

use crate::error::{require, Result};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// Where the N samples of a side of a [`HeightMap`] sit on its edge L.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Grid {
    /// The thesis's grid: x_i = i L/(N-1), i = 0..N-1, both ends included (spacing L/(N-1)).
    /// When the map is periodic its last row and column repeat the first.
    #[default]
    Closed,
    /// N distinct samples x_i = i L/N, i = 0..N-1 (spacing L/N, one pixel per sample): the
    /// convention of instruments, SurfaceTopography and Tamaas. When the map is periodic its
    /// period is L and the sample at x = L is the first one again.
    Open,
}

impl Grid {
    /// True for [`Grid::Closed`] (serde leaves the default out of a map's JSON).
    pub fn is_closed(&self) -> bool {
        *self == Grid::Closed
    }
    pub fn name(self) -> &'static str {
        match self {
            Grid::Closed => "closed",
            Grid::Open => "open",
        }
    }
    pub fn parse(s: &str) -> Result<Grid> {
        match s {
            "closed" => Ok(Grid::Closed),
            "open" => Ok(Grid::Open),
            _ => Err(crate::error::Error::param("grid", s, "a grid convention is closed or open")),
        }
    }
}

fn is_false(v: &bool) -> bool {
    !*v
}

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

/// Heights z (m) on an N × N grid x_i = i h, y_j = j h, i, j = 0..N-1, of spacing h set by
/// the grid convention `grid`: h = L/(N-1) for [`Grid::Closed`] (the points span [0, L]),
/// h = L/N for [`Grid::Open`] (N distinct samples, the last at L - h). `periodic` says that
/// the surface repeats with period L (closed: row and column N-1 then equal row and column 0;
/// open: the sample after the last is the first). Either way the distinct samples of one
/// period are the first [`HeightMap::intervals`] rows and columns, and the period is L.
/// Storage is row-major with x the slow index: `z[i * n + j] = z(x_i, y_j)`.
///
/// Serialised, `grid` and `periodic` are left out at their defaults (closed, not periodic),
/// so maps written before they existed read back unchanged and keep their bytes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeightMap {
    /// Block edge L (m); the period when `periodic`.
    pub length: f64,
    /// Grid points per side N, ≥ 2.
    pub n: usize,
    pub z: Vec<f64>,
    /// What made it (None for a height map read from a file).
    pub source: Option<SurfaceKind>,
    /// The grid convention: `closed` (N points over [0, L]) or `open` (spacing L/N).
    #[serde(default, skip_serializing_if = "Grid::is_closed")]
    pub grid: Grid,
    /// Whether the surface is periodic with period L.
    #[serde(default, skip_serializing_if = "is_false")]
    pub periodic: bool,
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
    /// A closed, non-periodic map of `n` × `n` heights over [0, `length`]² (the thesis's grid).
    pub fn closed(length: f64, n: usize, z: Vec<f64>) -> HeightMap {
        HeightMap { length, n, z, source: None, grid: Grid::Closed, periodic: false }
    }

    /// Sample `kind` on an N × N grid: W-M, paraboloid and flat on the closed grid over
    /// [0, L] (not periodic); a spectral surface on N distinct samples of one period L (open,
    /// periodic: FFT size N).
    pub fn generate(kind: &SurfaceKind, n: usize) -> Result<HeightMap> {
        kind.validate()?;
        require(n >= 2, "grid", n, "the grid needs N >= 2 points per side")?;
        let length = kind.length();
        let grid = if matches!(kind, SurfaceKind::Spectral(_)) { Grid::Open } else { Grid::Closed };
        let xs = grid_coords(length, n, grid);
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
                SurfaceKind::Spectral(p) => match p.amplitude {
                    spectral::SpectralAmplitude::Rq(v) => ("rq", v),
                    spectral::SpectralAmplitude::Prefactor(v) => ("prefactor", v),
                },
            };
            return Err(crate::error::Error::param(
                name,
                format!("{value:e}"),
                &format!(
                    "the heights overflow (a height is {bad}); the surface cannot be represented in double precision"
                ),
            ));
        }
        Ok(HeightMap { length, n, z, source: Some(kind.clone()), grid, periodic: grid == Grid::Open })
    }

    /// Cells of spacing h along the edge L: N - 1 (closed) or N (open); also the distinct
    /// samples per side of one period L that a periodic solver takes.
    pub fn intervals(&self) -> usize {
        match self.grid {
            Grid::Closed => self.n - 1,
            Grid::Open => self.n,
        }
    }

    /// Grid coordinates x_i = i h, i = 0..N-1 (h = [`HeightMap::spacing`]).
    pub fn coords(&self) -> Vec<f64> {
        grid_coords(self.length, self.n, self.grid)
    }

    /// Grid spacing h: L / (N-1) (closed) or L / N (open).
    pub fn spacing(&self) -> f64 {
        self.length / self.intervals() as f64
    }

    /// The same surface on the closed grid, for the solvers that mesh a block over [0, L'] with
    /// a node at every sample (the FE, Winkler): a closed map as it is; an open periodic map
    /// with its first row and column appended after the last (N + 1 points over [0, L], the
    /// same period); an open non-periodic map as its N samples over [0, (N-1) L/N].
    pub fn to_closed(&self) -> Cow<'_, HeightMap> {
        match (self.grid, self.periodic) {
            (Grid::Closed, _) => Cow::Borrowed(self),
            (Grid::Open, true) => {
                let (n, m) = (self.n, self.n + 1);
                let mut z = Vec::with_capacity(m * m);
                for i in 0..m {
                    let row = &self.z[(i % n) * n..(i % n + 1) * n];
                    z.extend_from_slice(row);
                    z.push(row[0]);
                }
                Cow::Owned(HeightMap {
                    length: self.length,
                    n: m,
                    z,
                    source: self.source.clone(),
                    grid: Grid::Closed,
                    periodic: true,
                })
            }
            (Grid::Open, false) => Cow::Owned(HeightMap {
                length: self.spacing() * (self.n - 1) as f64,
                n: self.n,
                z: self.z.clone(),
                source: self.source.clone(),
                grid: Grid::Closed,
                periodic: false,
            }),
        }
    }

    /// True when the last row and column repeat the first exactly (bit for bit): how a closed
    /// periodic grid looks.
    pub fn edges_repeat(&self) -> bool {
        let n = self.n;
        n >= 2
            && (0..n).all(|k| {
                self.at(n - 1, k).to_bits() == self.at(0, k).to_bits()
                    && self.at(k, n - 1).to_bits() == self.at(k, 0).to_bits()
            })
    }

    /// One sentence on the grid: convention, periodicity, spacing.
    pub fn describe_grid(&self) -> String {
        format!(
            "{} grid {n} x {n} of spacing {:e} m over L = {:e} m, {}",
            self.grid.name(),
            self.spacing(),
            self.length,
            if self.periodic { "periodic" } else { "not periodic" },
            n = self.n
        )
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
        // Forward differences between neighbours; an open periodic map also has the pair
        // (N-1, 0) across the period's edge.
        let wrap = self.grid == Grid::Open && self.periodic;
        let next = |i: usize| {
            if i + 1 < n {
                Some(i + 1)
            } else if wrap {
                Some(0)
            } else {
                None
            }
        };
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                if let Some(k) = next(i) {
                    sx += ((self.at(k, j) - self.at(i, j)) / h).powi(2);
                }
                if let Some(k) = next(j) {
                    sy += ((self.at(i, k) - self.at(i, j)) / h).powi(2);
                }
            }
        }
        let pairs = (n * if wrap { n } else { n - 1 }) as f64;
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

fn grid_coords(length: f64, n: usize, grid: Grid) -> Vec<f64> {
    let cells = match grid {
        Grid::Closed => n - 1,
        Grid::Open => n,
    };
    (0..n).map(|i| length * i as f64 / cells as f64).collect()
}
