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
//! For the periodic arrays, the same forces in load control against Tamaas
//! ([`super::bem_tamaas`]: time per step).
//!
//! And the thesis-bem case of issue 29: W-M D = 2.6, M = 10 on 513², free, 20 steps to
//! δ = 10 nm (quick: 129²), both methods run alternately (twice each in the full bench), the
//! totals and the fastest time.
//!
//! `quick`: 128² only. Full: 512² and 1024².

use super::{BenchRow, SWEEP_PREFIX};
use crate::bem::drivers::Problem;
use crate::bem::solver::surface_problem;
use crate::bem::{Boundary, CgSettings, CgState, Control, Method};
use crate::error::Result;
use crate::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind, WmParams};
use std::time::Instant;

const E_STAR: f64 = 2.2e11;
const TOLERANCE: f64 = 1e-10;
/// Alternating runs of each method on the thesis case (full bench).
const THESIS_REPEATS: usize = 2;
const METHODS: [(Method, &str); 2] =
    [(Method::Bugnicourt, "cg-bugnicourt"), (Method::PolonskyKeer, "cg-polonsky-keer")];

fn settings() -> CgSettings {
    CgSettings { tolerance: TOLERANCE, max_iterations: 100_000, hardness: f64::INFINITY }
}

/// All rows: the thesis case, then the sweeps.
pub fn rows(quick: bool) -> Result<Vec<BenchRow>> {
    let mut rows = if quick { thesis_case(129, 1)? } else { thesis_case(513, THESIS_REPEATS)? };
    rows.extend(sweeps(if quick { &[128] } else { &[512, 1024] })?);
    Ok(rows)
}

/// The sweeps of the module doc on g × g cells for each g of `grids` (both surfaces, periodic
/// and free, with the Tamaas rows of the periodic ones).
pub fn sweeps(grids: &[usize]) -> Result<Vec<BenchRow>> {
    let mut rows = Vec::new();
    for &g in grids {
        for (name, kind) in surfaces(g) {
            for boundary in [Boundary::Periodic, Boundary::Free] {
                // g × g cells: a free problem takes every node; a periodic one the distinct
                // samples of one period (all of an open spectral map, the first g of a closed
                // W-M map of g + 1 nodes).
                let closed = matches!(kind, SurfaceKind::Wm(_));
                let n = if boundary == Boundary::Periodic && closed { g + 1 } else { g };
                let map = HeightMap::generate(&kind, n)?;
                let label = format!("{name}, {boundary:?}, {g}²");
                let mut problem = surface_problem(&map, boundary, E_STAR)?;
                debug_assert_eq!(problem.cells(), g * g);
                let (r, loads) = sweep(&mut problem, &label, f64::INFINITY)?;
                rows.extend(r);
                if boundary == Boundary::Periodic {
                    rows.extend(super::bem_tamaas::rows(&mut problem, E_STAR, &loads, TOLERANCE, &label)?);
                }
            }
        }
    }
    Ok(rows)
}

/// One sweep of [`sweeps`] alone: surface `surface` (0 spectral, 1 W-M) on g × g cells with
/// `boundary`; the restarted CG stops starting steps once its steps have taken `old_budget`
/// seconds (its later rows are absent); for a periodic case, the Tamaas rows at the loads of
/// the steps numbered in `tamaas_steps` (all when empty, none when `None`).
pub fn sweep_case(
    g: usize,
    surface: usize,
    boundary: Boundary,
    old_budget: f64,
    tamaas_steps: Option<&[usize]>,
) -> Result<Vec<BenchRow>> {
    let (name, kind) = surfaces(g).swap_remove(surface.min(1));
    let closed = matches!(kind, SurfaceKind::Wm(_));
    let n = if boundary == Boundary::Periodic && closed { g + 1 } else { g };
    let map = HeightMap::generate(&kind, n)?;
    let label = format!("{name}, {boundary:?}, {g}²");
    let mut problem = surface_problem(&map, boundary, E_STAR)?;
    let (mut rows, loads) = sweep(&mut problem, &label, old_budget)?;
    if let (Boundary::Periodic, Some(steps)) = (boundary, tamaas_steps) {
        let loads: Vec<f64> =
            if steps.is_empty() { loads } else { steps.iter().filter_map(|&k| loads.get(k).copied()).collect() };
        rows.extend(super::bem_tamaas::rows(&mut problem, E_STAR, &loads, TOLERANCE, &label)?);
    }
    Ok(rows)
}

/// The two surfaces of the sweeps for a g × g grid: (label, kind), spectral then W-M.
pub fn surfaces(g: usize) -> Vec<(&'static str, SurfaceKind)> {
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
pub fn schedule(s: &[f64], boundary: Boundary) -> Vec<f64> {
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

/// Both methods through one schedule: rows per step, and the forces of this CG's steps.
/// The restarted CG starts no step once its steps have taken `old_budget` seconds.
fn sweep(problem: &mut Problem, label: &str, old_budget: f64) -> Result<(Vec<BenchRow>, Vec<f64>)> {
    let deltas = schedule(&problem.separation, problem.boundary);
    let mut runs = Vec::new();
    for (method, _) in METHODS {
        // The drivers' warm start: the secant prediction along the branch (this CG only).
        let mut state = CgState::new(problem.cells());
        state.follow_branch();
        let mut steps = Vec::new();
        let mut spent = 0.0;
        for &d in &deltas {
            if method == Method::PolonskyKeer && spent >= old_budget {
                eprintln!("bench bem: {label} {method:?}: budget of {old_budget} s spent, later steps not run");
                break;
            }
            let start = Instant::now();
            let s = problem.step_with(method, Control::Approach(d), &settings(), &mut state)?;
            let seconds = start.elapsed().as_secs_f64();
            eprintln!(
                "bench bem: {label} {method:?} δ {d:.4e}: A_c/A_0 {:.4}, {} iterations, {seconds:.2} s",
                s.contact_fraction, s.iterations
            );
            spent += seconds;
            steps.push((s, seconds));
        }
        runs.push(steps);
    }
    let mut rows = Vec::new();
    for (k, (_, name)) in METHODS.iter().enumerate() {
        for (j, (s, seconds)) in runs[k].iter().enumerate() {
            let other = runs[1 - k].get(j).map_or(f64::NAN, |o| o.0.force);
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
    let loads = runs[0].iter().map(|(s, _)| s.force).collect();
    Ok((rows, loads))
}

/// The thesis-bem case: W-M D = 2.6, M = 10, free, 20 steps to 10 nm; totals per method. The
/// two methods run alternately, `THESIS_REPEATS` times each (once when quick), so that both
/// see the same machine load; `seconds` is the fastest run, `seconds_spread` max - min, and each
/// run's time and the load average (/proc/loadavg) go to stderr.
pub fn thesis_case(n: usize, repeats: usize) -> Result<Vec<BenchRow>> {
    let wm = WmParams { fractal_dimension: 2.6, ridges: 10, seed: 1, ..WmParams::default() };
    let map = HeightMap::generate(&SurfaceKind::Wm(wm), n)?;
    // The default material: E = 200 GPa, ν = 0.3.
    let e_star = 200e9 / (1.0 - 0.3 * 0.3);
    let deltas: Vec<f64> = (1..=20).map(|k| 1e-8 * k as f64 / 20.0).collect();
    let controls: Vec<Control> = deltas.iter().map(|&d| Control::Approach(d)).collect();
    let mut out: Vec<(Vec<crate::bem::BemStep>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); METHODS.len()];
    for rep in 0..repeats.max(1) {
        for (k, (method, name)) in METHODS.iter().enumerate() {
            let start = Instant::now();
            let mut problem = surface_problem(&map, Boundary::Free, e_star)?;
            let (steps, _) = problem.run_with(*method, &controls, &settings())?;
            let seconds = start.elapsed().as_secs_f64();
            let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
            let total: usize = steps.iter().map(|s| s.iterations).sum();
            eprintln!(
                "bench bem: thesis case {n}² run {} {name}: {total} iterations, {seconds:.2} s, load average {}",
                rep + 1,
                load.split_whitespace().take(3).collect::<Vec<_>>().join(" ")
            );
            out[k].0 = steps;
            out[k].1.push(seconds);
        }
    }
    let mut rows = Vec::new();
    for (k, (_, name)) in METHODS.iter().enumerate() {
        let (steps, times) = &out[k];
        let last = steps[steps.len() - 1];
        let other = out[1 - k].0[steps.len() - 1].force;
        let fastest = times.iter().cloned().fold(f64::INFINITY, f64::min);
        let slowest = times.iter().cloned().fold(0.0, f64::max);
        rows.push(BenchRow {
            case: format!(
                "W-M D=2.6 M=10, free, {n}², 20 steps to δ = 10 nm (A_c/A_0 = {:.3} at δ_max), tol 1e-10: |P/P_other method - 1| at δ_max; seconds for all steps, fastest of {} alternating runs",
                last.contact_fraction,
                times.len()
            ),
            method: name.to_string(),
            parameter: format!("{SWEEP_PREFIX}grid={n}"),
            error: (last.force / other - 1.0).abs(),
            seconds: fastest,
            seconds_spread: slowest - fastest,
            evaluations: Some(steps.iter().map(|s| s.iterations as u64).sum()),
            peak_memory_bytes: None,
        });
    }
    Ok(rows)
}
