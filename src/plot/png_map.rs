//! Heat maps of large grids as PNG (a 1024² SVG would be tens of MB): one pixel per grid cell
//! (block means above 1024 cells per side, integer magnification below 256), the viridis
//! colour map, and a colour bar on the right. The title, unit and value range are stored as
//! PNG text chunks (Title, Unit, Min, Max), there being no font rasteriser here.
//! Written atomically through [`crate::report::write_atomic`]. [`encode_rgb`] and [`viridis`]
//! are the one PNG encoder and colour map of both map writers (also [`super::height_png`]).

use crate::error::{Error, Result};
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;

const MAX_SIDE: usize = 1024;
const MIN_SIDE: usize = 256;
const BAR: usize = 24;
const GAP: usize = 8;

/// Write `values` (nx rows × ny columns, row-major, row 0 at the top) as a PNG heat map.
/// Non-finite values are drawn white and left out of the range.
pub fn heat_map_png(path: &Path, nx: usize, ny: usize, values: &[f64], title: &str, unit: &str) -> Result<()> {
    if nx == 0 || ny == 0 || values.len() != nx * ny {
        return Err(Error::param("heat map", values.len(), &format!("needs {nx} x {ny} values")));
    }
    let (img, w, h) = raster(nx, ny, values);
    let (lo, hi) = range(values);
    let texts = [
        ("Title", title.to_string()),
        ("Unit", unit.to_string()),
        ("Min", format!("{lo:e}")),
        ("Max", format!("{hi:e}")),
    ];
    let bytes = encode_rgb(&img, w, h, &texts, None)
        .map_err(|e| Error::Other(format!("PNG encoding of {}: {e}", path.display())))?;
    crate::report::write_atomic(path, &bytes)
}

/// The viridis colour of t ∈ [0, 1] (clamped), the one colour map of every PNG map.
pub fn viridis(t: f64) -> [u8; 3] {
    let c = ViridisRGB::get_color(t.clamp(0.0, 1.0));
    [c.0, c.1, c.2]
}

/// PNG bytes of an 8-bit RGB image (w × h, row-major from the top) with text chunks and an
/// optional pixel aspect (pixels per unit along x and y): the one PNG encoder of the map
/// writers (this file's heat maps and [`super::height_png`]).
pub fn encode_rgb(
    rgb: &[u8],
    w: usize,
    h: usize,
    texts: &[(&str, String)],
    pixels_per_unit: Option<(u32, u32)>,
) -> std::result::Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w as u32, h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        if let Some((xppu, yppu)) = pixels_per_unit {
            enc.set_pixel_dims(Some(png::PixelDimensions { xppu, yppu, unit: png::Unit::Unspecified }));
        }
        for (key, value) in texts {
            enc.add_text_chunk(key.to_string(), value.clone())?;
        }
        let mut wr = enc.write_header()?;
        wr.write_image_data(rgb)?;
        wr.finish()?;
    }
    Ok(bytes)
}

fn range(values: &[f64]) -> (f64, f64) {
    let finite = values.iter().filter(|v| v.is_finite());
    let lo = finite.clone().cloned().fold(f64::INFINITY, f64::min);
    let hi = finite.cloned().fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() {
        (lo, hi)
    } else {
        (0.0, 0.0)
    }
}

/// RGB pixels (w × h) of the map and its colour bar.
fn raster(nx: usize, ny: usize, values: &[f64]) -> (Vec<u8>, usize, usize) {
    let side = nx.max(ny);
    let (block, zoom) = if side > MAX_SIDE { (side.div_ceil(MAX_SIDE), 1) } else { (1, (MIN_SIDE / side).max(1)) };
    let (rows, cols) = (nx.div_ceil(block) * zoom, ny.div_ceil(block) * zoom);
    let (w, h) = (cols + GAP + BAR, rows);
    let (lo, hi) = range(values);
    let span = if hi > lo { hi - lo } else { 1.0 };
    let colour = |v: f64| -> [u8; 3] {
        if !v.is_finite() {
            return [255, 255, 255];
        }
        viridis((v - lo) / span)
    };
    let mut img = vec![255u8; w * h * 3];
    for r in 0..rows {
        let bi = r / zoom * block;
        for c in 0..cols {
            let bj = c / zoom * block;
            let (mut sum, mut count) = (0.0, 0usize);
            for i in bi..(bi + block).min(nx) {
                for j in bj..(bj + block).min(ny) {
                    let v = values[i * ny + j];
                    if v.is_finite() {
                        sum += v;
                        count += 1;
                    }
                }
            }
            let v = if count > 0 { sum / count as f64 } else { f64::NAN };
            img[(r * w + c) * 3..(r * w + c) * 3 + 3].copy_from_slice(&colour(v));
        }
        let bar = colour(hi - span * r as f64 / (rows.max(2) - 1) as f64);
        for c in cols + GAP..w {
            img[(r * w + c) * 3..(r * w + c) * 3 + 3].copy_from_slice(&bar);
        }
    }
    (img, w, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_a_readable_png_with_range_chunks() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("map.png");
        let values: Vec<f64> = (0..30 * 20).map(|k| k as f64).collect();
        heat_map_png(&path, 30, 20, &values, "pressure", "Pa").unwrap();
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let reader = dec.read_info().unwrap();
        let info = reader.info();
        // 30 rows magnified 8× (256 / 30), 20 columns likewise, plus the colour bar.
        assert_eq!(info.height, 240);
        assert_eq!(info.width, 160 + (GAP + BAR) as u32);
        let max = info.uncompressed_latin1_text.iter().find(|t| t.keyword == "Max").unwrap();
        assert_eq!(max.text, format!("{:e}", 599.0));
        assert!(heat_map_png(&path, 3, 3, &values, "t", "u").is_err());
    }
}
