//! Running a study: config → surfaces → static force curves → fits → dynamics → report.
//! Every stage's typed result is stored as JSON under `DIR/stages/` with the hash of its
//! inputs ([`super::cache`]), so rerunning an unchanged study reuses it, and a changed input
//! recomputes only the stages downstream of the change. A measured surface (`file = "..."`)
//! is one realisation: its cases are solved once and stand for every seed.

use super::cache::{cached, Outcome};
use super::config::StudyConfig;
use super::shard::Selection;
use crate::error::Result;
use crate::fe::{ContactSolver, ForceCurve, WorkDir};
use crate::fit::{analyse, FitReport};
use crate::report::OutputDir;
use crate::surface::HeightMap;
use crate::topography::prepare::Measured;
use serde::{Deserialize, Serialize};

/// How to run a study.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Reduced resolution (the config's `[quick]` section).
    pub quick: bool,
    /// Phase realisations per surface, overriding `study.seeds`.
    pub seeds: Option<usize>,
    /// Only these chains (a shard's part, [`super::shard`]); all when None.
    pub select: Option<&'a Selection>,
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
    /// Per `[[surface]]` (config order): what was done to a measured surface's file (None for
    /// a generated surface).
    #[serde(default)]
    pub surface_notes: Vec<Option<String>>,
    /// Stages computed and reused in this invocation.
    pub computed: usize,
    pub reused: usize,
    /// Whether this run holds the dynamics stages tied to no case (Model II at given
    /// exponents, phase portraits): true unless it is a shard that does not own them.
    #[serde(default)]
    pub case_free: bool,
}

impl StudyResults {
    /// Realisation 0 of case `c`, which the dynamics and maps stages take their exponent from,
    /// when this run has it (a shard has only its own chains).
    pub fn first(&self, c: usize) -> Option<&CaseRun> {
        self.runs.get(c)?.first().filter(|r| r.realisation == 0)
    }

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

    // Surfaces: one per (surface, realisation); a measured surface is one realisation, the
    // same for every seed.
    // A chain is (surface, realisation): its surface and every case on it; a measured surface
    // is one chain (realisation 0).
    let chosen = |i: usize, r: usize| {
        let r = if cfg.surface[i].measured.is_some() { 0 } else { r };
        opts.select.is_none_or(|s| s.contains(i, r))
    };
    progress.start("surfaces", cfg.surface.len() * seeds);
    let mut maps: Vec<Vec<Option<HeightMap>>> = Vec::new();
    let mut notes: Vec<Option<String>> = Vec::new();
    let mut measured_keys: Vec<Option<String>> = Vec::new();
    for (i, s) in cfg.surface.iter().enumerate() {
        let mut per: Vec<Option<HeightMap>> = Vec::new();
        let mut note = None;
        let mut measured_key = None;
        for r in 0..seeds {
            if !chosen(i, r) {
                per.push(None);
                continue;
            }
            if let Some(m) = &s.measured {
                if r > 0 {
                    per.push(per[0].clone());
                    progress.item(&s.name, true);
                    continue;
                }
                let target = cfg.measured_target(i, opts.quick, solver.name());
                let key = measured_hash(m, target);
                let ((map, n), o) =
                    cached(out, &format!("stages/surface-{}-r0.json", s.name), "measured surface", &key, || {
                        cfg.measured_map(i, opts.quick, solver.name())
                            .unwrap_or_else(|| Err(crate::error::Error::Other("not a measured surface".into())))
                    })?;
                count(o);
                progress.item(&s.name, o == Outcome::Reused);
                per.push(Some(map));
                note = Some(n);
                measured_key = Some(key);
                continue;
            }
            let kind = cfg.surface_kind(i, r)?;
            let grid = cfg.grid(i, opts.quick);
            let (map, o) =
                cached(out, &format!("stages/surface-{}-r{r}.json", s.name), "surface", &(&kind, grid), || {
                    HeightMap::generate(&kind, grid)
                })?;
            count(o);
            progress.item(&s.name, o == Outcome::Reused);
            per.push(Some(map));
        }
        maps.push(per);
        notes.push(note);
        measured_keys.push(measured_key);
    }
    progress.finish();

    // Static contact and fits: one per (case, realisation).
    progress.start(&format!("static contact ({})", solver.name()), cfg.case.len() * seeds);
    let fit_opts = cfg.fit_options();
    let mut runs = Vec::new();
    for (c, spec) in cfg.case.iter().enumerate() {
        let si = cfg.surface_index(&spec.surface)?;
        let mut per: Vec<CaseRun> = Vec::new();
        for (r, map) in maps[si].iter().enumerate() {
            let Some(map) = map else { continue };
            // A measured surface: every realisation is the first.
            if measured_keys[si].is_some() && r > 0 {
                per.push(CaseRun { realisation: r, ..per[0].clone() });
                progress.item(&spec.name, true);
                continue;
            }
            let case = cfg.contact_case(c, map.clone(), opts.quick)?;
            // The surface enters the hash through its own inputs (heights read back from JSON
            // may differ from freshly computed ones in the last bit).
            let mut key_case = case.clone();
            key_case.surface.z.clear();
            let file = format!("stages/static-{}-r{r}.json", spec.name);
            let solve = || {
                let work = WorkDir::temporary()?;
                solver.solve(&case, &work)
            };
            let (curve, o) = match &measured_keys[si] {
                Some(m) => cached(out, &file, "static", &(solver.name(), &key_case, m), solve)?,
                None => {
                    let key = (solver.name(), &key_case, cfg.surface_kind(si, r)?, cfg.grid(si, opts.quick));
                    cached(out, &file, "static", &key, solve)?
                }
            };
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
        surface_notes: notes,
        computed,
        reused,
        case_free: opts.select.is_none_or(|s| s.case_free),
    })
}

/// The inputs of a measured surface's height map, as a hash: the prepared heights and grid
/// (bit for bit), how they were prepared and the points per side wanted.
fn measured_hash(m: &Measured, target: Option<usize>) -> String {
    let t = &m.topography;
    let mut bytes = Vec::with_capacity(8 * (t.z.len() + 8));
    for v in [t.nx as f64, t.ny as f64, t.dx, t.dy].iter().chain(&t.z) {
        bytes.extend_from_slice(&v.to_bits().to_le_bytes());
    }
    let heights = super::cache::fnv1a(&bytes);
    let inputs = (&m.label, heights, m.format, m.missing, m.detrend, target);
    super::cache::input_hash("measured surface", &inputs)
}
