//! The Taylor-adequacy boundary in the (Ω, F̂) plane: where the amplitude of the cubic Taylor
//! model u'' + 2ζu' + u + α₂u² + α₃u³ = p differs from the exact law's by the tolerance ε
//! (docs/theory.md, Taylor form; thesis "Dynamic Contact Interactions of Rough Fractal
//! Surfaces", eq. 3.5).
//!
//! Given: the exact and the Taylor [`Orbit`] blocks, ε and a sign s = ±1. Unknowns
//! z = (x_e, x_t, Ω, F̂) (the two Poincaré points, 6 components). Equations: R_e(x_e, Ω, F̂) = 0,
//! R_t(x_t, Ω, F̂) = 0, (A_t − A_e)/A_e − sε = 0 with A = (max u − min u)/2 of each orbit; the
//! last row is a forward difference (step 10⁻⁶(1 + |z_j|)). Both orbits are continued together,
//! so they stay on corresponding branches.
//!
//! Seeds: at a few fixed Ω the response is followed up in F̂ from the linear solution at
//! F̂_min (natural-parameter continuation, both laws) until the relative difference crosses ε.

use super::orbit::{fd_step, Orbit};
use super::tracer::System;
use crate::dynamics::continuation::correct_at;
use crate::dynamics::continuation::Settings;
use crate::dynamics::model::Oscillator;
use crate::error::Result;
use nalgebra::{DMatrix, DVector};

pub struct TaylorSystem {
    pub exact: Orbit,
    pub taylor: Orbit,
    pub tolerance: f64,
    /// +1: the Taylor amplitude is the larger one on this boundary.
    pub sign: f64,
}

impl TaylorSystem {
    /// (A_t − A_e)/A_e at z.
    pub fn relative_difference(&self, z: &DVector<f64>) -> Result<f64> {
        let e = self.exact.summary(&[z[0], z[1]], z[4], z[5])?.amplitude;
        let t = self.taylor.summary(&[z[2], z[3]], z[4], z[5])?.amplitude;
        Ok((t - e) / e)
    }
}

impl System for TaylorSystem {
    fn evaluate(&self, z: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let (w, f) = (z[4], z[5]);
        let le = self.exact.linearise(&[z[0], z[1]], w, f)?;
        let lt = self.taylor.linearise(&[z[2], z[3]], w, f)?;
        let mut j = DMatrix::zeros(5, 6);
        let (je, jt) = (Orbit::jacobian(&le), Orbit::jacobian(&lt));
        for r in 0..2 {
            for (c_src, c_dst) in [(0, 0), (1, 1), (2, 4), (3, 5)] {
                j[(r, c_dst)] = je[(r, c_src)];
            }
            for (c_src, c_dst) in [(0, 2), (1, 3), (2, 4), (3, 5)] {
                j[(2 + r, c_dst)] = jt[(r, c_src)];
            }
        }
        let d0 = self.relative_difference(z)?;
        for k in 0..6 {
            let h = fd_step(z[k]);
            let mut zp = z.clone();
            zp[k] += h;
            j[(4, k)] = (self.relative_difference(&zp)? - d0) / h;
        }
        let r = DVector::from_vec(vec![
            le.lin.residual[0],
            le.lin.residual[1],
            lt.lin.residual[0],
            lt.lin.residual[1],
            d0 - self.sign * self.tolerance,
        ]);
        Ok((r, j))
    }
}

/// The Poincaré point of the linearised steady state u'' + 2ζu' + u = a cos Ωτ + b sin Ωτ,
/// with a = p(0) and b = p(T/4) of the oscillator's forcing (exact for Models I and II).
pub fn linear_guess(osc: &Oscillator) -> [f64; 2] {
    let w = osc.omega;
    let (a, b) = (osc.forcing(0.0), osc.forcing(0.25 * osc.forcing_period()));
    // u = Re[c e^{iΩτ}], c = (a − i b)/(1 − Ω² + 2iζΩ).
    let (dr, di) = (1.0 - w * w, 2.0 * osc.damping_ratio * w);
    let d2 = dr * dr + di * di;
    let (cr, ci) = ((a * dr - b * di) / d2, (-b * dr - a * di) / d2);
    [cr, -ci * w]
}

/// A seed of the boundary on the line Ω = `omega`: natural continuation in F̂ over `levels`
/// (increasing) of both laws; returns z at the first level pair where |d| crosses ε,
/// interpolated, with the sign of d there, or `None` (no crossing, or a fold in F̂ first).
pub fn seed_on_line(system: &TaylorSystem, omega: f64, levels: &[f64], cs: &Settings) -> Option<(DVector<f64>, f64)> {
    let start = |orbit: &Orbit, f: f64| linear_guess(&orbit.at(omega, f));
    let (mut xe, mut xt) = (start(&system.exact, levels[0]), start(&system.taylor, levels[0]));
    let mut previous: Option<(DVector<f64>, f64)> = None;
    for &f in levels {
        let pe = correct_at(&system.exact.shooting(f), &DVector::from_column_slice(&xe), omega, cs).ok()?;
        let pt = correct_at(&system.taylor.shooting(f), &DVector::from_column_slice(&xt), omega, cs).ok()?;
        xe = [pe.x[0], pe.x[1]];
        xt = [pt.x[0], pt.x[1]];
        let z = DVector::from_vec(vec![xe[0], xe[1], xt[0], xt[1], omega, f]);
        let d = system.relative_difference(&z).ok()?;
        if let Some((zp, dp)) = &previous {
            if dp.abs() < system.tolerance && d.abs() >= system.tolerance {
                let w = (system.tolerance - dp.abs()) / (d.abs() - dp.abs());
                return Some((zp + w * (&z - zp), d.signum()));
            }
        } else if d.abs() >= system.tolerance {
            return None; // already beyond ε at F̂_min: the boundary lies below the range here
        }
        previous = Some((z, d));
    }
    None
}
