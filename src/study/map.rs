//! The study's map stage: the (Ω, F̂) map of Model I, u'' + 2ζu' + (1/n)[(1+u)₊ⁿ − 1] =
//! (F̂/n) cos Ωτ, for each case's fitted n ([`crate::dynamics::map`]: fold curves and cusps,
//! contact-loss and Taylor-adequacy boundaries; docs/theory.md, forced response), with a
//! figure per case (`figures/map_<case>.svg`) and a table of the cusps. Each map is a stage
//! stored with its input hash ([`super::cache`]).
//!
//! `[map]` keys: `omega` = [Ω_min, Ω_max], `force` = [F̂_min, F̂_max], `tolerance` (Taylor
//! boundary), `taylor_lines`, `damping_ratio` (default: `[dynamics]`'s), `cases` (all when
//! absent); under `--quick`: `quick` (run at all), `quick_omega`, `quick_force`,
//! `quick_taylor_lines`, `quick_cases`.

use super::cache::{cached, Outcome};
use super::config::locate::{key, Locator};
use super::config::StudyConfig;
use super::run::StudyResults;
use super::tables::Table;
use crate::dynamics::map::{compute_map, Map, MapSettings};
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::error::Result;
use crate::plot::map::{save_map, MapBox};
use crate::report::OutputDir;
use serde::{Deserialize, Serialize};

fn omega() -> [f64; 2] {
    [0.5, 1.5]
}
fn force() -> [f64; 2] {
    [0.01, 0.3]
}
fn tolerance() -> f64 {
    0.01
}
fn taylor_lines() -> usize {
    5
}

/// The `[map]` section.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapSpec {
    #[serde(default = "omega")]
    pub omega: [f64; 2],
    #[serde(default = "force")]
    pub force: [f64; 2],
    #[serde(default = "tolerance")]
    pub tolerance: f64,
    #[serde(default = "taylor_lines")]
    pub taylor_lines: usize,
    /// ζ (default: `[dynamics]`'s damping_ratio).
    pub damping_ratio: Option<f64>,
    /// Case names (all when absent).
    pub cases: Option<Vec<String>>,
    /// Run the maps under `--quick` at all.
    #[serde(default)]
    pub quick: bool,
    pub quick_omega: Option<[f64; 2]>,
    pub quick_force: Option<[f64; 2]>,
    #[serde(default)]
    pub quick_taylor_lines: usize,
    /// Cases mapped under `--quick` (default: the first mapped case).
    pub quick_cases: Option<Vec<String>>,
}

/// One case's map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseMap {
    pub case: String,
    pub n: f64,
    pub omega: [f64; 2],
    pub force: [f64; 2],
    pub map: Map,
    pub seconds: f64,
}

/// The maps of a study, or why there are none.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct MapResults {
    pub maps: Vec<CaseMap>,
    pub skipped: Option<String>,
    pub computed: usize,
    pub reused: usize,
    /// The maps that failed: "map of case NAME: why" (the report lists them; the study fails).
    #[serde(default)]
    pub failures: Vec<String>,
}

impl MapSpec {
    /// The damping ratio: this section's, else `[dynamics]`'s.
    pub fn damping(&self, cfg: &StudyConfig) -> Option<f64> {
        self.damping_ratio.or(cfg.dynamics.as_ref().map(|d| d.damping_ratio))
    }

    /// The case names mapped in this mode.
    pub fn case_names(&self, cfg: &StudyConfig, quick: bool) -> Vec<String> {
        let all: Vec<String> = match &self.cases {
            Some(c) => c.clone(),
            None => cfg.case.iter().map(|c| c.name.clone()).collect(),
        };
        match (&self.quick_cases, quick) {
            (_, false) => all,
            (Some(q), true) => q.clone(),
            (None, true) => all.into_iter().take(1).collect(),
        }
    }

    /// The map settings in this mode.
    pub fn settings(&self, quick: bool) -> MapSettings {
        let (omega, force, lines) = if quick {
            (self.quick_omega.unwrap_or(self.omega), self.quick_force.unwrap_or(self.force), self.quick_taylor_lines)
        } else {
            (self.omega, self.force, self.taylor_lines)
        };
        MapSettings {
            omega_min: omega[0],
            omega_max: omega[1],
            force_min: force[0],
            force_max: force[1],
            tolerance: self.tolerance,
            taylor_lines: lines,
            ..Default::default()
        }
    }
}

/// Run (or reuse) the map of every selected case.
pub fn run_maps(cfg: &StudyConfig, spec: &MapSpec, res: &StudyResults, out: &OutputDir) -> Result<MapResults> {
    let mut r = MapResults::default();
    if res.quick && !spec.quick {
        r.skipped = Some("maps are off under --quick ([map] quick = false)".into());
        return Ok(r);
    }
    let Some(zeta) = spec.damping(cfg) else {
        r.skipped = Some("no damping ratio ([map] damping_ratio or [dynamics] damping_ratio)".into());
        return Ok(r);
    };
    let s = spec.settings(res.quick);
    for name in spec.case_names(cfg, res.quick) {
        let Some(c) = cfg.case.iter().position(|k| k.name == name) else { continue };
        // A shard maps the cases of its own chains only.
        let Some(first) = res.first(c) else { continue };
        let n = first.fit.n;
        let osc = Oscillator {
            exponent: n,
            damping_ratio: zeta,
            excitation: Excitation::Force { amplitude: s.force_max },
            restoring: Restoring::Exact,
            omega: 1.0,
        };
        let key = (n, zeta, [s.omega_min, s.omega_max, s.force_min, s.force_max, s.tolerance], s.taylor_lines);
        let computed = cached(out, &format!("stages/map-{name}.json"), "map", &key, || {
            let start = std::time::Instant::now();
            let map = compute_map(&osc, &s).map_err(|e| e.within(format!("map of case {name}")))?;
            let seconds = start.elapsed().as_secs_f64();
            let (omega, force) = ([s.omega_min, s.omega_max], [s.force_min, s.force_max]);
            Ok(CaseMap { case: name.clone(), n, omega, force, map, seconds })
        });
        // A failed map is kept as a failure, never as an empty map; the other cases still run.
        let (m, o) = match computed {
            Ok(r) => r,
            Err(e) => {
                r.failures.push(e.to_string());
                continue;
            }
        };
        match o {
            Outcome::Computed => r.computed += 1,
            Outcome::Reused => r.reused += 1,
        }
        r.maps.push(m);
    }
    Ok(r)
}

/// The report's map section: a figure per case and the table of cusps.
pub fn map_section(r: &MapResults, damping: Option<f64>, out: &OutputDir) -> Result<String> {
    let mut md = String::from("\n## (Ω, F̂) maps (Model I)\n\n");
    if let Some(why) = &r.skipped {
        md.push_str(&format!("No maps in this run: {why}.\n"));
        return Ok(md);
    }
    for f in &r.failures {
        md.push_str(&format!("**Failed:** {f}. No map of this case is shown; the study exits with an error.\n\n"));
    }
    md.push_str("Fold curves bound the bistable region (jumps on sweeps); the cusp is the smallest forcing with bistability; beyond the contact-loss curve the steady state reaches u = −1; inside the Taylor boundary the cubic Taylor model's amplitude is within the tolerance of the exact law's.\n\n");
    let mut rows = vec![];
    for m in &r.maps {
        let file = format!("figures/map_{}.svg", m.case);
        let bx = MapBox { omega: (m.omega[0], m.omega[1]), force: (m.force[0], m.force[1]) };
        let title = format!("{}: n = {:.4}, ζ = {}", m.case, m.n, damping.unwrap_or(f64::NAN));
        save_map(&out.file(&file), &m.map, bx, &title, "F̂ = F/W")?;
        md.push_str(&format!(
            "![map {}]({file})\n\n{}: {} fold curve(s), {} contact-loss curve(s), {} Taylor boundary curve(s).\n\n",
            m.case,
            m.case,
            m.map.fold_curves.len(),
            m.map.contact_loss_curve.len(),
            m.map.taylor_boundary.len(),
        ));
        for c in &m.map.cusps {
            rows.push(vec![
                m.case.clone(),
                format!("{:.4}", m.n),
                format!("{:?}", c.kind),
                format!("{:.6}", c.omega),
                format!("{:.6}", c.force),
                format!("{:.6}", c.amplitude),
            ]);
        }
        if m.map.cusps.is_empty() {
            rows.push(vec![
                m.case.clone(),
                format!("{:.4}", m.n),
                "none in the box".into(),
                "".into(),
                "".into(),
                "".into(),
            ]);
        }
    }
    let header = ["case", "n", "kind", "Ω", "F̂", "amplitude"].map(String::from).to_vec();
    let table = Table { name: "map_cusps".into(), title: "Cusps of the fold curves".into(), header, rows };
    md.push_str(&table.write(out)?);
    Ok(md)
}

/// `[map]`: ranges 0 < lo < hi, tolerance > 0, known case names, a damping ratio ≥ 0
/// (errors name the file, line and key, as the other sections').
pub fn validate(spec: &MapSpec, cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    let range_ok = |r: &[f64; 2]| r[0].is_finite() && r[1].is_finite() && r[0] > 0.0 && r[1] > r[0];
    let ranges = [
        ("omega", Some(spec.omega)),
        ("force", Some(spec.force)),
        ("quick_omega", spec.quick_omega),
        ("quick_force", spec.quick_force),
    ];
    for (name, r) in ranges {
        if let Some(r) = r.filter(|r| !range_ok(r)) {
            return Err(loc.error(&key(&["map", name]), &format!("{r:?}: need 0 < {name}[0] < {name}[1]")));
        }
    }
    if !(spec.tolerance.is_finite() && spec.tolerance > 0.0) {
        return Err(loc.error(&key(&["map", "tolerance"]), &format!("{}: must be > 0", spec.tolerance)));
    }
    match spec.damping(cfg) {
        Some(z) if z.is_finite() && z >= 0.0 => {}
        Some(z) => return Err(loc.error(&key(&["map", "damping_ratio"]), &format!("{z}: must be >= 0"))),
        None => return Err(loc.error(&key(&["map"]), "needs damping_ratio (here or in [dynamics])")),
    }
    for (name, list) in [("cases", &spec.cases), ("quick_cases", &spec.quick_cases)] {
        if let Some(c) = list.iter().flatten().find(|c| !cfg.case.iter().any(|k| &k.name == *c)) {
            return Err(loc.error(&key(&["map", name]), &format!("no [[case]] named '{c}'")));
        }
    }
    Ok(())
}
