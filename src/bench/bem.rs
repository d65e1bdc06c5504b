//! Work against error of the FFT boundary-element solver.
//!
//! - Periodic, rough: one isotropic spectral surface (H = 0.8, λ_r = L/4, λ_s = 4 h of the
//!   coarsest grid) made on the finest grid and sampled every 2^k points for the coarser ones
//!   (the same surface on every grid), three displacement steps to δ = 1.5 Rq, relative CG
//!   tolerance 1e-10. Rows:
//!   grid, CG iterations (work), seconds per load step, memory (the solver's estimate and the
//!   peak RSS), and |P/P_finest - 1| at δ_max. The time per step should grow like
//!   N² log N × iterations.
//! - Free, Hertz (the test problem of tests/bem_hertz.rs): |P/P_Hertz - 1| per grid.
//! - Plane strain, Westergaard: half-width error against the closed form per grid.
//!
//! `quick`: grids up to 256² (periodic) and 128² (free). Full: periodic 256²-4096² (finest
//! 4096²), free 64²-512².

use super::{peak_rss_bytes, reset_peak_rss, BenchRow};
use crate::bem::drivers::estimate_bytes;
use crate::bem::profile::profile_problem;
use crate::bem::solver::surface_problem;
use crate::bem::{Boundary, CgSettings};
use crate::error::Result;
use crate::reference::{hertz, westergaard};
use crate::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use std::time::Instant;

const E_STAR: f64 = 2.2e11;

/// All rows of the section.
pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let mut rows = periodic(quick)?;
    rows.extend(free(quick)?);
    rows.extend(profile(quick)?);
    rows.extend(super::bem_sweep::rows(quick)?);
    Ok(rows)
}

fn settings(tolerance: f64) -> CgSettings {
    CgSettings { tolerance, max_iterations: 50_000, hardness: f64::INFINITY }
}

/// Every `stride`-th sample of an open periodic map (N divisible by `stride`).
fn subsample(map: &HeightMap, stride: usize) -> HeightMap {
    let n = map.n / stride;
    let mut z = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            z.push(map.at(i * stride, j * stride));
        }
    }
    HeightMap { length: map.length, n, z, source: None, grid: map.grid, periodic: map.periodic }
}

fn periodic(quick: bool) -> Result<Vec<BenchRow>> {
    let grids: &[usize] = if quick { &[64, 128, 256] } else { &[256, 512, 1024, 2048, 4096] };
    let finest = *grids.last().unwrap_or(&64);
    let rq = 1e-7;
    let params = SpectralParams {
        hurst: 0.8,
        length: 1e-4,
        rolloff: 0.25e-4,
        // Four points per shortest wavelength on the coarsest grid.
        cutoff: 4e-4 / grids[0] as f64,
        amplitude: SpectralAmplitude::Rq(rq),
        seed: 1,
    };
    let fine_map = HeightMap::generate(&SurfaceKind::Spectral(params), finest)?;
    let deltas = [0.5 * rq, rq, 1.5 * rq];
    let mut results = Vec::new();
    for &g in grids.iter().rev() {
        let map = subsample(&fine_map, finest / g);
        reset_peak_rss();
        let start = Instant::now();
        let mut problem = surface_problem(&map, Boundary::Periodic, E_STAR)?;
        let (steps, _) = problem.displacement_control(&deltas, &settings(1e-10))?;
        let seconds = start.elapsed().as_secs_f64();
        let iterations: usize = steps.iter().map(|s| s.iterations).sum();
        let last = steps[steps.len() - 1];
        results.push((g, seconds, iterations, last.force, last.contact_fraction, peak_rss_bytes()));
    }
    let reference = results[0].3;
    let mut rows = Vec::new();
    for (g, seconds, iterations, force, fraction, rss) in results.into_iter().rev() {
        rows.push(BenchRow {
            case: format!(
                "periodic spectral H=0.8, 3 steps to δ = 1.5 Rq (A_c/A_0 = {fraction:.3} at δ_max), tol 1e-10: |P/P_{finest}² - 1|; seconds per step; estimate {:.0} MB",
                estimate_bytes(g, g, Boundary::Periodic) as f64 / 1e6
            ),
            method: "bem-periodic".into(),
            parameter: format!("grid={g}"),
            error: (force / reference - 1.0).abs(),
            seconds: seconds / deltas.len() as f64,
            seconds_spread: 0.0,
            evaluations: Some(iterations as u64),
            peak_memory_bytes: rss,
        });
    }
    Ok(rows)
}

fn free(quick: bool) -> Result<Vec<BenchRow>> {
    let grids: &[usize] = if quick { &[32, 64, 128] } else { &[64, 128, 256, 512] };
    let (l, r) = (1e-3, 2e-3);
    let a = 0.25 * l;
    let delta = a * a / r;
    let exact = hertz::force(E_STAR, r, delta);
    let mut rows = Vec::new();
    for &g in grids {
        let map = HeightMap::generate(&SurfaceKind::Paraboloid { radius: r, length: l }, g + 1)?;
        reset_peak_rss();
        let start = Instant::now();
        let mut problem = surface_problem(&map, Boundary::Free, E_STAR)?;
        let (steps, _) = problem.displacement_control(&[delta], &settings(1e-10))?;
        let seconds = start.elapsed().as_secs_f64();
        rows.push(BenchRow {
            case: "free Hertz a = L/4, one step: |P/P_Hertz - 1|".into(),
            method: "bem-free".into(),
            parameter: format!("grid={}", g + 1),
            error: (steps[0].force / exact - 1.0).abs(),
            seconds,
            seconds_spread: 0.0,
            evaluations: Some(steps[0].iterations as u64),
            peak_memory_bytes: peak_rss_bytes(),
        });
    }
    Ok(rows)
}

fn profile(quick: bool) -> Result<Vec<BenchRow>> {
    let grids: &[usize] = if quick { &[1024, 4096] } else { &[1024, 4096, 16384, 65536] };
    let (lambda, amp) = (1e-4, 1e-7);
    let p_star = westergaard::full_contact_pressure(E_STAR, amp, lambda);
    let exact = westergaard::half_width(0.5 * p_star, p_star, lambda);
    let mut rows = Vec::new();
    for &g in grids {
        let z: Vec<f64> = (0..=g).map(|i| amp * (2.0 * std::f64::consts::PI * i as f64 / g as f64).cos()).collect();
        let h = lambda / g as f64;
        let start = Instant::now();
        let mut problem = profile_problem(&z, g, h, Boundary::Periodic, E_STAR, lambda)?;
        let (steps, _) = problem.load_control(&[0.5 * p_star * lambda], &settings(1e-10))?;
        let seconds = start.elapsed().as_secs_f64();
        let a = steps[0].contact_points as f64 * h / 2.0;
        rows.push(BenchRow {
            case: "plane strain Westergaard p̄ = p*/2: |a/a_exact - 1|".into(),
            method: "bem-periodic-2d".into(),
            parameter: format!("grid={g}"),
            error: (a / exact - 1.0).abs(),
            seconds,
            seconds_spread: 0.0,
            evaluations: Some(steps[0].iterations as u64),
            peak_memory_bytes: None,
        });
    }
    Ok(rows)
}
