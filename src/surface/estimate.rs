//! Estimating the fractal dimension of a surface from its profiles.
//!
//! Structure function of a profile z(x): S(τ) = < (z(x+τ) - z(x))² > ∝ τ^(2(3-D)) for
//! L_s ≪ τ ≪ L (a profile of a surface of dimension D has dimension D - 1; its Hurst exponent
//! is H = 3 - D). The slope s of ln S against ln τ over a window gives D = 3 - s/2.
//! Lags are taken on a geometric ladder; the fit is ordinary least squares ([`crate::fit::line`]).

/// S(τ_k) at lags τ_k = lag_k · dx for the given integer lags.
pub fn structure_function(profile: &[f64], dx: f64, lags: &[usize]) -> Vec<(f64, f64)> {
    lags.iter()
        .filter(|&&l| l > 0 && l < profile.len())
        .map(|&l| {
            let m = profile.len() - l;
            let s = (0..m).map(|i| (profile[i + l] - profile[i]).powi(2)).sum::<f64>() / m as f64;
            (l as f64 * dx, s)
        })
        .collect()
}

/// Integer lags spaced geometrically from `lo` to `hi` (inclusive), `per_decade` per decade.
pub fn geometric_lags(lo: usize, hi: usize, per_decade: usize) -> Vec<usize> {
    let mut lags = Vec::new();
    let (a, b) = ((lo.max(1)) as f64, hi as f64);
    let count = ((b / a).log10() * per_decade as f64).ceil().max(1.0) as usize;
    for k in 0..=count {
        let l = (a * (b / a).powf(k as f64 / count as f64)).round() as usize;
        if lags.last() != Some(&l) {
            lags.push(l);
        }
    }
    lags
}

/// D from the structure function averaged over several profiles (same sampling `dx`), fitted
/// over lags `lo..=hi` (grid units). Returns None if the fit is impossible.
pub fn dimension_from_profiles(profiles: &[Vec<f64>], dx: f64, lo: usize, hi: usize) -> Option<f64> {
    let lags = geometric_lags(lo, hi, 12);
    let mut acc: Vec<(f64, f64)> = Vec::new();
    for p in profiles {
        let s = structure_function(p, dx, &lags);
        if acc.is_empty() {
            acc = s;
        } else {
            for (a, b) in acc.iter_mut().zip(s) {
                a.1 += b.1;
            }
        }
    }
    let logs: Vec<(f64, f64)> = acc.iter().filter(|p| p.1 > 0.0).map(|p| (p.0.ln(), p.1.ln())).collect();
    crate::fit::line(&logs).map(|f| 3.0 - 0.5 * f.slope)
}
