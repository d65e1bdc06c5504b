//! The end of a study run, as the `study` command and `roughcontact.study` both finish it:
//! the report written (running the `[map]` and `[adhesion]` series on the way), `run.json`
//! with the stage counts of every part (static, dynamics, the report's series), and the
//! result's JSON keys (per case k, n and their intervals, the ensemble's spread, the thesis's
//! values beside them).

use crate::error::Result;
use crate::report::{OutputDir, RunInfo};
use crate::study::dynamics::DynamicsResults;
use crate::study::report::write_report;
use crate::study::{StudyConfig, StudyResults};
use serde_json::{json, Value};
use std::path::PathBuf;

/// What a finished study run reports.
#[derive(Debug, Clone)]
pub struct Finished {
    /// The result's JSON (`study`, `quick`, `seeds`, `solver`, `stages_computed`,
    /// `stages_reused`, `cases`, `report`).
    pub json: Value,
    /// Stages computed and reused over every part of the run.
    pub computed: usize,
    pub reused: usize,
    /// The written `report.md`.
    pub report: PathBuf,
}

/// Writes the report and `run.json` (from `run`, started before the first stage) and
/// assembles the result's JSON.
pub fn finish(
    cfg: &StudyConfig,
    config_text: &str,
    res: &StudyResults,
    dynamics: Option<&DynamicsResults>,
    out: &OutputDir,
    mut run: RunInfo,
) -> Result<Finished> {
    let written = write_report(cfg, config_text, res, dynamics, out)?;
    let report = out.file("report.md");
    let (dc, dr) = dynamics.map_or((0, 0), |d| (d.computed, d.reused));
    let computed = res.computed + dc + written.computed;
    let reused = res.reused + dr + written.reused;
    run.set("stages_computed", computed).set("stages_reused", reused).write(out)?;
    let cases: Vec<Value> = (0..cfg.case.len())
        .map(|c| {
            let f = &res.runs[c][0].fit;
            let (k, n) = res.spread(c);
            let note =
                cfg.surface_index(&cfg.case[c].surface).ok().and_then(|i| res.surface_notes.get(i).cloned().flatten());
            json!({
                "name": cfg.case[c].name, "k": f.k, "n": f.n, "k_ci": f.k_ci, "n_ci": f.n_ci, "r2": f.r2,
                "window": f.window, "warnings": f.warnings,
                "k_mean": k.mean, "k_std": k.std, "n_mean": n.mean, "n_std": n.std,
                "thesis_k": cfg.case[c].thesis_k, "thesis_n": cfg.case[c].thesis_n,
                "surface_note": note,
            })
        })
        .collect();
    let json = json!({
        "study": res.name, "quick": res.quick, "seeds": res.seeds, "solver": res.solver,
        "stages_computed": computed,
        "stages_reused": reused,
        "cases": cases, "report": report.display().to_string(),
    });
    Ok(Finished { json, computed, reused, report })
}
