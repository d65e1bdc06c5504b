//! `roughcontact compare CASE.toml --solvers builtin,fenicsx,freefem,calculix -o DIR --json
//! [--tolerance T]`: one contact case through several solvers; a table, an overlay plot, and
//! a non-zero exit status when a solver differs from the reference by more than T.

use anyhow::{bail, Result};
use clap::Args;
use roughcontact::plot::{LinePlot, Style};
use roughcontact::report::{markdown_table, RunInfo};
use roughcontact::solvers::solver_by_name;
use roughcontact::study::compare::{compare, MIN_LOAD_FRACTION};
use roughcontact::study::config::CaseFile;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CompareCmd {
    /// The case file: [surface], [material], [static] (keys as in a study file).
    pub case: PathBuf,
    /// Comma-separated solvers; the first that runs is the reference.
    #[arg(long, default_value = "builtin,fenicsx,freefem,calculix", value_delimiter = ',')]
    pub solvers: Vec<String>,
    /// Largest admissible max relative difference in P against the reference.
    #[arg(long, default_value_t = 0.05)]
    pub tolerance: f64,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(a: CompareCmd) -> Result<()> {
    a.out.check()?;
    if a.tolerance.is_nan() || a.tolerance <= 0.0 {
        bail!("invalid parameter tolerance = {}: must be > 0", a.tolerance);
    }
    let file = CaseFile::read(&a.case)?;
    let case = file.contact_case()?;
    let fit = file.fit;
    let solvers = a
        .solvers
        .iter()
        .map(|s| solver_by_name(s.trim(), case.mesh.mesher))
        .collect::<roughcontact::Result<Vec<_>>>()?;
    let out = a.out.create()?;
    let mut run = RunInfo::start();
    let bar = a.out.progress(solvers.len() as u64, "solvers");
    let rows = compare(&case, &solvers, &fit, &mut |name| {
        bar.set_message(name.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();

    let f = |v: Option<f64>, p: usize| v.map_or("–".to_string(), |x| format!("{x:.p$}"));
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.name.clone(),
                r.status.clone(),
                f(r.max_rel_diff, 5),
                f(r.k, 5),
                f(r.n, 5),
                r.dofs.map_or("–".into(), |d| d.to_string()),
            ]
        })
        .collect();
    // Results only in compare.md/csv (they can be diffed); seconds and memory go to run.json.
    let header = ["solver", "status", "max rel diff P", "k", "n", "DOFs"];
    let md = markdown_table(&header, &table);
    let costs: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| serde_json::json!({"solver": r.name, "seconds": r.seconds, "peak_memory_bytes": r.peak_memory_bytes}))
        .collect();
    run.set("solvers", &costs).write(&out)?;
    out.write("compare.md", md.as_bytes())?;
    let mut csv = header.join(",") + "\n";
    for r in &table {
        csv.push_str(&(r.iter().map(|c| c.replace(',', ";")).collect::<Vec<_>>().join(",") + "\n"));
    }
    out.write("compare.csv", csv.as_bytes())?;
    let mut plot = LinePlot::new("P* against δ*, every solver", "δ*", "P*").log_log();
    for (i, r) in rows.iter().enumerate() {
        if let Some(c) = &r.curve {
            plot.add(&r.name, c.normalized(), if i == 0 { Style::Solid } else { Style::Points }, i);
        }
    }
    plot.save(&out.file("compare.svg"))?;

    let exceeded: Vec<&str> =
        rows.iter().filter(|r| r.max_rel_diff.is_some_and(|d| d > a.tolerance)).map(|r| r.name.as_str()).collect();
    let files: Vec<String> =
        ["compare.md", "compare.csv", "compare.svg"].iter().map(|n| out.file(n).display().to_string()).collect();
    let json = serde_json::json!({
        "case": a.case.display().to_string(),
        "reference": rows.iter().find(|r| r.status == "ok").map(|r| r.name.clone()),
        "tolerance": a.tolerance,
        "min_load_fraction": MIN_LOAD_FRACTION,
        "solvers": rows,
        "exceeded": exceeded,
        "files": files,
    });
    let mut human = md.clone();
    for r in &rows {
        human.push_str(&format!(
            "{}: {} s, peak {} MiB\n",
            r.name,
            f(r.seconds, 3),
            r.peak_memory_bytes.map_or("–".into(), |b| format!("{:.1}", b as f64 / 1048576.0))
        ));
    }
    human.push_str(&format!("wrote {} (timings in run.json)\n", out.file("compare.md").display()));
    a.out.emit(&json, &human);
    if rows.iter().all(|r| r.status != "ok") {
        bail!("no solver ran");
    }
    if !exceeded.is_empty() {
        bail!("max relative difference exceeds --tolerance {} for: {}", a.tolerance, exceeded.join(", "));
    }
    Ok(())
}
