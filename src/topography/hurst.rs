//! Hurst exponent H of a self-affine surface and its fractal dimension D = 3 - H, two ways:
//!
//! - from the isotropic PSD, C(q) ∝ q^(-2(1+H)) over the self-affine range (Persson et al.
//!   2005, "On the nature of surface roughness with application to contact mechanics, sealing,
//!   rubber friction and adhesion", J. Phys.: Condens. Matter 17, R1, eq. 12; Jacobs et al.
//!   2017): ordinary least squares of ln C against ln q, H = -s/2 - 1, the 95 % interval
//!   from the slope's standard error (t quantile; bins treated as independent);
//! - from the height-difference structure function S(τ) = <(z(x+τ) - z(x))²> ∝ τ^(2H),
//!   averaged over all profiles along x and along y (lags on a geometric ladder), H = s/2.
//!
//! Default ranges: the PSD between q = 2π·4/L (a quarter of the shorter side) and half the
//! Nyquist wavevector, π/(2 d); the structure function between 2 pixels and a tenth of the
//! shorter side. Both can be given.

use super::psd::Psd;
use super::Topography;
use crate::fit::line;
use crate::surface::estimate::{geometric_lags, structure_function};
use serde::Serialize;
use std::f64::consts::PI;

/// A Hurst exponent from a fit over a range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HurstFit {
    pub hurst: f64,
    /// 95 % confidence interval of H.
    pub hurst_ci: [f64; 2],
    /// D = 3 - H.
    pub dimension: f64,
    /// The range fitted: wavevectors (1/m) for the PSD, lags (m) for the structure function.
    pub range: [f64; 2],
    pub points: usize,
    pub r2: f64,
    /// Fitted law: prefactor and exponent of C = a q^b (PSD) or S = a τ^b (structure function).
    pub prefactor: f64,
    pub exponent: f64,
}

/// The default PSD fit range of `t`: [8π / min(Lx, Ly), π / (2 max(dx, dy))].
pub fn default_q_range(t: &Topography) -> [f64; 2] {
    let (sx, sy) = t.physical_size();
    [2.0 * PI * 4.0 / sx.min(sy), PI / (2.0 * t.dx.max(t.dy))]
}

fn fit(points: &[(f64, f64)], range: [f64; 2], to_hurst: impl Fn(f64) -> f64) -> Option<HurstFit> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0 >= range[0] && p.0 <= range[1] && p.1 > 0.0)
        .map(|p| (p.0.ln(), p.1.ln()))
        .collect();
    let f = line(&logs)?;
    if logs.len() < 3 {
        return None;
    }
    let half = f.slope_ci95();
    let (a, b) = (to_hurst(f.slope - half), to_hurst(f.slope + half));
    let h = to_hurst(f.slope);
    Some(HurstFit {
        hurst: h,
        hurst_ci: [a.min(b), a.max(b)],
        dimension: 3.0 - h,
        range,
        points: logs.len(),
        r2: f.r2,
        prefactor: f.intercept.exp(),
        exponent: f.slope,
    })
}

/// H from the isotropic PSD over `range` (1/m). None when fewer than 3 bins fall in it.
pub fn from_psd(psd: &Psd, range: [f64; 2]) -> Option<HurstFit> {
    let pts: Vec<(f64, f64)> = psd.q.iter().cloned().zip(psd.c.iter().cloned()).collect();
    fit(&pts, range, |s| -0.5 * s - 1.0)
}

/// S(τ) averaged over the profiles along x and along y, at lags from 1 pixel to half the side.
pub fn structure(t: &Topography) -> Vec<(f64, f64)> {
    let h = t.dx.max(t.dy);
    let (sx, sy) = ((t.nx - 1) as f64 * t.dx, (t.ny - 1) as f64 * t.dy);
    let taus: Vec<f64> = geometric_lags(1, ((0.5 * sx.min(sy)) / h).floor().max(1.0) as usize, 10)
        .into_iter()
        .map(|l| l as f64 * h)
        .collect();
    let mean_over = |d: f64, profiles: &mut dyn Iterator<Item = Vec<f64>>| -> Vec<(f64, f64)> {
        let lags: Vec<usize> = taus.iter().map(|tau| (tau / d).round() as usize).collect();
        let mut acc: Vec<(f64, f64)> = Vec::new();
        let mut count = 0.0;
        for p in profiles {
            let s = structure_function(&p, d, &lags);
            if acc.is_empty() {
                acc = s;
            } else {
                acc.iter_mut().zip(s).for_each(|(a, b)| a.1 += b.1);
            }
            count += 1.0;
        }
        acc.iter().map(|&(tau, s)| (tau, s / count)).collect()
    };
    let sfx = mean_over(t.dx, &mut (0..t.ny).map(|j| (0..t.nx).map(|i| t.at(i, j)).collect()));
    let sfy = mean_over(t.dy, &mut (0..t.nx).map(|i| t.z[i * t.ny..(i + 1) * t.ny].to_vec()));
    // The two directions at the same physical lag (nearest pixel lag each), averaged.
    sfx.iter().zip(&sfy).map(|(a, b)| (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1))).collect()
}

/// The default structure-function range: [2 pixels, a tenth of the shorter side].
pub fn default_tau_range(t: &Topography) -> [f64; 2] {
    let (sx, sy) = ((t.nx - 1) as f64 * t.dx, (t.ny - 1) as f64 * t.dy);
    [2.0 * t.dx.max(t.dy), 0.1 * sx.min(sy)]
}

/// H from the structure function over `range` (m).
pub fn from_structure(sf: &[(f64, f64)], range: [f64; 2]) -> Option<HurstFit> {
    fit(sf, range, |s| 0.5 * s)
}
