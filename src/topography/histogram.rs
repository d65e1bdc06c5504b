//! Height histogram: `bins` equal bins over [min z, max z]; counts and the probability density
//! p = count / (N · width), so that Σ p · width = 1.

use serde::Serialize;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Histogram {
    /// Bin centres (m).
    pub z: Vec<f64>,
    pub count: Vec<usize>,
    /// Probability density (1/m).
    pub density: Vec<f64>,
    pub width: f64,
}

/// Histogram of the finite values of `z` in `bins` ≥ 1 bins.
pub fn histogram(z: &[f64], bins: usize) -> Histogram {
    let bins = bins.max(1);
    let finite = || z.iter().cloned().filter(|v| v.is_finite());
    let lo = finite().fold(f64::INFINITY, f64::min);
    let hi = finite().fold(f64::NEG_INFINITY, f64::max);
    let n = finite().count();
    if n == 0 {
        return Histogram { z: vec![], count: vec![], density: vec![], width: 0.0 };
    }
    let width = if hi > lo { (hi - lo) / bins as f64 } else { 1.0 };
    let mut count = vec![0usize; bins];
    for v in finite() {
        let k = (((v - lo) / width) as usize).min(bins - 1);
        count[k] += 1;
    }
    Histogram {
        z: (0..bins).map(|k| lo + (k as f64 + 0.5) * width).collect(),
        density: count.iter().map(|&c| c as f64 / (n as f64 * width)).collect(),
        count,
        width,
    }
}
