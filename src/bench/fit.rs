//! Cost of the force-curve fit ([`crate::fit::analyse()`], automatic window, two-segment
//! piecewise law) against the number of rows: a noisy pure power law P* = k δ*^n e^{σε}
//! (k = 2.7927, n = 1.5372, σ = 2 %), δ* uniform in steps. Each row: rows, seconds, and the error
//! |n - 1.5372| of the fitted exponent (the statistical error, ~σ/√rows; not a timing test).

use super::{peak_rss_bytes, time_it, BenchRow};
use crate::fit::{analyse, FitOptions};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// The noisy curve of `rows` points.
pub fn noisy_curve(rows: usize, seed: u64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut unit = move || ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64);
    (1..=rows)
        .map(|i| {
            let x = 1e-2 * i as f64 / rows as f64;
            let e = (-2.0 * unit().ln()).sqrt() * (2.0 * std::f64::consts::PI * unit()).cos();
            (x, 2.7927 * x.powf(1.5372) * (0.02 * e).exp())
        })
        .collect()
}

/// One row per curve length (quick: up to 1e5 rows; full: up to 1e6).
pub fn rows(quick: bool) -> Vec<BenchRow> {
    let sizes: &[usize] = if quick { &[1_000, 10_000, 100_000] } else { &[1_000, 10_000, 100_000, 1_000_000] };
    sizes
        .iter()
        .map(|&m| {
            let curve = noisy_curve(m, 1);
            let (seconds, spread, fit) = time_it(1, || analyse(&curve, &FitOptions::default()));
            let error = fit.map_or(f64::NAN, |r| (r.n - 1.5372).abs());
            BenchRow {
                case: format!("fit of a noisy power law (2 %), {m} rows (error: |n - 1.5372|)"),
                method: "analyse: auto window, piecewise 2 segments".into(),
                parameter: format!("rows={m}"),
                error,
                seconds,
                seconds_spread: spread,
                evaluations: Some(m as u64),
                peak_memory_bytes: peak_rss_bytes(),
            }
        })
        .collect()
}
