//! `compare` and `study` from Python: a case or study file and an output folder, run as the
//! CLI's `compare` and `study` commands run them (the same library calls, the same files in
//! the folder); results as the JSON text of the commands' `--json` output (same keys). Not
//! offered here: the CLI's work limits (`--max-*`), a compare baseline, and study shards.

use crate::args::no_extra;
use crate::errors::{bad, to_py, IntoPy};
use crate::run::solve;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use roughcontact::external::Provenance;
use roughcontact::fe::ForceCurve;
use roughcontact::report::{OutputDir, RunInfo};
use roughcontact::solvers::solver_with_timeout;
use roughcontact::study::compare::{compare as compare_solvers, SolverRow, MIN_LOAD_FRACTION};
use roughcontact::study::config::CaseFile;
use roughcontact::study::dynamics::run_dynamics;
use roughcontact::study::summary::{finish, Finished};
use roughcontact::study::{run_static, RunOptions, Silent, StudyConfig};
use roughcontact::Error;
use serde_json::json;
use std::path::PathBuf;
use std::time::Duration;

fn json_text(v: &serde_json::Value) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| bad("result", "?", &e.to_string()))
}

fn timeout_of(timeout: f64) -> PyResult<Duration> {
    if !(timeout.is_finite() && timeout > 0.0) {
        return Err(bad("timeout", roughcontact::error::number(timeout), "must be finite and > 0 (s)"));
    }
    Ok(Duration::from_secs_f64(timeout))
}

fn ser(e: serde_json::Error) -> Error {
    Error::Other(format!("cannot serialise the result: {e}"))
}

/// One contact case through several solvers (the `compare` command without `--baseline`).
/// Writes compare.md, compare.csv, compare.svg, compare.json, provenance.json and run.json to
/// `out_dir`; returns the JSON of compare.json. A solver beyond `tolerance` is listed in
/// `exceeded` (the CLI's exit status 1); a requested solver that does not run raises
/// `SolverError` unless `skip_missing`.
#[pyfunction]
#[pyo3(signature = (case, out_dir, *, solvers=vec!["builtin".into(), "fenicsx".into(), "freefem".into(), "calculix".into()],
    tolerance=0.05, skip_missing=false, timeout=roughcontact::solvers::static_options::StaticOptions::default().timeout, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn compare(
    py: Python<'_>,
    case: PathBuf,
    out_dir: PathBuf,
    solvers: Vec<String>,
    tolerance: f64,
    skip_missing: bool,
    timeout: f64,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    no_extra("compare", kwargs)?;
    if tolerance.is_nan() || tolerance <= 0.0 {
        return Err(bad("tolerance", roughcontact::error::number(tolerance), "must be > 0"));
    }
    if solvers.is_empty() {
        return Err(bad("solvers", "[]", "need at least one solver"));
    }
    let timeout = timeout_of(timeout)?;
    OutputDir::check(&out_dir).py_err()?;
    let file = CaseFile::read(&case).py_err()?;
    let names: Vec<String> = solvers.iter().map(|s| s.trim().to_string()).collect();
    let refs: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
    file.statics.check_mesh_keys(&refs).py_err()?;
    let contact = file.contact_case().py_err()?;
    let fit = file.fit;
    let surface_note = file.surface_note().py_err()?;
    // The solvers are not `Send`: built here to refuse a bad name early, again on the solve
    // thread.
    let mesher = contact.mesh.mesher;
    let build = move |names: &[String]| {
        names.iter().map(|s| solver_with_timeout(s, mesher, timeout)).collect::<roughcontact::Result<Vec<_>>>()
    };
    build(&names).py_err()?;
    let out = OutputDir::create(&out_dir).py_err()?;
    let c2 = contact.clone();
    let n2 = names.clone();
    let (rows, run) = solve(py, None, move |_| {
        let run = RunInfo::start();
        compare_solvers(&c2, &build(&n2)?, &fit, &mut |_| {}).map(|r| (r, run))
    })?;
    let skipped: Vec<&SolverRow> = rows.iter().filter(|r| r.status != "ok").collect();
    if !skipped.is_empty() && !skip_missing {
        let why: Vec<String> = skipped.iter().map(|r| format!("{}: {}", r.name, r.status)).collect();
        return Err(crate::errors::SolverError::new_err(format!(
            "requested solvers did not run ({}); pass skip_missing=True to compare the others",
            why.join("; ")
        )));
    }
    let ran: Vec<&str> = rows.iter().filter(|r| r.status == "ok").map(|r| r.name.as_str()).collect();
    let mut provenance = Provenance::new(&contact, &ran);
    if ran.iter().any(|s| roughcontact::external::provenance::uses_mesh(s)) {
        provenance.add_case_mesh(&contact);
    }
    let curves: Vec<ForceCurve> = rows.iter().filter_map(|r| r.curve.clone()).collect();
    let mut run = run;
    roughcontact::study::compare_files::write(&rows, &mut run, &out).py_err()?;
    let exceeded: Vec<&str> =
        rows.iter().filter(|r| r.max_rel_diff.is_some_and(|d| d > tolerance)).map(|r| r.name.as_str()).collect();
    provenance.write(out.path()).py_err()?;
    let files: Vec<String> = ["compare.md", "compare.csv", "compare.svg", "compare.json", "provenance.json"]
        .iter()
        .map(|n| out.file(n).display().to_string())
        .collect();
    let v = json!({
        "case": case.display().to_string(),
        "surface_note": surface_note,
        "reference": rows.iter().find(|r| r.status == "ok").map(|r| r.name.clone()),
        "tolerance": tolerance,
        "min_load_fraction": MIN_LOAD_FRACTION,
        "solvers": rows,
        "exceeded": exceeded,
        "ran": ran,
        "skipped": skipped.iter().map(|r| json!({"name": r.name, "why": r.status})).collect::<Vec<_>>(),
        "curves": curves,
        "regression": serde_json::Value::Null,
        "provenance": provenance,
        "files": files,
    });
    let text = serde_json::to_string_pretty(&v).map_err(ser).py_err()? + "\n";
    out.write("compare.json", text.as_bytes()).py_err()?;
    if rows.iter().all(|r| r.status != "ok") {
        return Err(crate::errors::SolverError::new_err("no solver ran"));
    }
    json_text(&v)
}

/// A study file end to end (the `study` command): surfaces, static contact, fits, dynamics
/// and report.md in `out_dir`, with the same resumable stages (a second run reuses them).
/// Returns the command's JSON; a failed dynamics stage raises `SolverError` after the report
/// is written, as the CLI exits 1 then.
#[pyfunction]
#[pyo3(signature = (config, out_dir, *, quick=false, seeds=None, no_dynamics=false, solver=None, timeout=roughcontact::solvers::static_options::StaticOptions::default().timeout,
    **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn study(
    py: Python<'_>,
    config: PathBuf,
    out_dir: PathBuf,
    quick: bool,
    seeds: Option<usize>,
    no_dynamics: bool,
    solver: Option<String>,
    timeout: f64,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    no_extra("study", kwargs)?;
    if seeds == Some(0) {
        return Err(bad("seeds", 0, "need >= 1"));
    }
    let timeout = timeout_of(timeout)?;
    OutputDir::check(&out_dir).py_err()?;
    let text = std::fs::read_to_string(&config).map_err(|e| to_py(Error::io("cannot read study file", &config, e)))?;
    let cfg = StudyConfig::parse(&text, &config).py_err()?;
    let name = solver.unwrap_or_else(|| cfg.statics.solver.clone());
    // The solver is not `Send`: built here to refuse a bad name early, again on the solve thread.
    solver_with_timeout(&name, cfg.statics.mesh.mesher, timeout).py_err()?;
    let out = OutputDir::create(&out_dir).py_err()?;
    let done = solve(py, None, move |_| -> roughcontact::Result<(serde_json::Value, Vec<String>)> {
        let solver = solver_with_timeout(&name, cfg.statics.mesh.mesher, timeout)?;
        let run = RunInfo::start();
        let opts = RunOptions { quick, seeds, select: None };
        let res = run_static(&cfg, &out, opts, solver.as_ref(), &mut Silent)?;
        let dynamics = match &cfg.dynamics {
            Some(spec) if !no_dynamics => Some(run_dynamics(&cfg, spec, &res, &out, quick, &mut Silent)?),
            _ => None,
        };
        let Finished { json: v, report, .. } = finish(&cfg, &text, &res, dynamics.as_ref(), &out, run)?;
        let failures = dynamics.as_ref().map(|d| d.failures()).unwrap_or_default();
        let failures = match failures.first() {
            Some(first) => {
                vec![format!("{} stage(s) failed (listed in {}); the first: {first}", failures.len(), report.display())]
            }
            None => vec![],
        };
        Ok((v, failures))
    })?;
    if let Some(msg) = done.1.first() {
        return Err(crate::errors::SolverError::new_err(msg.clone()));
    }
    json_text(&done.0)
}
