//! Cross-solver comparison: one [`ContactCase`] (same surface, mesh spec and δ schedule)
//! through several [`ContactSolver`]s, each curve compared with the first solver that ran
//! (the reference):
//!
//!   max_rel_diff = max_i |P_s(δ_i) - P_ref(δ_i)| / P_ref(δ_i)  over steps with
//!                  P_ref(δ_i) ≥ 1 % of P_ref(δ_max),
//!
//! (steps before first contact, where the relative difference means nothing, are left out),
//! with the fitted k, n of each curve, wall time, peak memory and DOFs. A solver whose
//! program is not installed is reported as skipped, not as a failure.

use crate::error::{Error, Result};
use crate::fe::{ContactCase, ContactSolver, ForceCurve, WorkDir};
use crate::fit::{analyse, FitOptions};
use serde::{Deserialize, Serialize};

/// Reference forces below this fraction of the largest are left out of max_rel_diff.
pub const MIN_LOAD_FRACTION: f64 = 0.01;

/// One solver's row of the comparison.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SolverRow {
    pub name: String,
    /// "ok", "not installed" or "failed: ...".
    pub status: String,
    pub k: Option<f64>,
    pub n: Option<f64>,
    pub seconds: Option<f64>,
    pub peak_memory_bytes: Option<u64>,
    pub dofs: Option<usize>,
    /// Against the reference (0 for the reference itself).
    pub max_rel_diff: Option<f64>,
    #[serde(skip)]
    pub curve: Option<ForceCurve>,
}

/// max_i |P_s - P_ref| / P_ref over the loaded steps (see the module doc).
pub fn max_rel_diff(curve: &ForceCurve, reference: &ForceCurve) -> Result<f64> {
    if curve.points.len() != reference.points.len() {
        return Err(Error::LengthMismatch {
            items: "steps",
            left: curve.solver.clone(),
            left_len: curve.points.len(),
            right: reference.solver.clone(),
            right_len: reference.points.len(),
        });
    }
    let pmax = reference.points.iter().map(|p| p.force.abs()).fold(0.0, f64::max);
    Ok(curve
        .points
        .iter()
        .zip(&reference.points)
        .filter(|(_, r)| r.force >= MIN_LOAD_FRACTION * pmax && r.force > 0.0)
        .map(|(s, r)| (s.force - r.force).abs() / r.force)
        .fold(0.0, f64::max))
}

/// Solve `case` with every solver (the first is the reference); `progress` is told each name.
pub fn compare(
    case: &ContactCase,
    solvers: &[Box<dyn ContactSolver>],
    fit: &FitOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<SolverRow>> {
    case.validate()?;
    let mut rows: Vec<SolverRow> = Vec::new();
    for s in solvers {
        progress(s.name());
        let work = WorkDir::temporary()?;
        let empty = |status: String| SolverRow {
            name: s.name().to_string(),
            status,
            k: None,
            n: None,
            seconds: None,
            peak_memory_bytes: None,
            dofs: None,
            max_rel_diff: None,
            curve: None,
        };
        let curve = match s.solve(case, &work) {
            Ok(c) => c,
            Err(Error::External { status, .. }) if status == "not found" => {
                rows.push(empty("not installed".into()));
                continue;
            }
            Err(e) => {
                rows.push(empty(format!("failed: {e}").replace('\n', " | ")));
                continue;
            }
        };
        let f = analyse(&curve.normalized(), fit).ok();
        let reference = rows.iter().find_map(|r| r.curve.as_ref());
        let diff = match reference {
            Some(r) => max_rel_diff(&curve, r)?,
            None => 0.0,
        };
        rows.push(SolverRow {
            name: s.name().to_string(),
            status: "ok".into(),
            k: f.as_ref().map(|f| f.k),
            n: f.as_ref().map(|f| f.n),
            seconds: Some(curve.seconds),
            peak_memory_bytes: curve.peak_memory_bytes,
            dofs: Some(curve.dofs),
            max_rel_diff: Some(diff),
            curve: Some(curve),
        });
    }
    Ok(rows)
}
