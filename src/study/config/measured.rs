//! A `[[surface]]` (or a case file's `[surface]`) with `file = "..."`: a measured topography
//! instead of generated parameters, with the keys of `--surface FILE` (`format`, `pixel_size`,
//! `unit`, `missing`, `detrend`, `periodic`). The keys are checked and the file is read, filled and
//! detrended once, when the study file is parsed, so that a bad entry is an error naming its
//! key and value before anything is written; the solver's height map is made from it later
//! ([`crate::study::StudyConfig::measured_map`]).

use super::locate::{child, present, KeyPart, Locator};
use super::schema::{PixelSize, SurfaceSpec};
use crate::error::{Error, Result};
use crate::topography::convention::PeriodicRule;
use crate::topography::detrend::Detrend;
use crate::topography::format::{Format, ReadOptions};
use crate::topography::missing::FillRule;
use crate::topography::prepare::{Measured, Preparation};
use std::path::Path;
use std::sync::Arc;

/// Keys of a generated surface, which a measured one must not have.
const GENERATED: [&str; 10] =
    ["kind", "dimension", "roughness", "radius", "length", "cutoff", "gamma", "ridges", "ridge_start", "seed"];

/// Keys only a measured surface has.
const MEASURED: [&str; 6] = ["format", "pixel_size", "unit", "missing", "detrend", "periodic"];

/// Check the keys of surface `s` at `here` (`surface[i]`) and, when it names a file, read it
/// (relative to the directory of the file `loc` reads) into `s.measured`.
pub fn load(s: &mut SurfaceSpec, here: &[KeyPart], loc: &Locator) -> Result<()> {
    let Some(file) = s.file.clone() else {
        if let Some(k) = MEASURED.iter().find(|k| present(loc.text, &child(here, k))) {
            return Err(
                loc.error(&child(here, k), "given without `file`: only a measured surface (file = \"...\") has it")
            );
        }
        return Ok(());
    };
    let given: Vec<String> =
        GENERATED.iter().filter(|k| present(loc.text, &child(here, k))).map(|k| format!("`{k}`")).collect();
    if !given.is_empty() {
        return Err(loc.error(
            &child(here, "file"),
            &format!(
                "\"{file}\" given together with {}: a surface is either measured (file = \"...\") or generated (kind and its parameters), not both",
                given.join(", ")
            ),
        ));
    }
    let prep = preparation(s, here, loc)?;
    let base = loc.file.parent().unwrap_or(Path::new(""));
    let path = base.join(&file);
    if let Ok(Some(what)) = crate::input::not_regular(&path, "cannot read surface file") {
        return Err(loc.error(
            &child(here, "file"),
            &format!("\"{file}\": not a regular file ({what}: {}); only a regular file is read", path.display()),
        ));
    }
    if !path.is_file() {
        return Err(loc.error(
            &child(here, "file"),
            &format!(
                "\"{file}\": no such file ({} does not exist; the path is relative to this file's directory)",
                path.display()
            ),
        ));
    }
    let m = Measured::read(&path, &file, &prep).map_err(|e| match e.root() {
        Error::InvalidParameter { name, value, reason } if MEASURED.contains(&name.as_str()) => {
            loc.error(&child(here, name), &format!("{value}: {reason}"))
        }
        _ => loc.error(&child(here, "file"), &format!("\"{file}\": {e}")),
    })?;
    s.measured = Some(Arc::new(m));
    Ok(())
}

/// The reading options of `s`, each value checked at its key.
fn preparation(s: &SurfaceSpec, here: &[KeyPart], loc: &Locator) -> Result<Preparation> {
    let at = |k: &str, e: Error| match e {
        Error::InvalidParameter { value, reason, .. } => loc.error(&child(here, k), &format!("{value}: {reason}")),
        e => e,
    };
    let format = s.format.as_deref().map(Format::parse).transpose().map_err(|e| at("format", e))?;
    let pixel_size = match s.pixel_size {
        None => None,
        Some(p) => {
            let (dx, dy) = match p {
                PixelSize::Square(d) => (d, d),
                PixelSize::Rect([a, b]) => (a, b),
            };
            use crate::topography::{pixel_in_range, PIXEL_RANGE};
            if !(pixel_in_range(dx) && pixel_in_range(dy)) {
                return Err(loc.error(&child(here, "pixel_size"), &format!("{dx:e}, {dy:e}: {PIXEL_RANGE}")));
            }
            Some((dx, dy))
        }
    };
    if let Some(u) = &s.unit {
        if crate::topography::units::length_factor(u).is_none() {
            return Err(loc.error(
                &child(here, "unit"),
                &format!("\"{u}\": not a length unit ({})", crate::topography::units::KNOWN),
            ));
        }
    }
    let missing = FillRule::parse(s.missing.as_deref().unwrap_or("neighbours")).map_err(|e| at("missing", e))?;
    let detrend = Detrend::parse(s.detrend.as_deref().unwrap_or("none")).map_err(|e| at("detrend", e))?;
    let periodic = PeriodicRule::parse(s.periodic.as_deref().unwrap_or("auto")).map_err(|e| at("periodic", e))?;
    Ok(Preparation { read: ReadOptions { format, pixel_size, unit: s.unit.clone() }, missing, detrend, periodic })
}
