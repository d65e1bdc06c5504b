//! Regression runs: a case re-solved now against a stored earlier run of it (a baseline,
//! `compare.json` with each solver's curve and the provenance). For every solver in both,
//! at the same δ steps,
//!
//!   d_i = |P_now(δ_i) - P_base(δ_i)| / P_base(δ_i)  over steps with P_base ≥ 1 % of its max,
//!
//! and the run fails beyond a tolerance T, naming the solver, the step and d_i, and what
//! changed in the provenance (program versions, mesh, case). A baseline of another case
//! (case hash differs) is refused whatever T, unless forced.

use super::provenance::Provenance;
use crate::error::{Error, Result};
use crate::fe::case::ForceCurve;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Base forces below this fraction of their largest are left out (before first contact).
pub const MIN_LOAD_FRACTION: f64 = 0.01;

/// A stored run: the provenance and the curves per solver.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Baseline {
    pub provenance: Provenance,
    pub curves: Vec<ForceCurve>,
}

impl Baseline {
    /// Read the `provenance` and `curves` fields of a compare.json.
    pub fn read(path: &Path) -> Result<Baseline> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read the baseline", path, e))?;
        serde_json::from_str(&text).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            line: e.line(),
            message: format!("not a compare.json with provenance and curves: {e}"),
        })
    }
}

/// One solver against its baseline curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegressionRow {
    pub solver: String,
    /// "ok", "exceeded", "not in baseline", "not run now" or "steps differ".
    pub status: String,
    /// The worst step (1-based), its δ, both forces and d.
    pub step: Option<usize>,
    pub delta: Option<f64>,
    pub baseline_force: Option<f64>,
    pub force: Option<f64>,
    pub max_rel_diff: Option<f64>,
}

/// The regression check of a run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Regression {
    pub tolerance: f64,
    pub rows: Vec<RegressionRow>,
    /// What differs in the provenance (empty: same versions, mesh and case).
    pub changes: Vec<String>,
    /// True when the baseline's case hash differs and `force` was given.
    pub forced: bool,
}

impl Regression {
    /// The solvers beyond the tolerance (or whose steps differ).
    pub fn failures(&self) -> Vec<&RegressionRow> {
        self.rows.iter().filter(|r| r.status == "exceeded" || r.status == "steps differ").collect()
    }

    /// A one-line message per failure, with the provenance changes; None when it passed.
    pub fn failure_message(&self) -> Option<String> {
        let f = self.failures();
        if f.is_empty() {
            return None;
        }
        let what: Vec<String> = f
            .iter()
            .map(|r| match (r.step, r.max_rel_diff) {
                (Some(s), Some(d)) => format!(
                    "{} at step {s} (δ = {:e} m): relative difference {d:.3e} (P = {:e} N, baseline {:e} N)",
                    r.solver,
                    r.delta.unwrap_or(f64::NAN),
                    r.force.unwrap_or(f64::NAN),
                    r.baseline_force.unwrap_or(f64::NAN)
                ),
                _ => format!("{}: {}", r.solver, r.status),
            })
            .collect();
        let changed =
            if self.changes.is_empty() { "nothing in the provenance".to_string() } else { self.changes.join("; ") };
        Some(format!(
            "beyond --tolerance {:e}: {}; changed since the baseline: {changed}",
            self.tolerance,
            what.join("; ")
        ))
    }
}

fn worst(now: &ForceCurve, base: &ForceCurve) -> Option<(usize, f64)> {
    let pmax = base.points.iter().map(|p| p.force.abs()).fold(0.0, f64::max);
    now.points
        .iter()
        .zip(&base.points)
        .enumerate()
        .filter(|(_, (_, b))| b.force > 0.0 && b.force >= MIN_LOAD_FRACTION * pmax)
        .map(|(i, (p, b))| (i, (p.force - b.force).abs() / b.force))
        .fold(None, |acc: Option<(usize, f64)>, (i, d)| match acc {
            Some((_, m)) if m >= d => acc,
            _ => Some((i, d)),
        })
}

fn row(now: &ForceCurve, base: &ForceCurve, tolerance: f64) -> RegressionRow {
    let mut r = RegressionRow {
        solver: now.solver.clone(),
        status: "ok".into(),
        step: None,
        delta: None,
        baseline_force: None,
        force: None,
        max_rel_diff: None,
    };
    let same_steps = now.points.len() == base.points.len()
        && now
            .points
            .iter()
            .zip(&base.points)
            .all(|(p, b)| (p.delta - b.delta).abs() <= 1e-9 * b.delta.abs().max(1e-300));
    if !same_steps {
        r.status = "steps differ".into();
        return r;
    }
    if let Some((i, d)) = worst(now, base) {
        r.step = Some(i + 1);
        r.delta = Some(base.points[i].delta);
        r.baseline_force = Some(base.points[i].force);
        r.force = Some(now.points[i].force);
        r.max_rel_diff = Some(d);
        if !(d <= tolerance) {
            r.status = "exceeded".into();
        }
    }
    r
}

/// Check `curves` (solved now, with `provenance`) against `baseline`. An error, before any
/// comparison, when the case hashes differ and `force` is false, or `tolerance` is not > 0.
pub fn check(
    baseline: &Baseline,
    provenance: &Provenance,
    curves: &[ForceCurve],
    tolerance: f64,
    force: bool,
) -> Result<Regression> {
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(Error::param("tolerance", tolerance, "must be > 0"));
    }
    let other_case = baseline.provenance.case_hash != provenance.case_hash;
    if other_case && !force {
        return Err(Error::param(
            "baseline",
            &baseline.provenance.case_hash,
            &format!(
                "the baseline is of another case (case hash {}, this case {}); pass --force to compare anyway",
                baseline.provenance.case_hash, provenance.case_hash
            ),
        ));
    }
    let mut rows = Vec::new();
    for c in curves {
        match baseline.curves.iter().find(|b| b.solver == c.solver) {
            Some(b) => rows.push(row(c, b, tolerance)),
            None => rows.push(RegressionRow {
                solver: c.solver.clone(),
                status: "not in baseline".into(),
                step: None,
                delta: None,
                baseline_force: None,
                force: None,
                max_rel_diff: None,
            }),
        }
    }
    for b in baseline.curves.iter().filter(|b| !curves.iter().any(|c| c.solver == b.solver)) {
        rows.push(RegressionRow {
            solver: b.solver.clone(),
            status: "not run now".into(),
            step: None,
            delta: None,
            baseline_force: None,
            force: None,
            max_rel_diff: None,
        });
    }
    Ok(Regression { tolerance, rows, changes: provenance.changes_from(&baseline.provenance), forced: other_case })
}
