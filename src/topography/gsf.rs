//! Gwyddion Simple Field (GSF): the magic line `Gwyddion Simple Field 1.0`, `Key = Value` lines
//! (XRes, YRes required; XReal, YReal, XOffset, YOffset, XYUnits, ZUnits, Title optional, and
//! `Comment`; any other key is an error naming its line), 1 to 4 NUL
//! bytes padding the header to a multiple of 4, then XRes · YRes little-endian float32 heights,
//! row by row (a row runs along x; row r is y_r). NaN marks a missing point.

use super::units::length_factor;
use super::Topography;
use crate::error::{Error, Result};
use std::path::Path;

const MAGIC: &str = "Gwyddion Simple Field 1.0";

/// The header fields read here: the GSF specification's own, and `Comment` (the grid tag this
/// tool writes). Any other key is an error naming its line: a misspelt optional field would
/// otherwise fall back to its default and change the surface.
const FIELDS: [&str; 10] =
    ["XRes", "YRes", "XReal", "YReal", "XOffset", "YOffset", "XYUnits", "ZUnits", "Title", "Comment"];

/// Read a GSF file. `unit` (metres per unit) is used only when the file names no units.
pub fn read(path: &Path, unit: Option<f64>) -> Result<Topography> {
    let bytes = crate::input::read(path, "cannot read surface file")?;
    let bad = |m: String| Error::bad_file(path, m);
    if !bytes.starts_with(MAGIC.as_bytes()) {
        return Err(bad(format!("not a GSF file: it does not start with '{MAGIC}'")));
    }
    let nul = bytes.iter().position(|&b| b == 0).ok_or_else(|| bad("the header is not ended by a NUL byte".into()))?;
    let header = std::str::from_utf8(&bytes[..nul]).map_err(|e| bad(format!("the header is not UTF-8: {e}")))?;
    let start = nul.div_ceil(4) * 4 + if nul % 4 == 0 { 4 } else { 0 };
    if bytes.len() < start || bytes[nul..start.min(bytes.len())].iter().any(|&b| b != 0) {
        return Err(bad(format!("the header ({nul} bytes) is not padded with NUL bytes to a multiple of 4")));
    }
    let mut keys = std::collections::HashMap::new();
    for (k, line) in header.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let (key, value) =
            line.split_once('=').ok_or_else(|| bad(format!("header line {}: '{line}' is not 'Key = Value'", k + 1)))?;
        let (key, value) = (key.trim().to_string(), value.trim().to_string());
        if !FIELDS.contains(&key.as_str()) {
            return Err(bad(format!(
                "header line {}: '{key}' is not a GSF field (known: {}; keys are case-sensitive)",
                k + 1,
                FIELDS.join(", ")
            )));
        }
        if let Some(before) = keys.get(&key).filter(|v| **v != value) {
            return Err(bad(format!(
                "header line {}: {key} = {value} contradicts the earlier {key} = {before}",
                k + 1
            )));
        }
        keys.insert(key, value);
    }
    let count = |key: &str| -> Result<usize> {
        let v = keys.get(key).ok_or_else(|| bad(format!("the header has no {key}")))?;
        v.parse::<usize>().map_err(|_| bad(format!("{key} = '{v}' is not a count")))
    };
    let real = |key: &str, default: f64| -> Result<f64> {
        keys.get(key)
            .map_or(Ok(default), |v| v.parse::<f64>().map_err(|_| bad(format!("{key} = '{v}' is not a number"))))
    };
    let factor = |key: &str| -> Result<f64> {
        match keys.get(key) {
            Some(u) => length_factor(u)
                .ok_or_else(|| bad(format!("{key} = '{u}' is not a length unit ({})", super::units::KNOWN))),
            None => Ok(unit.unwrap_or(1.0)),
        }
    };
    let (nx, ny) = (count("XRes")?, count("YRes")?);
    let (fxy, fz) = (factor("XYUnits")?, factor("ZUnits")?);
    let (lx, ly) = (real("XReal", 1.0)? * fxy, real("YReal", 1.0)? * fxy);
    let need = nx.checked_mul(ny).and_then(|c| c.checked_mul(4)).ok_or_else(|| bad("XRes x YRes overflows".into()))?;
    let got = bytes.len() - start;
    if got != need {
        return Err(bad(format!(
            "the header says {nx} x {ny} points ({need} bytes of float32), the file has {got} bytes of data"
        )));
    }
    // The file and the heights (f64) are held at once.
    let limit = crate::budget::memory_limit();
    if bytes.len() as f64 + 8.0 * (nx * ny) as f64 > limit {
        let needed = bytes.len() as f64 + 8.0 * (nx * ny) as f64;
        return Err(crate::input::too_large(path, &format!("{nx} x {ny} points"), needed, limit));
    }
    for (key, l, n) in [("XReal", lx, nx), ("YReal", ly, ny)] {
        let d = l / n as f64;
        if !(super::pixel_in_range(d) && l <= super::MAX_LENGTH) {
            return Err(bad(format!(
                "{key} = {} m over {n} points gives a pixel size of {}: {} (and the extent at most 1e30 m)",
                crate::error::number(l),
                crate::error::number(d),
                super::PIXEL_RANGE
            )));
        }
    }
    let mut z = vec![0.0; nx * ny];
    for (p, b) in bytes[start..].chunks_exact(4).enumerate() {
        let (ix, iy) = (p % nx, p / nx);
        z[ix * ny + iy] = f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64 * fz;
    }
    let mut t = Topography::new(nx, ny, lx / nx as f64, ly / ny as f64, z).map_err(|e| bad(e.to_string()))?;
    t.x0 = real("XOffset", 0.0)? * fxy;
    t.y0 = real("YOffset", 0.0)? * fxy;
    Ok(t)
}

/// The bytes of a GSF file holding `t` (units m; heights rounded to float32, the format's type).
pub fn write(t: &Topography) -> Vec<u8> {
    let (lx, ly) = t.physical_size();
    let mut out = format!(
        "{MAGIC}\nXRes = {}\nYRes = {}\nXReal = {lx:e}\nYReal = {ly:e}\nXOffset = {:e}\nYOffset = {:e}\nXYUnits = m\nZUnits = m\nTitle = roughcontact\n",
        t.nx, t.ny, t.x0, t.y0
    )
    .into_bytes();
    let pad = 4 - out.len() % 4;
    out.extend(std::iter::repeat_n(0u8, pad));
    for iy in 0..t.ny {
        for ix in 0..t.nx {
            out.extend_from_slice(&(t.at(ix, iy) as f32).to_le_bytes());
        }
    }
    out
}
