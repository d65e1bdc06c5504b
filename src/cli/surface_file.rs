//! `--surface FILE` for the commands that solve a contact case: a measured topography (X3P,
//! GSF, height matrix, x y z table) read in SI units, its missing points filled, detrended, and
//! taken as it is when it already is a square grid of square pixels, else resampled to the
//! solver's square `--grid` N × N — the returned note says which.

use super::analyse::TopographyReadArgs;
use anyhow::{Context, Result};
use clap::Args;
use roughcontact::surface::HeightMap;
use roughcontact::topography::detrend::{self, Detrend};
use roughcontact::topography::{missing, resample};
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
    /// Detrending of --surface FILE before solving: none, mean, plane (removes the tilt).
    #[arg(long, default_value = "plane", value_name = "HOW")]
    pub surface_detrend: String,
}

/// The height map of `path` for a solver whose grid is `grid` points per side, and a sentence
/// saying what was done to it.
pub fn load(path: &Path, a: &SurfaceFileArgs, grid: usize) -> Result<(HeightMap, String)> {
    let read = TopographyReadArgs {
        input_format: a.surface_format.clone(),
        pixel_size: a.surface_pixel_size.clone(),
        unit: a.surface_unit.clone(),
        missing: a.surface_missing.clone(),
    };
    let rule = read.fill_rule()?;
    let how = Detrend::parse(&a.surface_detrend)?;
    let loaded = read.read(path)?;
    let mut t = loaded.topography;
    let filled = missing::fill(&mut t, rule).with_context(|| format!("--surface {}", path.display()))?;
    let removed = detrend::apply(&mut t, how);
    let target = if t.nx == t.ny && t.square_pixels() { None } else { Some(grid) };
    let (map, how_grid) =
        resample::to_height_map(&t, target).with_context(|| format!("--surface {}", path.display()))?;
    let mut note = format!("surface {} ({}): {how_grid}", path.display(), loaded.format.name());
    if filled > 0 {
        note.push_str(&format!("; {filled} missing points {}", rule.describe()));
    }
    match how {
        Detrend::Plane => {
            note.push_str(&format!("; tilt removed (plane, slopes {:.3e}, {:.3e})", removed.slope_x, removed.slope_y))
        }
        Detrend::Mean => note.push_str("; mean removed"),
        Detrend::None => {}
    }
    Ok((map, note))
}
