//! `roughcontact bench`: work against error for every numerical method, on this machine.
//! Writes bench.csv, bench.md and one work-precision plot (error against seconds) per case.

use super::OutputArgs;
use anyhow::{bail, Result};
use clap::Args;
use roughcontact::bench::{self, BenchRow};
use roughcontact::plot::{LinePlot, Style};
use roughcontact::report::{markdown_table, OutputDir};
use serde_json::json;

#[derive(Args, Debug)]
pub struct BenchCmd {
    /// Reduced sizes and repetitions (about a minute; what CI runs).
    #[arg(long)]
    pub quick: bool,
    /// Run only these sections (repeatable): surface, material, dynamics, frc, map, fit, fe, bem, bem-fe, external, adhesion, stickiness.
    #[arg(long = "section", value_name = "NAME")]
    pub sections: Vec<String>,
    #[command(flatten)]
    pub out: OutputArgs,
}

type Section = fn(bool) -> roughcontact::Result<Vec<BenchRow>>;

/// The benchmark sections, in report order.
fn sections() -> Vec<(&'static str, Section)> {
    vec![
        ("surface", |q| Ok(bench::surface::surface_generation(q))),
        ("material", |q| Ok(bench::material::rows(q))),
        ("dynamics", |q| Ok(bench::dynamics::run(q))),
        ("frc", |q| Ok(bench::frc::rows(q))),
        ("map", |q| Ok(bench::map::rows(q))),
        ("fit", |q| Ok(bench::fit::rows(q))),
        ("fe", bench::fe::run),
        ("bem", bench::bem::run),
        ("bem-fe", bench::bem_fe::run),
        ("external", |q| Ok(bench::external::external_solvers(q))),
        ("adhesion", bench::adhesion::run),
        ("stickiness", bench::stickiness::run),
    ]
}

pub fn run(a: BenchCmd) -> Result<()> {
    a.out.check()?;
    let all = sections();
    if let Some(unknown) = a.sections.iter().find(|n| !all.iter().any(|(name, _)| name == n)) {
        let names: Vec<&str> = all.iter().map(|(n, _)| *n).collect();
        bail!("--section {unknown}: no such benchmark section (sections: {})", names.join(", "));
    }
    let secs: Vec<_> =
        all.into_iter().filter(|(name, _)| a.sections.is_empty() || a.sections.iter().any(|n| n == name)).collect();
    let pb = a.out.progress(secs.len() as u64, "bench");
    let mut rows = Vec::new();
    for (name, f) in &secs {
        pb.set_message(name.to_string());
        rows.extend(f(a.quick).map_err(|e| anyhow::anyhow!("benchmark section {name}: {e}"))?);
        pb.inc(1);
    }
    pb.finish_and_clear();
    if rows.is_empty() {
        bail!("no benchmark produced a row");
    }
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let dir = a.out.create()?;
    let csv_path = dir.write("bench.csv", bench_csv(&rows).as_bytes())?;
    let mut md = bench_table(&rows, cores, a.quick);
    let plots = work_precision_plots(&dir, &rows, &mut md)?;
    let bad = bench::inconsistent_groups(&rows);
    if !bad.is_empty() {
        md.push_str(&format!("\n**Warning**: error does not fall with work in: {}\n", bad.join("; ")));
    }
    let md_path = dir.write("bench.md", md.as_bytes())?;
    let v = json!({
        "cores": cores,
        "quick": a.quick,
        "rows": rows,
        "inconsistent": bad,
        "files": [csv_path.display().to_string(), md_path.display().to_string()],
        "plots": plots,
    });
    a.out.emit(&v, &md);
    Ok(())
}

fn fmt_opt(v: Option<u64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// bench.csv: one line per row.
fn bench_csv(rows: &[BenchRow]) -> String {
    let mut csv = String::from("case,method,parameter,error,seconds,seconds_spread,evaluations,peak_memory_bytes\n");
    for r in rows {
        csv.push_str(&format!(
            "\"{}\",\"{}\",\"{}\",{:e},{:e},{:e},{},{}\n",
            r.case,
            r.method,
            r.parameter,
            r.error,
            r.seconds,
            r.seconds_spread,
            fmt_opt(r.evaluations),
            fmt_opt(r.peak_memory_bytes)
        ));
    }
    csv
}

/// The head of bench.md: machine, mode and the table of rows.
fn bench_table(rows: &[BenchRow], cores: usize, quick: bool) -> String {
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.case.clone(),
                r.method.clone(),
                r.parameter.clone(),
                format!("{:.3e}", r.error),
                format!("{:.3e}", r.seconds),
                format!("{:.1e}", r.seconds_spread),
                fmt_opt(r.evaluations),
                r.peak_memory_bytes.map(|b| format!("{:.1}", b as f64 / 1048576.0)).unwrap_or_default(),
            ]
        })
        .collect();
    let mut md = format!(
        "# roughcontact benchmark\n\nMachine: {cores} cores. Mode: {}. Times: median over repetitions after one warm-up; spread = max - min.\n\n",
        if quick { "quick" } else { "full" }
    );
    md.push_str(&markdown_table(
        &["case", "method", "parameter", "error", "seconds", "spread", "evaluations", "peak MiB"],
        &table,
    ));
    md
}

/// One work-precision plot (error against seconds, one line per method) per case, linked
/// from `md`; the plot paths.
fn work_precision_plots(dir: &OutputDir, rows: &[BenchRow], md: &mut String) -> Result<Vec<String>> {
    let mut plots = Vec::new();
    // Per case: per method, the (seconds, error) points.
    type Lines = Vec<(String, Vec<(f64, f64)>)>;
    let mut by_case: Vec<(String, Lines)> = Vec::new();
    for ((case, method), g) in bench::groups(rows) {
        let pts: Vec<(f64, f64)> = g.iter().map(|r| (r.seconds, r.error)).collect();
        match by_case.iter_mut().find(|(c, _)| *c == case) {
            Some((_, v)) => v.push((method, pts)),
            None => by_case.push((case, vec![(method, pts)])),
        }
    }
    for (k, (case, methods)) in by_case.iter().enumerate() {
        let mut p = LinePlot::new(case, "wall time (s)", "error").log_log();
        for (i, (m, pts)) in methods.iter().enumerate() {
            p.add(m, pts.clone(), Style::LinePoints, i);
        }
        let name = format!("bench_{k}.svg");
        p.save(&dir.file(&name))?;
        md.push_str(&format!("\n![{case}]({name})\n"));
        plots.push(dir.file(&name).display().to_string());
    }
    Ok(plots)
}
