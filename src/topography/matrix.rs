//! Plain height matrices, as instruments and Gwyddion export them: one row of the text per y
//! line, one column per x point, numbers separated by white space, commas or semicolons, `NaN`
//! (or `nan`, `-`) for a missing point. A `#` header is read when present (Gwyddion's ASCII
//! export): `# Width: 10.00 µm` and `# Height: 10.00 µm` give the extent Lx = nx dx,
//! Ly = ny dy; `# Value units: m` the height unit. Without them, the pixel size and the unit
//! are given by the caller (`--pixel-size`, `--unit`). A header field given twice with
//! different values is an error naming both lines, and a `# Key: value` line with any other key
//! is an error naming the line (a free comment is a `#` line without `:`); `inf` is an error (only the NaN markers
//! mark a missing point); the pixel size must lie in [1e-30, 1e30] m.

use super::units::{length_factor, quantity, KNOWN};
use super::Topography;
use crate::error::{Error, Result};
use std::path::Path;

/// The `# Key: value` header fields a height matrix may carry (Gwyddion's ASCII export).
const FIELDS: &str = "Channel, Width, Height, Value units";

/// What the caller supplies for a file that does not say it itself.
#[derive(Debug, Clone, Copy, Default)]
pub struct Given {
    /// Pixel size (dx, dy) in metres.
    pub pixel_size: Option<(f64, f64)>,
    /// Metres per unit of the numbers in the file (heights, and lateral values without units).
    pub unit: Option<f64>,
}

/// Read a height matrix.
pub fn read(path: &Path, given: Given) -> Result<Topography> {
    // A number of text (at least two bytes with its separator) becomes an f64 twice over
    // (the rows, then the heights): the file is held about 9 times over.
    let text = crate::input::read_text(path, "cannot read surface file", 9.0)?;
    let bad = |line: usize, m: String| Error::Parse { path: path.to_path_buf(), line, message: m };
    let (mut width, mut height, mut zunit) = (None, None, None);
    let mut seen: [Option<(usize, String)>; 3] = [None, None, None];
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() {
            continue;
        }
        if let Some(h) = l.strip_prefix('#') {
            if let Some((key, value)) = h.split_once(':') {
                let shown = key.trim();
                let key = shown.to_lowercase();
                let parse_len = |v: &str| {
                    quantity(v).ok_or_else(|| bad(k + 1, format!("'{}' is not a length ({KNOWN})", v.trim())))
                };
                // A field given twice must say the same both times (which one would be meant?).
                let once = |slot: &mut Option<(usize, String)>| -> Result<()> {
                    match slot {
                        Some((line, v)) if v != value.trim() => Err(bad(
                            k + 1,
                            format!("'# {shown}: {}' contradicts line {line}, '# {shown}: {v}'", value.trim()),
                        )),
                        _ => {
                            *slot = Some((k + 1, value.trim().to_string()));
                            Ok(())
                        }
                    }
                };
                match key.as_str() {
                    "width" => {
                        once(&mut seen[0])?;
                        width = Some((parse_len(value)?, k + 1))
                    }
                    "height" => {
                        once(&mut seen[1])?;
                        height = Some((parse_len(value)?, k + 1))
                    }
                    "value units" => {
                        once(&mut seen[2])?;
                        zunit = Some(length_factor(value).ok_or_else(|| {
                            bad(k + 1, format!("value unit '{}' is not a length ({KNOWN})", value.trim()))
                        })?)
                    }
                    "channel" => {}
                    _ => {
                        return Err(bad(
                            k + 1,
                            format!(
                                "'# {shown}:' is not a header field of a height matrix (known: {FIELDS}); \
                                 a free comment is a '#' line without ':'"
                            ),
                        ))
                    }
                }
            }
            continue;
        }
        let row: Vec<f64> = l
            .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
            .filter(|s| !s.is_empty())
            .map(|s| match s {
                "-" | "nan" | "NaN" | "NAN" => Ok(f64::NAN),
                _ => match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    Ok(_) => Err(bad(
                        k + 1,
                        format!("'{s}' is not a finite height (only NaN, nan or - marks a missing point)"),
                    )),
                    Err(_) => Err(bad(k + 1, format!("'{s}' is not a number"))),
                },
            })
            .collect::<Result<_>>()?;
        if let Some(first) = rows.first() {
            if row.len() != first.len() {
                return Err(bad(k + 1, format!("{} values in this row, {} in the first", row.len(), first.len())));
            }
        }
        rows.push(row);
    }
    let (ny, nx) = (rows.len(), rows.first().map_or(0, |r| r.len()));
    if nx < 2 || ny < 2 {
        return Err(Error::bad_file(path, format!("{nx} x {ny} values: a height matrix needs at least 2 x 2")));
    }
    let unit = given.unit;
    type Header = Option<((f64, Option<f64>), usize)>;
    let lateral = |q: Header, n: usize, given_d: Option<f64>, what: &str| -> Result<f64> {
        let (d, line) = match (q, given_d) {
            (_, Some(d)) => (d, None),
            (Some(((v, Some(_)), line)), None) => (v / n as f64, Some(line)),
            (Some(((v, None), line)), None) => (v * unit.unwrap_or(1.0) / n as f64, Some(line)),
            (None, None) => {
                return Err(Error::bad_file(
                    path,
                    format!("no '# {what}:' header line gives the size: give the pixel size (--pixel-size)"),
                ))
            }
        };
        match line {
            Some(line) if !(super::pixel_in_range(d) && n as f64 * d <= super::MAX_LENGTH) => Err(bad(
                line,
                format!(
                    "'# {what}:' over {n} points gives a pixel size of {} m: {}",
                    crate::error::number(d),
                    super::PIXEL_RANGE
                ),
            )),
            _ => Ok(d),
        }
    };
    let dx = lateral(width, nx, given.pixel_size.map(|p| p.0), "Width")?;
    let dy = lateral(height, ny, given.pixel_size.map(|p| p.1), "Height")?;
    let fz = zunit.or(unit).unwrap_or(1.0);
    let mut z = vec![0.0; nx * ny];
    for (iy, row) in rows.iter().enumerate() {
        for (ix, v) in row.iter().enumerate() {
            z[ix * ny + iy] = v * fz;
        }
    }
    Topography::new(nx, ny, dx, dy, z).map_err(|e| Error::bad_file(path, e.to_string()))
}

/// A height matrix with Gwyddion's header (sizes and heights in metres, shortest round-trip
/// numbers; missing points as NaN).
pub fn write(t: &Topography) -> Vec<u8> {
    let (lx, ly) = t.physical_size();
    let mut out = format!("# Channel: Height\n# Width: {lx:e} m\n# Height: {ly:e} m\n# Value units: m\n").into_bytes();
    let mut buf = ryu::Buffer::new();
    for iy in 0..t.ny {
        for ix in 0..t.nx {
            if ix > 0 {
                out.push(b' ');
            }
            let v = t.at(ix, iy);
            out.extend_from_slice(if v.is_finite() { buf.format_finite(v) } else { "NaN" }.as_bytes());
        }
        out.push(b'\n');
    }
    out
}
