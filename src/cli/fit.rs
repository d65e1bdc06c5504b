//! `roughcontact fit FILE.csv`: fit P* = k (δ*)^n to a force curve, with the local exponent,
//! the fit window, the piecewise law and warnings. Writes fit.json (read back by the dynamics
//! with `--from-fit`), fit_points.csv and fit.svg to `-o DIR`.

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use roughcontact::fit::{analyse, read_curve_csv, FitOptions, Law, Method, WindowChoice};
use roughcontact::study::fit_output::{report_json, write_fit_files};
use std::path::PathBuf;

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawArg {
    /// One power law over the fit window.
    Single,
    /// A continuous piecewise power law over the whole curve (breakpoints by least squares).
    Piecewise,
}

#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodArg {
    /// Least squares on (ln δ*, ln P*).
    Loglog,
    /// Levenberg-Marquardt on the linear scale.
    Nonlinear,
}

#[derive(Args, Debug)]
pub struct FitCmd {
    /// CSV with columns delta_star,force_star (e.g. the force.csv of `roughcontact static`).
    pub file: PathBuf,
    /// Law offered downstream (`--from-fit`): single, or piecewise (segment at the operating point).
    #[arg(long, value_enum, default_value_t = LawArg::Single)]
    pub law: LawArg,
    /// Fit window: auto (longest range where one law holds within --tolerance on n_loc), all,
    /// steps:FIRST,LAST (1-based rows) or delta:LO,HI (δ* bounds).
    #[arg(long, default_value = "auto")]
    pub window: String,
    /// Least-squares problem for the single law's (k, n).
    #[arg(long, value_enum, default_value_t = MethodArg::Loglog)]
    pub method: MethodArg,
    /// Tolerance on n_loc for one power law to hold (automatic window and warnings).
    #[arg(long, default_value_t = FitOptions::default().tolerance)]
    pub tolerance: f64,
    /// Half-width h of the n_loc stencil (local quadratic over 2h+1 points).
    #[arg(long, default_value_t = FitOptions::default().smoothing)]
    pub smoothing: usize,
    /// Number of segments of the piecewise law.
    #[arg(long, default_value_t = FitOptions::default().segments)]
    pub segments: usize,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

pub fn run(a: FitCmd) -> Result<()> {
    a.out.check()?;
    let window: WindowChoice = a.window.parse()?;
    let opts = FitOptions {
        law: if a.law == LawArg::Piecewise { Law::Piecewise } else { Law::Single },
        method: if a.method == MethodArg::Nonlinear { Method::Nonlinear } else { Method::Loglog },
        window,
        tolerance: a.tolerance,
        smoothing: a.smoothing,
        segments: a.segments,
    };
    let curve = read_curve_csv(&a.file)?;
    let report = analyse(&curve, &opts).with_context(|| format!("fitting {}", a.file.display()))?;
    let out = a.out.create()?;
    let title = a.file.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    let files = write_fit_files(&out, "", &curve, &report, &title)?;

    let mut json = report_json(&report)?;
    json["files"] = serde_json::json!(files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>());
    let w = &report.window;
    let mut human = format!(
        "P* = k δ*^n ({:?}, window {} = steps {}-{}, δ* in [{:.4e}, {:.4e}], {} points)\n  k = {:.6} [{:.6}, {:.6}]\n  n = {:.6} [{:.6}, {:.6}]\n  R² = {:.6}\n",
        report.method, w.rule, w.first_step, w.last_step, w.delta_star[0], w.delta_star[1], w.points,
        report.k, report.k_ci[0], report.k_ci[1], report.n, report.n_ci[0], report.n_ci[1], report.r2
    );
    let nl: Vec<f64> = report.local_exponent.iter().map(|e| e.n_loc).collect();
    let (lo, hi) = nl.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    human.push_str(&format!("  n_loc from {lo:.4} to {hi:.4} over the curve\n"));
    for (i, s) in report.segments.iter().enumerate() {
        human.push_str(&format!(
            "  piecewise segment {}: δ* in [{:.4e}, {:.4e}], k = {:.5} [{:.5}, {:.5}], n = {:.4} [{:.4}, {:.4}]\n",
            i + 1,
            s.delta_star[0],
            s.delta_star[1],
            s.k,
            s.k_ci[0],
            s.k_ci[1],
            s.n,
            s.n_ci[0],
            s.n_ci[1]
        ));
    }
    for w in &report.warnings {
        human.push_str(&format!("warning: {w}\n"));
    }
    for f in &files {
        human.push_str(&format!("wrote {}\n", f.display()));
    }
    a.out.emit(&json, &human);
    Ok(())
}
