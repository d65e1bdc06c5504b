//! Time per load step of the half-space solver's constrained CG ([`crate::bem::cg`]) against
//! Tamaas 2.9's `PolonskyKeerRey` (Frérot et al. 2020, JOSS 5(51), 2121; Polonsky & Keer 1999
//! with Rey, Anciaux & Molinari 2017) on the same periodic arrays, both in load control through
//! the same mean pressures, each step warm-started from the previous one (Tamaas rescales the
//! pressures of its model to the new mean, ours is [`crate::bem::cg`]'s load control on Σ p =
//! W / A_cell).
//!
//! Problem: the separations s of a periodic [`Problem`] (one period, rows × cols cells) as the
//! heights -s of a Tamaas `basic_2d` model of size 1 × 1 in scaled units (lengths / L,
//! pressures / E*, E = 1, ν = 0: Tamaas's kernel is then 2/(|q|) as ours is 2/(E*|q|)), the
//! loads those the sweep's displacement steps found. Tamaas stops at its own error measure
//! ≤ [`TAMAAS_TOLERANCE`] (a relative complementarity in scaled units), ours at the relative
//! residual [`super::bem_sweep`]'s 1e-10; the row's `error` is |δ_Tamaas/δ - 1|, the approaches
//! they find for the same load (each solver's answer checks the other's). Tamaas's seconds are
//! timed inside Python around `solve` alone (no start-up, no I/O); both use the threads
//! they get by default on this machine.
//!
//! Skipped (rows absent, one notice on stderr) when no Python imports tamaas
//! ([`Tamaas::interpreter`]: `TAMAAS_PYTHON` or `python3` on PATH).

use super::BenchRow;
use super::SWEEP_PREFIX;
use crate::bem::drivers::Problem;
use crate::bem::{CgSettings, CgState, Control, Method};
use crate::error::{Error, Result};
use crate::external::Tamaas;
use crate::fe::case::WorkDir;
use std::process::Command;
use std::time::Instant;

/// Tamaas's stopping tolerance (its error measure, scaled units).
pub const TAMAAS_TOLERANCE: f64 = 1e-10;

const SCRIPT: &str = r#"
import sys, time
import numpy as np
import tamaas as tm
tm.set_log_level(tm.LogLevel.warning)
path, rows, cols, tol = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
loads = [float(v) for v in sys.argv[5].split(",")]
h = -np.fromfile(path, dtype="<f8").reshape(rows, cols)
model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [1.0, 1.0], [rows, cols])
model.E = 1.0
model.nu = 0.0
solver = tm.PolonskyKeerRey(model, h, tol)
solver.max_iter = 100000
for k, pm in enumerate(loads):
    t = time.perf_counter()
    err = solver.solve(pm)
    dt = time.perf_counter() - t
    d = float(h.max() - np.mean(model.displacement))
    nc = int(np.count_nonzero(np.asarray(model.traction) > 0))
    print(f"{k} {dt:.6e} {d:.17e} {nc} {err:.6e}", flush=True)
"#;

/// One Tamaas step: (seconds, approach in scaled units, contact points, Tamaas's error).
type TamaasStep = (f64, f64, usize, f64);

/// Rows for the periodic `problem` of modulus `e_star` (whose fields are then those of the last load) at the
/// total forces `loads` (N), ours then Tamaas's; none when Tamaas is missing.
pub fn rows(problem: &mut Problem, e_star: f64, loads: &[f64], tolerance: f64, label: &str) -> Result<Vec<BenchRow>> {
    let python = match Tamaas::default().interpreter() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("bench bem: Tamaas rows skipped ({e})");
            return Ok(Vec::new());
        }
    };
    let length = problem.influence.cell_area.sqrt() * problem.cols as f64;
    let set = CgSettings { tolerance, max_iterations: 100_000, hardness: f64::INFINITY };
    let mut state = CgState::new(problem.cells());
    let mut ours = Vec::new();
    for &w in loads {
        let start = Instant::now();
        let s = problem.step_with(Method::Bugnicourt, Control::Load(w), &set, &mut state)?;
        ours.push((s, start.elapsed().as_secs_f64()));
    }
    let area = length * length;
    let mean_pressures: Vec<f64> = loads.iter().map(|w| w / area / e_star).collect();
    let theirs = run_tamaas(&python, problem, length, &mean_pressures)?;
    let case = format!(
        "time per load step against Tamaas PolonskyKeerRey, {label}: ours tol {tolerance:e}, Tamaas tol {TAMAAS_TOLERANCE:e}; |δ_Tamaas/δ - 1|"
    );
    let mut out = Vec::new();
    for (k, ((s, seconds), t)) in ours.iter().zip(&theirs).enumerate() {
        let delta_t = t.1 * length;
        let error = (delta_t / s.delta - 1.0).abs();
        let fraction_t = t.2 as f64 / problem.cells() as f64;
        eprintln!(
            "bench bem: Tamaas {label} load {k}: A_c/A_0 {:.4} (Tamaas {fraction_t:.4}), ours {:.3} s ({} it), Tamaas {:.3} s (error {:.1e}), |dδ/δ| {error:.1e}",
            s.contact_fraction, seconds, s.iterations, t.0, t.3
        );
        let row = |method: &str, seconds: f64, evaluations: Option<u64>| BenchRow {
            case: case.clone(),
            method: method.to_string(),
            parameter: format!("{SWEEP_PREFIX}A_c/A_0={:.4}", s.contact_fraction),
            error,
            seconds,
            seconds_spread: 0.0,
            evaluations,
            peak_memory_bytes: None,
        };
        out.push(row("cg-bugnicourt-load", *seconds, Some(s.iterations as u64)));
        out.push(row("tamaas-pkr-load", t.0, None));
    }
    Ok(out)
}

fn run_tamaas(python: &std::path::Path, problem: &Problem, length: f64, loads: &[f64]) -> Result<Vec<TamaasStep>> {
    let work = WorkDir::temporary()?;
    let heights = work.path().join("separation.f64");
    let script = work.path().join("bench_tamaas.py");
    let bytes: Vec<u8> = problem.separation.iter().flat_map(|s| (s / length).to_le_bytes()).collect();
    std::fs::write(&heights, bytes).map_err(|e| Error::io("write", &heights, e))?;
    std::fs::write(&script, SCRIPT).map_err(|e| Error::io("write", &script, e))?;
    let list: Vec<String> = loads.iter().map(|p| format!("{p:.17e}")).collect();
    let out = Command::new(python)
        .arg(&script)
        .arg(&heights)
        .arg(problem.rows.to_string())
        .arg(problem.cols.to_string())
        .arg(format!("{TAMAAS_TOLERANCE:e}"))
        .arg(list.join(","))
        .output()
        .map_err(|e| Error::io("run", python, e))?;
    let failed = |why: String| Error::Numerical { context: "bench bem: Tamaas".into(), detail: why };
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        return Err(failed(format!("{}: {}", out.status, err.lines().last().unwrap_or(""))));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut steps = Vec::new();
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok());
        if let (Some(t), Some(d), Some(c), Some(e)) = (num(1), num(2), num(3), num(4)) {
            steps.push((t, d, c as usize, e));
        }
    }
    if steps.len() != loads.len() {
        return Err(failed(format!("{} of {} steps reported", steps.len(), loads.len())));
    }
    Ok(steps)
}
