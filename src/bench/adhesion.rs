//! The adhesive approach-and-retract sweep of the half-space solver ([`crate::bem::adhesive_sweep`],
//! the convex-concave iteration of [`crate::bem::adhesive`] around the constrained CG) on a
//! periodic rough surface: its time against the non-adhesive CG on the same δ list, and against
//! Tamaas's adhesive solver (`PolonskyKeerRey` on the gap with `ExponentialAdhesionFunctional`,
//! the same exponential law φ(g) = -w e^(-g/ρ)) on the same array and δ list.
//!
//! Case, in Tamaas's scaled units (L = 1, E* = 1): an isotropic spectral surface (H = 0.8,
//! λ_r = L/4, λ_s = L/8, Rq = 0.01, seed 5) on 512² periodic cells (quick: 128²), w = 2e-5,
//! ρ = 2e-3 (cohesive length ℓ = E* ρ²/w = 0.2 L), δ_max = 0.01 in 20 steps up and down again
//! (with the out-of-reach start of the sweep: the rows count the states), CG and outer
//! tolerance 1e-10. Our two rows time the median of [`REPS`] runs after a warm-up (spread: max -
//! min), and the time ratio is also given as the median over [`REPS`] interleaved pairs (one
//! adhesive sweep, then one plain), which cancels the machine's drift between the two medians.
//! Rows:
//! - `bem-adhesive`: the whole sweep (approach and retract); `error` the loop mismatch
//!   |P_retract - P_approach| at the lowest δ over max |P|; `evaluations` the CG iterations.
//! - `bem-non-adhesive`: the plain CG on the same δ list (approach then retract order; a δ
//!   below 0, out of contact without adhesion, is solved at δ = 0);
//!   `error` 0 (it is the reference of the time ratio), `evaluations` its CG iterations.
//! - `tamaas-adhesive`: Tamaas on the same δ list (timed inside Python, without start-up;
//!   [`crate::external::tamaas_adhesion`]), on 128² in the full bench beside a `bem-adhesive`
//!   row of the same 128² case: the largest grid on which it finishes within its 30 min
//!   timeout. Out of contact its error measure (relative to the pressure norm, which is only the
//!   law's small tension there) never reaches its tolerance, so every state out of contact, and
//!   the first ones touching in a few cells, run its whole 5000-iteration cap: about 40 of the
//!   75 states, 3-5 s each at 64² and about 64× that at 512² (some 3 h: why the 512² run had not
//!   finished in 20 min). `error` the largest force difference from `bem-adhesive` over max |P|
//!   on the states where Tamaas converges (its error ≤ [`crate::external::tamaas_adhesion::ACCEPT`]); the case names how many did
//!   not and how much of its time they took. Missing when Tamaas is not installed, and in the
//!   quick bench; killed at 30 min.

use super::{time_it, BenchRow, SWEEP_PREFIX};
use crate::bem::adhesive::AdhesiveSettings;
use crate::bem::adhesive_sweep::sweep;
use crate::bem::{AdhesionLaw, Boundary, CgSettings, Control, Problem};
use crate::error::Result;
use crate::external::tamaas_adhesion::{adhesive_sweep, TamaasAdhesiveSettings};
use crate::external::Tamaas;
use crate::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use std::time::Instant;

const WORK: f64 = 2e-5;
const RANGE: f64 = 2e-3;
const DELTA_MAX: f64 = 0.01;
const STEPS: usize = 20;
const TOLERANCE: f64 = 1e-10;
/// Timed repetitions of each of our sweeps after one warm-up (the median is the row's time:
/// single runs on this 2-core machine scattered the time ratio between 2.2 and 3.0).
pub const REPS: usize = 3;

/// How long Tamaas's adhesive sweep may take in the full bench.
const TAMAAS_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(1800);
/// Tamaas's iteration cap per state.
const TAMAAS_MAX_ITER: usize = 5000;
/// The grid of the Tamaas comparison in the full bench (module doc).
const TAMAAS_GRID: usize = 128;

/// One period of the case's surface on `n` samples a side: (heights row-major, cells a side).
fn surface(n: usize) -> Result<(Vec<f64>, usize)> {
    let p = SpectralParams {
        hurst: 0.8,
        length: 1.0,
        rolloff: 0.25,
        cutoff: 0.125,
        amplitude: SpectralAmplitude::Rq(1e-2),
        seed: 5,
    };
    let map = HeightMap::generate(&SurfaceKind::Spectral(p), n)?;
    let cells = map.intervals();
    let mut z = Vec::with_capacity(cells * cells);
    for i in 0..cells {
        z.extend_from_slice(&map.z[i * map.n..i * map.n + cells]);
    }
    Ok((z, cells))
}

fn settings() -> AdhesiveSettings {
    let cg = CgSettings { tolerance: TOLERANCE, max_iterations: 100_000, hardness: f64::INFINITY };
    AdhesiveSettings { cg, tolerance: TOLERANCE, max_outer: 5000 }
}

/// The adhesive sweep of the case on `n` samples a side: its row, the sweep and the surface.
fn adhesive_row(n: usize) -> Result<(BenchRow, crate::bem::adhesive_sweep::AdhesiveSweep, Vec<f64>, usize, f64)> {
    let (z, cells) = surface(n)?;
    let h = 1.0 / cells as f64;
    let law = AdhesionLaw::Exponential { work: WORK, range: RANGE };
    law.validate_on(1.0, h)?;
    let mut problem = Problem::new(&z, cells, cells, (h, h), Boundary::Periodic, 1.0, 1.0)?;
    let (t_adh, spread, sw) = time_it(REPS, || sweep(&mut problem, &law, DELTA_MAX, STEPS, true, &settings()));
    let sw = sw?;
    let scale = sw.steps.iter().map(|s| s.report.force.abs()).fold(0.0, f64::max);
    let iterations: usize = sw.steps.iter().map(|s| s.report.iterations).sum();
    let outer: usize = sw.steps.iter().map(|s| s.report.outer).sum();
    let row = BenchRow {
        case: format!(
            "{}: loop mismatch / max|P|; {outer} outer iterations; W_h = {:e} J, pull-off {:e} N",
            label(cells, sw.steps.len()),
            sw.hysteresis_energy.unwrap_or(f64::NAN),
            sw.pull_off_force.unwrap_or(f64::NAN)
        ),
        method: "bem-adhesive".into(),
        parameter: format!("{SWEEP_PREFIX}grid={cells}"),
        error: sw.loop_mismatch.unwrap_or(f64::NAN) / scale,
        seconds: t_adh,
        seconds_spread: spread,
        evaluations: Some(iterations as u64),
        peak_memory_bytes: None,
    };
    Ok((row, sw, z, cells, scale))
}

fn label(cells: usize, states: usize) -> String {
    format!(
        "adhesive sweep, spectral H=0.8 periodic {cells}², exponential w={WORK:e} ρ={RANGE:e} (L = E* = 1), δ_max={DELTA_MAX} in {STEPS} steps up and down ({states} states), tol {TOLERANCE:e}"
    )
}

/// The rows of the module doc.
pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let n = if quick { 128 } else { 512 };
    let (mut adhesive, sw, z, cells, _) = adhesive_row(n)?;
    let deltas: Vec<f64> = sw.steps.iter().map(|s| s.report.delta).collect();
    let h = 1.0 / cells as f64;
    let mut plain = Problem::new(&z, cells, cells, (h, h), Boundary::Periodic, 1.0, 1.0)?;
    let controls: Vec<Control> = deltas.iter().map(|&d| Control::Approach(d.max(0.0))).collect();
    let (t_plain, spread, out) = time_it(REPS, || plain.run(&controls, &settings().cg));
    let (steps, _) = out?;
    let plain_iterations: usize = steps.iter().map(|s| s.iterations).sum();
    // The ratio from interleaved pairs (one adhesive sweep, then one plain): this machine's
    // speed drifts by tens of percent over a minute, which the separate medians do not cancel.
    let law = AdhesionLaw::Exponential { work: WORK, range: RANGE };
    let mut sticky = Problem::new(&z, cells, cells, (h, h), Boundary::Periodic, 1.0, 1.0)?;
    let mut ratios = Vec::with_capacity(REPS);
    for _ in 0..REPS {
        let start = Instant::now();
        sweep(&mut sticky, &law, DELTA_MAX, STEPS, true, &settings())?;
        let t_a = start.elapsed().as_secs_f64();
        let start = Instant::now();
        plain.run(&controls, &settings().cg)?;
        ratios.push(t_a / start.elapsed().as_secs_f64());
    }
    ratios.sort_by(f64::total_cmp);
    adhesive.case.push_str(&format!(
        "; {:.2}x the non-adhesive time (ratio of the medians), {:.2}x (median of {REPS} interleaved pairs, {:.2}-{:.2})",
        adhesive.seconds / t_plain,
        ratios[REPS / 2],
        ratios[0],
        ratios[REPS - 1]
    ));
    let mut rows = vec![
        adhesive,
        BenchRow {
            case: format!(
                "{}: the non-adhesive CG on the same δ list (reference of the time ratio)",
                label(cells, deltas.len())
            ),
            method: "bem-non-adhesive".into(),
            parameter: format!("{SWEEP_PREFIX}grid={cells}"),
            error: 0.0,
            seconds: t_plain,
            seconds_spread: spread,
            evaluations: Some(plain_iterations as u64),
            peak_memory_bytes: None,
        },
    ];
    if quick {
        // Tamaas's adhesive solver takes minutes even at 128²: its row is for the full bench.
        eprintln!("notice: bench adhesion: the Tamaas row runs in the full bench only (minutes even at 128²)");
        return Ok(rows);
    }
    let Ok(python) = Tamaas::default().interpreter() else {
        eprintln!("notice: bench adhesion: Tamaas is not installed, its row is missing");
        return Ok(rows);
    };
    rows.extend(tamaas_comparison(&python, TAMAAS_GRID)?);
    Ok(rows)
}

/// The case on `n` samples a side: its `bem-adhesive` row, and the `tamaas-adhesive` row of
/// Tamaas (`python`) on the same array and δ list (missing, with a notice, when Tamaas fails or
/// is killed at its timeout).
pub fn tamaas_comparison(python: &std::path::Path, n: usize) -> Result<Vec<BenchRow>> {
    let (small, sw, z, cells, scale) = adhesive_row(n)?;
    let deltas: Vec<f64> = sw.steps.iter().map(|s| s.report.delta).collect();
    let law = AdhesionLaw::Exponential { work: WORK, range: RANGE };
    let set = TamaasAdhesiveSettings {
        length: 1.0,
        e_star: 1.0,
        tolerance: TOLERANCE,
        max_iter: TAMAAS_MAX_ITER,
        timeout: TAMAAS_TIMEOUT,
    };
    let t_bem = small.seconds;
    let mut rows = vec![small];
    match adhesive_sweep(python, &z, cells, &law, &deltas, &set) {
        Err(e) => eprintln!("notice: bench adhesion: the Tamaas row is missing: {e}"),
        Ok(t) => {
            let (mut df, mut da, mut skipped, mut capped) = (0.0f64, 0.0f64, 0usize, 0.0f64);
            for (row, s) in t.states.iter().zip(&sw.steps) {
                if !row.converged() {
                    skipped += 1;
                    capped += row.seconds;
                    continue;
                }
                df = df.max((row.force - s.report.force).abs() / scale);
                da = da.max((row.contact_cells as f64 - s.report.contact_points as f64).abs() / (cells * cells) as f64);
            }
            rows.push(BenchRow {
                case: format!(
                    "{}: Tamaas PolonskyKeerRey(gap) + ExponentialAdhesionFunctional, tol {TOLERANCE:e}, max_iter {TAMAAS_MAX_ITER}: max |P - P_bem| / max|P| over its converged states ({skipped} of {} not converged, at its cap: {capped:.1} s of its {:.1} s); contact area difference {da:.2e} of A0; {:.1}x the bem-adhesive time (its converged states alone {:.2} s)",
                    label(cells, deltas.len()),
                    deltas.len(),
                    t.seconds,
                    t.seconds / t_bem,
                    t.seconds - capped,
                ),
                method: "tamaas-adhesive".into(),
                parameter: format!("{SWEEP_PREFIX}grid={cells}"),
                error: df,
                seconds: t.seconds,
                seconds_spread: 0.0,
                evaluations: None,
                peak_memory_bytes: None,
            });
        }
    }
    Ok(rows)
}
