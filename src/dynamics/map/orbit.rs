//! The periodic-orbit block shared by the extended systems of the (Ω, F̂) map: the shooting
//! residual R(x, Ω, F̂) = φ_T(x; Ω, F̂) − x of u'' + 2ζu' + g(u) = p(τ; F̂), T = 2π/Ω, with its
//! Jacobian in (x, Ω, F̂) (docs/theory.md, forced response; Seydel 2010, §7.4).
//!
//! Given: an [`Oscillator`] whose excitation amplitude (F̂, or Z for Model II) becomes the
//! second parameter. R_x (the monodromy minus I) and R_Ω come from the variational equations of
//! [`Shooting`]; R_F̂ is a forward difference of the period map in F̂ (step 10⁻⁶(1 + F̂)):
//! the forcing is linear in F̂ for Models I and II, so the difference is exact up to the
//! integration error (relative ≈ rtol/10⁻⁶).

use crate::dynamics::continuation::{Linearisation, Problem};
use crate::dynamics::model::Oscillator;
use crate::dynamics::ode::Options;
use crate::dynamics::shooting::{OrbitSummary, Shooting};
use crate::error::Result;
use nalgebra::{DMatrix, DVector};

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
        Oscillator { omega, excitation: self.oscillator.excitation.with_amplitude(force), ..self.oscillator }
    }

    pub fn shooting(&self, force: f64) -> Shooting {
        Shooting { oscillator: self.at(self.oscillator.omega, force), options: self.options }
    }

    /// R with R_x and R_Ω (no R_F̂).
    pub fn evaluate(&self, x: &[f64], omega: f64, force: f64) -> Result<Linearisation> {
        self.shooting(force).evaluate(&DVector::from_column_slice(x), omega)
    }

    /// R and its full Jacobian in (x, Ω, F̂).
    pub fn linearise(&self, x: &[f64], omega: f64, force: f64) -> Result<OrbitLinearisation> {
        let lin = self.evaluate(x, omega, force)?;
        let h = fd_step(force);
        let plus = self.shooting(force + h).period_map(x, omega)?;
        let jac_force = DVector::from_vec(vec![
            (plus[0] - x[0] - lin.residual[0]) / h,
            (plus[1] - x[1] - lin.residual[1]) / h,
        ]);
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
