//! `--surface FILE` for the commands that solve a contact case: a measured topography (X3P,
//! GSF, height matrix, x y z table) read in SI units, its missing points filled, its grid
//! convention and periodicity decided (`--surface-periodic`), detrended only when asked, and
//! taken as it is when it already is a square grid of square pixels, else resampled to the
//! solver's square `--grid` N × N (the BEM, Tamaas: to square cells of the finer pixel size) — the
//! returned note says which ([`roughcontact::topography::prepare`]).

use super::analyse::TopographyReadArgs;
use anyhow::{Context, Result};
use clap::Args;
use roughcontact::surface::HeightMap;
use roughcontact::topography::convention::PeriodicRule;
use roughcontact::topography::detrend::Detrend;
use roughcontact::topography::prepare::{Measured, Preparation};
use std::path::Path;

/// How `--surface FILE` is read and prepared.
#[derive(Args, Debug, Clone)]
pub struct SurfaceFileArgs {
    /// Format of --surface FILE: x3p, gsf, matrix, xyz (default: from its first bytes and extension).
    #[arg(long, value_name = "FORMAT")]
    pub surface_format: Option<String>,
    /// Pixel size (m) of --surface FILE when the file does not give it: S, or DX,DY.
    #[arg(long, value_name = "S")]
    pub surface_pixel_size: Option<String>,
    /// Unit of the numbers of --surface FILE when the file does not give it (m, µm or um, nm, ...).
    #[arg(long, value_name = "U")]
    pub surface_unit: Option<String>,
    /// Missing points of --surface FILE: refuse, mean, or neighbours (filled from their neighbours).
    #[arg(long, default_value = "neighbours", value_name = "RULE")]
    pub surface_missing: String,
    /// Detrending of --surface FILE before solving: none (the surface given is solved), mean,
    /// plane (removes the tilt; a tilt over 10 % of the rms slope left in place is noted).
    #[arg(long, default_value = "none", value_name = "HOW")]
    pub surface_detrend: String,
    /// Periodicity of --surface FILE: auto (the file's grid tag; a file without one is periodic
    /// only when its last row and column repeat the first), yes, no.
    #[arg(long, default_value = "auto", value_name = "HOW")]
    pub surface_periodic: String,
}

/// The height map of `path` for a solver whose grid is `grid` points per side, and a sentence
/// saying what was done to it. `half_space` (a solver without a mesh: the BEM, Tamaas): a grid that is not square with square
/// pixels becomes square cells of its finer pixel size instead of `grid` points per side.
pub fn load(path: &Path, a: &SurfaceFileArgs, grid: usize, half_space: bool) -> Result<(HeightMap, String)> {
    let read = TopographyReadArgs {
        input_format: a.surface_format.clone(),
        pixel_size: a.surface_pixel_size.clone(),
        unit: a.surface_unit.clone(),
        missing: a.surface_missing.clone(),
    };
    let p = Preparation {
        read: read.options()?,
        missing: read.fill_rule()?,
        detrend: Detrend::parse(&a.surface_detrend)?,
        periodic: PeriodicRule::parse(&a.surface_periodic)?,
    };
    let m = Measured::read(path, &path.display().to_string(), &p)?;
    if let Some(note) = m.tilt_note() {
        eprintln!("note: {note}");
    }
    let target = if m.native_square() || half_space { None } else { Some(grid) };
    m.height_map(target).with_context(|| format!("--surface {}", path.display()))
}
