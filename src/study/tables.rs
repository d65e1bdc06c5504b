//! The study's tables: the thesis's Tables 2.1 (k, n against D and G), 2.2 (against E_t and Y)
//! and 3.1 (u_max = (n+1)^(1/n) - 1, the thesis's eq. 3.42) for the cases tagged with them,
//! our values beside the thesis's, and the per-case fit diagnostics. Each is written as CSV
//! (through the `csv` crate) and Markdown.

use super::config::{MaterialSpec, StudyConfig, SurfaceKindName, SurfaceSpec};
use super::run::StudyResults;
use crate::error::{Error, Result};
use crate::reference::oscillator::u_max;
use crate::report::{markdown_table, OutputDir};

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// A table written as CSV (text cells) and returned as Markdown.
pub struct Table {
    pub name: String,
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Write `tables/NAME.csv` and `tables/NAME.md`; returns the Markdown section.
    pub fn write(&self, out: &OutputDir) -> Result<String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let file = format!("tables/{}.csv", self.name);
        let csv_err = |e: csv::Error| Error::io("cannot write table", out.file(&file), e.into());
        w.write_record(&self.header).map_err(csv_err)?;
        for r in &self.rows {
            w.write_record(r).map_err(csv_err)?;
        }
        let bytes = w.into_inner().map_err(|e| Error::io("cannot write table", out.file(&file), e.into_error()))?;
        out.write(&file, &bytes)?;
        let h: Vec<&str> = self.header.iter().map(|s| s.as_str()).collect();
        let md = markdown_table(&h, &self.rows);
        out.write(&format!("tables/{}.md", self.name), md.as_bytes())?;
        Ok(format!("### {}\n\n{md}\n([CSV](tables/{}.csv))\n\n", self.title, self.name))
    }
}

/// What the tables need of the config and the results, with each case's surface and material.
struct Ctx<'a> {
    cfg: &'a StudyConfig,
    res: &'a StudyResults,
    surface: Vec<&'a SurfaceSpec>,
    material: Vec<&'a MaterialSpec>,
}

impl Ctx<'_> {
    fn tagged(&self, t: &str) -> Vec<usize> {
        (0..self.cfg.case.len()).filter(|&c| self.cfg.case[c].tables.iter().any(|x| x == t)).collect()
    }
    /// Our k, n, n's interval (and the spread over realisations when there are several).
    fn ours(&self, c: usize) -> Vec<String> {
        let f = &self.res.runs[c][0].fit;
        let mut v = vec![format!("{:.4}", f.k), format!("{:.4}", f.n), format!("[{:.4}, {:.4}]", f.n_ci[0], f.n_ci[1])];
        if self.res.seeds > 1 {
            let (k, n) = self.res.spread(c);
            v.push(format!("{:.4} ± {:.4}", k.mean, k.std));
            v.push(format!("{:.4} ± {:.4}", n.mean, n.std));
            // 95 % CI of the mean: t_{0.975, K-1} sd / √K (realisations independent).
            let half =
                |s: &super::run::Spread| crate::fit::t_quantile_975(s.count - 1) * s.std / (s.count as f64).sqrt();
            v.push(format!("{:.4} ± {:.4}", k.mean, half(&k)));
            v.push(format!("{:.4} ± {:.4}", n.mean, half(&n)));
        }
        v
    }
    fn our_header(&self) -> Vec<String> {
        let mut h = vec!["k".to_string(), "n".into(), "n 95 % CI".into()];
        if self.res.seeds > 1 {
            h.push(format!("k mean ± sd ({} seeds)", self.res.seeds));
            h.push(format!("n mean ± sd ({} seeds)", self.res.seeds));
            h.push("k mean ± 95 % CI".into());
            h.push("n mean ± 95 % CI".into());
        }
        h
    }
    /// (G, D) of case `c`'s surface.
    fn wm(&self, c: usize) -> (String, String) {
        let s = self.surface[c];
        match s.kind {
            SurfaceKindName::Wm => (s.roughness.map_or("–".into(), |g| format!("{g:.2e}")), opt(s.dimension, 2)),
            _ => (format!("{:?}", s.kind), "–".into()),
        }
    }
}

/// Tables 2.1, 2.2, 3.1 (for cases tagged with them) and the per-case fit summary.
pub fn tables(cfg: &StudyConfig, res: &StudyResults) -> Result<Vec<Table>> {
    let of_case = |c: &super::config::CaseSpec| -> Result<(&SurfaceSpec, &MaterialSpec)> {
        Ok((&cfg.surface[cfg.surface_index(&c.surface)?], &cfg.material[cfg.material_index(&c.material)?]))
    };
    let pairs = cfg.case.iter().map(of_case).collect::<Result<Vec<_>>>()?;
    let ctx =
        Ctx { cfg, res, surface: pairs.iter().map(|p| p.0).collect(), material: pairs.iter().map(|p| p.1).collect() };
    let mut out: Vec<Table> =
        [table_2_1(&ctx), table_2_2(&ctx), table_3_1(&ctx), ensemble(&ctx)].into_iter().flatten().collect();
    out.push(diagnostics(&ctx));
    Ok(out)
}

fn table_2_1(ctx: &Ctx) -> Option<Table> {
    let cases = ctx.tagged("2.1");
    if cases.is_empty() {
        return None;
    }
    let mut header = vec!["case".to_string(), "G (m)".into(), "D".into()];
    header.extend(ctx.our_header());
    header.extend(["thesis k".to_string(), "thesis n".into()]);
    let rows = cases
        .iter()
        .map(|&c| {
            let (g, d) = ctx.wm(c);
            let case = &ctx.cfg.case[c];
            let mut r = vec![case.name.clone(), g, d];
            r.extend(ctx.ours(c));
            r.extend([opt(case.thesis_k, 4), opt(case.thesis_n, 4)]);
            r
        })
        .collect();
    Some(Table { name: "table_2_1".into(), title: "Table 2.1: k and n against D and G (elastic)".into(), header, rows })
}

fn table_2_2(ctx: &Ctx) -> Option<Table> {
    let cases = ctx.tagged("2.2");
    if cases.is_empty() {
        return None;
    }
    let mut header = vec!["case".to_string(), "Y (MPa)".into(), "E_t (GPa)".into()];
    header.extend(ctx.our_header());
    header.extend(["thesis k".to_string(), "thesis n".into()]);
    let rows = cases
        .iter()
        .map(|&c| {
            let m = ctx.material[c];
            let case = &ctx.cfg.case[c];
            let mut r = vec![
                case.name.clone(),
                m.yield_strength.map_or("N/A".into(), |y| format!("{:.1}", y / 1e6)),
                m.tangent_modulus.map_or("linear elastic".into(), |e| format!("{:.0}", e / 1e9)),
            ];
            r.extend(ctx.ours(c));
            r.extend([opt(case.thesis_k, 5), opt(case.thesis_n, 4)]);
            r
        })
        .collect();
    Some(Table {
        name: "table_2_2".into(),
        title: "Table 2.2: k and n against E_t and Y (D = 2.4, G = 1.36e-11 m)".into(),
        header,
        rows,
    })
}

fn table_3_1(ctx: &Ctx) -> Option<Table> {
    let cases = ctx.tagged("3.1");
    if cases.is_empty() {
        return None;
    }
    let header = ["case", "G (m)", "D", "n", "u_max", "thesis n", "thesis u_max", "u_max from thesis n"]
        .map(String::from)
        .to_vec();
    let rows = cases
        .iter()
        .map(|&c| {
            let (g, d) = ctx.wm(c);
            let n = ctx.res.runs[c][0].fit.n;
            let case = &ctx.cfg.case[c];
            vec![
                case.name.clone(),
                g,
                d,
                format!("{n:.4}"),
                format!("{:.4}", u_max(n)),
                opt(case.thesis_n, 4),
                opt(case.thesis_u_max, 4),
                opt(case.thesis_n.map(u_max), 4),
            ]
        })
        .collect();
    Some(Table {
        name: "table_3_1".into(),
        title: "Table 3.1: u_max = (n+1)^(1/n) - 1 before contact loss".into(),
        header,
        rows,
    })
}

/// With K > 1 realisations: every case (tagged for a thesis table or not: pressure-capped
/// variants, resolution series) with its grid, material, k and n as mean ± 95 % CI, and the
/// thesis values where the file gives them.
fn ensemble(ctx: &Ctx) -> Option<Table> {
    if ctx.res.seeds <= 1 {
        return None;
    }
    let mut header = vec!["case".to_string(), "G (m)".into(), "D".into(), "grid".into(), "material".into()];
    header.extend(ctx.our_header().into_iter().skip(3));
    header.extend(["thesis k".to_string(), "thesis n".into()]);
    let rows = (0..ctx.cfg.case.len())
        .map(|c| {
            let (g, d) = ctx.wm(c);
            let case = &ctx.cfg.case[c];
            let si = ctx.cfg.surface_index(&case.surface).unwrap_or(0);
            let grid = ctx.cfg.grid(si, ctx.res.quick);
            let mut r = vec![case.name.clone(), g, d, format!("{grid}"), ctx.material[c].name.clone()];
            r.extend(ctx.ours(c).into_iter().skip(3));
            r.extend([opt(case.thesis_k, 4), opt(case.thesis_n, 4)]);
            r
        })
        .collect();
    Some(Table {
        name: "ensemble".into(),
        title: format!("k and n over {} realisations per case (mean ± sd, mean ± 95 % CI)", ctx.res.seeds),
        header,
        rows,
    })
}

fn diagnostics(ctx: &Ctx) -> Table {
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
    let rows = (0..ctx.cfg.case.len())
        .map(|c| {
            let run = &ctx.res.runs[c][0];
            let f = &run.fit;
            let nl: Vec<f64> = f.local_exponent.iter().map(|e| e.n_loc).collect();
            let (lo, hi) = nl.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            vec![
                ctx.cfg.case[c].name.clone(),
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
    Table { name: "fits".into(), title: "Fit diagnostics per case (first realisation)".into(), header, rows }
}
