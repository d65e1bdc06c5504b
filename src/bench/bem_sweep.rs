//! Iterations per load step against the contact fraction A_c/A_0 of the half-space solver's
//! constrained CG ([`crate::bem::cg`], without restarts) beside the earlier Polonsky-Keer CG with
//! restarts ([`crate::bem::polonsky_keer`]), on the same arrays and δ schedule.
//!
//! Surfaces: an isotropic spectral one (H = 0.8, λ_r = L/4, λ_s = 8 h) and the thesis's W-M
//! surface (D = 2.6, M = 10, G = 1.36e-11 m), each periodic and free, displacement control at
//! a relative CG tolerance of 1e-10. The δ schedule runs through the bearing-area quantiles of
//! the separation (0.2 % to 90 % of the points below δ), then towards full contact: for a
//! periodic grid up to 0.2 % below the mean separation (where A_c → A_0), for a free patch up
//! to 4 × the largest separation. Rows: one per step and method, `parameter` the contact
//! fraction reached, `evaluations` the CG iterations (FFT products of the search direction),
//! `seconds` the step's wall time and `error` |P/P_other - 1|, the force against the other
//! method's at the same δ (both stop at the same residual, so this is the answers' agreement).
//!
//! And the thesis-bem case of issue 29: W-M D = 2.6, M = 10 on 513², free, 20 steps to
//! δ = 10 nm (quick: 129²), both methods, the totals.
//!
//! `quick`: 128² only. Full: 512² and 1024².

use super::{BenchRow, SWEEP_PREFIX};
use crate::bem::solver::surface_problem;
use crate::bem::{Boundary, CgSettings, CgState, Control, Method};
use crate::error::Result;
use crate::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind, WmParams};
use std::time::Instant;

const E_STAR: f64 = 2.2e11;
const TOLERANCE: f64 = 1e-10;
const METHODS: [(Method, &str); 2] =
    [(Method::Bugnicourt, "cg-bugnicourt"), (Method::PolonskyKeer, "cg-polonsky-keer")];

fn settings() -> CgSettings {
    CgSettings { tolerance: TOLERANCE, max_iterations: 100_000, hardness: f64::INFINITY }
}

/// All rows: the sweeps, then the thesis case.
pub fn rows(quick: bool) -> Result<Vec<BenchRow>> {
    let grids: &[usize] = if quick { &[128] } else { &[512, 1024] };
    let mut rows = Vec::new();
    for &g in grids {
        for (name, kind) in surfaces(g) {
            for boundary in [Boundary::Periodic, Boundary::Free] {
                // Periodic: g² distinct points of a (g+1)-point map; free: a g-point map.
                let n = if boundary == Boundary::Periodic { g + 1 } else { g };
                let map = HeightMap::generate(&kind, n)?;
                rows.extend(sweep(&map, boundary, &format!("{name}, {boundary:?}, {g}²"))?);
            }
        }
    }
    rows.extend(thesis_case(if quick { 129 } else { 513 })?);
    Ok(rows)
}

fn surfaces(g: usize) -> Vec<(&'static str, SurfaceKind)> {
    let length = 1e-4;
    let spectral = SpectralParams {
        hurst: 0.8,
        length,
        rolloff: 0.25 * length,
        cutoff: 8.0 * length / g as f64,
        amplitude: SpectralAmplitude::Rq(1e-7),
        seed: 1,
    };
    let wm = WmParams { fractal_dimension: 2.6, ridges: 10, seed: 1, ..WmParams::default() };
    vec![("spectral H=0.8", SurfaceKind::Spectral(spectral)), ("W-M D=2.6 M=10", SurfaceKind::Wm(wm))]
}

/// The δ schedule of the module doc for separations `s`.
fn schedule(s: &[f64], boundary: Boundary) -> Vec<f64> {
    let mut sorted = s.to_vec();
    sorted.sort_by(f64::total_cmp);
    let q = |b: f64| sorted[((b * sorted.len() as f64) as usize).min(sorted.len() - 1)];
    let mut d: Vec<f64> = [0.002, 0.01, 0.05, 0.15, 0.3, 0.5, 0.7, 0.9].iter().map(|&b| q(b)).collect();
    match boundary {
        Boundary::Periodic => {
            let full = s.iter().sum::<f64>() / s.len() as f64;
            d.retain(|&x| x < 0.9 * full);
            d.extend([0.9, 0.97, 0.99, 0.998].iter().map(|c| c * full));
        }
        Boundary::Free => {
            let top = sorted[sorted.len() - 1];
            d.extend([1.0, 2.0, 4.0].iter().map(|c| c * top));
        }
    }
    d.retain(|&x| x > 0.0);
    d.dedup();
    d
}

/// Both methods through one schedule: rows per step.
fn sweep(map: &HeightMap, boundary: Boundary, label: &str) -> Result<Vec<BenchRow>> {
    let mut problem = surface_problem(map, boundary, E_STAR)?;
    let deltas = schedule(&problem.separation, boundary);
    let mut runs = Vec::new();
    for (method, _) in METHODS {
        let mut state = CgState::new(problem.cells());
        let mut steps = Vec::new();
        for &d in &deltas {
            let start = Instant::now();
            let s = problem.step_with(method, Control::Approach(d), &settings(), &mut state)?;
            steps.push((s, start.elapsed().as_secs_f64()));
        }
        runs.push(steps);
    }
    let mut rows = Vec::new();
    for (k, (_, name)) in METHODS.iter().enumerate() {
        for (j, (s, seconds)) in runs[k].iter().enumerate() {
            let other = runs[1 - k][j].0.force;
            rows.push(BenchRow {
                case: format!("iterations per step against A_c/A_0, {label}, tol 1e-10: |P/P_other method - 1|"),
                method: name.to_string(),
                parameter: format!("{SWEEP_PREFIX}A_c/A_0={:.4}", s.contact_fraction),
                error: (s.force / other - 1.0).abs(),
                seconds: *seconds,
                seconds_spread: 0.0,
                evaluations: Some(s.iterations as u64),
                peak_memory_bytes: None,
            });
        }
    }
    Ok(rows)
}

/// The thesis-bem case: W-M D = 2.6, M = 10, free, 20 steps to 10 nm; totals per method.
fn thesis_case(n: usize) -> Result<Vec<BenchRow>> {
    let wm = WmParams { fractal_dimension: 2.6, ridges: 10, seed: 1, ..WmParams::default() };
    let map = HeightMap::generate(&SurfaceKind::Wm(wm), n)?;
    // The default material: E = 200 GPa, ν = 0.3.
    let e_star = 200e9 / (1.0 - 0.3 * 0.3);
    let deltas: Vec<f64> = (1..=20).map(|k| 1e-8 * k as f64 / 20.0).collect();
    let mut out = Vec::new();
    for (method, _) in METHODS {
        let mut problem = surface_problem(&map, Boundary::Free, e_star)?;
        let controls: Vec<Control> = deltas.iter().map(|&d| Control::Approach(d)).collect();
        let start = Instant::now();
        let (steps, _) = problem.run_with(method, &controls, &settings())?;
        out.push((steps, start.elapsed().as_secs_f64()));
    }
    let mut rows = Vec::new();
    for (k, (_, name)) in METHODS.iter().enumerate() {
        let (steps, seconds) = &out[k];
        let last = steps[steps.len() - 1];
        let other = out[1 - k].0[steps.len() - 1].force;
        rows.push(BenchRow {
            case: format!(
                "W-M D=2.6 M=10, free, {n}², 20 steps to δ = 10 nm (A_c/A_0 = {:.3} at δ_max), tol 1e-10: |P/P_other method - 1| at δ_max; seconds for all steps",
                last.contact_fraction
            ),
            method: name.to_string(),
            parameter: format!("{SWEEP_PREFIX}grid={n}"),
            error: (last.force / other - 1.0).abs(),
            seconds: *seconds,
            seconds_spread: 0.0,
            evaluations: Some(steps.iter().map(|s| s.iterations as u64).sum()),
            peak_memory_bytes: None,
        });
    }
    Ok(rows)
}
