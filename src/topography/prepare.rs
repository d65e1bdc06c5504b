//! From a measured file to the square N × N [`HeightMap`] a contact solver takes, the one path
//! shared by `static --surface FILE`, a study's `file = "..."` surface and a `compare` case
//! file: read in SI units ([`format::read`]), the missing points filled by a stated rule
//! ([`missing::fill`]), its grid convention decided ([`convention`]: the file's tag, else
//! open and not periodic unless its edges repeat), detrended only when asked
//! ([`detrend::apply`]: default none; the mean, or the least-squares plane
//! z ≈ a + b x + c y), then taken on its native grid when that already is a square grid of
//! square pixels, else resampled bilinearly ([`resample::to_height_map`]). No equation beyond
//! those of the steps; every step adds to a note that the commands put in their output, and
//! a tilt left in place that is more than [`TILT_NOTE`] of the rms slope gets its own note.

use super::convention::{self, Convention, PeriodicRule};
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
    /// Detrending (default: none; the surface given is the surface solved).
    pub detrend: Detrend,
    /// Periodicity: from the file (auto), or imposed.
    pub periodic: PeriodicRule,
}

/// The tilt |∇(b x + c y)| of the fitted plane, as a fraction of the rms slope, above which a
/// tilt that is not removed is noted.
pub const TILT_NOTE: f64 = 0.1;

impl Default for Preparation {
    fn default() -> Self {
        Preparation {
            read: ReadOptions::default(),
            missing: FillRule::Neighbours,
            detrend: Detrend::None,
            periodic: PeriodicRule::Auto,
        }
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
    /// The grid convention of the native grid.
    pub convention: Convention,
    /// The tilt (∂z/∂x, ∂z/∂y) of the least-squares plane of the heights as read.
    pub tilt: (f64, f64),
    /// The rms slope of the heights as read (forward differences).
    pub rms_slope: f64,
}

impl Measured {
    /// Read `path` and prepare it by `p`; `label` names the file in the notes. Errors name the
    /// file (reading) or the option (`missing` when the rule refuses missing points).
    pub fn read(path: &Path, label: &str, p: &Preparation) -> Result<Measured> {
        let loaded = format::read(path, &p.read)?;
        let mut t = loaded.topography;
        let filled = missing::fill(&mut t, p.missing).map_err(|e| e.within(format!("surface {label}")))?;
        let tag = convention::read_tag(path, loaded.format).map_err(|e| e.within(format!("surface {label}")))?;
        let convention = Convention::decide(tag, &t, p.periodic);
        let fit = {
            let mut copy = t.clone();
            detrend::apply(&mut copy, Detrend::Plane)
        };
        let rms_slope = rms_slope(&t);
        let removed = detrend::apply(&mut t, p.detrend);
        Ok(Measured {
            topography: t,
            format: loaded.format,
            label: label.to_string(),
            filled,
            missing: p.missing,
            detrend: p.detrend,
            removed,
            convention,
            tilt: (fit.slope_x, fit.slope_y),
            rms_slope,
        })
    }

    /// A note when a tilt more than [`TILT_NOTE`] of the rms slope is left in the surface
    /// (detrending other than the plane), naming it and how to remove it.
    pub fn tilt_note(&self) -> Option<String> {
        let (bx, by) = self.tilt;
        let tilt = bx.hypot(by);
        (self.detrend != Detrend::Plane && self.rms_slope > 0.0 && tilt > TILT_NOTE * self.rms_slope).then(|| {
            format!(
                "surface {} has a tilt ({bx:.3e}, {by:.3e}), {:.0} % of its rms slope {:.3e}, solved as it is; --surface-detrend plane (detrend = \"plane\" in a study or compare file) removes it",
                self.label,
                100.0 * tilt / self.rms_slope,
                self.rms_slope
            )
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

    /// The block edge L (m) of the height map: the native grid's (its convention's), else the
    /// largest square from the origin.
    pub fn length(&self) -> f64 {
        let t = &self.topography;
        if self.native_square() {
            match (self.convention.length, self.convention.grid) {
                (Some(l), _) => l,
                (None, crate::surface::Grid::Closed) => (t.nx - 1) as f64 * t.dx,
                (None, crate::surface::Grid::Open) => t.nx as f64 * t.dx,
            }
        } else {
            ((t.nx - 1) as f64 * t.dx).min((t.ny - 1) as f64 * t.dy)
        }
    }

    /// The square height map of `n` points per side (None: the native grid when it is square
    /// with square pixels, else square cells of the finer pixel size) and a sentence saying
    /// what was done to the file.
    pub fn height_map(&self, n: Option<usize>) -> Result<(HeightMap, String)> {
        let (map, how_grid) = resample::to_height_map(&self.topography, n, &self.convention)
            .map_err(|e| e.within(format!("surface {}", self.label)))?;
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
            Detrend::None => note.push_str("; not detrended"),
        }
        if let Some(tilt) = self.tilt_note() {
            note.push_str(&format!("; note: {tilt}"));
        }
        Ok((map, note))
    }
}

/// sqrt(<(∂z/∂x)²> + <(∂z/∂y)²>) of `t` by forward differences (no missing points).
fn rms_slope(t: &Topography) -> f64 {
    let (nx, ny) = (t.nx, t.ny);
    let (mut sx, mut sy) = (0.0, 0.0);
    for i in 0..nx {
        for j in 0..ny {
            if i + 1 < nx {
                sx += ((t.at(i + 1, j) - t.at(i, j)) / t.dx).powi(2);
            }
            if j + 1 < ny {
                sy += ((t.at(i, j + 1) - t.at(i, j)) / t.dy).powi(2);
            }
        }
    }
    (sx / ((nx - 1) * ny) as f64 + sy / (nx * (ny - 1)) as f64).sqrt()
}
