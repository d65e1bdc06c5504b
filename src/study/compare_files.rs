//! The files of a comparison of solvers on one case, written the same way by the `compare`
//! command and by `rc.compare` from Python: `compare.md` and `compare.csv` (the results table:
//! status, max_rel_diff of P against the reference, k, n, DOFs), `compare.svg` (P* against δ*
//! of every solver), and each solver's seconds and peak memory in `run.json` (run facts kept
//! apart from the results, so that the result files can be diffed).

use super::compare::SolverRow;
use crate::error::Result;
use crate::plot::{LinePlot, Style};
use crate::report::{markdown_table, OutputDir, RunInfo};

/// The results table's header.
pub const HEADER: [&str; 6] = ["solver", "status", "max rel diff P", "k", "n", "DOFs"];

/// The results table: one row of text per solver ("–" where a value is missing).
pub fn table(rows: &[SolverRow]) -> Vec<Vec<String>> {
    let f = |v: Option<f64>, p: usize| v.map_or("–".to_string(), |x| format!("{x:.p$}"));
    rows.iter()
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
        .collect()
}

/// Write compare.md, compare.csv, compare.svg into `out` and the solvers' costs into `run`'s
/// run.json.
pub fn write(rows: &[SolverRow], run: &mut RunInfo, out: &OutputDir) -> Result<()> {
    let table = table(rows);
    let costs: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| serde_json::json!({"solver": r.name, "seconds": r.seconds, "peak_memory_bytes": r.peak_memory_bytes}))
        .collect();
    run.set("solvers", &costs).write(out)?;
    out.write("compare.md", markdown_table(&HEADER, &table).as_bytes())?;
    let mut csv = HEADER.join(",") + "\n";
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
    Ok(())
}
