//! Which reader a file needs: by `--format`, else by its first bytes (a zip archive is X3P, the
//! GSF magic line is GSF), else by its extension (`.x3p`, `.gsf`, `.xyz`; `.csv` with three
//! columns or an `x,y,z` header is an x y z table), else a height matrix.

use super::units::{length_factor, KNOWN};
use super::{gsf, matrix, x3p, xyz, Topography};
use crate::error::{Error, Result};
use serde::Serialize;
use std::path::Path;

/// A topography file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    X3p,
    Gsf,
    Matrix,
    Xyz,
}

impl Format {
    pub fn parse(s: &str) -> Result<Format> {
        match s.to_lowercase().as_str() {
            "x3p" => Ok(Format::X3p),
            "gsf" => Ok(Format::Gsf),
            "matrix" | "txt" | "asc" => Ok(Format::Matrix),
            "xyz" | "csv" => Ok(Format::Xyz),
            _ => Err(Error::param("format", s, "a topography format is one of x3p, gsf, matrix, xyz")),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Format::X3p => "x3p",
            Format::Gsf => "gsf",
            Format::Matrix => "matrix",
            Format::Xyz => "xyz",
        }
    }
    /// File extension of the format's writer.
    pub fn extension(self) -> &'static str {
        match self {
            Format::X3p => "x3p",
            Format::Gsf => "gsf",
            Format::Matrix => "txt",
            Format::Xyz => "csv",
        }
    }
}

/// How to read a file: the format (detected when None) and what formats without them lack.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    pub format: Option<Format>,
    /// Pixel size (dx, dy) in metres, for matrices without a size header.
    pub pixel_size: Option<(f64, f64)>,
    /// Unit of the numbers in the file where the format has none (`m`, `µm`, `nm`, ...).
    pub unit: Option<String>,
}

/// Guess the format from the first bytes and the extension.
pub fn detect(path: &Path) -> Result<Format> {
    use std::io::Read;
    // Before opening: a FIFO would block the open, a device would be read.
    crate::input::require_regular(path, "cannot read surface file")?;
    let mut head = vec![0u8; 512];
    let mut f = std::fs::File::open(path).map_err(|e| Error::io("cannot read surface file", path, e))?;
    let k = f.read(&mut head).map_err(|e| Error::io("cannot read surface file", path, e))?;
    head.truncate(k);
    if head.starts_with(b"PK\x03\x04") || head.starts_with(b"PK\x05\x06") {
        return Ok(Format::X3p);
    }
    if head.starts_with(b"Gwyddion Simple Field") {
        return Ok(Format::Gsf);
    }
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_lowercase();
    match ext.as_str() {
        "x3p" => return Ok(Format::X3p),
        "gsf" => return Ok(Format::Gsf),
        "xyz" => return Ok(Format::Xyz),
        _ => {}
    }
    let text = String::from_utf8_lossy(&head);
    let first = text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#')).unwrap_or("");
    let fields: Vec<&str> =
        first.split(|c: char| c.is_whitespace() || c == ',' || c == ';').filter(|s| !s.is_empty()).collect();
    let named_xyz = fields.iter().map(|s| s.trim_matches('"').to_lowercase()).collect::<Vec<_>>() == ["x", "y", "z"];
    if named_xyz || (ext == "csv" && fields.len() == 3) {
        Ok(Format::Xyz)
    } else {
        Ok(Format::Matrix)
    }
}

/// A topography read from a file, with what was read and how.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub topography: Topography,
    pub format: Format,
}

/// Read `path` in SI units.
pub fn read(path: &Path, opts: &ReadOptions) -> Result<Loaded> {
    let unit = match &opts.unit {
        Some(u) => {
            Some(length_factor(u).ok_or_else(|| Error::param("unit", u, &format!("not a length unit ({KNOWN})")))?)
        }
        None => None,
    };
    crate::input::require_regular(path, "cannot read surface file")?;
    let format = match opts.format {
        Some(f) => f,
        None => detect(path)?,
    };
    let topography = match format {
        Format::X3p => x3p::read(path)?,
        Format::Gsf => gsf::read(path, unit)?,
        Format::Matrix => matrix::read(path, matrix::Given { pixel_size: opts.pixel_size, unit })?,
        Format::Xyz => xyz::read(path, unit)?,
    };
    Ok(Loaded { topography, format })
}

/// The bytes of `t` in `format`.
pub fn write(t: &Topography, format: Format) -> Result<Vec<u8>> {
    Ok(match format {
        Format::X3p => x3p::write(t)?,
        Format::Gsf => gsf::write(t),
        Format::Matrix => matrix::write(t),
        Format::Xyz => xyz::write(t),
    })
}
