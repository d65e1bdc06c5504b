//! The response against forcing at a fixed frequency (S-curves): periodic orbits of
//! u'' + 2ζu' + g(u) = p(τ; F̂) continued in F̂ at fixed Ω, with stability, folds (where the
//! amplitude jumps on a slow force ramp), period doublings and jumps (docs/theory.md, forced
//! response; Seydel 2010, §4).
//!
//! Given: an [`Oscillator`] (its excitation amplitude is the parameter λ = F̂, or Z for
//! Model II), Ω and [F̂_min, F̂_max]. Method: the shooting residual of [`Orbit`] (R_x, R_Ω from
//! the variational equations, R_F̂ a forward difference) under the same pseudo-arclength
//! continuation as `frc` ([`continuation::trace`]), started at F̂_min from the linear steady
//! state (or, failing Newton, from a time integration).

use super::orbit::Orbit;
use super::taylor::linear_guess;
use crate::dynamics::continuation::{self, BifurcationKind, Linearisation, Problem};
use crate::dynamics::model::Oscillator;
use crate::dynamics::ode::Options;
use crate::dynamics::shooting::eigenvalues_2x2;
use crate::dynamics::sweep::{self, SweepSettings};
use crate::error::{require, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// Shooting at fixed Ω with λ = F̂.
pub struct ForceProblem {
    pub orbit: Orbit,
    pub omega: f64,
}

impl Problem for ForceProblem {
    fn evaluate(&self, x: &DVector<f64>, force: f64) -> Result<Linearisation> {
        require(force.is_finite() && force >= 0.0, "force", force, "must be finite and >= 0")?;
        let ol = self.orbit.linearise(x.as_slice(), self.omega, force)?;
        Ok(Linearisation { residual: ol.lin.residual, jac_x: ol.lin.jac_x, jac_lambda: ol.jac_force })
    }
    fn multipliers(&self, _x: &DVector<f64>, _f: f64, lin: &Linearisation) -> Result<Vec<Complex<f64>>> {
        Ok(eigenvalues_2x2(&(&lin.jac_x + DMatrix::identity(2, 2))))
    }
}

/// One point of the S-curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ForcePoint {
    pub force: f64,
    pub amplitude: f64,
    pub max: f64,
    pub min: f64,
    pub first_harmonic: f64,
    pub stable: bool,
    /// Index of the stretch of constant stability.
    pub branch: usize,
    pub contact_loss: bool,
    #[serde(skip)]
    pub unknowns: Vec<f64>,
}

/// A fold or period doubling on the S-curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ForceBifurcation {
    pub force: f64,
    pub amplitude: f64,
}

/// A jump between stable orbits at a fold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ForceJump {
    pub force: f64,
    pub from_amplitude: f64,
    pub to_amplitude: f64,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct ForceResponse {
    pub omega: f64,
    pub points: Vec<ForcePoint>,
    pub folds: Vec<ForceBifurcation>,
    pub period_doublings: Vec<ForceBifurcation>,
    pub jumps: Vec<ForceJump>,
    pub notes: Vec<String>,
}

/// The S-curve of `osc` at Ω = `omega` over [force_min, force_max].
pub fn force_response(
    osc: &Oscillator,
    omega: f64,
    force_min: f64,
    force_max: f64,
    shooting: Options,
    cs: &continuation::Settings,
) -> Result<ForceResponse> {
    osc.validate()?;
    require(omega.is_finite() && omega > 0.0, "omega", omega, "must be finite and > 0")?;
    require(force_min.is_finite() && force_min >= 0.0, "force_min", force_min, "must be finite and >= 0")?;
    require(force_max.is_finite() && force_max > force_min, "force_max", force_max, "must be > force_min")?;
    let orbit = Orbit { oscillator: *osc, options: shooting };
    let problem = ForceProblem { orbit: orbit.clone(), omega };
    let mut s = cs.clone();
    s.lambda_range = (force_min, force_max);
    s.tolerance = s.tolerance.max(100.0 * shooting.rtol);
    s.validate()?;
    let start = orbit.at(omega, force_min);
    let guess = DVector::from_column_slice(&linear_guess(&start));
    let curve = match continuation::trace(&problem, &guess, force_min, 1.0, &s) {
        Ok(c) => c,
        Err(_) => {
            let (x, _) = sweep::steady_state(&start, [0.0, 0.0], &SweepSettings::default())?;
            continuation::trace(&problem, &DVector::from_column_slice(&x), force_min, 1.0, &s)?
        }
    };
    let mut points = Vec::with_capacity(curve.points.len());
    let mut branch = 0;
    for (i, p) in curve.points.iter().enumerate() {
        if i > 0 && p.stable != curve.points[i - 1].stable {
            branch += 1;
        }
        let q = orbit.summary(p.x.as_slice(), omega, p.lambda)?;
        points.push(ForcePoint {
            force: p.lambda,
            amplitude: q.amplitude,
            max: q.max,
            min: q.min,
            first_harmonic: q.first_harmonic,
            stable: p.stable,
            branch,
            contact_loss: q.contact_loss,
            unknowns: p.x.iter().copied().collect(),
        });
    }
    let (mut folds, mut period_doublings, mut fold_index) = (vec![], vec![], vec![]);
    for b in &curve.bifurcations {
        let found = ForceBifurcation { force: points[b.point].force, amplitude: points[b.point].amplitude };
        match b.kind {
            BifurcationKind::Fold => {
                folds.push(found);
                fold_index.push(b.point);
            }
            BifurcationKind::PeriodDoubling => period_doublings.push(found),
        }
    }
    let jumps = fold_index.iter().filter_map(|&i| jump_at(&points, i)).collect();
    let reached = points.last().is_some_and(|p| (p.force - force_max).abs() <= 1e-12 * force_max);
    let mut notes = vec![];
    if !reached {
        notes.push(format!(
            "the curve turned back and left through F̂ = {force_min}: its part above is not connected to F̂_min"
        ));
    }
    Ok(ForceResponse { omega, points, folds, period_doublings, jumps, notes })
}

/// From the fold at `points[i]`, where a stable stretch ends, to the nearest stable orbit at
/// the same F̂ on another stretch.
fn jump_at(points: &[ForcePoint], i: usize) -> Option<ForceJump> {
    let ends_stable = (i > 0 && points[i - 1].stable) || (i + 1 < points.len() && points[i + 1].stable);
    if !ends_stable {
        return None;
    }
    let (f, a) = (points[i].force, points[i].amplitude);
    let mut best: Option<f64> = None;
    for j in 0..points.len().saturating_sub(1) {
        if j + 1 >= i.saturating_sub(1) && j <= i + 1 {
            continue;
        }
        let (p, q) = (&points[j], &points[j + 1]);
        if !(p.stable && q.stable) || (p.force - f) * (q.force - f) > 0.0 || p.force == q.force {
            continue;
        }
        let other = p.amplitude + (q.amplitude - p.amplitude) * (f - p.force) / (q.force - p.force);
        if best.is_none_or(|b| (other - a).abs() < (b - a).abs()) {
            best = Some(other);
        }
    }
    best.map(|to| ForceJump { force: f, from_amplitude: a, to_amplitude: to })
}
