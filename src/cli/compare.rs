//! `roughcontact compare CASE.toml --solvers builtin,fenicsx,freefem,calculix -o DIR --json
//! [--tolerance T] [--skip-missing] [--baseline PREVIOUS/compare.json [--force]]`: one contact
//! case through several solvers; a table, an overlay plot, `compare.json` (rows, curves,
//! provenance) and `provenance.json`, and a non-zero exit status when a requested solver is
//! missing or fails (unless `--skip-missing`), when a solver differs from the reference by
//! more than T, or, with `--baseline`, when a curve differs from the stored one by more than T
//! (then T is the regression tolerance and the solvers are not checked against each other).

use anyhow::{bail, Result};
use clap::Args;
use roughcontact::external::regression::{self, Baseline, Regression};
use roughcontact::external::Provenance;
use roughcontact::fe::ForceCurve;
use roughcontact::report::{markdown_table, RunInfo};
use roughcontact::solvers::solver_with_timeout;
use roughcontact::study::compare::{compare, SolverRow, MIN_LOAD_FRACTION};
use roughcontact::study::compare_files;
use roughcontact::study::config::CaseFile;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CompareCmd {
    /// The case file: [surface], [material], [static] (keys as in a study file; [surface] may
    /// be a measured file, `file = "..."`, the same for every solver).
    pub case: PathBuf,
    /// Comma-separated solvers; the first that runs is the reference.
    #[arg(long, default_value = "builtin,fenicsx,freefem,calculix", value_delimiter = ',')]
    pub solvers: Vec<String>,
    /// Largest admissible max relative difference in P against the reference (with
    /// --baseline: against the stored curve of the same solver).
    #[arg(long, default_value_t = 0.05)]
    pub tolerance: f64,
    /// Run the solvers that are there and list the missing or failing ones as skipped
    /// (default: a requested solver that does not run is an error).
    #[arg(long)]
    pub skip_missing: bool,
    /// A previous run's compare.json: re-solve and compare each solver's curve with it.
    #[arg(long, value_name = "PREVIOUS/compare.json")]
    pub baseline: Option<PathBuf>,
    /// Compare with a baseline of another case (its case hash differs) anyway.
    #[arg(long, requires = "baseline")]
    pub force: bool,
    #[command(flatten)]
    pub timeout: super::case_args::TimeoutArgs,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(a: CompareCmd, limits: &super::limits::LimitArgs) -> Result<()> {
    a.out.check()?;
    if a.tolerance.is_nan() || a.tolerance <= 0.0 {
        bail!("invalid parameter tolerance = {}: must be > 0", a.tolerance);
    }
    let file = CaseFile::read(&a.case)?;
    // A [static.mesh] key that none of the solvers uses is refused, not ignored.
    let names: Vec<&str> = a.solvers.iter().map(|s| s.trim()).collect();
    file.statics.check_mesh_keys(&names)?;
    let n = file.surface.grid(&file.surface_defaults) as f64;
    let m = &file.statics.mesh;
    let dim = if file.statics.space == roughcontact::study::config::SpaceName::TwoD { 2.0 } else { 3.0 };
    // Each solver in turn, as it discretises the case (a half-space solver has no mesh).
    let mut estimate = roughcontact::budget::Estimate::default();
    for name in &a.solvers {
        let model = roughcontact::solvers::model(name.trim());
        let solve = super::limits::solve(
            model,
            dim,
            n,
            m.refinement as f64,
            m.layers as f64,
            m.order as f64,
            file.statics.steps as f64,
        );
        estimate = estimate.then(roughcontact::budget::surface(n, 1.0).then(solve));
    }
    super::limits::check_estimate(&format!("compare {}", a.case.display()), estimate, limits)?;
    let case = file.contact_case()?;
    let fit = file.fit;
    let surface_note = file.surface_note()?;
    // The baseline is read and its case checked before anything is solved.
    let baseline = match &a.baseline {
        Some(p) => {
            let b = Baseline::read(p)?;
            let here = roughcontact::external::provenance::case_hash(&case);
            if b.provenance.case_hash != here && !a.force {
                bail!(
                    "invalid parameter baseline = {}: it is of another case (case hash {}, this case {}); pass --force to compare anyway",
                    p.display(),
                    b.provenance.case_hash,
                    here
                );
            }
            Some(b)
        }
        None => None,
    };
    let solvers = a
        .solvers
        .iter()
        .map(|s| solver_with_timeout(s.trim(), case.mesh.mesher, a.timeout.duration()))
        .collect::<roughcontact::Result<Vec<_>>>()?;
    let out = a.out.create()?;
    let mut run = RunInfo::start();
    let bar = a.out.progress(solvers.len() as u64, "solvers");
    let rows = compare(&case, &solvers, &fit, &mut |name| {
        bar.set_message(name.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let skipped: Vec<&SolverRow> = rows.iter().filter(|r| r.status != "ok").collect();
    if !skipped.is_empty() && !a.skip_missing {
        let why: Vec<String> = skipped.iter().map(|r| format!("{}: {}", r.name, r.status)).collect();
        bail!("requested solvers did not run ({}); pass --skip-missing to compare the others", why.join("; "));
    }
    let ran: Vec<&str> = rows.iter().filter(|r| r.status == "ok").map(|r| r.name.as_str()).collect();
    let mut provenance = Provenance::new(&case, &ran);
    if ran.iter().any(|s| roughcontact::external::provenance::uses_mesh(s)) {
        provenance.add_case_mesh(&case);
    }
    let curves: Vec<ForceCurve> = rows.iter().filter_map(|r| r.curve.clone()).collect();
    let regression = match &baseline {
        Some(b) => Some(regression::check(b, &provenance, &curves, a.tolerance, a.force)?),
        None => None,
    };

    // Results only in compare.md/csv (they can be diffed); seconds and memory go to run.json.
    compare_files::write(&rows, &mut run, &out)?;
    let md = markdown_table(&compare_files::HEADER, &compare_files::table(&rows));

    let exceeded: Vec<&str> = match &regression {
        Some(_) => Vec::new(),
        None => {
            rows.iter().filter(|r| r.max_rel_diff.is_some_and(|d| d > a.tolerance)).map(|r| r.name.as_str()).collect()
        }
    };
    let regression_md = regression.as_ref().map(regression_table).unwrap_or_default();
    if !regression_md.is_empty() {
        out.write("regression.md", regression_md.as_bytes())?;
    }
    provenance.write(out.path())?;
    let files: Vec<String> = ["compare.md", "compare.csv", "compare.svg", "compare.json", "provenance.json"]
        .iter()
        .map(|n| out.file(n).display().to_string())
        .collect();
    let json = serde_json::json!({
        "case": a.case.display().to_string(),
        "surface_note": surface_note,
        "reference": rows.iter().find(|r| r.status == "ok").map(|r| r.name.clone()),
        "tolerance": a.tolerance,
        "min_load_fraction": MIN_LOAD_FRACTION,
        "solvers": rows,
        "exceeded": exceeded,
        "ran": ran,
        "skipped": skipped.iter().map(|r| serde_json::json!({"name": r.name, "why": r.status})).collect::<Vec<_>>(),
        "curves": curves,
        "regression": regression,
        "provenance": provenance,
        "files": files,
    });
    let mut human = surface_note.as_ref().map_or(String::new(), |n| format!("{n}\n")) + &md;
    for r in &rows {
        human.push_str(&format!(
            "{}: {} s, peak {} MiB\n",
            r.name,
            r.seconds.map_or("–".to_string(), |x| format!("{x:.3}")),
            r.peak_memory_bytes.map_or("–".into(), |b| format!("{:.1}", b as f64 / 1048576.0))
        ));
    }
    out.write("compare.json", (serde_json::to_string_pretty(&json)? + "\n").as_bytes())?;
    human.push_str(&format!("{regression_md}wrote {} (timings in run.json)\n", out.file("compare.md").display()));
    a.out.emit(&json, &human);
    if rows.iter().all(|r| r.status != "ok") {
        bail!("no solver ran");
    }
    if !exceeded.is_empty() {
        bail!("max relative difference exceeds --tolerance {} for: {}", a.tolerance, exceeded.join(", "));
    }
    if let Some(msg) = regression.as_ref().and_then(|r| r.failure_message()) {
        bail!("regression against {}: {msg}", a.baseline.as_ref().map_or(String::new(), |p| p.display().to_string()));
    }
    Ok(())
}

/// The per-solver differences from the baseline, and what changed in the provenance.
fn regression_table(r: &Regression) -> String {
    let f = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{x:.6e}"));
    let rows: Vec<Vec<String>> = r
        .rows
        .iter()
        .map(|x| {
            vec![
                x.solver.clone(),
                x.status.clone(),
                x.step.map_or("–".into(), |s| s.to_string()),
                f(x.delta),
                f(x.baseline_force),
                f(x.force),
                f(x.max_rel_diff),
            ]
        })
        .collect();
    let header = ["solver", "status", "worst step", "δ (m)", "baseline P (N)", "P (N)", "rel diff"];
    let changes = if r.changes.is_empty() { "none".to_string() } else { r.changes.join("; ") };
    format!(
        "\nRegression against the baseline (tolerance {:e}):\n\n{}\nChanged since the baseline: {changes}\n",
        r.tolerance,
        markdown_table(&header, &rows)
    )
}
