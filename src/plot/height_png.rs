//! Height maps as PNG: one image pixel per grid point (x to the right, y upwards), viridis
//! colours over [min z, max z], the range and pixel size in PNG text chunks; and an SVG figure
//! (axes, title, colour bar drawn by plotters) that embeds that PNG as its raster, so that a
//! 1024² map is a few MB instead of a million SVG rectangles.

use super::png_map::{encode_rgb, viridis};
use crate::error::{Error, Result};

fn png_err(e: impl std::fmt::Display) -> Error {
    Error::Other(format!("PNG encoding failed: {e}"))
}

/// RGB rows of the height map `z[i * ny + j]` (top row = largest y); NaN is drawn grey.
fn raster(z: &[f64], nx: usize, ny: usize) -> (Vec<u8>, f64, f64) {
    let lo = z.iter().cloned().filter(|v| v.is_finite()).fold(f64::INFINITY, f64::min);
    let hi = z.iter().cloned().filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut rgb = Vec::with_capacity(nx * ny * 3);
    for row in 0..ny {
        let j = ny - 1 - row;
        for i in 0..nx {
            let v = z[i * ny + j];
            let c = if v.is_finite() { viridis((v - lo) / span) } else { [128; 3] };
            rgb.extend_from_slice(&c);
        }
    }
    (rgb, lo, hi)
}

/// PNG bytes of the height map `z[i * ny + j]` with pixel size dx × dy (m).
pub fn height_png(z: &[f64], nx: usize, ny: usize, dx: f64, dy: f64) -> Result<Vec<u8>> {
    let (rgb, lo, hi) = raster(z, nx, ny);
    // Pixel aspect ratio for non-square pixels (pixels per unit inversely to their size).
    let (px, py) = (1.0 / dx, 1.0 / dy);
    let s = 1e6 / px.max(py);
    let ppu = ((px * s).round().max(1.0) as u32, (py * s).round().max(1.0) as u32);
    let texts = [
        ("Title", "roughcontact height map (viridis, low to high)".to_string()),
        ("z range (m)", format!("{lo:e} {hi:e}")),
        ("pixel size (m)", format!("{dx:e} {dy:e}")),
    ];
    encode_rgb(&rgb, nx, ny, &texts, Some(ppu)).map_err(png_err)
}

/// Standard base64 (RFC 4648) of `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}
