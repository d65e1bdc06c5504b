//! The study's tables (CSV + Markdown), figures (SVG) and `report.md`, with the thesis's values
//! beside ours where it gives them (Tables 2.1, 2.2, 3.1 of the thesis; u_max of Table 3.1 is
//! the closed form u_max = (n+1)^(1/n) - 1 of SPEC.md §3, eq. 3.42).

use super::config::{StudyConfig, SurfaceKindName};
use super::fit_output::write_fit_files;
use super::run::StudyResults;
use crate::error::Result;
use crate::plot::{heatmap, LinePlot, Style};
use crate::report::{markdown_table, OutputDir};

use super::dynamics::{DynamicsResults, FrcCurve};
use crate::dynamics::branches::stretches;
use crate::dynamics::frc::Method;
use crate::reference::oscillator::u_max;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// A table written as CSV (text cells) and returned as Markdown.
struct Table {
    name: String,
    title: String,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn write(&self, out: &OutputDir) -> Result<String> {
        let mut csv = self.header.join(",");
        csv.push('\n');
        for r in &self.rows {
            let cells: Vec<String> =
                r.iter().map(|c| if c.contains(',') { format!("\"{c}\"") } else { c.clone() }).collect();
            csv.push_str(&cells.join(","));
            csv.push('\n');
        }
        out.write(&format!("tables/{}.csv", self.name), csv.as_bytes())?;
        let h: Vec<&str> = self.header.iter().map(|s| s.as_str()).collect();
        let md = markdown_table(&h, &self.rows);
        out.write(&format!("tables/{}.md", self.name), md.as_bytes())?;
        Ok(format!("### {}\n\n{md}\n([CSV](tables/{}.csv))\n\n", self.title, self.name))
    }
}

/// Write every table, figure and `report.md`; returns the report's Markdown.
pub fn write_report(
    cfg: &StudyConfig,
    config_text: &str,
    res: &StudyResults,
    dynamics: Option<&DynamicsResults>,
    out: &OutputDir,
) -> Result<String> {
    for sub in ["tables", "figures", "cases"] {
        let d = out.file(sub);
        std::fs::create_dir_all(&d).map_err(|e| crate::error::Error::io("cannot create directory", &d, e))?;
    }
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
        let grid = cfg.grid(cfg.surface_index(&spec.surface), res.quick);
        let flat = crate::surface::HeightMap {
            length: cfg.surface_defaults.length,
            n: grid,
            z: vec![0.0; grid * grid],
            source: None,
        };
        let c = cfg.contact_case(0, flat, res.quick);
        md.push_str(&format!(
            "Resolution used: grid {grid} × {grid}, {} steps to δ_max = {:e} m, {:?}, mesh {:?}.\n\n",
            c.steps, c.delta_max, c.space, c.mesh
        ));
    }
    md.push_str(&format!(
        "Stages computed in this run: {}; reused from a previous run: {}.\n\n",
        res.computed, res.reused
    ));

    md.push_str("## Tables\n\nThe thesis's values (its own random surfaces, ANSYS) are printed beside ours; a different realisation gives different numbers, the trends are what carries over (SPEC.md §2).\n\n");
    for t in tables(cfg, res) {
        md.push_str(&t.write(out)?);
    }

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

    if let Some(d) = dynamics {
        md.push_str(&dynamics_section(cfg, d, out)?);
    }

    md.push_str("## Surfaces\n\n");
    for (i, s) in cfg.surface.iter().enumerate() {
        let kind = cfg.surface_kind(i, 0);
        let map = crate::surface::HeightMap::generate(&kind, cfg.grid(i, res.quick))?;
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
    md.push_str(&format!("\n## Study file\n\n```toml\n{}\n```\n", config_text.trim_end()));
    out.write("report.md", md.as_bytes())?;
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

/// Tables 2.1, 2.2, 3.1 (for cases tagged with them) and the per-case fit summary.
fn tables(cfg: &StudyConfig, res: &StudyResults) -> Vec<Table> {
    let tagged = |t: &str| -> Vec<usize> {
        (0..cfg.case.len()).filter(|&c| cfg.case[c].tables.iter().any(|x| x == t)).collect()
    };
    let seeds = res.seeds > 1;
    let ours = |c: usize| -> Vec<String> {
        let f = &res.runs[c][0].fit;
        let mut v = vec![format!("{:.4}", f.k), format!("{:.4}", f.n), format!("[{:.4}, {:.4}]", f.n_ci[0], f.n_ci[1])];
        if seeds {
            let (k, n) = res.spread(c);
            v.push(format!("{:.4} ± {:.4}", k.mean, k.std));
            v.push(format!("{:.4} ± {:.4}", n.mean, n.std));
        }
        v
    };
    let mut our_header = vec!["k".to_string(), "n".into(), "n 95 % CI".into()];
    if seeds {
        our_header.push(format!("k mean ± sd ({} seeds)", res.seeds));
        our_header.push(format!("n mean ± sd ({} seeds)", res.seeds));
    }
    let wm = |c: usize| -> (String, String) {
        let s = &cfg.surface[cfg.surface_index(&cfg.case[c].surface)];
        match s.kind {
            SurfaceKindName::Wm => (s.roughness.map_or("–".into(), |g| format!("{g:.2e}")), opt(s.dimension, 2)),
            _ => (format!("{:?}", s.kind), "–".into()),
        }
    };
    let mut out = Vec::new();

    let t21 = tagged("2.1");
    if !t21.is_empty() {
        let mut header = vec!["case".to_string(), "G (m)".into(), "D".into()];
        header.extend(our_header.clone());
        header.extend(["thesis k".to_string(), "thesis n".into()]);
        let rows = t21
            .iter()
            .map(|&c| {
                let (g, d) = wm(c);
                let mut r = vec![cfg.case[c].name.clone(), g, d];
                r.extend(ours(c));
                r.extend([opt(cfg.case[c].thesis_k, 4), opt(cfg.case[c].thesis_n, 4)]);
                r
            })
            .collect();
        out.push(Table {
            name: "table_2_1".into(),
            title: "Table 2.1: k and n against D and G (elastic)".into(),
            header,
            rows,
        });
    }
    let t22 = tagged("2.2");
    if !t22.is_empty() {
        let mut header = vec!["case".to_string(), "Y (MPa)".into(), "E_t (GPa)".into()];
        header.extend(our_header.clone());
        header.extend(["thesis k".to_string(), "thesis n".into()]);
        let rows = t22
            .iter()
            .map(|&c| {
                let m = &cfg.material[cfg.material_index(&cfg.case[c].material)];
                let mut r = vec![
                    cfg.case[c].name.clone(),
                    m.yield_strength.map_or("N/A".into(), |y| format!("{:.1}", y / 1e6)),
                    m.tangent_modulus.map_or("linear elastic".into(), |e| format!("{:.0}", e / 1e9)),
                ];
                r.extend(ours(c));
                r.extend([opt(cfg.case[c].thesis_k, 5), opt(cfg.case[c].thesis_n, 4)]);
                r
            })
            .collect();
        out.push(Table {
            name: "table_2_2".into(),
            title: "Table 2.2: k and n against E_t and Y (D = 2.4, G = 1.36e-11 m)".into(),
            header,
            rows,
        });
    }
    let t31 = tagged("3.1");
    if !t31.is_empty() {
        let header = ["case", "G (m)", "D", "n", "u_max", "thesis n", "thesis u_max", "u_max from thesis n"]
            .map(String::from)
            .to_vec();
        let rows = t31
            .iter()
            .map(|&c| {
                let (g, d) = wm(c);
                let n = res.runs[c][0].fit.n;
                vec![
                    cfg.case[c].name.clone(),
                    g,
                    d,
                    format!("{n:.4}"),
                    format!("{:.4}", u_max(n)),
                    opt(cfg.case[c].thesis_n, 4),
                    opt(cfg.case[c].thesis_u_max, 4),
                    opt(cfg.case[c].thesis_n.map(u_max), 4),
                ]
            })
            .collect();
        out.push(Table {
            name: "table_3_1".into(),
            title: "Table 3.1: u_max = (n+1)^(1/n) - 1 before contact loss".into(),
            header,
            rows,
        });
    }
    let header = [
        "case",
        "window (steps)",
        "n (window)",
        "n_loc min",
        "n_loc max",
        "piecewise n",
        "breakpoints δ*",
        "final A_c/A_0",
        "warnings",
    ]
    .map(String::from)
    .to_vec();
    let rows = (0..cfg.case.len())
        .map(|c| {
            let run = &res.runs[c][0];
            let f = &run.fit;
            let nl: Vec<f64> = f.local_exponent.iter().map(|e| e.n_loc).collect();
            let (lo, hi) = nl.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            vec![
                cfg.case[c].name.clone(),
                format!("{}-{} ({})", f.window.first_step, f.window.last_step, f.window.rule),
                format!("{:.4}", f.n),
                format!("{lo:.3}"),
                format!("{hi:.3}"),
                f.segments.iter().map(|s| format!("{:.3}", s.n)).collect::<Vec<_>>().join(" / "),
                f.breakpoints.iter().map(|b| format!("{b:.3e}")).collect::<Vec<_>>().join(" / "),
                run.contact_fraction().last().map_or("–".into(), |p| format!("{:.3}", p.1)),
                f.warnings.len().to_string(),
            ]
        })
        .collect();
    out.push(Table { name: "fits".into(), title: "Fit diagnostics per case (first realisation)".into(), header, rows });
    out
}

/// Add an FRC to a plot: stable stretches solid, unstable dashed, one colour per curve
/// (the stretches of [`stretches`], as in the `frc` command).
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
