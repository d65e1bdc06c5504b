//! The periodic-orbit block shared by the extended systems of the (Ω, F̂) map: the shooting
//! residual R(x, Ω, F̂) = φ_T(x; Ω, F̂) − x of u'' + 2ζu' + g(u) = p(τ; F̂), T = 2π/Ω, with its
//! Jacobian in (x, Ω, F̂) (docs/theory.md, forced response; Seydel 2010, §7.4).
//!
//! Given: an [`Oscillator`] whose excitation amplitude (F̂, or Z for Model II) becomes the
//! second parameter. R_x (the monodromy minus I) and R_Ω come from the variational equations of
//! [`Shooting`]; R_F̂ is a forward difference of the period map in F̂ (step 10⁻⁶(1 + F̂)):
//! the forcing is linear in F̂ for Models I and II, so the difference is exact up to the
//! integration error (relative ≈ rtol/10⁻⁶). For the exact law with n < 1 all of R_x, R_Ω are
//! central differences of the period map (see [`Orbit::evaluate`]).

use crate::dynamics::continuation::{Linearisation, Problem};
use crate::dynamics::model::{Excitation, Oscillator, Restoring};
use crate::dynamics::ode::Options;
use crate::dynamics::shooting::{OrbitSummary, Shooting};
use crate::error::Result;
use nalgebra::{DMatrix, DVector};

/// The same kind of excitation with another amplitude.
pub fn with_amplitude(e: &Excitation, amplitude: f64) -> Excitation {
    match e {
        Excitation::Force { .. } => Excitation::Force { amplitude },
        Excitation::Base { .. } => Excitation::Base { amplitude },
        Excitation::BaseThesis { .. } => Excitation::BaseThesis { amplitude },
    }
}

/// Forward-difference step for a component of size `v`.
pub fn fd_step(v: f64) -> f64 {
    1e-6 * (1.0 + v.abs())
}

/// One oscillator with the excitation amplitude as a free parameter.
#[derive(Debug, Clone)]
pub struct Orbit {
    pub oscillator: Oscillator,
    pub options: Options,
}

/// R, R_x, R_Ω, R_F̂ at one (x, Ω, F̂).
#[derive(Debug, Clone)]
pub struct OrbitLinearisation {
    pub lin: Linearisation,
    pub jac_force: DVector<f64>,
}

impl Orbit {
    /// The oscillator at Ω with amplitude F̂.
    pub fn at(&self, omega: f64, force: f64) -> Oscillator {
        Oscillator { omega, excitation: with_amplitude(&self.oscillator.excitation, force), ..self.oscillator }
    }

    pub fn shooting(&self, force: f64) -> Shooting {
        Shooting { oscillator: self.at(self.oscillator.omega, force), options: self.options }
    }

    /// Exact law with n < 1: g' is unbounded at u = −1 and the monodromy is a difference
    /// quotient of the period map.
    pub fn rough(&self) -> bool {
        self.oscillator.restoring == Restoring::Exact && self.oscillator.exponent < 1.0
    }

    /// R with R_x and R_Ω (no R_F̂).
    pub fn evaluate(&self, x: &[f64], omega: f64, force: f64) -> Result<Linearisation> {
        if self.rough() {
            return self.by_differences(x, omega, force);
        }
        self.shooting(force).evaluate(&DVector::from_column_slice(x), omega)
    }

    /// Central differences of the period map with step 10⁻⁴ (relative): truncation ≈ 1e-8 and
    /// integration noise ≈ rtol/10⁻⁴ ≈ 1e-6, smooth enough for a second difference in
    /// [`folds`](super::folds) (the `shooting` quotient uses 10⁻⁶, too noisy for that).
    fn by_differences(&self, x: &[f64], omega: f64, force: f64) -> Result<Linearisation> {
        let sh = self.shooting(force);
        let y = sh.period_map(x, omega)?;
        let residual = DVector::from_vec(vec![y[0] - x[0], y[1] - x[1]]);
        let mut jac_x = DMatrix::zeros(2, 2);
        for j in 0..2 {
            let h = 1e-4 * (1.0 + x[j].abs());
            let (mut xp, mut xm) = ([x[0], x[1]], [x[0], x[1]]);
            xp[j] += h;
            xm[j] -= h;
            let (yp, ym) = (sh.period_map(&xp, omega)?, sh.period_map(&xm, omega)?);
            for i in 0..2 {
                jac_x[(i, j)] = (yp[i] - ym[i]) / (2.0 * h) - if i == j { 1.0 } else { 0.0 };
            }
        }
        let h = 1e-4 * omega;
        let (yp, ym) = (sh.period_map(x, omega + h)?, sh.period_map(x, omega - h)?);
        let jac_lambda = DVector::from_vec(vec![(yp[0] - ym[0]) / (2.0 * h), (yp[1] - ym[1]) / (2.0 * h)]);
        Ok(Linearisation { residual, jac_x, jac_lambda })
    }

    /// R and its full Jacobian in (x, Ω, F̂).
    pub fn linearise(&self, x: &[f64], omega: f64, force: f64) -> Result<OrbitLinearisation> {
        let lin = self.evaluate(x, omega, force)?;
        let h = fd_step(force);
        let plus = self.shooting(force + h).period_map(x, omega)?;
        let jac_force =
            DVector::from_vec(vec![(plus[0] - x[0] - lin.residual[0]) / h, (plus[1] - x[1] - lin.residual[1]) / h]);
        Ok(OrbitLinearisation { lin, jac_force })
    }

    /// The 2 × 4 Jacobian [R_x | R_Ω | R_F̂].
    pub fn jacobian(ol: &OrbitLinearisation) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(2, 4);
        j.view_mut((0, 0), (2, 2)).copy_from(&ol.lin.jac_x);
        j.view_mut((0, 2), (2, 1)).copy_from(&ol.lin.jac_lambda);
        j.view_mut((0, 3), (2, 1)).copy_from(&ol.jac_force);
        j
    }

    /// Extremes, amplitude and contact loss of the orbit through x.
    pub fn summary(&self, x: &[f64], omega: f64, force: f64) -> Result<OrbitSummary> {
        crate::dynamics::shooting::orbit_summary(&self.at(omega, force), x, self.options)
    }

    /// Floquet multipliers from a linearisation: all inside the unit circle ⇒ stable.
    pub fn stable(lin: &Linearisation) -> bool {
        let phi = &lin.jac_x + DMatrix::identity(2, 2);
        crate::dynamics::shooting::eigenvalues_2x2(&phi).iter().all(|m| m.norm() < 1.0)
    }
}
