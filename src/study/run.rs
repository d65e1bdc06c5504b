//! Running a study: config → surfaces → static force curves → fits → dynamics → report.
//! Every stage's typed result is stored as JSON under `DIR/stages/` with the hash of its
//! inputs ([`super::cache`]), so rerunning an unchanged study reuses it, and a changed input
//! recomputes only the stages downstream of the change.

use super::cache::{cached, Outcome};
use super::config::StudyConfig;
use crate::error::Result;
use crate::fe::{ContactSolver, ForceCurve, WorkDir};
use crate::fit::{analyse, FitReport};
use crate::report::OutputDir;
use crate::surface::HeightMap;
use serde::{Deserialize, Serialize};

/// How to run a study.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Reduced resolution (the config's `[quick]` section).
    pub quick: bool,
    /// Phase realisations per surface, overriding `study.seeds`.
    pub seeds: Option<usize>,
}

/// Progress of the stages, for the caller to display.
pub trait Progress {
    /// A stage with `total` items starts.
    fn start(&mut self, stage: &str, total: usize);
    /// One item of the current stage is done (`reused`: taken from the store).
    fn item(&mut self, label: &str, reused: bool);
    fn finish(&mut self);
}

/// A [`Progress`] that shows nothing.
pub struct Silent;

impl Progress for Silent {
    fn start(&mut self, _: &str, _: usize) {}
    fn item(&mut self, _: &str, _: bool) {}
    fn finish(&mut self) {}
}

/// One case on one phase realisation.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseRun {
    pub case: String,
    /// Realisation index r (seed = surface seed + r).
    pub realisation: usize,
    pub curve: ForceCurve,
    pub fit: FitReport,
}

impl CaseRun {
    /// (δ*, contact fraction A_c / A_0) where the solver reports contact areas.
    pub fn contact_fraction(&self) -> Vec<(f64, f64)> {
        let c = &self.curve;
        c.points.iter().filter_map(|p| p.contact_area.map(|a| (p.delta / c.length, a / c.nominal_area))).collect()
    }
}

/// Mean and sample standard deviation over realisations.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Spread {
    pub mean: f64,
    pub std: f64,
    pub count: usize,
}

impl Spread {
    pub fn of(values: &[f64]) -> Spread {
        let m = values.len();
        let mean = values.iter().sum::<f64>() / m as f64;
        let std =
            if m > 1 { (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (m - 1) as f64).sqrt() } else { 0.0 };
        Spread { mean, std, count: m }
    }
}

/// Everything a study produced.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyResults {
    pub name: String,
    pub quick: bool,
    pub seeds: usize,
    pub solver: String,
    /// Per case (config order), per realisation.
    pub runs: Vec<Vec<CaseRun>>,
    /// Stages computed and reused in this invocation.
    pub computed: usize,
    pub reused: usize,
}

impl StudyResults {
    /// Mean and spread of k and n over the realisations of case `c`.
    pub fn spread(&self, c: usize) -> (Spread, Spread) {
        let k: Vec<f64> = self.runs[c].iter().map(|r| r.fit.k).collect();
        let n: Vec<f64> = self.runs[c].iter().map(|r| r.fit.n).collect();
        (Spread::of(&k), Spread::of(&n))
    }
}

/// Run the static and fit stages of `cfg`, storing results in `out`.
pub fn run_static(
    cfg: &StudyConfig,
    out: &OutputDir,
    opts: RunOptions,
    solver: &dyn ContactSolver,
    progress: &mut dyn Progress,
) -> Result<StudyResults> {
    let seeds = cfg.seeds(opts.seeds);
    let (mut computed, mut reused) = (0, 0);
    let mut count = |o: Outcome| match o {
        Outcome::Computed => computed += 1,
        Outcome::Reused => reused += 1,
    };

    // Surfaces: one per (surface, realisation).
    progress.start("surfaces", cfg.surface.len() * seeds);
    let mut maps: Vec<Vec<HeightMap>> = Vec::new();
    for (i, s) in cfg.surface.iter().enumerate() {
        let mut per = Vec::new();
        for r in 0..seeds {
            let kind = cfg.surface_kind(i, r)?;
            let grid = cfg.grid(i, opts.quick);
            let (map, o) =
                cached(out, &format!("stages/surface-{}-r{r}.json", s.name), "surface", &(&kind, grid), || {
                    HeightMap::generate(&kind, grid)
                })?;
            count(o);
            progress.item(&s.name, o == Outcome::Reused);
            per.push(map);
        }
        maps.push(per);
    }
    progress.finish();

    // Static contact and fits: one per (case, realisation).
    progress.start(&format!("static contact ({})", solver.name()), cfg.case.len() * seeds);
    let fit_opts = cfg.fit_options();
    let mut runs = Vec::new();
    for (c, spec) in cfg.case.iter().enumerate() {
        let si = cfg.surface_index(&spec.surface)?;
        let mut per = Vec::new();
        for (r, map) in maps[si].iter().enumerate() {
            let case = cfg.contact_case(c, map.clone(), opts.quick)?;
            // The surface enters the hash through its own inputs (heights read back from JSON
            // may differ from freshly computed ones in the last bit).
            let mut key_case = case.clone();
            key_case.surface.z.clear();
            let key = (solver.name(), &key_case, cfg.surface_kind(si, r)?, cfg.grid(si, opts.quick));
            let (curve, o) = cached(out, &format!("stages/static-{}-r{r}.json", spec.name), "static", &key, || {
                let work = WorkDir::temporary()?;
                solver.solve(&case, &work)
            })?;
            count(o);
            progress.item(&spec.name, o == Outcome::Reused);
            let pts = curve.normalized();
            let fit =
                analyse(&pts, &fit_opts).map_err(|e| e.within(format!("case {} (realisation {r})", spec.name)))?;
            per.push(CaseRun { case: spec.name.clone(), realisation: r, curve, fit });
        }
        runs.push(per);
    }
    progress.finish();
    Ok(StudyResults {
        name: cfg.study.name.clone(),
        quick: opts.quick,
        seeds,
        solver: solver.name().to_string(),
        runs,
        computed,
        reused,
    })
}
