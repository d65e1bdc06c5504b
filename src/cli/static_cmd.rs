//! `roughcontact static`: the force-displacement curve P(δ) of the rough block pressed by a
//! rigid flat, its power-law fit P* = k (δ*)^n over a stated window, force.csv and a log-log
//! plot with the fit.

use super::bem_args::{self, BemArgs, BoundaryArg};
use super::case_args::{inputs, CaseArgs, TimeoutArgs};
use super::OutputArgs;
use anyhow::Context;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use roughcontact::external::gmsh::MeshFormat;
use roughcontact::external::tamaas::Control;
use roughcontact::external::Tamaas;
use roughcontact::fe::{ContactCase, ContactSolver, ForceCurve, Mesher, Space};
use roughcontact::fit::PowerLaw;
use roughcontact::plot::{LinePlot, Style};
use roughcontact::report::{OutputDir, RunInfo};
use roughcontact::solvers::static_options::StaticOptions;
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
    /// Tamaas, the periodic FFT-BEM half-space (no mesh; --python or TAMAAS_PYTHON).
    Tamaas,
    /// FFT boundary elements on an elastic half-space (--boundary, --tolerance, --load, --hardness).
    Bem,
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
    /// Tamaas: the Python interpreter that imports tamaas (default: $TAMAAS_PYTHON, else the
    /// first python3 on PATH that does).
    #[arg(long, value_name = "PATH")]
    pub python: Option<std::path::PathBuf>,
    /// Element layers through the depth.
    #[arg(long, default_value_t = StaticOptions::default().layers)]
    pub layers: usize,
    #[arg(long, value_enum, default_value_t = MesherArg::Builtin)]
    pub mesher: MesherArg,
    /// Fit window: lowest δ as a fraction of δ_max.
    #[arg(long, default_value_t = StaticOptions::default().fit_from)]
    pub fit_from: f64,
    /// Fit window: highest δ as a fraction of δ_max.
    #[arg(long, default_value_t = StaticOptions::default().fit_to)]
    pub fit_to: f64,
    #[command(flatten)]
    pub timeout: TimeoutArgs,
    #[command(flatten)]
    pub bem: BemArgs,
    #[command(flatten)]
    pub out: OutputArgs,
    /// The flags given on the command line (not defaulted), filled by `cli::parse`: a
    /// solver-specific one given to a solver that does not use it is refused.
    #[arg(skip)]
    pub given: Vec<String>,
}

impl StaticCmd {
    /// The solver as it names itself (`builtin-gmsh` on the Gmsh mesh, `bem-free` with
    /// `--boundary free`), the name [`roughcontact::solvers::options`] speaks of.
    pub fn solver_name(&self) -> &'static str {
        match self.solver {
            SolverArg::Builtin if self.mesher == MesherArg::Gmsh => "builtin-gmsh",
            SolverArg::Builtin => "builtin",
            SolverArg::Fenicsx => "fenicsx",
            SolverArg::Freefem => "freefem",
            SolverArg::Calculix => "calculix",
            SolverArg::Tamaas => "tamaas",
            SolverArg::Bem if self.bem.boundary == BoundaryArg::Free => "bem-free",
            SolverArg::Bem => "bem",
        }
    }

    /// Refuse every given solver-specific flag that the solver does not use.
    pub fn check_flags(&self) -> Result<()> {
        let solver = self.solver_name();
        for flag in &self.given {
            roughcontact::solvers::options::check(solver, flag, flag).map_err(|e| {
                let hint = if e.to_string().contains("builtin-gmsh") {
                    "; builtin-gmsh is --solver builtin --mesher gmsh"
                } else {
                    ""
                };
                anyhow::anyhow!("{e}{hint}")
            })?;
        }
        if self.given.iter().any(|f| f == "--tangent") {
            roughcontact::solvers::options::check_tangent(self.solver_name(), self.case.tangent_modulus)?;
        }
        if self.bem.load.is_some() && self.given.iter().any(|f| f == "--steps") {
            bail!("--steps {} is not used with --load (one step per load): give one of them", self.case.steps);
        }
        Ok(())
    }
}

pub fn run(a: StaticCmd) -> Result<()> {
    a.check_flags()?;
    a.out.check()?;
    let law = a.bem.law()?;
    if !(a.fit_from >= 0.0 && a.fit_from < a.fit_to && a.fit_to <= 1.0) {
        bail!("invalid fit window --fit-from {} --fit-to {}: need 0 <= from < to <= 1", a.fit_from, a.fit_to);
    }
    let mesher = match a.mesher {
        MesherArg::Builtin => Mesher::Builtin,
        MesherArg::Gmsh => Mesher::Gmsh,
    };
    let loads = a.bem.load.as_deref();
    let (mut case, space_note) = a.case.case_for(
        mesher,
        a.layers,
        1,
        matches!(a.solver, SolverArg::Bem | SolverArg::Tamaas),
        loads.is_some(),
    )?;
    if a.solver == SolverArg::Tamaas {
        let control = loads.map_or(Control::Displacement, |w| Control::Load(w.to_vec()));
        Tamaas::check(&case, &control).with_context(|| inputs(&case))?;
    }
    // Locked before the solve: DIR/work-<solver> is in it.
    let dir = a.out.create()?;
    let mut run = RunInfo::start();
    let (curve, bem) = if a.solver == SolverArg::Bem {
        let (r, maps, note) = bem_args::solve(&a.bem, &case, &dir)?;
        (r.curve.clone(), Some((r, maps, note)))
    } else {
        (solve(&a, &case, mesher).with_context(|| inputs(&case))?, None)
    };
    let norm = curve.normalized();
    // Load control: the case's schedule is the δ the loads reached, and the window is over it.
    if let Some(w) = loads {
        case.delta_max = curve.points.iter().map(|p| p.delta).fold(0.0, f64::max);
        case.steps = w.len();
    }
    let top = case.delta_max;
    let window = (a.fit_from * top, a.fit_to * top);
    // With a sweep, the fit is over the approach rows only.
    let sweep = bem.as_ref().and_then(|(r, _, _)| r.sweep.as_ref());
    let approach = |i: usize| sweep.is_none_or(|s| s.steps[i].branch == roughcontact::bem::Branch::Approach);
    let fitted: Vec<(f64, f64)> = curve
        .points
        .iter()
        .zip(&norm)
        .enumerate()
        .filter(|(i, (p, _))| {
            approach(*i) && p.delta >= window.0 * (1.0 - 1e-12) && p.delta <= window.1 * (1.0 + 1e-12)
        })
        .map(|(_, (_, n))| *n)
        .collect();
    let fit = roughcontact::fit::power_law(&fitted);
    let extra: Option<Vec<[f64; 2]>> =
        bem.as_ref().map(|(r, _, _)| r.steps.iter().map(|s| [s.contact_fraction, s.iterations as f64]).collect());
    let adhesive: Option<Vec<(&'static str, f64)>> = bem.as_ref().and_then(|(r, _, _)| {
        r.sweep.as_ref().map(|s| s.steps.iter().map(|st| (st.branch.name(), st.attractive_area * r.depth)).collect())
    });
    let mut files = write_files(&dir, &curve, &norm, &fitted, fit.as_ref(), extra.as_deref(), adhesive.as_deref())?;
    if let Some((_, maps, _)) = &bem {
        files.extend(maps.iter().cloned());
    }
    // Timings and memory vary from run to run: run.json, not the result files.
    run.set("solve_seconds", curve.seconds).set("peak_memory_bytes", curve.peak_memory_bytes).write(&dir)?;
    let mut provenance = roughcontact::external::Provenance::new(&case, &[curve.solver.as_str()]);
    match (a.solver, &a.python) {
        (SolverArg::Tamaas, Some(python)) => provenance.add_tamaas(python),
        (SolverArg::Tamaas, None) => {}
        // builtin-gmsh and FEniCSx leave the MSH 4.1 mesh they solved on in DIR/work-<solver>.
        (SolverArg::Builtin | SolverArg::Fenicsx, _) => {
            let msh = work_path(&a, a.solver).join(MeshFormat::Msh41.file_name());
            provenance.add_case_mesh_from(&case, Some(&msh))
        }
        // The half-space has no mesh: building the FE mesh of a 4096² case only to hash it
        // would need many times the solve's memory.
        (SolverArg::Bem, _) => {}
        _ => provenance.add_case_mesh(&case),
    }
    provenance.write(dir.path())?;
    let curve_json: Vec<serde_json::Value> = curve
        .points
        .iter()
        .zip(&norm)
        .enumerate()
        .map(|(i, (p, n))| {
            let mut v = json!({"delta": p.delta, "force": p.force, "delta_star": n.0, "force_star": n.1, "contact_nodes": p.contact_nodes, "contact_area": p.contact_area});
            if let (Some((r, _, _)), Some(o)) = (&bem, v.as_object_mut()) {
                if let Some(extra) = bem_args::step_json(r, i).as_object() {
                    o.extend(extra.clone());
                }
            }
            v
        })
        .collect();
    let fit_json = fit
        .as_ref()
        .map(|f| json!({"k": f.k, "n": f.n, "r2": f.r2, "k_ci": f.k_ci, "n_ci": f.n_ci, "points": f.points}));
    let mut v = json!({
        "curve": curve_json,
        "fit": fit_json,
        "fit_window": {"delta_from": window.0, "delta_to": window.1},
        "dofs": curve.dofs,
        "seconds": curve.seconds,
        "solver": curve.solver,
        "space": if case.space == Space::TwoD { "2d" } else { "3d" },
        "space_note": space_note,
        "warnings": case.warnings(),
        "peak_memory_bytes": curve.peak_memory_bytes,
        "files": files,
        "provenance": provenance,
        "bem": bem.as_ref().map(|(r, _, note)| json!({"boundary": format!("{:?}", a.bem.boundary).to_lowercase(), "tolerance": a.bem.tolerance, "hardness": if r.hardness.is_finite() { Some(r.hardness) } else { None }, "plastic_model": note})),
    });
    let mut text = human(&curve, &space_note, window, fit.as_ref(), &files);
    if let (Some((r, _, _)), Some(o)) = (&bem, v.as_object_mut()) {
        if r.sweep.is_some() {
            let extra = bem_args::sweep_json(r, law.as_ref(), case.material.e_star());
            if let Some(e) = extra.as_object() {
                o.extend(e.clone());
            }
            text.push_str(&format!(
                "adhesion: pull-off force {}, hysteresis energy {}, {} jump-in and {} pull-off events\n",
                extra["pull_off_force"],
                extra["hysteresis_energy"],
                extra["jump_in"].as_array().map_or(0, |a| a.len()),
                extra["pull_off"].as_array().map_or(0, |a| a.len())
            ));
        }
    }
    a.out.emit(&v, &text);
    Ok(())
}

/// The force curve of `case` from the chosen solver. The built-in solver runs in this process,
/// whose peak resident memory is then reported as its peak memory (external solvers report
/// their child process's).
fn solve(a: &StaticCmd, case: &ContactCase, mesher: Mesher) -> Result<ForceCurve> {
    let mut curve = match a.solver {
        SolverArg::Builtin if mesher == Mesher::Builtin => {
            let mesh = roughcontact::fe::solver::case_mesh(case)?;
            let bar = a.out.progress(case.steps as u64, "static");
            let c = roughcontact::fe::solve_on_mesh(&mesh, case, &mut |_| bar.inc(1))?;
            bar.finish_and_clear();
            c
        }
        // External solvers and the built-in one on the Gmsh mesh; deck and logs kept in DIR/work-<solver>.
        other => {
            let name = format!("{other:?}").to_lowercase();
            let work = roughcontact::fe::WorkDir::at(work_path(a, other))?;
            match (other, a.bem.load.as_deref()) {
                (SolverArg::Tamaas, loads) => {
                    let tamaas = Tamaas { python: a.python.clone(), timeout: a.timeout.duration() };
                    match loads {
                        Some(w) => tamaas.approach_at_loads(case, w, &work)?,
                        None => tamaas.solve(case, &work)?,
                    }
                }
                _ => roughcontact::solvers::solver_with_timeout(&name, mesher, a.timeout.duration())?
                    .solve(case, &work)?,
            }
        }
    };
    if a.solver == SolverArg::Builtin {
        curve.peak_memory_bytes = roughcontact::bench::peak_rss_bytes();
    }
    Ok(curve)
}

/// DIR/work-<solver>: where `solver` keeps its deck, mesh and logs.
fn work_path(a: &StaticCmd, solver: SolverArg) -> std::path::PathBuf {
    a.out.output.join(format!("work-{}", format!("{solver:?}").to_lowercase()))
}

/// force.csv and force.svg (the curve with the fit over the window points `fitted`).
fn write_files(
    dir: &OutputDir,
    curve: &ForceCurve,
    norm: &[(f64, f64)],
    fitted: &[(f64, f64)],
    fit: Option<&PowerLaw>,
    extra: Option<&[[f64; 2]]>,
    adhesive: Option<&[(&'static str, f64)]>,
) -> Result<Vec<String>> {
    let rows: Vec<Vec<f64>> = curve
        .points
        .iter()
        .zip(norm)
        .enumerate()
        .map(|(i, (p, n))| {
            let mut row =
                vec![p.delta, p.force, n.0, n.1, p.contact_nodes.unwrap_or(0) as f64, p.contact_area.unwrap_or(0.0)];
            if let Some(e) = extra {
                row.extend_from_slice(&e[i]);
            }
            row
        })
        .collect();
    let mut header = vec!["delta", "force", "delta_star", "force_star", "contact_nodes", "contact_area"];
    if extra.is_some() {
        header.extend(["contact_fraction", "cg_iterations"]);
    }
    // An adhesive or retract sweep: the loop P(δ) on linear axes, approach and retract.
    let loop_svg = match adhesive {
        Some(rows) => {
            let mut plot =
                LinePlot::new(&format!("P(δ), {} solver, approach and retract", curve.solver), "δ (m)", "P (N)");
            for (k, branch) in ["approach", "retract"].into_iter().enumerate() {
                let pts: Vec<(f64, f64)> = curve
                    .points
                    .iter()
                    .zip(rows)
                    .filter(|(_, r)| r.0 == branch)
                    .map(|(p, _)| (p.delta, p.force))
                    .collect();
                if !pts.is_empty() {
                    plot.add(branch, pts, Style::Solid, k);
                }
            }
            Some(plot.to_svg()?)
        }
        None => None,
    };
    let positive: Vec<(f64, f64)> = norm.iter().cloned().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
    let mut plot =
        LinePlot::new(&format!("P*(δ*), {} solver", curve.solver), "δ* = δ / L", "P* = P / (A₀ E')").log_log();
    plot.add(if curve.solver == "bem" { "BEM" } else { "FE" }, positive, Style::Points, 0);
    if let Some(f) = fit {
        let line: Vec<(f64, f64)> = fitted.iter().map(|p| (p.0, f.eval(p.0))).collect();
        plot.add(&format!("fit k = {:.4}, n = {:.4}", f.k, f.n), line, Style::Solid, 1);
    }
    // The figure is rendered (its data checked) before any file is written.
    let svg_text = plot.to_svg()?;
    let csv = match adhesive {
        None => dir.write_csv("force.csv", &header, &rows)?,
        Some(extra) => {
            // The numeric columns, then `branch` (text) and `attractive_area`.
            let mut numeric = rows.clone();
            for (row, e) in numeric.iter_mut().zip(extra) {
                row.push(e.1);
            }
            let mut all = header.clone();
            all.push("attractive_area");
            roughcontact::report::check_finite("force.csv", &all, &numeric)?;
            header.extend(["branch", "attractive_area"]);
            let mut text = header.join(",");
            text.push('\n');
            for (row, e) in rows.iter().zip(extra) {
                let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
                text.push_str(&format!("{},{},{:e}\n", cells.join(","), e.0, e.1));
            }
            dir.write("force.csv", text.as_bytes())?
        }
    };
    let svg = dir.write("force.svg", svg_text.as_bytes())?;
    let mut out = vec![csv.display().to_string(), svg.display().to_string()];
    if let Some(text) = loop_svg {
        out.push(dir.write("force_loop.svg", text.as_bytes())?.display().to_string());
    }
    Ok(out)
}

/// The human-readable summary.
fn human(
    curve: &ForceCurve,
    space_note: &str,
    (lo, hi): (f64, f64),
    fit: Option<&PowerLaw>,
    files: &[String],
) -> String {
    let last = curve.points.last().expect("at least one step");
    let fit_text = match fit {
        Some(f) => format!(
            "P* = {:.6} (δ*)^{:.6}  (R² = {:.6}, n 95% CI [{:.4}, {:.4}], {} points)",
            f.k, f.n, f.r2, f.n_ci[0], f.n_ci[1], f.points
        ),
        None => "no fit: fewer than 2 points with P > 0 in the window".to_string(),
    };
    format!(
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
    )
}
