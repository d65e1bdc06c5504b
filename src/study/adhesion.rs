//! The study's adhesion series (`[adhesion]`, docs/theory.md §3.1 "Adhesion in a study"): for
//! each work of adhesion w of the series, on one case,
//!
//! 1. the static approach-retract curve of the adhesive half-space (BEM, the case's δ schedule
//!    up to δ_max and back down until the surfaces separate, [`crate::bem::adhesive_sweep`]),
//!    with its pull-off force, jump-in and pull-off events and hysteresis energy ∮ P dδ;
//! 2. that curve as the oscillator's two-branch restoring law
//!    ([`crate::dynamics::adhesion::table`]: u = δ/δ_s - 1, g = (P - W)/(nW), the attached
//!    branch the retract curve, the detached branch the approach curve), with n the case's
//!    fitted exponent and W the static load;
//! 3. free vibration from rest at u₀ (Ω₀(u₀), and the smallest u₀ > 0 whose orbit loses
//!    contact, by bisection), the Model I frequency response at `force` by sweeps up and down
//!    (jumps, the bistable interval, the contact-loss interval), and the same pair of sweeps at
//!    each of `forces`: the (Ω, F̂) map's bistable region and contact-loss region
//!    ([`crate::dynamics::adhesion::sweep`]).
//!
//! At w = 0 there is no adhesive law: the static stage is the same sweep with the inert law
//! (its approach rows are the non-adhesive solve's) and the oscillator takes the approach curve
//! as a one-branch table, never switched. Contact is lost at a pull-off with adhesion (or, on
//! the detached branch, below its first row in contact) and where u falls below -1 (δ < 0:
//! the surfaces apart) without.
//!
//! `[adhesion]` keys: `law` ("maugis" | "exponential"), `work` (one w) or `works` (a list,
//! J/m²), `stress` (σ₀, Pa, maugis), `range` (ρ, m, exponential); optional: `case` (default:
//! the first), `load` (W, N; default `load_fraction` (0.1) × the largest force of the case's
//! static curve), `damping_ratio` (default `[dynamics]`'s), `force` (F̂ of the FRC, 0.1),
//! `omega` ([0.5, 1.5]), `points` (frequencies per sweep, 21), `forces` (map levels,
//! [0.05, 0.1, 0.2]), `u0_points` (9), `max_periods` (per frequency, 400). Each static curve
//! and each w's dynamics is a stage stored with its input hash ([`super::cache`]).

use super::cache::{cached, fnv1a, Outcome};
use super::config::locate::{key, Locator};
use super::config::StudyConfig;
use super::run::StudyResults;
use super::tables::Table;
use crate::bem::adhesion::AdhesionLaw;
use crate::bem::{BemOptions, BemSolver, Boundary, Branch};
use crate::dynamics::adhesion::free::adhesive_free_orbit;
use crate::dynamics::adhesion::periodic::AdhesiveOrbit;
use crate::dynamics::adhesion::sweep::{adhesive_frc, AdhesiveSweepSettings};
use crate::dynamics::adhesion::table::TableLaw;
use crate::dynamics::adhesion::{AdhesiveLaw, AdhesiveOscillator, Branches};
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::error::{Error, Result};
use crate::plot::{LinePlot, Style};
use crate::report::OutputDir;
use crate::surface::HeightMap;
use serde::{Deserialize, Serialize};

/// The interaction law's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LawName {
    Maugis,
    Exponential,
}

fn load_fraction() -> f64 {
    0.1
}
fn force() -> f64 {
    0.1
}
fn omega() -> [f64; 2] {
    [0.5, 1.5]
}
fn points() -> usize {
    21
}
fn forces() -> Vec<f64> {
    vec![0.05, 0.1, 0.2]
}
fn u0_points() -> usize {
    9
}
fn max_periods() -> usize {
    400
}

/// The `[adhesion]` section (module doc).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdhesionSpec {
    pub law: LawName,
    /// One w (J/m²) ...
    pub work: Option<f64>,
    /// ... or a series.
    pub works: Option<Vec<f64>>,
    /// σ₀ (Pa), maugis.
    pub stress: Option<f64>,
    /// ρ (m), exponential.
    pub range: Option<f64>,
    /// The case (default: the first).
    pub case: Option<String>,
    /// W (N).
    pub load: Option<f64>,
    #[serde(default = "load_fraction")]
    pub load_fraction: f64,
    pub damping_ratio: Option<f64>,
    #[serde(default = "force")]
    pub force: f64,
    #[serde(default = "omega")]
    pub omega: [f64; 2],
    #[serde(default = "points")]
    pub points: usize,
    #[serde(default = "forces")]
    pub forces: Vec<f64>,
    #[serde(default = "u0_points")]
    pub u0_points: usize,
    #[serde(default = "max_periods")]
    pub max_periods: usize,
}

impl AdhesionSpec {
    /// The series of w in file order.
    pub fn works(&self) -> Vec<f64> {
        self.works.clone().or(self.work.map(|w| vec![w])).unwrap_or_default()
    }

    /// The interaction law at w.
    pub fn law_at(&self, work: f64) -> AdhesionLaw {
        match self.law {
            LawName::Maugis => AdhesionLaw::Maugis { work, stress: self.stress.unwrap_or(f64::NAN) },
            LawName::Exponential => AdhesionLaw::Exponential { work, range: self.range.unwrap_or(f64::NAN) },
        }
    }

    /// The index of the case of the series.
    pub fn case_index(&self, cfg: &StudyConfig) -> Option<usize> {
        match &self.case {
            None => (!cfg.case.is_empty()).then_some(0),
            Some(n) => cfg.case.iter().position(|c| &c.name == n),
        }
    }

    pub fn damping(&self, cfg: &StudyConfig) -> Option<f64> {
        self.damping_ratio.or(cfg.dynamics.as_ref().map(|d| d.damping_ratio))
    }

    fn omegas(&self) -> Vec<f64> {
        let m = self.points;
        (0..m).map(|i| self.omega[0] + (self.omega[1] - self.omega[0]) * i as f64 / (m - 1) as f64).collect()
    }
}

/// The static approach-retract curve at one w.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct AdhesiveStatic {
    pub work: f64,
    pub law: AdhesionLaw,
    /// "bem" (periodic) or "bem-free".
    pub solver: String,
    /// (δ (m), P (N), contact area (m²), attractive area (m²)), δ ascending.
    pub approach: Vec<[f64; 4]>,
    /// The same, δ descending from δ_max until the surfaces separate.
    pub retract: Vec<[f64; 4]>,
    /// The most tensile force of the retract branch (N).
    pub pull_off_force: Option<f64>,
    /// ∮ P dδ (J).
    pub hysteresis_energy: Option<f64>,
    pub loop_mismatch: Option<f64>,
    /// (δ, P) after each jump into contact of a patch, and after each pull-off.
    pub jump_in: Vec<[f64; 2]>,
    pub pull_off: Vec<[f64; 2]>,
}

/// One periodic (or last-period) response of a sweep.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct OrbitRow {
    pub omega: f64,
    pub amplitude: f64,
    pub max: f64,
    pub min: f64,
    pub pull_offs: usize,
    /// On the attached branch at τ = 0 (false: the orbit stays on the approach branch).
    pub attached: bool,
    /// Contact lost in the period: a pull-off, or on the detached branch below its first row
    /// in contact (adhesion), or u below -1 (w = 0).
    pub contact_loss: bool,
    pub forcing_work: f64,
    pub viscous_loss: f64,
    pub hysteresis_loss: f64,
    pub energy_residual: Option<f64>,
    pub stable: bool,
    pub periodic: bool,
    pub max_multiplier: Option<f64>,
}

/// A jump of a sweep.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct JumpRow {
    pub omega: f64,
    pub from_amplitude: f64,
    pub to_amplitude: f64,
    pub sweeping_up: bool,
}

/// The pair of sweeps at one forcing level.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SweepLevel {
    pub force: f64,
    pub up: Vec<OrbitRow>,
    /// In increasing Ω.
    pub down: Vec<OrbitRow>,
    pub jumps: Vec<JumpRow>,
    /// [Ω_lo, Ω_hi] of the grid frequencies where the periodic responses up and down differ by
    /// more than 1e-6 (1 + A).
    pub bistable: Option<[f64; 2]>,
    /// [Ω_lo, Ω_hi] of the grid frequencies that lose contact on either sweep.
    pub contact_loss: Option<[f64; 2]>,
}

/// One free orbit.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FreeRow {
    pub u0: f64,
    pub omega0: f64,
    pub u_low: f64,
    pub u_high: f64,
    pub contact_loss: bool,
}

/// The dynamics at one w.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct AdhesiveDynamics {
    pub work: f64,
    pub exponent: f64,
    pub damping_ratio: f64,
    /// W (N).
    pub load: f64,
    /// δ_s (m): the attached branch carries W there.
    pub static_approach: f64,
    pub hysteretic: bool,
    /// u of the jump-in and of the pull-off (None at w = 0).
    pub jump_in: Option<f64>,
    pub pull_off: Option<f64>,
    /// The loop area per cycle that loses contact, normalised (nW δ_s) and in J.
    pub loop_energy: f64,
    pub loop_energy_joules: f64,
    pub interpolation_error: Option<f64>,
    pub free: Vec<FreeRow>,
    pub free_failures: Vec<String>,
    /// The smallest u₀ > 0 whose free orbit from rest loses contact (None: none up to the
    /// table's top).
    pub contact_loss_u0: Option<f64>,
    pub frc: Option<SweepLevel>,
    pub map: Vec<SweepLevel>,
    /// Sweeps that failed (forcing level: why).
    pub failures: Vec<String>,
}

/// Both stages of one w.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AdhesionPoint {
    pub statics: AdhesiveStatic,
    pub dynamics: Option<AdhesiveDynamics>,
}

/// The series, or why there is none.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct AdhesionResults {
    pub case: String,
    pub points: Vec<AdhesionPoint>,
    pub skipped: Option<String>,
    pub failures: Vec<String>,
    pub computed: usize,
    pub reused: usize,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The static curve of case `c` at w (`quick`: its reduced resolution).
fn static_stage(
    cfg: &StudyConfig,
    c: usize,
    law: AdhesionLaw,
    solver: &str,
    quick: bool,
    out: &OutputDir,
) -> Result<(AdhesiveStatic, Outcome)> {
    let si = cfg.surface_index(&cfg.case[c].surface)?;
    let map = match cfg.measured_map(si, quick, solver) {
        Some(m) => m?.0,
        None => HeightMap::generate(&cfg.surface_kind(si, 0)?, cfg.grid(si, quick))?,
    };
    let case = cfg.contact_case(c, map, quick)?;
    let mut key_case = case.clone();
    let mut bytes = Vec::with_capacity(8 * case.surface.z.len());
    for v in &case.surface.z {
        bytes.extend_from_slice(&v.to_bits().to_le_bytes());
    }
    key_case.surface.z.clear();
    let key = (solver, &key_case, fnv1a(&bytes), law);
    let name = &cfg.case[c].name;
    let file = format!("stages/adhesion-static-{name}-w{}.json", law.work());
    cached(out, &file, "adhesion-static", &key, || {
        let boundary = if solver == "bem-free" { Boundary::Free } else { Boundary::Periodic };
        let bem = BemSolver::new(BemOptions { boundary, adhesion: Some(law), retract: true, ..BemOptions::default() });
        let r = bem.solve_detailed(&case, None).map_err(|e| e.within(format!("adhesive static of case {name}")))?;
        let sw = r.sweep.as_ref().ok_or_else(|| Error::Other("the adhesive solve returned no sweep".into()))?;
        let d = r.depth;
        let (mut approach, mut retract) = (vec![], vec![]);
        for (s, p) in sw.steps.iter().zip(&r.curve.points) {
            let row = [p.delta, p.force, s.contact_area * d, s.attractive_area * d];
            match s.branch {
                Branch::Approach => approach.push(row),
                Branch::Retract => retract.push(row),
            }
        }
        // The approach rows ascending (an approach extended downward comes after the retract).
        approach.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let ev = |e: &[crate::bem::adhesive_sweep::Event]| -> Vec<[f64; 2]> {
            e.iter().map(|e| [e.delta, e.force * d]).collect()
        };
        Ok(AdhesiveStatic {
            work: law.work(),
            law,
            solver: solver.to_string(),
            approach,
            retract,
            pull_off_force: sw.pull_off_force.map(|f| f * d),
            hysteresis_energy: sw.hysteresis_energy.map(|e| e * d),
            loop_mismatch: sw.loop_mismatch.map(|e| e * d),
            jump_in: ev(&sw.jump_in),
            pull_off: ev(&sw.pull_off),
        })
    })
}

/// The oscillator's law of a static curve (module doc): two branches with adhesion, the
/// approach curve alone at w = 0.
pub fn table_law(st: &AdhesiveStatic, exponent: f64, load: f64) -> Result<TableLaw> {
    // At w = 0 the non-adhesive curve as the plain solver gives it: from first touch on.
    let approach: Vec<(f64, f64)> =
        st.approach.iter().filter(|r| st.work > 0.0 || r[0] > 0.0).map(|r| (r[0], r[1])).collect();
    let retract: Vec<(f64, f64)> = st.retract.iter().map(|r| (r[0], r[1])).collect();
    let name = format!("static curve at w = {}", st.work);
    let retract = (st.work > 0.0).then_some(&retract[..]);
    TableLaw::from_curves(&name, &approach, retract, exponent, load)
}

fn span(rows: &[(f64, bool)]) -> Option<[f64; 2]> {
    let hit: Vec<f64> = rows.iter().filter(|r| r.1).map(|r| r.0).collect();
    (!hit.is_empty()).then(|| [hit[0], hit[hit.len() - 1]])
}

/// The pair of sweeps at one forcing level, summarised. `touch`: the u below which the
/// detached (approach) branch is out of contact (its lowest row in contact); an orbit loses
/// contact when it pulls off, or stays detached and falls below `touch`, or (one-branch law,
/// w = 0) falls below u = -1.
pub fn sweep_level(
    ao: &AdhesiveOscillator,
    force: f64,
    omegas: &[f64],
    st: &AdhesiveSweepSettings,
    touch: f64,
) -> Result<SweepLevel> {
    let level = AdhesiveOscillator {
        oscillator: Oscillator { excitation: Excitation::Force { amplitude: force }, ..ao.oscillator },
        law: ao.law.clone(),
    };
    let hysteretic = ao.law.jump_in().is_finite();
    let frc = adhesive_frc(&level, omegas, st)?;
    let row = |o: &AdhesiveOrbit| OrbitRow {
        omega: o.omega,
        amplitude: o.amplitude,
        max: o.max,
        min: o.min,
        pull_offs: o.pull_offs,
        attached: o.contact == crate::dynamics::adhesion::Contact::Attached,
        contact_loss: if hysteretic {
            o.pull_offs > 0 || (o.contact == crate::dynamics::adhesion::Contact::Detached && o.min < touch)
        } else {
            o.min < -1.0
        },
        forcing_work: o.forcing_work,
        viscous_loss: o.viscous_loss,
        hysteresis_loss: o.hysteresis_loss,
        energy_residual: finite(o.energy_residual),
        stable: o.stable,
        periodic: o.periodic,
        max_multiplier: finite(o.max_multiplier),
    };
    let up: Vec<OrbitRow> = frc.up.iter().map(row).collect();
    let down: Vec<OrbitRow> = frc.down.iter().map(row).collect();
    let pairs = up.iter().zip(&down);
    let bistable: Vec<(f64, bool)> = pairs
        .clone()
        .map(|(a, b)| {
            (a.omega, a.periodic && b.periodic && (a.amplitude - b.amplitude).abs() > 1e-6 * (1.0 + a.amplitude.abs()))
        })
        .collect();
    let loss: Vec<(f64, bool)> = pairs.map(|(a, b)| (a.omega, a.contact_loss || b.contact_loss)).collect();
    let jumps = frc
        .jumps
        .iter()
        .map(|j| JumpRow {
            omega: j.omega,
            from_amplitude: j.from_amplitude,
            to_amplitude: j.to_amplitude,
            sweeping_up: j.sweeping_up,
        })
        .collect();
    Ok(SweepLevel { force, up, down, jumps, bistable: span(&bistable), contact_loss: span(&loss) })
}

/// The free orbits and the contact-loss threshold of a law (module doc).
fn free_vibration(law: &AdhesiveLaw, top: f64, points: usize) -> (Vec<FreeRow>, Vec<String>, Option<f64>) {
    let hysteretic = law.jump_in().is_finite();
    let orbit = |u0: f64| -> Result<FreeRow> {
        let o = adhesive_free_orbit(law, u0)?;
        let loss = if hysteretic { o.pull_off } else { o.u_low < -1.0 };
        Ok(FreeRow { u0, omega0: o.omega0, u_low: o.u_low, u_high: o.u_high, contact_loss: loss })
    };
    let (lo, hi) = (-0.9, 0.95 * top);
    let (mut rows, mut failures) = (vec![], vec![]);
    for i in 0..points {
        let u0 = lo + (hi - lo) * i as f64 / (points.max(2) - 1) as f64;
        if u0.abs() < 1e-9 {
            continue;
        }
        match orbit(u0) {
            Ok(r) => rows.push(r),
            Err(e) => failures.push(format!("u0 = {u0}: {e}")),
        }
    }
    // The threshold: bisection between the last u₀ > 0 that keeps contact and the first that
    // loses it (30 halvings: 1e-9 of the bracket).
    let losing = |u0: f64| orbit(u0).map(|r| r.contact_loss);
    let positive: Vec<&FreeRow> = rows.iter().filter(|r| r.u0 > 0.0).collect();
    let threshold = positive.iter().position(|r| r.contact_loss).and_then(|k| {
        let (mut a, mut b) = (if k == 0 { 0.0 } else { positive[k - 1].u0 }, positive[k].u0);
        for _ in 0..30 {
            let m = 0.5 * (a + b);
            match losing(m) {
                Ok(true) => b = m,
                Ok(false) => a = m,
                Err(_) => return None,
            }
        }
        Some(0.5 * (a + b))
    });
    (rows, failures, threshold)
}

/// The dynamics of one static curve.
fn dynamics_stage(
    spec: &AdhesionSpec,
    st: &AdhesiveStatic,
    exponent: f64,
    load: f64,
    zeta: f64,
) -> Result<AdhesiveDynamics> {
    let t = table_law(st, exponent, load)?;
    let hysteretic = t.is_hysteretic();
    let (static_approach, top) = (t.static_approach, t.u_max());
    let (loop_energy, loop_joules, err) = (t.loop_energy(), t.loop_energy_joules(), t.interpolation_error_estimate());
    let law = AdhesiveLaw { exponent, branches: Branches::Table(Box::new(t)) };
    let (jump_in, pull_off) = (finite(law.jump_in()), finite(law.pull_off()));
    let (free, free_failures, contact_loss_u0) = free_vibration(&law, top, spec.u0_points);
    let osc = Oscillator {
        exponent,
        damping_ratio: zeta,
        excitation: Excitation::Force { amplitude: spec.force },
        restoring: Restoring::Exact,
        omega: spec.omega[0],
    };
    let ao = AdhesiveOscillator::new(osc, law)?;
    let settings = AdhesiveSweepSettings { max_periods: spec.max_periods, ..AdhesiveSweepSettings::default() };
    let omegas = spec.omegas();
    let mut failures = vec![];
    // The detached branch is in contact from its lowest approach row with a contact area.
    let first_contact = st.approach.iter().filter(|r| r[2] > 0.0).map(|r| r[0]).fold(f64::INFINITY, f64::min);
    let touch = if hysteretic { first_contact / static_approach - 1.0 } else { -1.0 };
    let mut level = |f: f64| match sweep_level(&ao, f, &omegas, &settings, touch) {
        Ok(l) => Some(l),
        Err(e) => {
            failures.push(format!("F̂ = {f}: {e}"));
            None
        }
    };
    let map: Vec<SweepLevel> = spec.forces.iter().filter_map(|&f| level(f)).collect();
    // The FRC is the map's level at F̂ when the map has it (a failed level stays failed).
    let frc = match map.iter().find(|l| l.force == spec.force) {
        Some(l) => Some(l.clone()),
        None if spec.forces.contains(&spec.force) => None,
        None => level(spec.force),
    };
    Ok(AdhesiveDynamics {
        work: st.work,
        exponent,
        damping_ratio: zeta,
        load,
        static_approach,
        hysteretic,
        jump_in,
        pull_off,
        loop_energy,
        loop_energy_joules: loop_joules,
        interpolation_error: finite(err),
        free,
        free_failures,
        contact_loss_u0,
        frc,
        map,
        failures,
    })
}

/// The static load W of the series: `load`, else `load_fraction` × the largest force of the
/// case's static curve.
pub fn series_load(spec: &AdhesionSpec, res: &StudyResults, c: usize) -> Option<f64> {
    spec.load.or_else(|| {
        let run = res.first(c)?;
        let peak = run.curve.points.iter().map(|p| p.force).fold(f64::NEG_INFINITY, f64::max);
        finite(spec.load_fraction * peak).filter(|w| *w > 0.0)
    })
}

/// Run (or reuse) every stage of the series.
pub fn run_adhesion(
    cfg: &StudyConfig,
    spec: &AdhesionSpec,
    res: &StudyResults,
    out: &OutputDir,
) -> Result<AdhesionResults> {
    let mut r = AdhesionResults::default();
    let Some(c) = spec.case_index(cfg) else {
        r.skipped = Some("no case".into());
        return Ok(r);
    };
    r.case = cfg.case[c].name.clone();
    // A shard runs the series of its own chains only.
    let Some(first) = res.first(c) else {
        r.skipped = Some(format!("case {} is not in this run", r.case));
        return Ok(r);
    };
    let n = first.fit.n;
    let solver = if res.solver == "bem-free" { "bem-free" } else { "bem" };
    let zeta = spec.damping(cfg);
    let load = series_load(spec, res, c);
    let count = |o: Outcome, r: &mut AdhesionResults| match o {
        Outcome::Computed => r.computed += 1,
        Outcome::Reused => r.reused += 1,
    };
    for w in spec.works() {
        let law = spec.law_at(w);
        let statics = match static_stage(cfg, c, law, solver, res.quick, out) {
            Ok((s, o)) => {
                count(o, &mut r);
                s
            }
            Err(e) if matches!(e.root(), Error::NotFound { what: "stored stage", .. }) => return Err(e),
            Err(e) => {
                r.failures.push(format!("adhesive static at w = {w}: {e}"));
                continue;
            }
        };
        let (Some(zeta), Some(load)) = (zeta, load) else {
            r.points.push(AdhesionPoint { statics, dynamics: None });
            continue;
        };
        let settings = (spec.force, spec.omega, spec.points, &spec.forces, spec.u0_points, spec.max_periods);
        let key = (n, load, zeta, &statics, settings);
        let file = format!("stages/adhesion-dynamics-{}-w{w}.json", r.case);
        let dynamics =
            match cached(out, &file, "adhesion-dynamics", &key, || dynamics_stage(spec, &statics, n, load, zeta)) {
                Ok((d, o)) => {
                    count(o, &mut r);
                    r.failures.extend(d.failures.iter().map(|f| format!("adhesive sweep at w = {w}, {f}")));
                    Some(d)
                }
                Err(e) if matches!(e.root(), Error::NotFound { what: "stored stage", .. }) => return Err(e),
                Err(e) => {
                    r.failures.push(format!("adhesive dynamics at w = {w}: {e}"));
                    None
                }
            };
        r.points.push(AdhesionPoint { statics, dynamics });
    }
    Ok(r)
}

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or("–".into(), f)
}

fn interval(v: Option<[f64; 2]>) -> String {
    v.map_or("none".into(), |[a, b]| format!("[{a:.4}, {b:.4}]"))
}

/// The report's adhesion section: tables, the overlay figures per w and `adhesion.json`.
pub fn adhesion_section(r: &AdhesionResults, out: &OutputDir) -> Result<String> {
    let mut md = String::from("\n## Adhesion: a series in the work of adhesion w\n\n");
    if let Some(why) = &r.skipped {
        md.push_str(&format!("No adhesion series in this run: {why}.\n"));
        return Ok(md);
    }
    for f in &r.failures {
        md.push_str(&format!("**Failed:** {f}. The study exits with an error.\n\n"));
    }
    md.push_str(&format!(
        "Case {}: the static BEM approach-retract curve at each w, then the oscillator with that curve as its two-branch restoring law (attached: retract curve, detached: approach curve; docs/theory.md §3.1). Contact is lost at the pull-off with adhesion (or on the detached branch below its first row in contact), below u = -1 at w = 0. Ω and u of each w are in its own scales (δ_s in the table).\n\n",
        r.case
    ));
    let mut static_rows = vec![];
    let mut dyn_rows = vec![];
    let mut map_rows = vec![];
    let mut force = LinePlot::new("approach (solid) and retract (dashed) per w", "δ (m)", "P (N)");
    let mut free = LinePlot::new("free vibration per w", "u₀", "Ω₀");
    let mut frc = LinePlot::new("frequency response per w: sweep up (solid), down (dashed)", "Ω", "amplitude");
    let mut map = LinePlot::new("(Ω, F̂) per w: bistable (solid), contact loss (dashed)", "Ω", "F̂");
    for (colour, p) in r.points.iter().enumerate() {
        let s = &p.statics;
        let label = format!("w = {}", s.work);
        force.add(&label, s.approach.iter().map(|x| (x[0], x[1])).collect(), Style::Solid, colour);
        force.add("", s.retract.iter().map(|x| (x[0], x[1])).collect(), Style::Dashed, colour);
        static_rows.push(vec![
            format!("{}", s.work),
            opt(s.pull_off_force, |v| format!("{v:.4e}")),
            opt(s.hysteresis_energy, |v| format!("{v:.4e}")),
            s.jump_in.len().to_string(),
            s.pull_off.len().to_string(),
            opt(s.loop_mismatch, |v| format!("{v:.2e}")),
        ]);
        let Some(d) = &p.dynamics else { continue };
        free.add(&label, d.free.iter().map(|f| (f.u0, f.omega0)).collect(), Style::LinePoints, colour);
        if let Some(l) = &d.frc {
            frc.add(&label, l.up.iter().map(|o| (o.omega, o.amplitude)).collect(), Style::Solid, colour);
            frc.add("", l.down.iter().map(|o| (o.omega, o.amplitude)).collect(), Style::Dashed, colour);
            let jump = |up: bool| {
                let j: Vec<String> =
                    l.jumps.iter().filter(|j| j.sweeping_up == up).map(|j| format!("{:.4}", j.omega)).collect();
                if j.is_empty() {
                    "–".into()
                } else {
                    j.join(", ")
                }
            };
            dyn_rows.push(vec![
                format!("{}", d.work),
                format!("{:.4e}", d.static_approach),
                format!("{:.4}", d.loop_energy),
                format!("{:.4e}", d.loop_energy_joules),
                opt(d.pull_off, |v| format!("{v:.4}")),
                opt(d.contact_loss_u0, |v| format!("{v:.6}")),
                jump(true),
                jump(false),
                interval(l.bistable),
                interval(l.contact_loss),
                format!("{:.4e}", l.up.iter().chain(&l.down).map(|o| o.hysteresis_loss).fold(0.0, f64::max)),
            ]);
        }
        let (mut lo, mut hi, mut cl) = (vec![], vec![], vec![]);
        for l in &d.map {
            if let Some([a, b]) = l.bistable {
                map.add("", vec![(a, l.force), (b, l.force)], Style::Solid, colour);
                lo.push((a, l.force));
                hi.push((b, l.force));
            }
            if let Some([a, b]) = l.contact_loss {
                map.add("", vec![(a, l.force), (b, l.force)], Style::Dashed, colour);
                cl.push((a, l.force));
            }
            map_rows.push(vec![
                format!("{}", d.work),
                format!("{}", l.force),
                interval(l.bistable),
                interval(l.contact_loss),
                l.jumps.len().to_string(),
            ]);
        }
        // The fold estimates (edges of the bistable intervals) and the contact-loss boundary
        // (lowest Ω losing contact) across the levels.
        map.add(&format!("{label} folds"), lo, Style::LinePoints, colour);
        map.add("", hi, Style::LinePoints, colour);
        map.add(&format!("{label} contact loss"), cl, Style::Points, colour);
    }
    for (file, plot) in [
        ("figures/adhesion_static.svg", &force),
        ("figures/adhesion_free.svg", &free),
        ("figures/adhesion_frc.svg", &frc),
        ("figures/adhesion_map.svg", &map),
    ] {
        plot.save(&out.file(file))?;
        md.push_str(&format!("![{file}]({file})\n\n"));
    }
    let h = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let tables = [
        Table {
            name: "adhesion_static".into(),
            title: "Static approach-retract curves per w".into(),
            header: h(&[
                "w (J/m²)",
                "pull-off force (N)",
                "hysteresis energy (J)",
                "jump-ins",
                "pull-offs",
                "loop mismatch (N)",
            ]),
            rows: static_rows,
        },
        Table {
            name: "adhesion_dynamics".into(),
            title:
                "The oscillator per w (FRC at the series' F̂; Ω, u in each w's own scales δ_s, ω_s = (nW/(mδ_s))^(1/2))"
                    .into(),
            header: h(&[
                "w (J/m²)",
                "δ_s (m)",
                "loop area (nWδ_s)",
                "loop area (J)",
                "pull-off u_off",
                "free contact loss from u₀",
                "jump up Ω",
                "jump down Ω",
                "bistable Ω",
                "contact loss Ω",
                "hysteresis loss per period (max)",
            ]),
            rows: dyn_rows,
        },
        Table {
            name: "adhesion_map".into(),
            title: "(Ω, F̂) map per w and forcing level".into(),
            header: h(&["w (J/m²)", "F̂", "bistable Ω", "contact loss Ω", "jumps"]),
            rows: map_rows,
        },
    ];
    for t in &tables {
        md.push_str(&t.write(out)?);
    }
    let json = serde_json::to_string_pretty(r)
        .map_err(|detail| Error::Serialise { what: "adhesion results".into(), detail })?;
    out.write("adhesion.json", json.as_bytes())?;
    md.push_str("All numbers of the series: [adhesion.json](adhesion.json).\n");
    Ok(md)
}

/// `[adhesion]`: a law with its parameter, a series of w ≥ 0, a known case, sweep settings in
/// range, a damping ratio (errors name the file, line and key).
pub fn validate(spec: &AdhesionSpec, cfg: &StudyConfig, loc: &Locator) -> Result<()> {
    let err = |k: &str, m: String| Err(loc.error(&key(&["adhesion", k]), &m));
    match (&spec.work, &spec.works) {
        (Some(_), Some(_)) => return err("works", "give work (one w) or works (a list), not both".into()),
        (None, None) => return err("law", "needs work (one w) or works (a list of w, J/m²)".into()),
        (_, Some(v)) if v.is_empty() => return err("works", "the list is empty".into()),
        _ => {}
    }
    for w in spec.works() {
        if !(w.is_finite() && w >= 0.0) {
            let k = if spec.work.is_some() { "work" } else { "works" };
            return err(k, format!("{w}: the work of adhesion must be finite and >= 0 (J/m²)"));
        }
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    match spec.law {
        LawName::Maugis => {
            if spec.range.is_some() {
                return err("range", "is for law = \"exponential\"; maugis takes stress (σ₀, Pa)".into());
            }
            match spec.stress {
                None => return err("law", "maugis needs stress (σ₀, Pa)".into()),
                Some(s) if !positive(s) => return err("stress", format!("{s}: must be finite and > 0 (Pa)")),
                _ => {}
            }
        }
        LawName::Exponential => {
            if spec.stress.is_some() {
                return err("stress", "is for law = \"maugis\"; exponential takes range (ρ, m)".into());
            }
            match spec.range {
                None => return err("law", "exponential needs range (ρ, m)".into()),
                Some(s) if !positive(s) => return err("range", format!("{s}: must be finite and > 0 (m)")),
                _ => {}
            }
        }
    }
    if let Some(c) = &spec.case {
        if !cfg.case.iter().any(|k| &k.name == c) {
            return err("case", format!("no [[case]] named '{c}'"));
        }
    }
    if let Some(w) = spec.load.filter(|w| !positive(*w)) {
        return err("load", format!("{w}: must be finite and > 0 (N)"));
    }
    if !(spec.load_fraction > 0.0 && spec.load_fraction < 1.0) {
        return err("load_fraction", format!("{}: must be in (0, 1)", spec.load_fraction));
    }
    let o = spec.omega;
    if !(positive(o[0]) && o[1].is_finite() && o[1] > o[0]) {
        return err("omega", format!("{o:?}: need 0 < omega[0] < omega[1]"));
    }
    if spec.points < 2 {
        return err("points", format!("{}: a sweep needs at least 2 frequencies", spec.points));
    }
    if !(spec.force.is_finite() && spec.force >= 0.0) {
        return err("force", format!("{}: must be finite and >= 0", spec.force));
    }
    if let Some(f) = spec.forces.iter().find(|f| !(f.is_finite() && **f >= 0.0)) {
        return err("forces", format!("{f}: forcing levels must be finite and >= 0"));
    }
    if spec.u0_points < 2 {
        return err("u0_points", format!("{}: need at least 2", spec.u0_points));
    }
    if spec.max_periods < 3 {
        return err("max_periods", format!("{}: need at least 3", spec.max_periods));
    }
    match spec.damping(cfg) {
        Some(z) if z.is_finite() && z >= 0.0 => Ok(()),
        Some(z) => err("damping_ratio", format!("{z}: must be >= 0")),
        None => err("law", "needs damping_ratio (here or in [dynamics])".into()),
    }
}
