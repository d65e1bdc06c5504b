//! The study's tables (CSV + Markdown), figures (SVG) and `report.md`, with the thesis's values
//! beside ours where it gives them (Tables 2.1, 2.2, 3.1 of the thesis; u_max of Table 3.1 is
//! the closed form u_max = (n+1)^(1/n) - 1, the thesis's eq. 3.42; docs/theory.md).

use super::config::StudyConfig;
use super::fit_output::write_fit_files;
use super::run::StudyResults;
use super::tables::{tables, Table};
use crate::error::Result;
use crate::plot::{heatmap, LinePlot, Style};
use crate::report::OutputDir;

use super::dynamics::{DynamicsResults, FrcCurve};
use crate::dynamics::branches::stretches;
use crate::dynamics::frc::Method;

/// What [`write_report`] wrote.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Written {
    /// The report's Markdown.
    pub markdown: String,
    /// Stages the report's series (`[map]`, `[adhesion]`) computed and reused: with the static
    /// and dynamics stages', the counts of `run.json`.
    pub computed: usize,
    pub reused: usize,
}

/// Write every table, figure and `report.md`, running (or reusing) the `[map]` and
/// `[adhesion]` series on the way.
pub fn write_report(
    cfg: &StudyConfig,
    config_text: &str,
    res: &StudyResults,
    dynamics: Option<&DynamicsResults>,
    out: &OutputDir,
) -> Result<Written> {
    for sub in ["tables", "figures", "cases"] {
        let d = out.file(sub);
        std::fs::create_dir_all(&d).map_err(|e| crate::error::Error::io("cannot create directory", &d, e))?;
    }
    let mut md = header(cfg, res)?;
    md.push_str("## Tables\n\nThe thesis's values (its own random surfaces, ANSYS) are printed beside ours; a different realisation gives different numbers, the trends are what carries over (docs/theory.md, the static contact problem).\n\n");
    for t in tables(cfg, res)? {
        md.push_str(&t.write(out)?);
    }

    md.push_str(&curve_figures(cfg, res, out)?);
    md.push_str(&case_fits(cfg, res, out)?);
    if let Some(d) = dynamics {
        md.push_str(&dynamics_section(cfg, d, out)?);
    }
    let mut map_failures = vec![];
    let mut adhesion_failures: Vec<String> = vec![];
    let (mut computed, mut reused) = (0, 0);
    if let Some(spec) = &cfg.map {
        let maps = super::map::run_maps(cfg, spec, res, out)?;
        (computed, reused) = (computed + maps.computed, reused + maps.reused);
        md.push_str(&super::map::map_section(&maps, spec.damping(cfg), out)?);
        map_failures = maps.failures;
    }
    if let Some(spec) = &cfg.adhesion {
        let series = super::adhesion::run_adhesion(cfg, spec, res, out)?;
        (computed, reused) = (computed + series.computed, reused + series.reused);
        md.push_str(&super::adhesion::adhesion_section(&series, out)?);
        adhesion_failures = series.failures;
    }

    md.push_str(&surfaces(cfg, res, out)?);
    md.push_str(&format!("\n## Study file\n\n```toml\n{}\n```\n", config_text.trim_end()));
    out.write("report.md", md.as_bytes())?;
    // The report holds what worked and what failed; the run still fails.
    if let Some(first) = map_failures.first() {
        return Err(crate::error::Error::Other(format!(
            "{} map stage(s) failed (listed in {}); the first: {first}",
            map_failures.len(),
            out.file("report.md").display()
        )));
    }
    if let Some(first) = adhesion_failures.first() {
        return Err(crate::error::Error::Other(format!(
            "{} adhesion stage(s) failed (listed in {}); the first: {first}",
            adhesion_failures.len(),
            out.file("report.md").display()
        )));
    }
    Ok(Written { markdown: md, computed, reused })
}

/// The opening paragraph: solver, resolution, realisations, stages.
fn header(cfg: &StudyConfig, res: &StudyResults) -> Result<String> {
    let mut md = format!("# Study: {}\n\n{}\n\n", cfg.study.name, cfg.study.description);
    md.push_str(&format!(
        "Static solver: **{}**; resolution: **{}**; phase realisations per surface: **{}** (seeds {}..{}).\n\n",
        res.solver,
        if res.quick { "quick (reduced, `[quick]` section)" } else { "full" },
        res.seeds,
        cfg.surface_defaults.seed,
        cfg.surface_defaults.seed + res.seeds as u64 - 1
    ));
    if let Some(spec) = cfg.case.first() {
        let grid = cfg.grid_for(cfg.surface_index(&spec.surface)?, res.quick, &res.solver);
        let flat = crate::surface::HeightMap::closed(cfg.surface_defaults.length, grid, vec![0.0; grid * grid]);
        let c = cfg.contact_case(0, flat, res.quick)?;
        md.push_str(&format!(
            "Resolution used: grid {grid} × {grid}, {} steps to δ_max = {:e} m, {:?}, mesh {:?}.\n\n",
            c.steps, c.delta_max, c.space, c.mesh
        ));
    }
    // How many stages this invocation computed or reused is a fact of the run, not a result:
    // it is in run.json, so that report.md of a resumed study is the fresh study's.
    md.push_str("Stages are stored under `stages/` and reused by a rerun; what this run computed and reused, its timings and host are in `run.json`.\n\n");

    Ok(md)
}

/// The overlay figures of force, n_loc and contact fraction per case group.
fn curve_figures(cfg: &StudyConfig, res: &StudyResults, out: &OutputDir) -> Result<String> {
    let mut md = String::new();
    md.push_str("## Force curves, local exponent and contact fraction\n\n");
    md.push_str("n_loc = d ln P* / d ln δ* shows where one power law is a fair model: where it is flat. The contact fraction A_c / A_0 shows how much of the surface carries the load.\n\n");
    for (group, members) in groups(cfg) {
        let tag = group.replace('.', "_");
        let label = if group == "all" { "all cases".to_string() } else { format!("Table {group} cases") };
        let mut force = LinePlot::new(&format!("P* against δ* ({label})"), "δ*", "P*").log_log();
        let mut nloc = LinePlot::new(&format!("local exponent ({label})"), "δ*", "n_loc = d ln P*/d ln δ*");
        nloc.log_x = true;
        let mut contact = LinePlot::new(&format!("contact fraction ({label})"), "δ*", "A_c / A_0");
        for (colour, &c) in members.iter().enumerate() {
            let run = &res.runs[c][0];
            let name = &cfg.case[c].name;
            force.add(
                name,
                run.curve.normalized().into_iter().filter(|p| p.1 > 0.0).collect(),
                Style::LinePoints,
                colour,
            );
            nloc.add(
                name,
                run.fit.local_exponent.iter().map(|e| (e.delta_star, e.n_loc)).collect(),
                Style::LinePoints,
                colour,
            );
            contact.add(name, run.contact_fraction(), Style::LinePoints, colour);
        }
        for (kind, plot) in [("force", &force), ("nloc", &nloc), ("contact", &contact)] {
            let file = format!("figures/{kind}_{tag}.svg");
            plot.save(&out.file(&file))?;
            md.push_str(&format!("![{kind} {label}]({file})\n\n"));
        }
    }

    Ok(md)
}

/// The fit files and figure of every case and realisation.
fn case_fits(cfg: &StudyConfig, res: &StudyResults, out: &OutputDir) -> Result<String> {
    let mut md = String::new();
    md.push_str("## Per-case fits\n\nEach figure: the log-log data with the single law over its window and the piecewise law, and n_loc beside it. The fit files (`fit.json`) can be passed to the dynamics with `--from-fit`.\n\n");
    for (c, per) in res.runs.iter().enumerate() {
        for run in per {
            let prefix = format!("cases/{}-r{}-", cfg.case[c].name, run.realisation);
            write_fit_files(out, &prefix, &run.curve.normalized(), &run.fit, &cfg.case[c].name)?;
            if run.realisation == 0 {
                md.push_str(&format!("### {}\n\n![fit {}]({prefix}fit.svg)\n\n", cfg.case[c].name, cfg.case[c].name));
                for w in &run.fit.warnings {
                    md.push_str(&format!("- warning: {w}\n"));
                }
                md.push('\n');
            }
        }
    }

    Ok(md)
}

/// A height-map figure and the statistics of every surface (first realisation); for a
/// measured one, what was done to its file.
fn surfaces(cfg: &StudyConfig, res: &StudyResults, out: &OutputDir) -> Result<String> {
    let mut md = String::new();
    md.push_str("## Surfaces\n\n");
    for (i, s) in cfg.surface.iter().enumerate() {
        let map = match cfg.measured_map(i, res.quick, &res.solver) {
            Some(m) => {
                let (map, note) = m?;
                md.push_str(&format!("- {}: measured, {note}\n", s.name));
                map
            }
            None => crate::surface::HeightMap::generate(&cfg.surface_kind(i, 0)?, cfg.grid(i, res.quick))?,
        };
        let xs = map.coords();
        let z: Vec<Vec<f64>> = (0..map.n).map(|a| (0..map.n).map(|b| map.at(a, b)).collect()).collect();
        let file = format!("figures/surface_{}.svg", s.name);
        heatmap(&out.file(&file), &format!("surface {}", s.name), &xs, &xs, &z)?;
        let st = map.stats();
        md.push_str(&format!(
            "- {}: Rq = {:.3e} m, peak = {:.3e} m, rms slope = {:.3} ([figure]({file}))\n",
            s.name, st.rq, st.peak, st.rms_slope
        ));
    }
    Ok(md)
}

/// Case groups for the overlay figures: one per thesis table tag 2.x, or all cases.
fn groups(cfg: &StudyConfig) -> Vec<(String, Vec<usize>)> {
    let mut tags: Vec<String> = cfg.case.iter().flat_map(|c| c.tables.iter().cloned()).filter(|t| t != "3.1").collect();
    tags.sort();
    tags.dedup();
    let mut g: Vec<(String, Vec<usize>)> = tags
        .into_iter()
        .map(|t| (t.clone(), (0..cfg.case.len()).filter(|&c| cfg.case[c].tables.contains(&t)).collect()))
        .collect();
    let untagged: Vec<usize> = (0..cfg.case.len()).filter(|&c| cfg.case[c].tables.iter().all(|t| t == "3.1")).collect();
    if g.is_empty() || !untagged.is_empty() {
        g.push(("all".into(), if g.is_empty() { (0..cfg.case.len()).collect() } else { untagged }));
    }
    g
}

/// Add an FRC to a plot: stable stretches solid, unstable dashed, one colour per curve.
fn add_frc(plot: &mut LinePlot, c: &FrcCurve, colour: usize) {
    for (k, s) in stretches(&c.points, Method::Continuation).iter().enumerate() {
        let label = if k == 0 { c.label.clone() } else { String::new() };
        plot.add(&label, s.omega_amplitude(&c.points), if s.stable { Style::Solid } else { Style::Dashed }, colour);
    }
}

fn dynamics_section(cfg: &StudyConfig, d: &DynamicsResults, out: &OutputDir) -> Result<String> {
    let mut md = format!("## Dynamics\n\nζ = {} (the thesis does not give ζ). Exponents: each case's single-law n. FRCs by shooting with pseudo-arclength continuation: stable branches solid, unstable dashed.\n\n", d.damping_ratio);
    md.push_str("### Free vibration: Ω₀ against u₀ (thesis Figs. 3.4-3.7)\n\n");
    for (group, members) in groups(cfg) {
        let tag = group.replace('.', "_");
        let mut p = LinePlot::new(&format!("natural frequency (cases of {group})"), "u₀", "Ω₀");
        for (colour, &c) in members.iter().enumerate() {
            let f = &d.free[c];
            p.add(&format!("{} (n = {:.3})", f.label, f.n), f.points.clone(), Style::LinePoints, colour);
        }
        let file = format!("figures/free_{tag}.svg");
        p.save(&out.file(&file))?;
        md.push_str(&format!("![free {group}]({file})\n\n"));
    }
    for f in d.free.iter().filter(|f| !f.failures.is_empty()) {
        md.push_str(&format!("- {} (n = {:.4}): Ω₀ not computed at {}\n", f.label, f.n, f.failures.join("; ")));
    }
    let free_rows: Vec<Vec<f64>> =
        d.free.iter().flat_map(|f| f.points.iter().map(move |&(u, w)| vec![f.n, u, w])).collect();
    out.write_csv("tables/free.csv", &["n", "u0", "omega0"], &free_rows)?;
    for (model, curves, what) in [("I", &d.model1, "F̂"), ("II", &d.model2, "Z")] {
        if curves.is_empty() {
            continue;
        }
        md.push_str(&format!("### Model {model} frequency-response curves\n\n"));
        let mut levels: Vec<f64> = curves.iter().map(|c| c.level).collect();
        levels.sort_by(|a, b| a.partial_cmp(b).unwrap());
        levels.dedup();
        let mut rows = Vec::new();
        for level in levels {
            let mut p = LinePlot::new(&format!("Model {model}, {what} = {level}"), "Ω", "amplitude");
            for (colour, c) in curves.iter().filter(|c| c.level == level).enumerate() {
                add_frc(&mut p, c, colour);
                rows.push(vec![
                    c.label.clone(),
                    format!("{:.4}", c.n),
                    format!("{level}"),
                    c.jump_up.map_or("–".into(), |v| format!("{v:.4}")),
                    c.jump_down.map_or("–".into(), |v| format!("{v:.4}")),
                    c.points.iter().any(|p| p.contact_loss).to_string(),
                    c.notes.join("; "),
                ]);
            }
            let file = format!("figures/frc{}_{}.svg", model.len(), format!("{level}").replace('.', "_"));
            p.save(&out.file(&file))?;
            md.push_str(&format!("![Model {model} {what}={level}]({file})\n\n"));
        }
        let t = Table {
            name: format!("frc_model{}", model.len()),
            title: format!("Model {model}: jumps"),
            header: ["curve", "n", what, "jump up Ω", "jump down Ω", "contact loss", "notes"]
                .map(String::from)
                .to_vec(),
            rows,
        };
        md.push_str(&t.write(out)?);
    }
    if !d.phase.is_empty() {
        let mut p = LinePlot::new("free vibration phase portraits", "u", "u'");
        let mut ns: Vec<f64> = d.phase.iter().map(|c| c.n).collect();
        ns.dedup();
        for c in &d.phase {
            let colour = ns.iter().position(|&n| n == c.n).unwrap_or(0);
            p.add(
                &format!("n = {}, u₀ = {}", c.n, c.u0),
                c.points.clone(),
                if c.u0 > 0.0 { Style::Solid } else { Style::Dashed },
                colour,
            );
        }
        p.save(&out.file("figures/phase.svg"))?;
        md.push_str("### Phase portraits\n\n![phase portraits](figures/phase.svg)\n\n");
    }
    Ok(md)
}
