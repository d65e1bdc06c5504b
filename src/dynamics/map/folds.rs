//! Fold (saddle-node) and period-doubling curves of the periodic orbits of
//! u'' + 2ζu' + g(u) = p(τ; F̂) in the (Ω, F̂) plane, and the cusps where two fold branches
//! meet (docs/theory.md, forced response; Seydel 2010, §5.5 and §7.6; Kuznetsov 2004, §10.2).
//!
//! Given: an [`Orbit`] block. Unknowns z = (u₀, u'₀, Ω, F̂). Minimally augmented system
//! (Govaerts 2000, ch. 4): R(x, Ω, F̂) = 0 (periodicity, 2 equations) and
//! c(z) = det(Φ − σI) = 0, Φ the monodromy, σ = +1 for a fold (a multiplier at +1, R_x singular,
//! the condition `frc` locates as the turning point in Ω), σ = −1 for a period doubling. The row
//! ∇c is a forward difference of the variational monodromy (step 10⁻⁶(1 + |z_j|)); the curve is
//! traced by [`super::tracer`].
//!
//! A cusp is where F̂ is extremal along a fold curve while Ω is stationary too: both
//! components of the tangent vanish there (normal form x³ − a x − b: a = 3x², b = −2x³). Zeros of
//! the F̂-component of the tangent are located by regula falsi; a zero with a nonzero
//! Ω-component is a smooth turn of the fold curve in F̂ (where an isola is born or merges).

use super::orbit::{fd_step, Orbit};
use super::tracer::{self, Joined, System, TraceSettings};
use crate::error::Result;
use nalgebra::{DMatrix, DVector};

/// R = 0 and det(Φ − σI) = 0.
pub struct MultiplierSystem {
    pub orbit: Orbit,
    /// +1: fold; −1: period doubling.
    pub sigma: f64,
    /// Relative step of the forward differences of det(Φ − σI): 10⁻⁶, or 10⁻³ where Φ is
    /// itself a difference quotient (exact law, n < 1).
    pub step: f64,
}

impl MultiplierSystem {
    pub fn new(orbit: Orbit, sigma: f64) -> MultiplierSystem {
        let o = &orbit.oscillator;
        let rough = o.restoring == crate::dynamics::model::Restoring::Exact && o.exponent < 1.0;
        MultiplierSystem { orbit, sigma, step: if rough { 1e-3 } else { 1e-6 } }
    }
}

impl MultiplierSystem {
    fn condition(&self, jac_x: &DMatrix<f64>) -> f64 {
        let s = 1.0 - self.sigma; // Φ − σI = R_x + (1 − σ)I
        (jac_x[(0, 0)] + s) * (jac_x[(1, 1)] + s) - jac_x[(0, 1)] * jac_x[(1, 0)]
    }
}

impl System for MultiplierSystem {
    fn evaluate(&self, z: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let (x, omega, force) = ([z[0], z[1]], z[2], z[3]);
        let base = self.orbit.linearise(&x, omega, force)?;
        let c0 = self.condition(&base.lin.jac_x);
        let mut j = DMatrix::zeros(3, 4);
        j.view_mut((0, 0), (2, 4)).copy_from(&Orbit::jacobian(&base));
        for k in 0..4 {
            let h = fd_step(z[k]) * self.step / 1e-6;
            let mut zp = z.clone();
            zp[k] += h;
            let lin = self.orbit.evaluate(&[zp[0], zp[1]], zp[2], zp[3])?;
            j[(2, k)] = (self.condition(&lin.jac_x) - c0) / h;
        }
        let f = DVector::from_vec(vec![base.lin.residual[0], base.lin.residual[1], c0]);
        Ok((f, j))
    }
}

/// A located zero of the F̂-component of a fold curve's tangent.
#[derive(Debug, Clone)]
pub struct ForceTurn {
    pub z: DVector<f64>,
    pub tangent: DVector<f64>,
    /// F̂ is a minimum there (else a maximum) along the curve.
    pub minimum: bool,
}

/// The zeros of the F̂-component of the tangent along `curve`.
pub fn force_turns(system: &dyn System, curve: &Joined, s: &TraceSettings) -> Vec<ForceTurn> {
    let test = |_: &DVector<f64>, t: &DVector<f64>| t[3];
    let mut out = vec![];
    for k in 0..curve.points.len().saturating_sub(1) {
        let (a, b) = (curve.tangents[k][3], curve.tangents[k + 1][3]);
        if a == 0.0 || a.signum() == b.signum() {
            continue;
        }
        if let Ok((z, tangent)) = tracer::locate(system, curve, k, &test, s) {
            out.push(ForceTurn { z, tangent, minimum: a < 0.0 });
        }
    }
    out
}

/// Newton from `guess` onto the curve of `system` where component `index` equals `value`.
pub fn fix(
    system: &dyn System,
    guess: &DVector<f64>,
    index: usize,
    value: f64,
    s: &TraceSettings,
) -> Result<DVector<f64>> {
    let mut row = DVector::zeros(guess.len());
    row[index] = 1.0;
    let mut g = guess.clone();
    g[index] = value;
    Ok(tracer::correct(system, &g, &row, value, s)?.0)
}
