//! Tamaas's adhesive rough contact as a peer of [`crate::bem::adhesive_sweep`]: its
//! `PolonskyKeerRey` solver on the gap variable with an `ExponentialAdhesionFunctional` term
//! (Rey, Anciaux & Molinari 2017, Comput. Mech. 60, "Normal adhesive contact on rough surfaces:
//! efficient algorithm for FFT-based BEM resolution"), the interaction energy
//! φ(g) = -w e^(-g/ρ) per unit area of gap g ≥ 0, on one period L × L of a periodic
//! half-space of modulus E* (Tamaas's E with ν = 0) under a rigid flat, in displacement
//! control: at each approach δ (measured from the first touch of the highest sample, as the
//! BEM sweep measures it) Tamaas is given the mean gap (max h - mean h) - δ and returns the
//! tractions; the force is their mean × L², the contact cells those with gap ≤ 0. The states
//! are solved in the order given, each from the last (Tamaas keeps its state), so an
//! approach-then-retract list is a hysteresis sweep for Tamaas too. Nothing here is numerical:
//! the numbers come from Tamaas.
//!
//! Its convergence test is its own error measure against `tolerance`, relative to the pressure
//! norm: out of contact (no cell at g = 0, only the tension of the law acting) that norm is the
//! small attraction and the measure stays at 1e6-1e9 whatever the iteration, so every such state
//! runs the whole `max_iter` iterations (measured on 64², 24 Dec 2026: 3-5 s a state at the cap
//! against 0.05 s for a converged state in contact); states touching in a few cells end at
//! the cap too, with an error of 1e-9..1e-8. A state counts as converged at an error at most
//! [`ACCEPT`].

use super::process::{Invocation, Program};
use crate::bem::AdhesionLaw;
use crate::error::{require, Error, Result};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

/// Tamaas's error at or below which a state counts as converged (10× the tolerance the callers
/// give it, 1e-10: its error measure fluctuates about its tolerance in contact).
pub const ACCEPT: f64 = 1e-9;

/// The settings of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TamaasAdhesiveSettings {
    /// Period L (m, or Tamaas's scaled units).
    pub length: f64,
    /// E* (Pa).
    pub e_star: f64,
    /// Tamaas's tolerance on its error measure.
    pub tolerance: f64,
    /// Tamaas's iteration cap per state.
    pub max_iter: usize,
    /// Wall-clock limit of the whole run (the Python process is killed there).
    pub timeout: Duration,
}

/// One state as Tamaas gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TamaasAdhesiveState {
    pub delta: f64,
    /// Net force (N; negative in tension).
    pub force: f64,
    /// Cells at gap ≤ 0.
    pub contact_cells: usize,
    /// Tamaas's own error measure at the end of the solve.
    pub error: f64,
    /// Wall time of this state's solve (s, inside Python).
    pub seconds: f64,
}

impl TamaasAdhesiveState {
    /// Its error at most [`ACCEPT`].
    pub fn converged(&self) -> bool {
        self.error <= ACCEPT
    }
}

/// A whole run.
#[derive(Debug, Clone, PartialEq)]
pub struct TamaasAdhesiveSweep {
    pub states: Vec<TamaasAdhesiveState>,
    /// Wall time of all the solves (s, inside Python, without its start-up and the reading of
    /// the heights).
    pub seconds: f64,
}

/// The Python script of a run: heights from `heights` (CSV), one state per line of output.
pub fn script(heights: &Path, law: &AdhesionLaw, deltas: &[f64], set: &TamaasAdhesiveSettings) -> Result<String> {
    let AdhesionLaw::Exponential { work, range } = *law else {
        return Err(Error::param("adhesion", law.name(), "Tamaas's adhesive peer here takes the exponential law only"));
    };
    law.validate()?;
    require(set.length.is_finite() && set.length > 0.0, "length", set.length, "must be > 0")?;
    require(set.e_star.is_finite() && set.e_star > 0.0, "e_star", set.e_star, "must be > 0")?;
    require(set.max_iter >= 1, "max_iter", set.max_iter, "must be >= 1")?;
    let list: Vec<String> = deltas.iter().map(|d| format!("{d:e}")).collect();
    Ok(format!(
        r#"import time, numpy as np, tamaas as tm
tm.set_log_level(tm.LogLevel.error)
h = np.loadtxt("{h}", delimiter=",", ndmin=2)
L = {length:e}
model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [L, L], list(h.shape))
model.E = {e:e}
model.nu = 0.0
solver = tm.PolonskyKeerRey(model, h, {tol:e}, tm.PolonskyKeerRey.gap, tm.PolonskyKeerRey.gap)
adh = tm.ExponentialAdhesionFunctional(h)
adh.parameters = {{"rho": {rho:e}, "surface_energy": {w:e}}}
solver.addFunctionalTerm(adh)
solver.max_iter = {it}
full = h.max() - h.mean()
out = []
start = time.perf_counter()
for d in [{list}]:
    t = time.perf_counter()
    err = solver.solve(full - d)
    t = time.perf_counter() - t
    g = model.displacement - h
    out.append((d, model.traction.mean() * L * L, int((g <= 0).sum()), err, t))
print("seconds", time.perf_counter() - start)
for row in out:
    print(*row)
"#,
        h = heights.display(),
        length = set.length,
        e = set.e_star,
        tol = set.tolerance,
        rho = range,
        w = work,
        it = set.max_iter,
        list = list.join(", ")
    ))
}

/// Run Tamaas (`python`) on the heights `z` (rows × cols, row-major: one period) over the
/// approaches `deltas`, in a temporary directory, in a process group of its own killed at
/// the timeout.
pub fn adhesive_sweep(
    python: &Path,
    z: &[f64],
    cols: usize,
    law: &AdhesionLaw,
    deltas: &[f64],
    set: &TamaasAdhesiveSettings,
) -> Result<TamaasAdhesiveSweep> {
    require(cols >= 1 && z.len().is_multiple_of(cols) && !z.is_empty(), "heights", z.len(), "must be whole rows")?;
    let dir = tempfile::tempdir().map_err(|e| Error::io("cannot create a temporary dir", std::env::temp_dir(), e))?;
    let mut heights = String::new();
    for r in z.chunks(cols) {
        let line: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
        let _ = writeln!(heights, "{}", line.join(","));
    }
    let hpath = dir.path().join("h.csv");
    std::fs::write(&hpath, heights).map_err(|e| Error::io("cannot write", &hpath, e))?;
    let text = script(&hpath, law, deltas, set)?;
    let spath = dir.path().join("adhesion.py");
    std::fs::write(&spath, &text).map_err(|e| Error::io("cannot write", &spath, e))?;
    let program = Program::new(&python.to_string_lossy(), "tamaas (pip)");
    let run = Invocation::new(program, &["adhesion.py"], "tamaas", set.timeout).run(dir.path())?;
    let stdout = std::fs::read(&run.stdout_log).map_err(|e| Error::io("cannot read", &run.stdout_log, e))?;
    parse(&String::from_utf8_lossy(&stdout), deltas.len())
        .map_err(|detail| Error::Numerical { context: "tamaas adhesive sweep".into(), detail })
}

/// The output of [`script`]: a timing line, then `states` lines of δ, force, contact cells,
/// error, seconds.
pub fn parse(text: &str, states: usize) -> std::result::Result<TamaasAdhesiveSweep, String> {
    let mut lines = text.lines();
    let seconds = lines
        .next()
        .and_then(|l| l.strip_prefix("seconds "))
        .and_then(|v| v.trim().parse::<f64>().ok())
        .ok_or("no timing line")?;
    let mut out = Vec::with_capacity(states);
    for l in lines {
        let v: Vec<f64> = l.split_whitespace().filter_map(|x| x.parse().ok()).collect();
        if v.len() == 5 {
            let contact_cells = v[2] as usize;
            out.push(TamaasAdhesiveState { delta: v[0], force: v[1], contact_cells, error: v[3], seconds: v[4] });
        }
    }
    if out.len() != states {
        return Err(format!("{} states in the output, {states} asked", out.len()));
    }
    Ok(TamaasAdhesiveSweep { states: out, seconds })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_output_is_read_back_and_a_short_one_refused() {
        let text = "seconds 1.5\n0.001 -2e-5 3 1e-10 0.25\n0.002 1e-4 7 5e-9 1.25\n";
        let s = parse(text, 2).unwrap();
        assert_eq!(s.seconds, 1.5);
        assert_eq!(
            s.states[1],
            TamaasAdhesiveState { delta: 0.002, force: 1e-4, contact_cells: 7, error: 5e-9, seconds: 1.25 }
        );
        assert!(s.states[0].converged() && !s.states[1].converged());
        assert!(parse(text, 3).unwrap_err().contains("2 states"));
        assert!(parse("0.1 1 2 3 4\n", 1).is_err());
        let set = TamaasAdhesiveSettings {
            length: 1.0,
            e_star: 1.0,
            tolerance: 1e-10,
            max_iter: 10,
            timeout: Duration::from_secs(1),
        };
        let maugis = AdhesionLaw::Maugis { work: 1.0, stress: 1.0 };
        let e = script(Path::new("h.csv"), &maugis, &[0.0], &set).unwrap_err().to_string();
        assert!(e.contains("exponential"), "{e}");
    }
}
