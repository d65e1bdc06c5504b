//! From a measured file to the square N × N [`HeightMap`] a contact solver takes, the one path
//! shared by `static --surface FILE`, a study's `file = "..."` surface and a `compare` case
//! file: read in SI units ([`format::read`]), the missing points filled by a stated rule
//! ([`missing::fill`]), detrended ([`detrend::apply`]: the mean, or the least-squares plane
//! z ≈ a + b x + c y), then taken on its native grid when that already is a square grid of
//! square pixels, else resampled bilinearly ([`resample::to_height_map`]). No equation beyond
//! those of the steps; every step adds to a note that the commands put in their output.

use super::detrend::{self, Detrend, Removed};
use super::format::{self, Format, ReadOptions};
use super::missing::{self, FillRule};
use super::{resample, Topography};
use crate::error::Result;
use crate::surface::HeightMap;
use std::path::Path;

/// How a measured file is read and treated before it is solved.
#[derive(Debug, Clone)]
pub struct Preparation {
    /// Format, pixel size and unit where the file does not give them.
    pub read: ReadOptions,
    /// What to do with missing points.
    pub missing: FillRule,
    /// Detrending (default: the plane, which removes the tilt of a measurement).
    pub detrend: Detrend,
}

impl Default for Preparation {
    fn default() -> Self {
        Preparation { read: ReadOptions::default(), missing: FillRule::Neighbours, detrend: Detrend::Plane }
    }
}

/// A measured topography read, filled and detrended, ready to become a solver's height map.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The heights (m) after filling and detrending, on the file's own grid.
    pub topography: Topography,
    pub format: Format,
    /// How the file is named in notes (as the user wrote it).
    pub label: String,
    /// Missing points there were, and the rule that filled them.
    pub filled: usize,
    pub missing: FillRule,
    pub detrend: Detrend,
    /// What the detrending removed.
    pub removed: Removed,
}

impl Measured {
    /// Read `path` and prepare it by `p`; `label` names the file in the notes. Errors name the
    /// file (reading) or the option (`missing` when the rule refuses missing points).
    pub fn read(path: &Path, label: &str, p: &Preparation) -> Result<Measured> {
        let loaded = format::read(path, &p.read)?;
        let mut t = loaded.topography;
        let filled = missing::fill(&mut t, p.missing).map_err(|e| e.within(format!("surface {label}")))?;
        let removed = detrend::apply(&mut t, p.detrend);
        Ok(Measured {
            topography: t,
            format: loaded.format,
            label: label.to_string(),
            filled,
            missing: p.missing,
            detrend: p.detrend,
            removed,
        })
    }

    /// True when the file's grid is square with square pixels: it is taken as it is.
    pub fn native_square(&self) -> bool {
        self.topography.nx == self.topography.ny && self.topography.square_pixels()
    }

    /// Points per side of the height map for `n` (see [`Measured::height_map`]).
    pub fn points(&self, n: Option<usize>) -> usize {
        match n {
            Some(n) => n,
            None if self.native_square() => self.topography.nx,
            None => resample::default_points(&self.topography),
        }
    }

    /// The block edge L (m) of the height map: the largest square from the origin.
    pub fn length(&self) -> f64 {
        let t = &self.topography;
        if self.native_square() {
            (t.nx - 1) as f64 * t.dx
        } else {
            ((t.nx - 1) as f64 * t.dx).min((t.ny - 1) as f64 * t.dy)
        }
    }

    /// The square height map of `n` points per side (None: the native grid when it is square
    /// with square pixels, else square cells of the finer pixel size) and a sentence saying
    /// what was done to the file.
    pub fn height_map(&self, n: Option<usize>) -> Result<(HeightMap, String)> {
        let (map, how_grid) =
            resample::to_height_map(&self.topography, n).map_err(|e| e.within(format!("surface {}", self.label)))?;
        let mut note = format!("surface {} ({}): {how_grid}", self.label, self.format.name());
        if self.filled > 0 {
            note.push_str(&format!("; {} missing points {}", self.filled, self.missing.describe()));
        }
        match self.detrend {
            Detrend::Plane => note.push_str(&format!(
                "; tilt removed (plane, slopes {:.3e}, {:.3e})",
                self.removed.slope_x, self.removed.slope_y
            )),
            Detrend::Mean => note.push_str("; mean removed"),
            Detrend::None => {}
        }
        Ok((map, note))
    }
}
