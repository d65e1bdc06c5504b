//! `roughcontact study CONFIG.toml -o DIR [--quick] [--seeds K]`: run a study file end to
//! end (surfaces, static contact, fits, report) with resumable stages; or one shard of it
//! (`--shard I/N`), its merge (`--merge-only`), its SLURM scripts (`--emit-slurm`) or what is
//! stored (`--status`): [`super::study_shard`].

use anyhow::Result;
use clap::Args;
use roughcontact::solvers::solver_with_timeout;
use roughcontact::study::dynamics::run_dynamics;
use roughcontact::study::summary::{finish, Finished};
use roughcontact::study::{run_static, Progress, RunOptions, StudyConfig};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct StudyCmd {
    /// The study file (TOML), e.g. fixtures/thesis.toml.
    pub config: PathBuf,
    /// Reduced resolution (the file's [quick] section): for CI and a first look.
    #[arg(long)]
    pub quick: bool,
    /// Repeat every surface over K random phase sets and report the mean and spread of k, n.
    #[arg(long)]
    pub seeds: Option<usize>,
    /// Skip the dynamics stages (surfaces, static contact and fits only).
    #[arg(long)]
    pub no_dynamics: bool,
    /// Static solver, overriding the file's static.solver.
    #[arg(long)]
    pub solver: Option<String>,
    #[command(flatten)]
    pub timeout: super::case_args::TimeoutArgs,
    #[command(flatten)]
    pub shard: super::study_shard::ShardArgs,
    #[command(flatten)]
    pub out: super::OutputArgs,
}

/// Progress bars per stage (hidden under --json or off a terminal).
pub(super) struct Bars<'a> {
    pub out: &'a super::OutputArgs,
    pub bar: Option<indicatif::ProgressBar>,
}

impl Progress for Bars<'_> {
    fn start(&mut self, stage: &str, total: usize) {
        self.bar = Some(self.out.progress(total as u64, stage));
    }
    fn item(&mut self, _label: &str, _reused: bool) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }
    fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}

pub fn run(a: StudyCmd, limits: &super::limits::LimitArgs) -> Result<()> {
    a.out.check()?;
    if a.seeds == Some(0) {
        anyhow::bail!("invalid parameter seeds = 0: need >= 1");
    }
    let text = std::fs::read_to_string(&a.config)
        .map_err(|e| anyhow::anyhow!("cannot read study file {}: {e}", a.config.display()))?;
    let cfg = StudyConfig::parse(&text, &a.config)?;
    let seeds = cfg.seeds(a.seeds);
    let name = a.solver.as_deref().unwrap_or(&cfg.statics.solver);
    let solver = solver_with_timeout(name, cfg.statics.mesh.mesher, a.timeout.duration())?;
    if a.shard.other_mode() {
        return super::study_shard::run(&a, &cfg, solver.as_ref(), limits);
    }
    let estimate = roughcontact::study::estimate::study(&cfg, seeds, a.quick, name);
    if !a.shard.merge_only {
        let what = format!("study {} with {seeds} seed(s)", a.config.display());
        super::limits::check_estimate(&what, estimate, limits)?;
    }
    if a.shard.merge_only && !a.out.output.join("stages").is_dir() {
        anyhow::bail!("--merge-only: {} holds no stages/ (nothing stored to merge)", a.out.output.display());
    }
    let mut out = a.out.create()?;
    if a.shard.merge_only {
        super::study_shard::refuse_missing(&a, &cfg, &out, solver.as_ref())?;
        out = out.reuse_only();
    }
    let run = roughcontact::report::RunInfo::start();
    let mut bars = Bars { out: &a.out, bar: None };
    let opts = RunOptions { quick: a.quick, seeds: a.seeds, select: None };
    let res = run_static(&cfg, &out, opts, solver.as_ref(), &mut bars)?;
    let dynamics = match &cfg.dynamics {
        Some(spec) if !a.no_dynamics => Some(run_dynamics(&cfg, spec, &res, &out, a.quick, &mut bars)?),
        _ => None,
    };
    let Finished { json, computed, reused, report } = finish(&cfg, &text, &res, dynamics.as_ref(), &out, run)?;
    let mut human = format!(
        "study '{}' ({} cases, solver {}, {} seed(s){})\n",
        res.name,
        cfg.case.len(),
        res.solver,
        res.seeds,
        if res.quick { ", quick" } else { "" }
    );
    for (c, spec) in cfg.case.iter().enumerate() {
        let f = &res.runs[c][0].fit;
        human.push_str(&format!(
            "  {:<16} k = {:<10.4} n = {:<8.4} (thesis {}){}\n",
            spec.name,
            f.k,
            f.n,
            spec.thesis_n.map_or("–".into(), |v| format!("{v}")),
            if f.warnings.is_empty() { "" } else { "  [warnings]" }
        ));
    }
    human.push_str(&format!("stages computed {computed}, reused {reused}\nwrote {}\n", report.display()));
    a.out.emit(&json, &human);
    for w in dynamics.as_ref().map(|d| d.partial_failures()).unwrap_or_default() {
        eprintln!("warning: {w}");
    }
    let failures = dynamics.as_ref().map(|d| d.failures()).unwrap_or_default();
    if let Some(first) = failures.first() {
        anyhow::bail!("{} stage(s) failed (listed in {}); the first: {first}", failures.len(), report.display());
    }
    Ok(())
}
