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
//! tolerance 1e-10. Rows:
//! - `bem-adhesive`: the whole sweep (approach and retract); `error` the loop mismatch
//!   |P_retract - P_approach| at the lowest δ over max |P|; `evaluations` the CG iterations.
//! - `bem-non-adhesive`: the plain CG on the same δ list (approach then retract order; a δ
//!   below 0, out of contact without adhesion, is solved at δ = 0);
//!   `error` 0 (it is the reference of the time ratio), `evaluations` its CG iterations.
//! - `tamaas-adhesive`: Tamaas on the same δ list (timed inside Python, without start-up);
//!   `error` the largest force difference from `bem-adhesive` over max |P| on the states where
//!   Tamaas reports convergence (its error ≤ 1e-9); the case names how many states it did not.
//!   Missing when Tamaas is not installed, and in the quick bench (it takes minutes even at 128²);
//!   killed at 30 min.

use super::{BenchRow, SWEEP_PREFIX};
use crate::bem::adhesive::AdhesiveSettings;
use crate::bem::adhesive_sweep::sweep;
use crate::bem::{AdhesionLaw, Boundary, CgSettings, Control, Problem};
use crate::error::{Error, Result};
use crate::external::process::{Invocation, Program};
use crate::external::Tamaas;
use crate::surface::{HeightMap, SpectralAmplitude, SpectralParams, SurfaceKind};
use std::fmt::Write as _;
use std::time::Instant;

const WORK: f64 = 2e-5;
const RANGE: f64 = 2e-3;
const DELTA_MAX: f64 = 0.01;
const STEPS: usize = 20;
const TOLERANCE: f64 = 1e-10;

/// The rows of the module doc.
/// How long Tamaas's adhesive sweep may take in the full bench.
const TAMAAS_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(1800);

pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let n = if quick { 128 } else { 512 };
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
    let h = 1.0 / cells as f64;
    let law = AdhesionLaw::Exponential { work: WORK, range: RANGE };
    law.validate_on(1.0, h)?;
    let cg = CgSettings { tolerance: TOLERANCE, max_iterations: 100_000, hardness: f64::INFINITY };
    let set = AdhesiveSettings { cg, tolerance: TOLERANCE, max_outer: 5000 };

    let mut problem = Problem::new(&z, cells, cells, (h, h), Boundary::Periodic, 1.0, 1.0)?;
    let start = Instant::now();
    let sw = sweep(&mut problem, &law, DELTA_MAX, STEPS, true, &set)?;
    let t_adh = start.elapsed().as_secs_f64();
    let deltas: Vec<f64> = sw.steps.iter().map(|s| s.report.delta).collect();
    let scale = sw.steps.iter().map(|s| s.report.force.abs()).fold(0.0, f64::max);
    let adh_iterations: usize = sw.steps.iter().map(|s| s.report.iterations).sum();
    let outer: usize = sw.steps.iter().map(|s| s.report.outer).sum();

    let mut plain = Problem::new(&z, cells, cells, (h, h), Boundary::Periodic, 1.0, 1.0)?;
    let controls: Vec<Control> = deltas.iter().map(|&d| Control::Approach(d.max(0.0))).collect();
    let start = Instant::now();
    let (steps, _) = plain.run(&controls, &cg)?;
    let t_plain = start.elapsed().as_secs_f64();
    let plain_iterations: usize = steps.iter().map(|s| s.iterations).sum();

    let states = deltas.len();
    let label = format!(
        "adhesive sweep, spectral H=0.8 periodic {cells}², exponential w={WORK:e} ρ={RANGE:e} (L = E* = 1), δ_max={DELTA_MAX} in {STEPS} steps up and down ({states} states), tol {TOLERANCE:e}"
    );
    let mut rows = vec![
        BenchRow {
            case: format!(
                "{label}: loop mismatch / max|P|; {outer} outer iterations; {:.2}x the non-adhesive time; W_h = {:e} J, pull-off {:e} N",
                t_adh / t_plain,
                sw.hysteresis_energy.unwrap_or(f64::NAN),
                sw.pull_off_force.unwrap_or(f64::NAN)
            ),
            method: "bem-adhesive".into(),
            parameter: format!("{SWEEP_PREFIX}grid={cells}"),
            error: sw.loop_mismatch.unwrap_or(f64::NAN) / scale,
            seconds: t_adh,
            seconds_spread: 0.0,
            evaluations: Some(adh_iterations as u64),
            peak_memory_bytes: None,
        },
        BenchRow {
            case: format!("{label}: the non-adhesive CG on the same δ list (reference of the time ratio)"),
            method: "bem-non-adhesive".into(),
            parameter: format!("{SWEEP_PREFIX}grid={cells}"),
            error: 0.0,
            seconds: t_plain,
            seconds_spread: 0.0,
            evaluations: Some(plain_iterations as u64),
            peak_memory_bytes: None,
        },
    ];
    if quick {
        // Tamaas's adhesive solver takes minutes even at 128² (and had not finished 75 states
        // at 512² in 20 min): its row is for the full bench only.
        eprintln!("notice: bench adhesion: the Tamaas row runs in the full bench only (minutes even at 128²)");
    } else if let Ok(python) = Tamaas::default().interpreter() {
        let forces: Vec<f64> = sw.steps.iter().map(|s| s.report.force).collect();
        let areas: Vec<usize> = sw.steps.iter().map(|s| s.report.contact_points).collect();
        match tamaas(&python, &z, cells, &deltas) {
            Err(e) => eprintln!("notice: bench adhesion: the Tamaas row is missing: {e}"),
            Ok((seconds, table)) => {
                let (mut df, mut da, mut skipped) = (0.0f64, 0.0f64, 0usize);
                for ((row, f), a) in table.iter().zip(&forces).zip(&areas) {
                    if !(row.2 <= 1e-9) {
                        skipped += 1;
                        continue;
                    }
                    df = df.max((row.0 - f).abs() / scale);
                    da = da.max((row.1 as f64 - *a as f64).abs() / (cells * cells) as f64);
                }
                rows.push(BenchRow {
                case: format!(
                    "{label}: Tamaas PolonskyKeerRey(gap) + ExponentialAdhesionFunctional, tol 1e-10: max |P - P_bem| / max|P| over its converged states ({skipped} of {states} not converged); contact area difference {da:.2e} of A0"
                ),
                method: "tamaas-adhesive".into(),
                parameter: format!("{SWEEP_PREFIX}grid={cells}"),
                error: df,
                seconds,
                seconds_spread: 0.0,
                evaluations: None,
                peak_memory_bytes: None,
            });
            }
        }
    }
    Ok(rows)
}

/// Per state: Tamaas's force, contact cells and its own error.
type TamaasRows = Vec<(f64, usize, f64)>;

/// Tamaas on the δ list: (seconds of the solves, its rows).
fn tamaas(python: &std::path::Path, z: &[f64], n: usize, deltas: &[f64]) -> Result<(f64, TamaasRows)> {
    let dir = tempfile::tempdir().map_err(|e| Error::io("cannot create a temporary dir", std::env::temp_dir(), e))?;
    let mut heights = String::new();
    for r in z.chunks(n) {
        let line: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
        let _ = writeln!(heights, "{}", line.join(","));
    }
    let hpath = dir.path().join("h.csv");
    std::fs::write(&hpath, heights).map_err(|e| Error::io("cannot write", &hpath, e))?;
    let list: Vec<String> = deltas.iter().map(|d| format!("{d:e}")).collect();
    let script = format!(
        r#"import time, numpy as np, tamaas as tm
tm.set_log_level(tm.LogLevel.error)
h = np.loadtxt("{h}", delimiter=",")
model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [1.0, 1.0], list(h.shape))
model.E = 1.0
model.nu = 0.0
solver = tm.PolonskyKeerRey(model, h, 1e-10, tm.PolonskyKeerRey.gap, tm.PolonskyKeerRey.gap)
adh = tm.ExponentialAdhesionFunctional(h)
adh.parameters = {{"rho": {rho:e}, "surface_energy": {w:e}}}
solver.addFunctionalTerm(adh)
solver.max_iter = 5000
full = h.max() - h.mean()
out = []
t = time.perf_counter()
for d in [{list}]:
    err = solver.solve(full - d)
    g = model.displacement - h
    out.append((model.traction.mean(), int((g <= 0).sum()), err))
print("seconds", time.perf_counter() - t)
for f, c, e in out:
    print(f, c, e)
"#,
        h = hpath.display(),
        rho = RANGE,
        w = WORK,
        list = list.join(", ")
    );
    // In a process group of its own, killed at the timeout or on Ctrl-C with the bench.
    let spath = dir.path().join("adhesion.py");
    std::fs::write(&spath, &script).map_err(|e| Error::io("cannot write", &spath, e))?;
    let program = Program::new(&python.to_string_lossy(), "tamaas (pip)");
    let run = Invocation::new(program, &["adhesion.py"], "tamaas", TAMAAS_TIMEOUT).run(dir.path())?;
    let stdout = std::fs::read(&run.stdout_log).map_err(|e| Error::io("cannot read", &run.stdout_log, e))?;
    let text = String::from_utf8_lossy(&stdout);
    let mut lines = text.lines();
    let seconds =
        lines.next().and_then(|l| l.strip_prefix("seconds ")).and_then(|v| v.trim().parse::<f64>().ok()).ok_or_else(
            || Error::Numerical {
                context: "tamaas adhesion bench".into(),
                detail: format!("no timing line (see {})", run.stderr_log.display()),
            },
        )?;
    let mut table = Vec::new();
    for l in lines {
        let v: Vec<f64> = l.split_whitespace().filter_map(|x| x.parse().ok()).collect();
        if v.len() == 3 {
            table.push((v[0], v[1] as usize, v[2]));
        }
    }
    if table.len() != deltas.len() {
        return Err(Error::Numerical { context: "tamaas adhesion bench".into(), detail: "short output".into() });
    }
    Ok((seconds, table))
}
