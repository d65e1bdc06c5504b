//! Frequency-response curves (FRCs) of u'' + 2ζu' + g(u) = p(τ) (`docs/theory.md` §3) by three
//! methods, with folds, jumps and stability: the driver behind `roughcontact frc`.
//!
//! - [`Method::Continuation`]: shooting ([`shooting`]) with
//!   pseudo-arclength continuation in Ω: both stable branches and the unstable one, folds and
//!   period doublings located; valid with contact loss.
//! - [`Method::Hbm`]: harmonic balance ([`hbm`](crate::dynamics::hbm)) with the same
//!   continuation and Hill stability; the number of harmonics H is doubled (8 → 32) until the
//!   last harmonic is below `harmonic_tolerance` × the largest amplitude on the curve. Fast
//!   and spectrally accurate while u stays smooth; where contact is lost its error decays only
//!   algebraically in H (a note says so).
//! - [`Method::Sweep`]: the thesis's time-domain sweep up and down
//!   ([`sweep`]): stable orbits only, jumps to within the frequency
//!   step.
//!
//! Continuation starts at Ω_min from the steady state of a time integration (Newton finishes
//! it); if the curve turns back and leaves through Ω_min (a fold whose partner lies below the
//! range, e.g. for light damping), a second piece is traced down from Ω_max
//! ([`FrcPoint::piece`]). Isolas not connected to either end are not found.
//!
//! Jumps on a continuation curve: at a fold where a stable branch ends, a slow sweep jumps to
//! the other stable orbit at the same Ω (the one nearest in amplitude); `jump_up` / `jump_down`
//! are the Ω where the amplitude jumps up / down (sweeping down / up for a softening curve),
//! the largest such jump when there are several.

use crate::dynamics::continuation::{self, BifurcationKind, Curve, Problem};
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
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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
    /// Continuation: 0 for the curve traced from Ω_min, 1 for a second piece traced from
    /// Ω_max when the first left through Ω_min; sweep: 0.
    pub piece: usize,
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
    require(
        s.omega_max.is_finite() && s.omega_max > s.omega_min,
        "omega_max",
        s.omega_max,
        "must be finite and > omega_min",
    )?;
    let mut cs = s.continuation.clone();
    cs.lambda_range = (s.omega_min, s.omega_max);
    if s.method != Method::Sweep {
        cs.validate()?;
    }
    // A starting orbit for Newton: the steady state from rest, or where 300 periods lead
    // when the transients are slower than that (Newton finishes the job).
    let steady = |omega: f64| {
        let o = Oscillator { omega, ..*osc };
        let budget = SweepSettings { max_periods: s.sweep.max_periods.min(300), ..s.sweep.clone() };
        sweep::steady_state(&o, [0.0, 0.0], &budget)
            .map(|(x, _)| x)
            .or_else(|_| sweep::advance(&o, [0.0, 0.0], 300, s.sweep.options))
    };
    match s.method {
        Method::Sweep => by_sweep(osc, s),
        Method::Continuation => {
            let sh = Shooting { oscillator: *osc, options: s.shooting };
            // Newton cannot resolve updates below the integration error of the period map.
            cs.tolerance = cs.tolerance.max(100.0 * s.shooting.rtol);
            let mut notes = vec![];
            let pieces = trace_pieces(&sh, |w| Ok(DVector::from_vec(steady(w)?.to_vec())), &cs, &mut notes)?;
            let summaries = pieces
                .iter()
                .map(|c| c.points.iter().map(|p| sh.summary(p.x.as_slice(), p.lambda)).collect::<Result<Vec<_>>>())
                .collect::<Result<Vec<_>>>()?;
            if osc.restoring == crate::dynamics::model::Restoring::Exact && osc.exponent < 1.0 {
                notes.push("n < 1: g'(u) is unbounded at u = -1, so the monodromy and R_Ω are central differences of the period map (multipliers to about 1e-6)".to_string());
            }
            Ok(from_curves(Method::Continuation, &pieces, &summaries, None, notes))
        }
        Method::Hbm => {
            let mut h = s.harmonics.unwrap_or(8);
            loop {
                let hb = HarmonicBalance::new(*osc, h)?;
                let guess = |w: f64| match hb.linear_guess(w).and_then(|g| continuation::correct_at(&hb, &g, w, &cs)) {
                    Ok(p) => Ok(p.x),
                    Err(_) => hb.from_orbit(w, steady(w)?),
                };
                let mut notes = vec![];
                let pieces = trace_pieces(&hb, guess, &cs, &mut notes)?;
                let summaries: Vec<Vec<OrbitSummary>> =
                    pieces.iter().map(|c| c.points.iter().map(|p| hbm_summary(&hb, &p.x)).collect()).collect();
                let amax = summaries.iter().flatten().map(|q| q.amplitude).fold(0.0, f64::max);
                let tail = pieces.iter().flat_map(|c| c.points.iter()).map(|p| hb.tail(&p.x)).fold(0.0, f64::max);
                let converged = tail <= s.harmonic_tolerance * amax.max(1e-300);
                if s.harmonics.is_some() || converged || h >= 32 {
                    let total: usize = summaries.iter().map(|v| v.len()).sum();
                    let lost = summaries.iter().flatten().filter(|q| q.contact_loss).count();
                    if lost > 0 {
                        notes.push(format!(
                            "contact is lost at {lost} of {total} points: g(u) is not smooth at u = -1, the harmonic coefficients decay algebraically (last harmonic {tail:.1e} of {amax:.3}) and harmonic balance is not accurate there; use --method continuation (shooting)"
                        ));
                    } else if !converged {
                        notes.push(format!(
                            "last harmonic {tail:.1e} above the tolerance {:.1e} × {amax:.3} with H = {h}",
                            s.harmonic_tolerance
                        ));
                    }
                    return Ok(from_curves(Method::Hbm, &pieces, &summaries, Some(h), notes));
                }
                h *= 2;
            }
        }
    }
}

/// Trace from Ω_min upwards; if the curve turns back and leaves through Ω_min (folds whose
/// other branch lies beyond the range), trace a second piece from Ω_max downwards. If that
/// second piece cannot be started or traced, the first is returned with a note.
fn trace_pieces<P: Problem>(
    problem: &P,
    guess: impl Fn(f64) -> Result<DVector<f64>>,
    cs: &continuation::Settings,
    notes: &mut Vec<String>,
) -> Result<Vec<Curve>> {
    let (a, b) = cs.lambda_range;
    let first = continuation::trace(problem, &guess(a)?, a, 1.0, cs)?;
    let reached = first.points.last().is_some_and(|p| (p.lambda - b).abs() <= 1e-12 * b);
    let mut pieces = vec![first];
    if !reached {
        match guess(b).and_then(|x| continuation::trace(problem, &x, b, -1.0, cs)) {
            Ok(second) => pieces.push(second),
            Err(e) => notes.push(format!("the curve from Ω = {a} turns back and leaves through Ω = {a}; the piece from Ω = {b} could not be traced: {e}")),
        }
    }
    Ok(pieces)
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
        piece: 0,
        contact_loss: q.contact_loss,
        unknowns: unknowns.to_vec(),
    }
}

fn from_curves(
    method: Method,
    pieces: &[Curve],
    summaries: &[Vec<OrbitSummary>],
    harmonics: Option<usize>,
    notes: Vec<String>,
) -> Frc {
    let mut points: Vec<FrcPoint> = Vec::new();
    let (mut folds, mut period_doublings, mut fold_index) = (vec![], vec![], vec![]);
    let mut branch = 0;
    for (k, (curve, sums)) in pieces.iter().zip(summaries).enumerate() {
        let offset = points.len();
        for (i, p) in curve.points.iter().enumerate() {
            if (i == 0 && k > 0) || (i > 0 && p.stable != curve.points[i - 1].stable) {
                branch += 1;
            }
            let mut q = point(p.lambda, &sums[i], p.stable, branch, p.x.as_slice());
            q.piece = k;
            points.push(q);
        }
        for b in &curve.bifurcations {
            let found = Bifurcation { omega: curve.points[b.point].lambda, amplitude: sums[b.point].amplitude };
            match b.kind {
                BifurcationKind::Fold => {
                    folds.push(found);
                    fold_index.push(offset + b.point);
                }
                BifurcationKind::PeriodDoubling => period_doublings.push(found),
            }
        }
    }
    let jumps: Vec<JumpAt> = fold_index.iter().filter_map(|&i| jump_at_fold(&points, i)).collect();
    let (jump_up, jump_down) = main_jumps(&jumps);
    Frc { method, points, folds, period_doublings, jumps, jump_up, jump_down, harmonics, notes }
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
        if !(p.stable && q.stable) || p.piece != q.piece || (p.omega - w) * (q.omega - w) > 0.0 || p.omega == q.omega {
            continue;
        }
        let other = p.amplitude + (q.amplitude - p.amplitude) * (w - p.omega) / (q.omega - p.omega);
        if best.is_none_or(|b| (other - a).abs() < (b - a).abs()) {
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
            .max_by(|a, b| {
                (a.to_amplitude - a.from_amplitude).abs().total_cmp(&(b.to_amplitude - b.from_amplitude).abs())
            })
            .map(|j| j.omega)
    };
    (largest(true), largest(false))
}

fn by_sweep(osc: &Oscillator, s: &FrcSettings) -> Result<Frc> {
    require(s.sweep_points >= 2, "sweep_points", s.sweep_points, "a sweep needs at least 2 frequencies")?;
    let m = s.sweep_points;
    let omegas: Vec<f64> =
        (0..m).map(|i| s.omega_min + (s.omega_max - s.omega_min) * i as f64 / (m - 1) as f64).collect();
    let sw = sweep::sweep(osc, &omegas, &s.sweep)?;
    let mut points: Vec<FrcPoint> = sw.up.iter().map(|p| point(p.omega, &p.summary, true, 0, &p.state)).collect();
    points.extend(sw.down.iter().map(|p| point(p.omega, &p.summary, true, 1, &p.state)));
    let jumps: Vec<JumpAt> = sw
        .jumps
        .iter()
        .map(|j| JumpAt { omega: j.omega, from_amplitude: j.from_amplitude, to_amplitude: j.to_amplitude })
        .collect();
    let (jump_up, jump_down) = main_jumps(&jumps);
    Ok(Frc {
        method: Method::Sweep,
        points,
        folds: vec![],
        period_doublings: vec![],
        jumps,
        jump_up,
        jump_down,
        harmonics: None,
        notes: vec![],
    })
}

/// The periodic orbit at Ω by shooting, Newton from the Poincaré point `guess` (e.g. a
/// continuation point's unknowns): its summary and stability.
pub fn shooting_at(osc: &Oscillator, omega: f64, guess: &[f64], s: &FrcSettings) -> Result<(OrbitSummary, bool)> {
    let sh = Shooting { oscillator: *osc, options: s.shooting };
    let p = continuation::correct_at(&sh, &DVector::from_vec(guess.to_vec()), omega, &s.continuation)?;
    Ok((sh.summary(p.x.as_slice(), omega)?, p.stable))
}
