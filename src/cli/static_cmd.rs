//! `roughcontact static`: the force-displacement curve P(δ) of the rough block pressed by a
//! rigid flat, its power-law fit P* = k (δ*)^n over a stated window, force.csv and a log-log
//! plot with the fit.

use super::case_args::CaseArgs;
use super::OutputArgs;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use roughcontact::fe::{Mesher, Space};
use roughcontact::plot::{LinePlot, Style};
use serde_json::json;

/// Which contact solver runs the case.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverArg {
    /// The built-in FE solver (no external program).
    Builtin,
    /// FEniCSx (dolfinx), always on the Gmsh mesh.
    Fenicsx,
    /// FreeFEM, always on the Gmsh mesh.
    Freefem,
    /// CalculiX, always on the Gmsh mesh.
    Calculix,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MesherArg {
    Builtin,
    Gmsh,
}

#[derive(Args, Debug)]
pub struct StaticCmd {
    #[command(flatten)]
    pub case: CaseArgs,
    #[arg(long, value_enum, default_value_t = SolverArg::Builtin)]
    pub solver: SolverArg,
    /// Element layers through the depth.
    #[arg(long, default_value_t = 12)]
    pub layers: usize,
    #[arg(long, value_enum, default_value_t = MesherArg::Builtin)]
    pub mesher: MesherArg,
    /// Fit window: lowest δ as a fraction of δ_max.
    #[arg(long, default_value_t = 0.1)]
    pub fit_from: f64,
    /// Fit window: highest δ as a fraction of δ_max.
    #[arg(long, default_value_t = 1.0)]
    pub fit_to: f64,
    #[command(flatten)]
    pub out: OutputArgs,
}

pub fn run(a: StaticCmd) -> Result<()> {
    a.out.check()?;
    if !(a.fit_from >= 0.0 && a.fit_from < a.fit_to && a.fit_to <= 1.0) {
        bail!("invalid fit window --fit-from {} --fit-to {}: need 0 <= from < to <= 1", a.fit_from, a.fit_to);
    }
    let mesher = match a.mesher {
        MesherArg::Builtin => Mesher::Builtin,
        MesherArg::Gmsh => Mesher::Gmsh,
    };
    let (case, space_note) = a.case.case(mesher, a.layers, 1)?;
    let curve = match a.solver {
        SolverArg::Builtin if mesher == Mesher::Builtin => {
            let mesh = roughcontact::fe::solver::case_mesh(&case)?;
            let bar = a.out.progress(case.steps as u64, "static");
            let c = roughcontact::fe::solve_on_mesh(&mesh, &case, &mut |_| bar.inc(1))?;
            bar.finish_and_clear();
            c
        }
        // External solvers and the built-in one on the Gmsh mesh; deck and logs kept in DIR/work-<solver>.
        other => {
            let name = format!("{other:?}").to_lowercase();
            let work = roughcontact::fe::WorkDir::at(a.out.output.join(format!("work-{name}")))?;
            roughcontact::solvers::solver_by_name(&name, mesher)?.solve(&case, &work)?
        }
    };
    let norm = curve.normalized();
    let (lo, hi) = (a.fit_from * case.delta_max, a.fit_to * case.delta_max);
    let window: Vec<(f64, f64)> = curve
        .points
        .iter()
        .zip(&norm)
        .filter(|(p, _)| p.delta >= lo * (1.0 - 1e-12) && p.delta <= hi * (1.0 + 1e-12))
        .map(|(_, n)| *n)
        .collect();
    let fit = roughcontact::fit::power_law(&window);
    let dir = a.out.create()?;
    let rows: Vec<Vec<f64>> = curve
        .points
        .iter()
        .zip(&norm)
        .map(|(p, n)| {
            vec![p.delta, p.force, n.0, n.1, p.contact_nodes.unwrap_or(0) as f64, p.contact_area.unwrap_or(0.0)]
        })
        .collect();
    let csv = dir.write_csv(
        "force.csv",
        &["delta", "force", "delta_star", "force_star", "contact_nodes", "contact_area"],
        &rows,
    )?;
    let positive: Vec<(f64, f64)> = norm.iter().cloned().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
    let mut plot =
        LinePlot::new(&format!("P*(δ*), {} solver", curve.solver), "δ* = δ / L", "P* = P / (A₀ E')").log_log();
    plot.add("FE", positive, Style::Points, 0);
    if let Some(f) = &fit {
        let fitted: Vec<(f64, f64)> = window.iter().map(|p| (p.0, f.eval(p.0))).collect();
        plot.add(&format!("fit k = {:.4}, n = {:.4}", f.k, f.n), fitted, Style::Solid, 1);
    }
    let svg = dir.file("force.svg");
    plot.save(&svg)?;
    let curve_json: Vec<serde_json::Value> = curve
        .points
        .iter()
        .zip(&norm)
        .map(|(p, n)| json!({"delta": p.delta, "force": p.force, "delta_star": n.0, "force_star": n.1, "contact_nodes": p.contact_nodes, "contact_area": p.contact_area}))
        .collect();
    let fit_json =
        fit.map(|f| json!({"k": f.k, "n": f.n, "r2": f.r2, "k_ci": f.k_ci, "n_ci": f.n_ci, "points": f.points}));
    let files = [csv.display().to_string(), svg.display().to_string()];
    let v = json!({
        "curve": curve_json,
        "fit": fit_json,
        "fit_window": {"delta_from": lo, "delta_to": hi},
        "dofs": curve.dofs,
        "seconds": curve.seconds,
        "solver": curve.solver,
        "space": if case.space == Space::TwoD { "2d" } else { "3d" },
        "space_note": space_note,
        "peak_memory_bytes": curve.peak_memory_bytes,
        "files": files,
    });
    let last = curve.points.last().expect("at least one step");
    let fit_text = match fit {
        Some(f) => format!(
            "P* = {:.6} (δ*)^{:.6}  (R² = {:.6}, n 95% CI [{:.4}, {:.4}], {} points)",
            f.k, f.n, f.r2, f.n_ci[0], f.n_ci[1], f.points
        ),
        None => "no fit: fewer than 2 points with P > 0 in the window".to_string(),
    };
    let human = format!(
        "static: {space_note}\nsolver {}, {} DOFs, {} steps in {:.2} s\nδ_max = {:e} m: P = {:e} N, {} nodes in contact, area {:e} m²\nfit over δ in [{lo:e}, {hi:e}] m: {fit_text}\nwrote {}\n",
        curve.solver,
        curve.dofs,
        curve.points.len(),
        curve.seconds,
        last.delta,
        last.force,
        last.contact_nodes.unwrap_or(0),
        last.contact_area.unwrap_or(0.0),
        files.join(", "),
    );
    a.out.emit(&v, &human);
    Ok(())
}
