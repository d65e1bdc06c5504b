//! Frequency-response curves (FRCs) of u'' + 2ζu' + g(u) = p(τ) (SPEC.md §3) by three
//! methods, with folds, jumps and stability: the driver behind `roughcontact frc`.
//!
//! - [`Method::Continuation`]: shooting ([`shooting`](crate::dynamics::shooting)) with
//!   pseudo-arclength continuation in Ω: both stable branches and the unstable one, folds and
//!   period doublings located; valid with contact loss.
//! - [`Method::Hbm`]: harmonic balance ([`hbm`](crate::dynamics::hbm)) with the same
//!   continuation and Hill stability; the number of harmonics H is doubled (8 → 32) until the
//!   last harmonic is below `harmonic_tolerance` × the largest amplitude on the curve. Fast
//!   and spectrally accurate while u stays smooth; where contact is lost its error decays only
//!   algebraically in H (a note says so).
//! - [`Method::Sweep`]: the thesis's time-domain sweep up and down
//!   ([`sweep`](crate::dynamics::sweep)): stable orbits only, jumps to within the frequency
//!   step.
//!
//! Jumps on a continuation curve: at a fold where a stable branch ends, a slow sweep jumps to
//! the other stable orbit at the same Ω (the one nearest in amplitude); `jump_up` / `jump_down`
//! are the Ω where the amplitude jumps up / down (sweeping down / up for a softening curve),
//! the largest such jump when there are several.

use crate::dynamics::continuation::{self, BifurcationKind, Curve};
use crate::dynamics::hbm::HarmonicBalance;
use crate::dynamics::model::Oscillator;
use crate::dynamics::ode::Options;
use crate::dynamics::shooting::{self, OrbitSummary, Shooting};
use crate::dynamics::sweep::{self, SweepSettings};
use crate::error::{require, Result};
use nalgebra::DVector;

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    Continuation,
    Hbm,
    Sweep,
}

#[derive(Debug, Clone)]
pub struct FrcSettings {
    pub method: Method,
    pub omega_min: f64,
    pub omega_max: f64,
    /// Harmonic balance: fixed H, or `None` to adapt H.
    pub harmonics: Option<usize>,
    /// Harmonic balance: adapt H until |c_H| < this × max amplitude.
    pub harmonic_tolerance: f64,
    /// Sweep: number of equispaced frequencies.
    pub sweep_points: usize,
    pub sweep: SweepSettings,
    /// Continuation settings (`lambda_range` is set from omega_min, omega_max).
    pub continuation: continuation::Settings,
    /// Shooting integrator tolerances.
    pub shooting: Options,
}

impl Default for FrcSettings {
    fn default() -> Self {
        FrcSettings {
            method: Method::Continuation,
            omega_min: 0.3,
            omega_max: 1.5,
            harmonics: None,
            harmonic_tolerance: 1e-9,
            sweep_points: 121,
            sweep: SweepSettings::default(),
            continuation: continuation::Settings { max_step: 0.03, max_turn: 0.1, ..Default::default() },
            shooting: shooting::default_options(),
        }
    }
}

/// One point of the FRC.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrcPoint {
    pub omega: f64,
    pub amplitude: f64,
    pub max: f64,
    pub min: f64,
    pub first_harmonic: f64,
    pub stable: bool,
    /// Continuation: index of the stretch of constant stability along the curve (0, 1, 2, …);
    /// sweep: 0 sweep up, 1 sweep down.
    pub branch: usize,
    pub contact_loss: bool,
    /// The method's unknowns: (u, u') at τ = 0 (shooting, sweep) or harmonic coefficients.
    #[serde(skip)]
    pub unknowns: Vec<f64>,
}

/// A located fold or period doubling.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bifurcation {
    pub omega: f64,
    pub amplitude: f64,
}

/// A jump between stable orbits.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JumpAt {
    pub omega: f64,
    pub from_amplitude: f64,
    pub to_amplitude: f64,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct Frc {
    pub method: Method,
    pub points: Vec<FrcPoint>,
    pub folds: Vec<Bifurcation>,
    pub period_doublings: Vec<Bifurcation>,
    pub jumps: Vec<JumpAt>,
    pub jump_up: Option<f64>,
    pub jump_down: Option<f64>,
    /// Harmonics used (harmonic balance).
    pub harmonics: Option<usize>,
    /// Validity remarks (e.g. harmonic balance with contact loss).
    pub notes: Vec<String>,
}

/// The FRC of `osc` (its `omega` is ignored) over [omega_min, omega_max].
pub fn frequency_response(osc: &Oscillator, s: &FrcSettings) -> Result<Frc> {
    osc.validate()?;
    require(s.omega_min.is_finite() && s.omega_min > 0.0, "omega_min", s.omega_min, "must be finite and > 0")?;
    require(s.omega_max.is_finite() && s.omega_max > s.omega_min, "omega_max", s.omega_max, "must be finite and > omega_min")?;
    let mut cs = s.continuation.clone();
    cs.lambda_range = (s.omega_min, s.omega_max);
    let start = Oscillator { omega: s.omega_min, ..*osc };
    match s.method {
        Method::Sweep => by_sweep(osc, s),
        Method::Continuation => {
            let (x0, _) = sweep::steady_state(&start, [0.0, 0.0], &s.sweep)?;
            let sh = Shooting { oscillator: *osc, options: s.shooting };
            let curve = continuation::trace(&sh, &DVector::from_vec(x0.to_vec()), s.omega_min, 1.0, &cs)?;
            let summaries = curve.points.iter().map(|p| sh.summary(p.x.as_slice(), p.lambda)).collect::<Result<Vec<_>>>()?;
            let mut notes = vec![];
            if osc.restoring == crate::dynamics::model::Restoring::Exact && osc.exponent < 1.0 {
                notes.push("n < 1: g'(u) is unbounded at u = -1, so the monodromy and R_Ω are central differences of the period map (multipliers to about 1e-6)".to_string());
            }
            Ok(from_curve(Method::Continuation, &curve, &summaries, None, notes))
        }
        Method::Hbm => {
            let mut h = s.harmonics.unwrap_or(8);
            loop {
                let hb = HarmonicBalance::new(*osc, h)?;
                let x0 = match hb.linear_guess(s.omega_min).and_then(|g| continuation::correct_at(&hb, &g, s.omega_min, &cs)) {
                    Ok(p) => p.x,
                    Err(_) => {
                        let (y0, _) = sweep::steady_state(&start, [0.0, 0.0], &s.sweep)?;
                        hb.from_orbit(s.omega_min, y0)?
                    }
                };
                let curve = continuation::trace(&hb, &x0, s.omega_min, 1.0, &cs)?;
                let summaries: Vec<OrbitSummary> = curve.points.iter().map(|p| hbm_summary(&hb, &p.x)).collect();
                let amax = summaries.iter().map(|q| q.amplitude).fold(0.0, f64::max);
                let tail = curve.points.iter().map(|p| hb.tail(&p.x)).fold(0.0, f64::max);
                let converged = tail <= s.harmonic_tolerance * amax.max(1e-300);
                if s.harmonics.is_some() || converged || h >= 32 {
                    let mut notes = vec![];
                    let lost = summaries.iter().filter(|q| q.contact_loss).count();
                    if lost > 0 {
                        notes.push(format!(
                            "contact is lost at {lost} of {} points: g(u) is not smooth at u = -1, the harmonic coefficients decay algebraically (last harmonic {tail:.1e} of {amax:.3}) and harmonic balance is not accurate there; use --method continuation (shooting)",
                            summaries.len()
                        ));
                    } else if !converged {
                        notes.push(format!("last harmonic {tail:.1e} above the tolerance {:.1e} × {amax:.3} with H = {h}", s.harmonic_tolerance));
                    }
                    return Ok(from_curve(Method::Hbm, &curve, &summaries, Some(h), notes));
                }
                h *= 2;
            }
        }
    }
}

fn hbm_summary(hb: &HarmonicBalance, x: &DVector<f64>) -> OrbitSummary {
    let (max, min) = hb.extremes(x);
    let contact_loss = hb.oscillator.restoring == crate::dynamics::model::Restoring::Exact && min < -1.0;
    OrbitSummary { max, min, amplitude: 0.5 * (max - min), first_harmonic: hb.first_harmonic(x), contact_loss }
}

fn point(omega: f64, q: &OrbitSummary, stable: bool, branch: usize, unknowns: &[f64]) -> FrcPoint {
    FrcPoint {
        omega,
        amplitude: q.amplitude,
        max: q.max,
        min: q.min,
        first_harmonic: q.first_harmonic,
        stable,
        branch,
        contact_loss: q.contact_loss,
        unknowns: unknowns.to_vec(),
    }
}

fn from_curve(method: Method, curve: &Curve, summaries: &[OrbitSummary], harmonics: Option<usize>, notes: Vec<String>) -> Frc {
    let mut points = Vec::with_capacity(curve.points.len());
    let mut branch = 0;
    for (i, p) in curve.points.iter().enumerate() {
        if i > 0 && p.stable != curve.points[i - 1].stable {
            branch += 1;
        }
        points.push(point(p.lambda, &summaries[i], p.stable, branch, p.x.as_slice()));
    }
    let pick = |kind| {
        curve.bifurcations.iter().filter(|b| b.kind == kind).map(|b| Bifurcation { omega: curve.points[b.point].lambda, amplitude: summaries[b.point].amplitude }).collect::<Vec<_>>()
    };
    let folds = pick(BifurcationKind::Fold);
    let fold_index: Vec<usize> = curve.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).map(|b| b.point).collect();
    let jumps: Vec<JumpAt> = fold_index.iter().filter_map(|&i| jump_at_fold(&points, i)).collect();
    let (jump_up, jump_down) = main_jumps(&jumps);
    Frc { method, points, folds, period_doublings: pick(BifurcationKind::PeriodDoubling), jumps, jump_up, jump_down, harmonics, notes }
}

/// The jump from the fold at `points[i]` to the stable orbit at the same Ω nearest in
/// amplitude, if a stable branch ends at the fold and another exists there.
fn jump_at_fold(points: &[FrcPoint], i: usize) -> Option<JumpAt> {
    let ends_stable = (i > 0 && points[i - 1].stable) || (i + 1 < points.len() && points[i + 1].stable);
    if !ends_stable {
        return None;
    }
    let (w, a) = (points[i].omega, points[i].amplitude);
    let mut best: Option<f64> = None;
    for j in 0..points.len().saturating_sub(1) {
        if j + 1 >= i.saturating_sub(1) && j <= i + 1 {
            continue; // the segments at the fold itself
        }
        let (p, q) = (&points[j], &points[j + 1]);
        if !(p.stable && q.stable) || (p.omega - w) * (q.omega - w) > 0.0 || p.omega == q.omega {
            continue;
        }
        let other = p.amplitude + (q.amplitude - p.amplitude) * (w - p.omega) / (q.omega - p.omega);
        if best.map_or(true, |b| (other - a).abs() < (b - a).abs()) {
            best = Some(other);
        }
    }
    best.map(|to| JumpAt { omega: w, from_amplitude: a, to_amplitude: to })
}

fn main_jumps(jumps: &[JumpAt]) -> (Option<f64>, Option<f64>) {
    let largest = |up: bool| {
        jumps
            .iter()
            .filter(|j| (j.to_amplitude > j.from_amplitude) == up)
            .max_by(|a, b| (a.to_amplitude - a.from_amplitude).abs().total_cmp(&(b.to_amplitude - b.from_amplitude).abs()))
            .map(|j| j.omega)
    };
    (largest(true), largest(false))
}

fn by_sweep(osc: &Oscillator, s: &FrcSettings) -> Result<Frc> {
    require(s.sweep_points >= 2, "sweep_points", s.sweep_points, "a sweep needs at least 2 frequencies")?;
    let m = s.sweep_points;
    let omegas: Vec<f64> = (0..m).map(|i| s.omega_min + (s.omega_max - s.omega_min) * i as f64 / (m - 1) as f64).collect();
    let sw = sweep::sweep(osc, &omegas, &s.sweep)?;
    let mut points: Vec<FrcPoint> = sw.up.iter().map(|p| point(p.omega, &p.summary, true, 0, &p.state)).collect();
    points.extend(sw.down.iter().map(|p| point(p.omega, &p.summary, true, 1, &p.state)));
    let jumps: Vec<JumpAt> = sw.jumps.iter().map(|j| JumpAt { omega: j.omega, from_amplitude: j.from_amplitude, to_amplitude: j.to_amplitude }).collect();
    let (jump_up, jump_down) = main_jumps(&jumps);
    Ok(Frc { method: Method::Sweep, points, folds: vec![], period_doublings: vec![], jumps, jump_up, jump_down, harmonics: None, notes: vec![] })
}

/// The periodic orbit at Ω by shooting, Newton from the Poincaré point `guess` (e.g. a
/// continuation point's unknowns): its summary and stability.
pub fn shooting_at(osc: &Oscillator, omega: f64, guess: &[f64], s: &FrcSettings) -> Result<(OrbitSummary, bool)> {
    let sh = Shooting { oscillator: *osc, options: s.shooting };
    let p = continuation::correct_at(&sh, &DVector::from_vec(guess.to_vec()), omega, &s.continuation)?;
    Ok((sh.summary(p.x.as_slice(), omega)?, p.stable))
}
