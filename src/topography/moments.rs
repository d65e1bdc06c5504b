//! Height moments and the rms slope and curvature of a topography, defined as
//! SurfaceTopography (Pastewka et al., `Sq`, `rms_gradient`, `rms_curvature_from_area`)
//! defines them, so that values compare:
//!
//! ```text
//!     mean = <z>,  Rq = <(z - mean)²>^(1/2),  Ra = <|z - mean|>,
//!     Rsk = <(z - mean)³> / Rq³,  Rku = <(z - mean)⁴> / Rq⁴,
//!     peak = max z - mean,  valley = min z - mean  (over all N = nx ny points);
//!     rms slope = < (Δx z / dx)² + (Δy z / dy)² >^(1/2), forward differences
//!       Δx z = z(i+1, j) - z(i, j), averaged over i < nx - 1, j < ny - 1;
//!     rms curvature = ½ < (δx² z / dx² + δy² z / dy²)² >^(1/2), central second differences
//!       δx² z = z(i+1, j) - 2 z(i, j) + z(i-1, j), averaged over the interior points
//!       (the mean curvature (κ1 + κ2)/2 ≈ ∇²z / 2 in the small-slope approximation).
//! ```
//!
//! Given the heights (no missing points), computes these numbers.

use super::Topography;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Moments {
    pub mean: f64,
    pub rq: f64,
    pub ra: f64,
    pub rsk: f64,
    pub rku: f64,
    pub peak: f64,
    pub valley: f64,
    pub rms_slope: f64,
    pub rms_curvature: f64,
}

/// The moments of `t`. The sums are formed of the deviations scaled by the power of two
/// nearest their largest magnitude (an exact scaling, undone at the end), so that neither z⁴
/// of large heights overflows nor that of tiny ones underflows.
pub fn moments(t: &Topography) -> Moments {
    let m = t.z.len() as f64;
    let mean = match t.z.iter().sum::<f64>() / m {
        v if v.is_finite() => v,
        _ => t.z.iter().map(|v| v / m).sum::<f64>(),
    };
    let k = power_of_two_scale(t.z.iter().fold(0.0f64, |a, v| a.max((v - mean).abs())));
    let (mut s1, mut s2, mut s3, mut s4) = (0.0, 0.0, 0.0, 0.0);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in &t.z {
        let d = (v - mean) / k;
        s1 += d.abs();
        s2 += d * d;
        s3 += d * d * d;
        s4 += d * d * d * d;
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let rq_unit = (s2 / m).sqrt();
    let (rsk, rku) = if rq_unit > 0.0 { (s3 / m / rq_unit.powi(3), s4 / m / rq_unit.powi(4)) } else { (0.0, 0.0) };
    Moments {
        mean,
        rq: rq_unit * k,
        ra: s1 / m * k,
        rsk,
        rku,
        peak: hi - mean,
        valley: lo - mean,
        rms_slope: rms_slope(t),
        rms_curvature: rms_curvature(t),
    }
}

/// The power of two nearest below `magnitude` (1 for 0 or a non-finite value): dividing by
/// it is exact, and brings numbers of that magnitude to [1, 2) before they are squared or
/// raised to the fourth power.
fn power_of_two_scale(magnitude: f64) -> f64 {
    if magnitude > 0.0 && magnitude.is_finite() {
        2f64.powi(magnitude.log2().floor() as i32)
    } else {
        1.0
    }
}

/// < (Δx z/dx)² + (Δy z/dy)² >^(1/2) over i < nx-1, j < ny-1.
pub fn rms_slope(t: &Topography) -> f64 {
    let (nx, ny) = (t.nx, t.ny);
    let mut s = 0.0;
    for i in 0..nx - 1 {
        for j in 0..ny - 1 {
            let gx = (t.at(i + 1, j) - t.at(i, j)) / t.dx;
            let gy = (t.at(i, j + 1) - t.at(i, j)) / t.dy;
            s += gx * gx + gy * gy;
        }
    }
    (s / ((nx - 1) * (ny - 1)) as f64).sqrt()
}

/// ½ < (δx² z/dx² + δy² z/dy²)² >^(1/2) over the interior; 0 for grids without interior.
pub fn rms_curvature(t: &Topography) -> f64 {
    let (nx, ny) = (t.nx, t.ny);
    if nx < 3 || ny < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 1..nx - 1 {
        for j in 1..ny - 1 {
            let cx = (t.at(i + 1, j) - 2.0 * t.at(i, j) + t.at(i - 1, j)) / (t.dx * t.dx);
            let cy = (t.at(i, j + 1) - 2.0 * t.at(i, j) + t.at(i, j - 1)) / (t.dy * t.dy);
            s += (cx + cy) * (cx + cy);
        }
    }
    0.5 * (s / ((nx - 2) * (ny - 2)) as f64).sqrt()
}
