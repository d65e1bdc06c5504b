//! The study's dynamics stages (`docs/theory.md` §3), for the exponents n fitted in the static stage:
//!
//! - free undamped vibration: Ω₀(u₀) for u₀ across (-1, u_max), u_max = (n+1)^(1/n) - 1
//!   ([`crate::dynamics::free`]);
//! - Model I FRCs, u'' + 2ζu' + (1/n)[(1+u)_+^n - 1] = (F̂/n) cos Ωτ, for every case and F̂;
//! - Model II FRCs (thesis form or consistent form) for each Z and its exponents;
//! - phase portraits of free vibration from the given u₀.
//!
//! FRCs use shooting with pseudo-arclength continuation ([`crate::dynamics::frc`]): stable and
//! unstable branches. The exponent used is the case's single-law n (its fit window is in the
//! fit report). Results are stored per stage with their input hash ([`super::cache`]).

use super::cache::{cached, Outcome};
use super::config::{BaseForm, DynamicsSpec, Model1Spec, Model2Spec, PhaseSpec, StudyConfig};
use super::run::{Progress, StudyResults};
use crate::dynamics::frc::{frequency_response, FrcPoint, FrcSettings, Method};
use crate::dynamics::free::natural_frequency;
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::dynamics::response::{time_history, ResponseOptions};
use crate::error::Result;
use crate::reference::oscillator::u_max;
use crate::report::OutputDir;
use serde::{Deserialize, Serialize};

/// Ω₀ against u₀ for one exponent.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FreeCurve {
    pub label: String,
    pub n: f64,
    pub u_max: f64,
    /// (u₀, Ω₀).
    pub points: Vec<(f64, f64)>,
    /// u₀ where the quadrature failed (left out of `points`), with the error.
    pub failures: Vec<String>,
}

/// One frequency-response curve.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FrcCurve {
    /// "I" (force) or "II" (base).
    pub model: String,
    pub label: String,
    pub n: f64,
    /// F̂ (Model I) or Z (Model II).
    pub level: f64,
    /// The points as [`frequency_response`] gives them.
    pub points: Vec<FrcPoint>,
    pub jump_up: Option<f64>,
    pub jump_down: Option<f64>,
    pub notes: Vec<String>,
}

/// A free orbit in the phase plane.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PhaseCurve {
    pub n: f64,
    pub u0: f64,
    /// (u, u').
    pub points: Vec<(f64, f64)>,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct DynamicsResults {
    pub free: Vec<FreeCurve>,
    pub model1: Vec<FrcCurve>,
    pub model2: Vec<FrcCurve>,
    pub phase: Vec<PhaseCurve>,
    pub damping_ratio: f64,
    pub computed: usize,
    pub reused: usize,
}

impl DynamicsResults {
    /// Every stage that failed (a free-vibration curve without a point, a frequency-response
    /// curve), one line each: the study reports them in report.md and then exits non-zero.
    pub fn failures(&self) -> Vec<String> {
        let free = self
            .free
            .iter()
            .filter(|f| f.points.is_empty() && !f.failures.is_empty())
            .map(|f| format!("free {}: no point computed ({})", f.label, f.failures[0]));
        let frc = self.model1.iter().chain(&self.model2).flat_map(|c| {
            c.notes.iter().filter(|n| n.starts_with("FRC failed")).map(move |n| format!("{}: {n}", c.label))
        });
        free.chain(frc).collect()
    }

    /// Points left out of a curve that was computed (listed in report.md): one line each.
    pub fn partial_failures(&self) -> Vec<String> {
        let partial = self.free.iter().filter(|f| !f.points.is_empty());
        partial.flat_map(|f| f.failures.iter().map(move |e| format!("free {}: point left out: {e}", f.label))).collect()
    }
}

fn frc(osc: &Oscillator, model: &str, label: String, level: f64, omega: [f64; 2], points: usize) -> Result<FrcCurve> {
    let mut s =
        FrcSettings { method: Method::Continuation, omega_min: omega[0], omega_max: omega[1], ..Default::default() };
    // At most `points` continuation steps' worth of resolution over the range.
    s.continuation.max_step = s.continuation.max_step.max((omega[1] - omega[0]) / points.max(2) as f64);
    let f = match frequency_response(osc, &s) {
        Ok(f) => f,
        // A failed curve is reported (its note), not fatal to the study.
        Err(e) => {
            return Ok(FrcCurve {
                model: model.into(),
                label,
                n: osc.exponent,
                level,
                points: vec![],
                jump_up: None,
                jump_down: None,
                notes: vec![format!("FRC failed: {e}")],
            })
        }
    };
    Ok(FrcCurve {
        model: model.into(),
        label,
        n: osc.exponent,
        level,
        points: f.points,
        jump_up: f.jump_up,
        jump_down: f.jump_down,
        notes: f.notes,
    })
}

/// Bookkeeping shared by the stages: where results are stored, and how many were computed or
/// reused.
struct Stages<'a> {
    cfg: &'a StudyConfig,
    res: &'a StudyResults,
    out: &'a OutputDir,
    quick: bool,
    d: DynamicsResults,
}

impl Stages<'_> {
    fn count(&mut self, o: Outcome) {
        match o {
            Outcome::Computed => self.d.computed += 1,
            Outcome::Reused => self.d.reused += 1,
        }
    }

    /// The single-law exponent n of case c.
    fn case_n(&self, c: usize) -> f64 {
        self.res.runs[c][0].fit.n
    }
}

/// Run every dynamics stage of `spec` on the fitted exponents of `res`.
pub fn run_dynamics(
    cfg: &StudyConfig,
    spec: &DynamicsSpec,
    res: &StudyResults,
    out: &OutputDir,
    quick: bool,
    progress: &mut dyn Progress,
) -> Result<DynamicsResults> {
    let d = DynamicsResults { damping_ratio: spec.damping_ratio, ..Default::default() };
    let mut st = Stages { cfg, res, out, quick, d };
    free_stage(&mut st, spec, progress)?;
    if let Some(m1) = &spec.model1 {
        model1_stage(&mut st, m1, spec.damping_ratio, progress)?;
    }
    if let Some(m2) = &spec.model2 {
        model2_stage(&mut st, m2, spec.damping_ratio, progress)?;
    }
    if let Some(ph) = &spec.phase {
        phase_stage(&mut st, ph, progress)?;
    }
    Ok(st.d)
}

/// Ω₀(u₀) over (-1, u_max) for every case.
fn free_stage(st: &mut Stages, spec: &DynamicsSpec, progress: &mut dyn Progress) -> Result<()> {
    let cfg = st.cfg;
    let u0_points = if st.quick { spec.u0_points.min(cfg.quick.u0_points) } else { spec.u0_points };
    progress.start("free vibration", cfg.case.len());
    for (c, case) in cfg.case.iter().enumerate() {
        // A shard has the exponents of its own chains only.
        if st.res.first(c).is_none() {
            continue;
        }
        let n = st.case_n(c);
        let key = (n, u0_points);
        let (curve, o) = cached(st.out, &format!("stages/free-{}.json", case.name), "free", &key, || {
            let um = u_max(n);
            let (lo, hi) = (-0.99, 0.99 * um);
            let (mut points, mut failures) = (Vec::new(), Vec::new());
            for u0 in
                (0..u0_points).map(|i| lo + (hi - lo) * i as f64 / (u0_points - 1) as f64).filter(|u0| u0.abs() > 1e-9)
            {
                match natural_frequency(n, u0) {
                    Ok(w) => points.push((u0, w)),
                    Err(e) => failures.push(format!("u0 = {u0}: {e}")),
                }
            }
            Ok(FreeCurve { label: case.name.clone(), n, u_max: um, points, failures })
        })?;
        st.count(o);
        progress.item(&case.name, o == Outcome::Reused);
        st.d.free.push(curve);
    }
    progress.finish();
    Ok(())
}

/// Model I FRCs for every (quick: selected) case and forcing level.
fn model1_stage(st: &mut Stages, m1: &Model1Spec, zeta: f64, progress: &mut dyn Progress) -> Result<()> {
    let (cfg, quick) = (st.cfg, st.quick);
    let points = if quick { m1.points.min(cfg.quick.omega_points) } else { m1.points };
    let levels = if quick { &m1.forcing[..m1.forcing.len().min(cfg.quick.forcing_levels)] } else { &m1.forcing[..] };
    let cases: Vec<usize> = (0..cfg.case.len())
        .filter(|&c| (!quick || cfg.quick.runs_dynamics(&cfg.case[c].name)) && st.res.first(c).is_some())
        .collect();
    progress.start("Model I FRCs", cases.len() * levels.len());
    for &c in &cases {
        let case = &cfg.case[c];
        let n = st.case_n(c);
        for &f in levels {
            let osc = Oscillator {
                exponent: n,
                damping_ratio: zeta,
                excitation: Excitation::Force { amplitude: f },
                restoring: Restoring::Exact,
                omega: m1.omega[0],
            };
            let key = (n, zeta, f, m1.omega, points);
            let (curve, o) =
                cached(st.out, &format!("stages/frc1-{}-F{f}.json", case.name), "frc-model1", &key, || {
                    frc(&osc, "I", format!("{} F̂={f}", case.name), f, m1.omega, points)
                })?;
            st.count(o);
            progress.item(&case.name, o == Outcome::Reused);
            st.d.model1.push(curve);
        }
    }
    progress.finish();
    Ok(())
}

/// Model II FRCs for each run's Z, over its (quick: selected) cases and its exponents.
fn model2_stage(st: &mut Stages, m2: &Model2Spec, zeta: f64, progress: &mut dyn Progress) -> Result<()> {
    let (cfg, quick) = (st.cfg, st.quick);
    let points = if quick { m2.points.min(cfg.quick.omega_points) } else { m2.points };
    let runs = if quick { &m2.run[..m2.run.len().min(cfg.quick.model2_runs)] } else { &m2.run[..] };
    let total: usize = runs.iter().map(|r| r.cases.len() + r.exponents.len()).sum();
    progress.start("Model II FRCs", total);
    for r in runs {
        let mut items: Vec<(String, f64)> = r
            .cases
            .iter()
            .filter(|c| !quick || cfg.quick.runs_dynamics(c))
            .map(|c| (c, cfg.case.iter().position(|k| &k.name == c).expect("validated")))
            .filter(|&(_, i)| st.res.first(i).is_some())
            .map(|(c, i)| (c.clone(), st.case_n(i)))
            .collect();
        if st.res.case_free {
            items.extend(r.exponents.iter().map(|&n| (format!("n={n}"), n)));
        }
        for (label, n) in items {
            let excitation = match m2.form {
                BaseForm::Thesis => Excitation::BaseThesis { amplitude: r.z },
                BaseForm::Consistent => Excitation::Base { amplitude: r.z },
            };
            let osc = Oscillator {
                exponent: n,
                damping_ratio: zeta,
                excitation,
                restoring: Restoring::Exact,
                omega: m2.omega[0],
            };
            let key = (n, zeta, r.z, m2.form, m2.omega, points);
            let (curve, o) = cached(st.out, &format!("stages/frc2-{label}-Z{}.json", r.z), "frc-model2", &key, || {
                frc(&osc, "II", format!("{label} Z={}", r.z), r.z, m2.omega, points)
            })?;
            st.count(o);
            progress.item(&label, o == Outcome::Reused);
            st.d.model2.push(curve);
        }
    }
    progress.finish();
    Ok(())
}

/// Phase portraits: one natural period of the free orbit from each (n, u₀).
fn phase_stage(st: &mut Stages, ph: &PhaseSpec, progress: &mut dyn Progress) -> Result<()> {
    if !st.res.case_free {
        return Ok(());
    }
    progress.start("phase portraits", ph.exponents.len() * ph.u0.len());
    for &n in &ph.exponents {
        for &u0 in &ph.u0 {
            let (curve, o) = cached(st.out, &format!("stages/phase-n{n}-u{u0}.json"), "phase", &(n, u0), || {
                // One natural period: a forcing of zero amplitude at Ω = Ω₀ sets the period.
                let w0 = natural_frequency(n, u0)?;
                let osc = Oscillator {
                    exponent: n,
                    damping_ratio: 0.0,
                    excitation: Excitation::Force { amplitude: 0.0 },
                    restoring: Restoring::Exact,
                    omega: w0,
                };
                let opts =
                    ResponseOptions { periods: 1, record_periods: 1, samples_per_period: 400, ..Default::default() };
                let h = time_history(&osc, u0, 0.0, &opts)?;
                Ok(PhaseCurve { n, u0, points: h.u.iter().zip(&h.v).map(|(&u, &v)| (u, v)).collect() })
            })?;
            st.count(o);
            progress.item("phase", o == Outcome::Reused);
            st.d.phase.push(curve);
        }
    }
    progress.finish();
    Ok(())
}
