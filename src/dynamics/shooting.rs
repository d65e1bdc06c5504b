//! Shooting for the T-periodic forced response of u'' + 2ζu' + g(u) = p(τ), T = 2π/Ω
//! (`docs/theory.md` §3), with its Floquet multipliers.
//!
//! Given: an [`Oscillator`] (its `omega` is overridden by λ = Ω). Unknowns: the state
//! x = (u, u') at τ = 0 (the forcing fixes the phase). Residual: R(x, Ω) = φ_T(x; Ω) − x, the
//! period map minus the identity. R_x = Φ(T) − I, with the monodromy Φ from the variational
//! equations δy' = [0 1; −g'(u) −2ζ] δy, Φ(0) = I, integrated together with the orbit;
//! R_Ω = w(T) − f(T, y(T)) 2π/Ω², with w' = [0 1; −g'(u) −2ζ] w + (0, ∂p/∂Ω), w(0) = 0
//! (∂p/∂Ω by a central difference in Ω at fixed τ). The Floquet multipliers are the
//! eigenvalues of Φ(T) (Seydel 2010, §7.4; Nayfeh & Balachandran 1995, §7.2). Liouville:
//! μ₁μ₂ = det Φ = e^{−2ζT}, a check used by the tests.
//!
//! Contact loss (exact law, u < −1): the integrator restarts at the switching surface u = −1
//! (event of `ode`), so no step straddles it. The vector field is continuous there (g is), so
//! the saltation matrix I + (f⁺ − f⁻)nᵀ/(nᵀf⁻) is the identity and Φ needs no jump. For n ≥ 1,
//! g' is bounded (it jumps from 1 to 0 at n = 1, tends to 0 for n > 1) and the variational
//! equations are integrated as they are. For n < 1, g' = (1+u)^{n−1} is unbounded as u → −1⁺
//! (integrable along a transversal crossing, but no RK step controller resolves it): R_x
//! and R_Ω are then central differences of the period map (state only, step 10⁻⁶ relative),
//! so the multipliers and the tangent carry ≈1e-6 relative error.

use crate::dynamics::continuation::{Linearisation, Problem};
use crate::dynamics::model::{Oscillator, Restoring};
use crate::dynamics::ode::{Direction, Dopri5, Event, Options};
use crate::error::Result;
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

/// Shooting on the period map of one oscillator.
#[derive(Debug, Clone)]
pub struct Shooting {
    pub oscillator: Oscillator,
    /// Integrator tolerances (the residual is only as accurate as these).
    pub options: Options,
}

/// What a periodic orbit looks like, from a time integration over one period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OrbitSummary {
    pub max: f64,
    pub min: f64,
    /// (max − min)/2.
    pub amplitude: f64,
    /// √(a₁² + b₁²) of u's Fourier series at the forcing frequency.
    pub first_harmonic: f64,
    /// Exact law and min u < −1: the surfaces separate during part of the period.
    pub contact_loss: bool,
}

/// State + monodromy (column-major 2 × 2) + parameter sensitivity: 8 components.
struct Augmented {
    osc: Oscillator,
    minus: Oscillator,
    plus: Oscillator,
    dh: f64,
}

impl crate::dynamics::ode::System for Augmented {
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let z = self.osc.damping_ratio;
        let k = self.osc.restoring_stiffness(y[0]);
        dy[0] = y[1];
        dy[1] = self.osc.acceleration(t, y[0], y[1]);
        for c in 0..2 {
            let (a, b) = (y[2 + 2 * c], y[3 + 2 * c]);
            dy[2 + 2 * c] = b;
            dy[3 + 2 * c] = -k * a - 2.0 * z * b;
        }
        let dp = (self.plus.forcing(t) - self.minus.forcing(t)) / (2.0 * self.dh);
        dy[6] = y[7];
        dy[7] = -k * y[6] - 2.0 * z * y[7] + dp;
    }
}

/// Default shooting tolerances (amplitudes to about 1e-9; see `bench::frc`).
pub fn default_options() -> Options {
    Options { rtol: 1e-10, atol: 1e-12, ..Options::default() }
}

impl Shooting {
    pub fn new(oscillator: Oscillator) -> Result<Shooting> {
        oscillator.validate()?;
        Ok(Shooting { oscillator, options: default_options() })
    }

    fn at(&self, omega: f64) -> Oscillator {
        Oscillator { omega, ..self.oscillator }
    }

    fn contact_event(&self) -> Option<Event<'static>> {
        (self.oscillator.restoring == Restoring::Exact)
            .then(|| Event::new(|_, y: &[f64]| y[0] + 1.0, Direction::Both).switching())
    }

    /// An integrator for one period: at most T/16 per step so no switching crossing is missed.
    fn solver(&self, omega: f64) -> Dopri5<'static> {
        let mut o = self.options;
        o.h_max = o.h_max.min(2.0 * PI / omega / 16.0);
        let mut s = Dopri5::new(o);
        if let Some(e) = self.contact_event() {
            s = s.with_event(e);
        }
        s
    }

    /// φ_T(x): the state after one forcing period from x at τ = 0.
    pub fn period_map(&self, x: &[f64], omega: f64) -> Result<[f64; 2]> {
        let osc = self.at(omega);
        let sol = self.solver(omega).solve(&osc, 0.0, x, 2.0 * PI / omega)?;
        Ok([sol.y[0], sol.y[1]])
    }

    fn needs_difference_jacobian(&self) -> bool {
        self.oscillator.restoring == Restoring::Exact && self.oscillator.exponent < 1.0
    }

    fn linearise_by_differences(&self, x: &DVector<f64>, omega: f64) -> Result<Linearisation> {
        let y = self.period_map(x.as_slice(), omega)?;
        let residual = DVector::from_vec(vec![y[0] - x[0], y[1] - x[1]]);
        let mut jac_x = DMatrix::zeros(2, 2);
        for j in 0..2 {
            let h = 1e-6 * (1.0 + x[j].abs());
            let mut xp = x.clone();
            xp[j] += h;
            let mut xm = x.clone();
            xm[j] -= h;
            let (yp, ym) = (self.period_map(xp.as_slice(), omega)?, self.period_map(xm.as_slice(), omega)?);
            for i in 0..2 {
                jac_x[(i, j)] = (yp[i] - ym[i]) / (2.0 * h) - if i == j { 1.0 } else { 0.0 };
            }
        }
        let h = 1e-6 * omega;
        let (yp, ym) = (self.period_map(x.as_slice(), omega + h)?, self.period_map(x.as_slice(), omega - h)?);
        let jac_lambda = DVector::from_vec(vec![(yp[0] - ym[0]) / (2.0 * h), (yp[1] - ym[1]) / (2.0 * h)]);
        Ok(Linearisation { residual, jac_x, jac_lambda })
    }

    /// Summary of the orbit through x at τ = 0 over one period: extremes at the turning points
    /// u' = 0 (located events), the first harmonic by the trapezoidal rule on 64 dense-output
    /// samples (spectrally accurate for a periodic integrand).
    pub fn summary(&self, x: &[f64], omega: f64) -> Result<OrbitSummary> {
        orbit_summary(&self.at(omega), x, self.options)
    }
}

/// See [`Shooting::summary`]; also used by the time-domain sweep.
pub fn orbit_summary(osc: &Oscillator, x: &[f64], options: Options) -> Result<OrbitSummary> {
    let period = osc.forcing_period();
    let samples = 64;
    let times: Vec<f64> = (0..samples).map(|j| period * j as f64 / samples as f64).collect();
    let mut o = options;
    o.h_max = o.h_max.min(period / 16.0);
    let mut solver =
        Dopri5::new(o).with_event(Event::new(|_, y: &[f64]| y[1], Direction::Both)).with_sample_times(times);
    if osc.restoring == Restoring::Exact {
        solver = solver.with_event(Event::new(|_, y: &[f64]| y[0] + 1.0, Direction::Both).switching());
    }
    let sol = solver.solve(osc, 0.0, x, period)?;
    let mut max = x[0].max(sol.y[0]);
    let mut min = x[0].min(sol.y[0]);
    for e in sol.events.iter().filter(|e| e.index == 0) {
        max = max.max(e.y[0]);
        min = min.min(e.y[0]);
    }
    let (mut a, mut b) = (0.0, 0.0);
    for (t, y) in &sol.samples {
        let (s, c) = (osc.omega * t).sin_cos();
        a += y[0] * c;
        b += y[0] * s;
    }
    let first_harmonic = 2.0 / samples as f64 * a.hypot(b);
    let contact_loss = osc.restoring == Restoring::Exact && min < -1.0;
    Ok(OrbitSummary { max, min, amplitude: 0.5 * (max - min), first_harmonic, contact_loss })
}

/// Eigenvalues of a real 2 × 2 matrix.
pub fn eigenvalues_2x2(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let tr = m[(0, 0)] + m[(1, 1)];
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    let disc = Complex::new(0.25 * tr * tr - det, 0.0).sqrt();
    vec![Complex::new(0.5 * tr, 0.0) + disc, Complex::new(0.5 * tr, 0.0) - disc]
}

impl Problem for Shooting {
    fn evaluate(&self, x: &DVector<f64>, omega: f64) -> Result<Linearisation> {
        crate::error::require(
            omega.is_finite() && omega > 0.0,
            "omega",
            omega,
            "the frequency Ω must be finite and > 0",
        )?;
        if self.needs_difference_jacobian() {
            return self.linearise_by_differences(x, omega);
        }
        let dh = 1e-6 * omega;
        let sys = Augmented { osc: self.at(omega), minus: self.at(omega - dh), plus: self.at(omega + dh), dh };
        let y0 = [x[0], x[1], 1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        let period = 2.0 * PI / omega;
        let sol = self.solver(omega).solve(&sys, 0.0, &y0, period)?;
        let y = &sol.y;
        let residual = DVector::from_vec(vec![y[0] - x[0], y[1] - x[1]]);
        let jac_x = DMatrix::from_column_slice(2, 2, &[y[2] - 1.0, y[3], y[4], y[5] - 1.0]);
        let f = [y[1], sys.osc.acceleration(period, y[0], y[1])];
        let dt = -2.0 * PI / (omega * omega);
        let jac_lambda = DVector::from_vec(vec![y[6] + f[0] * dt, y[7] + f[1] * dt]);
        Ok(Linearisation { residual, jac_x, jac_lambda })
    }

    fn multipliers(&self, _x: &DVector<f64>, _omega: f64, lin: &Linearisation) -> Result<Vec<Complex<f64>>> {
        Ok(eigenvalues_2x2(&(&lin.jac_x + DMatrix::identity(2, 2))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::model::Excitation;

    /// The variational R_x and R_Ω against central differences of the period map
    /// (docs/architecture.md, convention 6), with contact loss during the period (n = 1.5372, F̂ = 0.5).
    #[test]
    fn jacobian_matches_finite_differences() {
        let osc = Oscillator {
            exponent: 1.5372,
            damping_ratio: 0.05,
            excitation: Excitation::Force { amplitude: 0.5 },
            restoring: Restoring::Exact,
            omega: 0.9,
        };
        let sh = Shooting::new(osc).unwrap();
        let x = DVector::from_vec(vec![1.4, 0.0]);
        let lin = sh.evaluate(&x, 0.9).unwrap();
        let fd = sh.linearise_by_differences(&x, 0.9).unwrap();
        assert!(sh.summary(x.as_slice(), 0.9).unwrap().min < -1.0, "the test orbit must lose contact");
        assert!((&lin.jac_x - &fd.jac_x).amax() < 1e-6, "{} vs {}", lin.jac_x, fd.jac_x);
        assert!((&lin.jac_lambda - &fd.jac_lambda).amax() < 1e-5, "{} vs {}", lin.jac_lambda, fd.jac_lambda);
        // Liouville: det Φ = exp(−2ζT).
        let phi = &lin.jac_x + DMatrix::identity(2, 2);
        let det = phi.determinant();
        assert!((det - (-2.0 * 0.05 * 2.0 * PI / 0.9f64).exp()).abs() < 1e-9, "{det}");
    }
}
