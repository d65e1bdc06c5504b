//! Isolas of the frequency response of u'' + 2ζu' + g(u) = p(τ; F̂): branches of periodic
//! orbits detached from the main curve, found from the (Ω, F̂) map (docs/theory.md, forced
//! response; Seydel 2010, §7.6 on isolas born at fold-curve turns in the forcing).
//!
//! Given: an oscillator at F̂, the FRC at F̂ (the main curve) and a map over the same Ω range
//! with F̂ inside its box. Method: the fold curves of the map cut by the line F̂ = const give
//! every fold of every branch at F̂ whose fold curve the map traced ([`fold_points_at_force`]);
//! a fold point that is not one of the main curve's folds (|ΔΩ| > 10⁻⁴ or relative amplitude
//! difference > 10⁻³) lies on a detached branch. From each such point the branch is continued in
//! Ω (shooting residual R(x, Ω) = 0 traced by pseudo-arclength, [`super::tracer`]) until it
//! closes (an isola) or leaves the Ω range. Isolas whose fold curves the map did not trace (not
//! reaching the top of the map's box) are not found: the result says so.

use super::build::fold_points_at_force;
use super::orbit::Orbit;
use super::tracer::{self, Bound, StopReason, System, TraceSettings};
use super::{Map, MapSettings};
use crate::dynamics::frc::Frc;
use crate::dynamics::model::Oscillator;
use crate::error::Result;
use nalgebra::{DMatrix, DVector};

/// R(x, Ω) = 0 at fixed F̂: unknowns z = (u₀, u'₀, Ω).
struct FrcSystem {
    orbit: Orbit,
    force: f64,
}

impl System for FrcSystem {
    fn evaluate(&self, z: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let lin = self.orbit.evaluate(&[z[0], z[1]], z[2], self.force)?;
        let mut j = DMatrix::zeros(2, 3);
        j.view_mut((0, 0), (2, 2)).copy_from(&lin.jac_x);
        j.view_mut((0, 2), (2, 1)).copy_from(&lin.jac_lambda);
        Ok((lin.residual, j))
    }
}

/// One detached branch at F̂.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Isola {
    /// (Ω, amplitude, stable) along the branch.
    pub points: Vec<(f64, f64, bool)>,
    /// The fold of the map it was seeded from.
    pub seed_omega: f64,
    pub seed_amplitude: f64,
    /// Closed (an isola proper) or where it stopped.
    pub end: StopReason,
}

/// The search result: the isolas, or why none.
#[derive(Debug, Clone, serde::Serialize)]
pub struct IsolaSearch {
    pub force: f64,
    pub isolas: Vec<Isola>,
    /// Fold points of the map at F̂ and how many matched the main curve's folds.
    pub map_fold_points: usize,
    pub on_main_curve: usize,
    pub closed_fold_curves: usize,
    pub note: String,
}

/// Detached branches at `force` of `osc` from `map` (computed with `s`), `main` the FRC at F̂.
pub fn find_isolas(osc: &Oscillator, s: &MapSettings, map: &Map, main: &Frc, force: f64) -> Result<IsolaSearch> {
    let orbit = Orbit { oscillator: *osc, options: s.shooting };
    let folds = fold_points_at_force(osc, s, map, force)?;
    let on_main = |w: f64, a: f64| {
        main.folds.iter().any(|f| (f.omega - w).abs() <= 1e-4 && (f.amplitude - a).abs() <= 1e-3 * a.abs().max(1e-12))
    };
    let detached: Vec<_> = folds.iter().filter(|p| !on_main(p.omega, p.amplitude)).collect();
    let closed = map.fold_curves.iter().filter(|c| c.closed()).count();
    let mut ts = TraceSettings { tolerance: s.trace.tolerance.max(100.0 * s.shooting.rtol), ..s.trace.clone() };
    ts.bounds = vec![Bound { index: 2, lo: s.omega_min, hi: s.omega_max, name: "omega" }];
    let system = FrcSystem { orbit: orbit.clone(), force };
    let mut isolas: Vec<Isola> = vec![];
    for p in &detached {
        // Skip a fold already on a traced isola.
        let seen = isolas.iter().any(|i| {
            i.points.iter().any(|q| (q.0 - p.omega).abs() < 1e-4 && (q.1 - p.amplitude).abs() < 1e-3 * p.amplitude)
        });
        if seen {
            continue;
        }
        let z0 = DVector::from_vec(vec![p.unknowns[0], p.unknowns[1], p.omega]);
        let orient = DVector::from_vec(vec![1.0, 0.0, 0.0]);
        let Ok(t0) = tracer::tangent(&system, &z0, &orient) else { continue };
        let j = tracer::trace_both(&system, &z0, &t0, &ts);
        let points = j
            .points
            .iter()
            .map(|z| {
                let a = orbit.summary(&[z[0], z[1]], z[2], force).map(|q| q.amplitude).unwrap_or(f64::NAN);
                let st = orbit.evaluate(&[z[0], z[1]], z[2], force).map(|l| Orbit::stable(&l)).unwrap_or(false);
                (z[2], a, st)
            })
            .collect();
        isolas.push(Isola { points, seed_omega: p.omega, seed_amplitude: p.amplitude, end: j.end });
    }
    let note = if isolas.is_empty() {
        format!(
            "no isola at F̂ = {force} for Ω in [{}, {}]: the map's fold curves (box F̂ in [{}, {}], {} curve(s), {closed} closed) cross F̂ = {force} at {} point(s), all folds of the main curve; isolas whose fold curves do not reach F̂ = {} are not seen",
            s.omega_min, s.omega_max, s.force_min, s.force_max, map.fold_curves.len(), folds.len(), s.force_max
        )
    } else {
        format!(
            "{} detached branch(es) at F̂ = {force}, seeded from the map's folds not on the main curve",
            isolas.len()
        )
    };
    Ok(IsolaSearch {
        force,
        isolas,
        map_fold_points: folds.len(),
        on_main_curve: folds.len() - detached.len(),
        closed_fold_curves: closed,
        note,
    })
}
