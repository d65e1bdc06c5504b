//! The contact-loss (grazing) boundary in the (Ω, F̂) plane: the periodic orbits of
//! u'' + 2ζu' + g(u) = p(τ; F̂) whose minimum just reaches u = −1, where the surfaces first
//! separate (docs/theory.md, contact loss; di Bernardo et al. 2008, *Piecewise-smooth Dynamical
//! Systems*, §7.2, grazing of a periodic orbit).
//!
//! Given: an [`Orbit`] block (exact law). Unknowns z = (u₀, u'₀, Ω, F̂). Equations:
//! R(x, Ω, F̂) = 0 and m(z) + 1 = 0 with m = min_τ u(τ) over one period (turning points u' = 0
//! located as events on the dense output, see `shooting::orbit_summary`). By the envelope
//! theorem m is as smooth as the orbit where the minimum is unique; ∇m is a forward
//! difference (step 10⁻⁶(1 + |z_j|)).

use super::orbit::{fd_step, Orbit};
use super::tracer::System;
use crate::error::Result;
use nalgebra::{DMatrix, DVector};

pub struct GrazingSystem {
    pub orbit: Orbit,
}

impl GrazingSystem {
    fn min_plus_one(&self, z: &DVector<f64>) -> Result<f64> {
        Ok(self.orbit.summary(&[z[0], z[1]], z[2], z[3])?.min + 1.0)
    }
}

impl System for GrazingSystem {
    fn evaluate(&self, z: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let base = self.orbit.linearise(&[z[0], z[1]], z[2], z[3])?;
        let m0 = self.min_plus_one(z)?;
        let mut j = DMatrix::zeros(3, 4);
        j.view_mut((0, 0), (2, 4)).copy_from(&Orbit::jacobian(&base));
        for k in 0..4 {
            let h = fd_step(z[k]);
            let mut zp = z.clone();
            zp[k] += h;
            j[(2, k)] = (self.min_plus_one(&zp)? - m0) / h;
        }
        Ok((DVector::from_vec(vec![base.lin.residual[0], base.lin.residual[1], m0]), j))
    }
}
