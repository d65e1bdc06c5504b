//! A study split over processes or a SLURM job array: `--shard I/N` (one shard's chains into
//! DIR's stage store), `--merge-only` (the report from stored stages, refusing to compute),
//! `--emit-slurm --shards N [--partition P] [--account A]` (DIR/slurm/study.sbatch and
//! merge.sbatch) and `--status` (what is stored and pending). The split is the library's
//! ([`roughcontact::study::shard`]); nothing numerical here.

use super::study::{Bars, StudyCmd};
use anyhow::{bail, Context, Result};
use clap::Args;
use roughcontact::budget::Estimate;
use roughcontact::error::Error;
use roughcontact::fe::ContactSolver;
use roughcontact::report::{lock, OutputDir};
use roughcontact::study::adhesion::run_adhesion;
use roughcontact::study::dynamics::run_dynamics;
use roughcontact::study::map::run_maps;
use roughcontact::study::shard::{chains, Chain, ChainKind, Plan, Selection};
use roughcontact::study::slurm::SlurmJob;
use roughcontact::study::{run_static, RunOptions, Silent, StudyConfig};

/// The largest number of shards (a SLURM array is usually capped at 1001 tasks).
const MAX_SHARDS: usize = 100_000;

#[derive(Args, Debug, Clone, Default)]
pub struct ShardArgs {
    /// Compute only shard I of N (0 <= I < N, e.g. $SLURM_ARRAY_TASK_ID/4) into DIR's stage
    /// store; many shards may write into one DIR at once. The study without --shard then
    /// writes the report.
    #[arg(long, value_name = "I/N", value_parser = parse_shard, conflicts_with_all = ["merge_only", "emit_slurm", "status"])]
    pub shard: Option<(usize, usize)>,
    /// Write the report from the stored stages only: refuse to compute anything, listing the
    /// stages still missing.
    #[arg(long, conflicts_with_all = ["emit_slurm", "status"])]
    pub merge_only: bool,
    /// Write DIR/slurm/study.sbatch (a job array, one task per shard) and DIR/slurm/merge.sbatch
    /// (the merge), and print the commands that submit them. Needs --shards N.
    #[arg(long, requires = "shards", conflicts_with = "status")]
    pub emit_slurm: bool,
    /// The number of shards, for --emit-slurm and --status (default for --status: the split
    /// of the shards that ran in DIR).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub shards: Option<usize>,
    /// SLURM partition of the jobs (--emit-slurm).
    #[arg(long, value_name = "P", requires = "emit_slurm")]
    pub partition: Option<String>,
    /// SLURM account charged for the jobs (--emit-slurm).
    #[arg(long, value_name = "A", requires = "emit_slurm")]
    pub account: Option<String>,
    /// CPUs of each array task (--emit-slurm; its ROUGHCONTACT_THREADS) [default: 1].
    #[arg(long, value_name = "C", value_parser = parse_cpus, requires = "emit_slurm")]
    pub cpus_per_task: Option<usize>,
    /// Print the stored and pending stages per case and per shard, and the estimated work
    /// left; computes nothing, locks nothing.
    #[arg(long)]
    pub status: bool,
}

impl ShardArgs {
    /// A mode other than the whole study (which --merge-only still is).
    pub fn other_mode(&self) -> bool {
        self.shard.is_some() || self.emit_slurm || self.status || self.shards.is_some()
    }
}

fn parse_count(s: &str) -> std::result::Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_SHARDS).contains(&n) => Ok(n),
        _ => Err(format!("'{s}': need a whole number of shards from 1 to {MAX_SHARDS}")),
    }
}

fn parse_cpus(s: &str) -> std::result::Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=4096).contains(&n) => Ok(n),
        _ => Err(format!("'{s}': need a whole number of CPUs from 1 to 4096")),
    }
}

/// `I/N` with 0 <= I < N <= [`MAX_SHARDS`].
pub fn parse_shard(s: &str) -> std::result::Result<(usize, usize), String> {
    let bad = || format!("'{s}': need I/N, shard I of N with 0 <= I < N <= {MAX_SHARDS} (e.g. 0/4)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n) = (i.trim().parse::<usize>().map_err(|_| bad())?, n.trim().parse::<usize>().map_err(|_| bad())?);
    if n == 0 || n > MAX_SHARDS || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// `--shard`, `--status` or `--emit-slurm`.
pub fn run(
    a: &StudyCmd,
    cfg: &StudyConfig,
    solver: &dyn ContactSolver,
    limits: &super::limits::LimitArgs,
) -> Result<()> {
    let s = &a.shard;
    if s.shard.is_none() && !s.emit_slurm && !s.status {
        bail!("--shards N goes with --emit-slurm or --status (one shard is --shard I/N)");
    }
    let all = chains(cfg, cfg.seeds(a.seeds), a.quick, solver.name());
    if s.status {
        return status(a, cfg, solver, all);
    }
    if s.emit_slurm {
        return emit_slurm(a, cfg, all);
    }
    let (i, n) = s.shard.expect("a shard");
    shard(a, cfg, solver, Plan::new(all, n), i, limits)
}

fn shard(
    a: &StudyCmd,
    cfg: &StudyConfig,
    solver: &dyn ContactSolver,
    plan: Plan,
    i: usize,
    limits: &super::limits::LimitArgs,
) -> Result<()> {
    let n = plan.shards;
    let sel = plan.selection(i);
    let (loads, peaks) = (plan.loads(), plan.peaks());
    let what = format!("shard {i}/{n} of study {}", a.config.display());
    super::limits::check_estimate(&what, Estimate::new(peaks[i], loads[i]), limits)?;
    let out = OutputDir::create_shard(&a.out.output, i, n)?;
    let mut bars = Bars { out: &a.out, bar: None };
    let opts = RunOptions { quick: a.quick, seeds: a.seeds, select: Some(&sel) };
    let res = run_static(cfg, &out, opts, solver, &mut bars)?;
    let (mut computed, mut reused) = (res.computed, res.reused);
    if let Some(spec) = cfg.dynamics.as_ref().filter(|_| !a.no_dynamics) {
        let d = run_dynamics(cfg, spec, &res, &out, a.quick, &mut bars)?;
        (computed, reused) = (computed + d.computed, reused + d.reused);
    }
    if let Some(spec) = &cfg.map {
        let m = run_maps(cfg, spec, &res, &out)?;
        (computed, reused) = (computed + m.computed, reused + m.reused);
    }
    if let Some(spec) = &cfg.adhesion {
        let m = run_adhesion(cfg, spec, &res, &out)?;
        (computed, reused) = (computed + m.computed, reused + m.reused);
    }
    let mine = plan.owner.iter().filter(|&&o| o == i).count();
    let total: f64 = loads.iter().sum();
    let json = serde_json::json!({
        "study": cfg.study.name, "shard": i, "shards": n, "chains": mine, "chains_total": plan.chains.len(),
        "work": loads[i], "work_total": total, "stages_computed": computed, "stages_reused": reused,
    });
    let human = format!(
        "shard {i}/{n} of study '{}': {mine} of {} chains, estimated work {:.2e} of {:.2e} flops\nstages computed {computed}, reused {reused}\n",
        cfg.study.name,
        plan.chains.len(),
        loads[i],
        total
    );
    a.out.emit(&json, &human);
    Ok(())
}

/// The name of the stored stage a reuse-only run missed, if that is what `e` is.
fn missing_stage(e: &Error) -> Option<String> {
    match e.root() {
        Error::NotFound { what: "stored stage", name } => Some(name.clone()),
        _ => None,
    }
}

/// The first stage of `chain` not stored in `out` (None: all stored), found by running the
/// chain with nothing computed.
fn probe(
    a: &StudyCmd,
    cfg: &StudyConfig,
    out: &OutputDir,
    solver: &dyn ContactSolver,
    chain: ChainKind,
) -> Result<Option<String>> {
    let out = out.clone().reuse_only();
    let sel = Selection::one(chain);
    let opts = RunOptions { quick: a.quick, seeds: a.seeds, select: Some(&sel) };
    let run = || -> roughcontact::error::Result<()> {
        let res = run_static(cfg, &out, opts, solver, &mut Silent)?;
        if let Some(spec) = cfg.dynamics.as_ref().filter(|_| !a.no_dynamics) {
            run_dynamics(cfg, spec, &res, &out, a.quick, &mut Silent)?;
        }
        if let Some(spec) = &cfg.map {
            run_maps(cfg, spec, &res, &out)?;
        }
        if let Some(spec) = &cfg.adhesion {
            run_adhesion(cfg, spec, &res, &out)?;
        }
        Ok(())
    };
    match run() {
        Ok(()) => Ok(None),
        Err(e) => match missing_stage(&e) {
            Some(name) => Ok(Some(name)),
            None => Err(e.into()),
        },
    }
}

/// The surface and static stage files of a chain that are not on disk; else the one `first`
/// (present but stale, or a later stage).
fn missing_files(cfg: &StudyConfig, out: &OutputDir, chain: ChainKind, first: &str) -> Vec<String> {
    let mut files = vec![];
    if let ChainKind::Surface { surface, realisation: r } = chain {
        let s = &cfg.surface[surface];
        files.push(format!("stages/surface-{}-r{r}.json", s.name));
        files.extend(
            cfg.case.iter().filter(|c| c.surface == s.name).map(|c| format!("stages/static-{}-r{r}.json", c.name)),
        );
    }
    files.retain(|f| !out.file(f).exists());
    if files.is_empty() {
        files.push(first.to_string());
    }
    files
}

/// The split the shards in `dir` used (the N of their claims), if any.
fn split_in(dir: &std::path::Path) -> Option<usize> {
    lock::claims(dir).iter().map(|c| c.count).max().filter(|&c| c > 0)
}

/// `--merge-only`: refuse when a chain is not stored, naming its missing stages and shard.
pub fn refuse_missing(a: &StudyCmd, cfg: &StudyConfig, out: &OutputDir, solver: &dyn ContactSolver) -> Result<()> {
    let plan = Plan::new(chains(cfg, cfg.seeds(a.seeds), a.quick, solver.name()), split_in(out.path()).unwrap_or(1));
    let mut missing = vec![];
    let mut pending = 0;
    for (chain, &owner) in plan.chains.iter().zip(&plan.owner) {
        if let Some(first) = probe(a, cfg, out, solver, chain.kind)? {
            pending += 1;
            let shard = if plan.shards > 1 { format!(" (shard {owner}/{})", plan.shards) } else { String::new() };
            missing.extend(missing_files(cfg, out, chain.kind, &first).into_iter().map(|f| format!("{f}{shard}")));
        }
    }
    if pending == 0 {
        return Ok(());
    }
    let shown = missing.iter().take(12).cloned().collect::<Vec<_>>().join(", ");
    let more = if missing.len() > 12 { format!(" and {} more", missing.len() - 12) } else { String::new() };
    bail!(
        "--merge-only computes nothing, and {pending} of {} chains are not stored: missing {shown}{more} (run their shards first; --status lists them)",
        plan.chains.len()
    )
}

fn status(a: &StudyCmd, cfg: &StudyConfig, solver: &dyn ContactSolver, all: Vec<Chain>) -> Result<()> {
    let dir = &a.out.output;
    let n = a.shard.shards.or_else(|| split_in(dir)).unwrap_or(1);
    let plan = Plan::new(all, n);
    let out = OutputDir::observe(dir);
    let mut first: Vec<Option<String>> = vec![];
    for c in &plan.chains {
        first.push(probe(a, cfg, &out, solver, c.kind)?);
    }
    let claims = lock::claims(dir);
    // Per case: chains of its surface stored / all.
    let mut cases = vec![];
    let mut human = String::new();
    let stored_all = first.iter().filter(|f| f.is_none()).count();
    let total: f64 = plan.chains.iter().map(|c| c.flops).sum();
    let left: f64 =
        plan.chains.iter().zip(&first).filter(|(_, f)| f.is_some()).map(|(c, _)| c.flops).fold(0.0, |a, b| a + b);
    human.push_str(&format!(
        "study '{}' in {}: {} chains in {n} shard(s), {stored_all} stored, {} pending; estimated work left {left:.2e} of {total:.2e} flops\ncases (realisations stored / all):\n",
        cfg.study.name,
        dir.display(),
        plan.chains.len(),
        plan.chains.len() - stored_all
    ));
    for case in &cfg.case {
        let of_case: Vec<bool> = plan
            .chains
            .iter()
            .zip(&first)
            .filter(|(c, _)| matches!(c.kind, ChainKind::Surface { surface, .. } if cfg.surface[surface].name == case.surface))
            .map(|(_, f)| f.is_none())
            .collect();
        let stored = of_case.iter().filter(|&&s| s).count();
        human.push_str(&format!("  {:<20} {stored}/{}\n", case.name, of_case.len()));
        cases.push(serde_json::json!({"name": case.name, "stored": stored, "total": of_case.len()}));
    }
    human.push_str("shards (chains stored / all, work left):\n");
    let mut shards = vec![];
    for s in 0..n {
        let mine: Vec<usize> = (0..plan.chains.len()).filter(|&k| plan.owner[k] == s).collect();
        let stored = mine.iter().filter(|&&k| first[k].is_none()).count();
        let left: f64 =
            mine.iter().filter(|&&k| first[k].is_some()).map(|&k| plan.chains[k].flops).fold(0.0, |a, b| a + b);
        let claim = claims.iter().find(|c| c.index == s && c.count == n);
        let state = match claim {
            Some(c) if c.live => format!("running (process {})", c.pid.map_or("unknown".into(), |p| p.to_string())),
            Some(c) if c.pid.is_some() => format!("stopped (process {} died)", c.pid.unwrap_or(0)),
            _ if stored == mine.len() => "done".into(),
            _ => "not running".into(),
        };
        human.push_str(&format!("  {s}/{n}  {stored}/{}  {left:.2e} flops  {state}\n", mine.len()));
        shards.push(serde_json::json!({
            "index": s, "chains": mine.len(), "stored": stored, "work_left": left, "state": state,
            "pending": mine.iter().filter_map(|&k| first[k].clone()).collect::<Vec<_>>(),
        }));
    }
    let pending: Vec<serde_json::Value> = plan
        .chains
        .iter()
        .zip(&first)
        .zip(&plan.owner)
        .filter_map(|((c, f), &o)| f.as_ref().map(|f| (c, f, o)))
        .map(|(c, f, o)| serde_json::json!({"first_missing": f, "shard": o, "work": c.flops}))
        .collect();
    let json = serde_json::json!({
        "study": cfg.study.name, "shards": n, "chains": plan.chains.len(), "stored": stored_all,
        "pending": plan.chains.len() - stored_all, "work_total": total, "work_left": left,
        "cases": cases, "shard": shards, "missing": pending,
    });
    a.out.emit(&json, &human);
    Ok(())
}

fn emit_slurm(a: &StudyCmd, cfg: &StudyConfig, all: Vec<Chain>) -> Result<()> {
    let s = &a.shard;
    let n = s.shards.expect("clap requires --shards");
    // The merge holds every surface read back: 8 bytes a point, twice for the JSON text.
    let merge_bytes: f64 = all
        .iter()
        .filter_map(|c| match c.kind {
            ChainKind::Surface { surface, .. } => Some(cfg.grid_for(surface, a.quick, &cfg.statics.solver) as f64),
            ChainKind::CaseFree => None,
        })
        .map(|g| 16.0 * g * g)
        .sum();
    let plan = Plan::new(all, n);
    let (loads, peaks) = (plan.loads(), plan.peaks());
    let dir = &a.out.output;
    std::fs::create_dir_all(dir.join("slurm")).with_context(|| format!("cannot create {}/slurm", dir.display()))?;
    let dir = dir.canonicalize().with_context(|| format!("cannot resolve {}", dir.display()))?;
    let exe = std::env::current_exe().context("cannot find this program's path")?;
    let file = a.config.canonicalize().with_context(|| format!("cannot resolve {}", a.config.display()))?;
    let path = |p: &std::path::Path| p.to_string_lossy().into_owned();
    let mut command = vec![path(&exe), "study".into(), path(&file), "-o".into(), path(&dir)];
    if a.quick {
        command.push("--quick".into());
    }
    if let Some(k) = a.seeds {
        command.extend(["--seeds".into(), k.to_string()]);
    }
    if let Some(solver) = &a.solver {
        command.extend(["--solver".into(), solver.clone()]);
    }
    if a.no_dynamics {
        command.push("--no-dynamics".into());
    }
    command.extend(["--timeout".into(), format!("{}", a.timeout.timeout)]);
    let job = SlurmJob {
        name: cfg.study.name.clone(),
        dir: path(&dir),
        command,
        shards: n,
        cpus_per_task: s.cpus_per_task.unwrap_or(1),
        shard_flops: loads.iter().cloned().fold(0.0, f64::max),
        shard_bytes: peaks.iter().cloned().fold(0.0, f64::max),
        merge_bytes,
        partition: s.partition.clone(),
        account: s.account.clone(),
    };
    let study = dir.join("slurm/study.sbatch");
    let merge = dir.join("slurm/merge.sbatch");
    roughcontact::report::write_atomic(&study, job.study_script().as_bytes())?;
    roughcontact::report::write_atomic(&merge, job.merge_script().as_bytes())?;
    let submit = [
        format!("jid=$(sbatch --parsable {})", roughcontact::study::slurm::quote(&path(&study))),
        format!("sbatch --dependency=afterok:${{jid%%;*}} {}", roughcontact::study::slurm::quote(&path(&merge))),
    ];
    let mean = loads.iter().sum::<f64>() / n as f64;
    let json = serde_json::json!({
        "study_script": path(&study), "merge_script": path(&merge), "shards": n,
        "work_max": job.shard_flops, "work_mean": mean, "memory_max": job.shard_bytes,
        "minutes": roughcontact::study::slurm::minutes(job.shard_flops),
        "mebibytes": roughcontact::study::slurm::mebibytes(job.shard_bytes), "submit": submit,
    });
    let human = format!(
        "wrote {} ({n} tasks; work per task max {:.2e}, mean {:.2e} flops; asks {} min, {} MiB, {} CPU(s) each)\nwrote {}\nsubmit with:\n  {}\n  {}\n",
        study.display(),
        job.shard_flops,
        mean,
        roughcontact::study::slurm::minutes(job.shard_flops),
        roughcontact::study::slurm::mebibytes(job.shard_bytes),
        job.cpus_per_task,
        merge.display(),
        submit[0],
        submit[1]
    );
    a.out.emit(&json, &human);
    Ok(())
}
