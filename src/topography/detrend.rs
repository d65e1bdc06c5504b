//! Detrending before analysis: none, the mean height, or the least-squares plane
//! z ≈ a + b x + c y (removes the tilt of a measurement). On a full regular grid with centred
//! indices u = i - (nx-1)/2, v = j - (ny-1)/2 the normal equations decouple:
//! `a = <z>`, `b = Σ u z / Σ u²`, `c = Σ v z / Σ v²` (per pixel; divided by dx, dy for the slopes).

use super::Topography;
use crate::error::{Error, Result};
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Detrend {
    None,
    Mean,
    Plane,
}

impl Detrend {
    pub fn parse(s: &str) -> Result<Detrend> {
        match s {
            "none" => Ok(Detrend::None),
            "mean" => Ok(Detrend::Mean),
            "plane" => Ok(Detrend::Plane),
            _ => Err(Error::param("detrend", s, "detrending is one of none, mean, plane")),
        }
    }
}

/// What was removed: the mean height (m) and the tilt ∂z/∂x, ∂z/∂y of the plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Removed {
    pub mean: f64,
    pub slope_x: f64,
    pub slope_y: f64,
}

/// Detrend `t` in place (no missing points allowed: fill them first).
pub fn apply(t: &mut Topography, how: Detrend) -> Removed {
    let (nx, ny) = (t.nx, t.ny);
    let mean = t.z.iter().sum::<f64>() / t.z.len() as f64;
    let mut removed = Removed { mean: 0.0, slope_x: 0.0, slope_y: 0.0 };
    match how {
        Detrend::None => {}
        Detrend::Mean => {
            t.z.iter_mut().for_each(|v| *v -= mean);
            removed.mean = mean;
        }
        Detrend::Plane => {
            let (cu, cv) = (0.5 * (nx - 1) as f64, 0.5 * (ny - 1) as f64);
            let (mut suz, mut svz) = (0.0, 0.0);
            for i in 0..nx {
                for j in 0..ny {
                    let z = t.z[i * ny + j] - mean;
                    suz += (i as f64 - cu) * z;
                    svz += (j as f64 - cv) * z;
                }
            }
            // Σ u² over the grid = ny Σ_i (i - cu)² = ny nx (nx² - 1) / 12.
            let suu = (ny * nx) as f64 * ((nx * nx) as f64 - 1.0) / 12.0;
            let svv = (nx * ny) as f64 * ((ny * ny) as f64 - 1.0) / 12.0;
            let (b, c) = (suz / suu, svz / svv);
            for i in 0..nx {
                for j in 0..ny {
                    t.z[i * ny + j] -= mean + b * (i as f64 - cu) + c * (j as f64 - cv);
                }
            }
            removed = Removed { mean, slope_x: b / t.dx, slope_y: c / t.dy };
        }
    }
    removed
}
