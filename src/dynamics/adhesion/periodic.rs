//! Periodic orbits of the adhesive oscillator (`docs/theory.md` §3.1) by shooting on the hybrid
//! period map: x = (u, u') at τ = 0 and the branch s there, R(x) = φ_T(x, s) - x = 0 with the
//! branch back to s after one period T = 2π/Ω.
//!
//! Method: Newton's method with the Jacobian ∂φ_T/∂x by central differences (step 10⁻⁷(1 + |x_j|)):
//! the switching times move with x, so φ_T is smooth only between orbits with the same switch
//! sequence, and a difference quotient carries the saltation of every transversal switch without
//! forming it. Steps that do not reduce |R| are halved (at most 20 times); converged when
//! |R| ≤ tol (1 + |x|). The eigenvalues of ∂φ_T/∂x are the Floquet multipliers (stable when
//! both lie inside the unit circle). Harmonic balance does not apply (the law is discontinuous
//! and history-dependent): `frc --method hbm` refuses the adhesive law.
//!
//! The energy over the orbit: forcing work W_f = ∫p u' dτ and viscous loss D = ∫2ζu'² dτ come
//! from the augmented integration ([`crate::dynamics::adhesion::hybrid`]); the hysteresis loss
//! is (number of pull-offs) × the loop area E_h of the law, and W_f = D + that on a steady cycle.

use crate::dynamics::adhesion::hybrid::AdhesiveOscillator;
use crate::dynamics::adhesion::law::Contact;
use crate::dynamics::ode::Options;
use crate::dynamics::shooting::eigenvalues_2x2;
use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// A periodic orbit with its energy accounts over one period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AdhesiveOrbit {
    pub omega: f64,
    /// (u, u') at τ = 0.
    pub state: [f64; 2],
    /// The branch at τ = 0.
    pub contact: Contact,
    pub max: f64,
    pub min: f64,
    pub amplitude: f64,
    /// Pull-offs (contact losses) per period.
    pub pull_offs: usize,
    /// Forcing work per period.
    pub forcing_work: f64,
    /// Viscous loss per period.
    pub viscous_loss: f64,
    /// pull_offs × loop area.
    pub hysteresis_loss: f64,
    /// |W_f - D - H| / W_f.
    pub energy_residual: f64,
    /// Largest |Floquet multiplier| (NaN when not computed).
    pub max_multiplier: f64,
    pub stable: bool,
    /// |R| at the end of Newton.
    pub residual: f64,
    pub newton_iterations: usize,
    /// A period-1 orbit (false: the sweep found no period-1 steady state here, and max, min and
    /// the energies are those of the last period integrated).
    pub periodic: bool,
}

/// Shooting settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingSettings {
    pub options: Options,
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        ShootingSettings {
            options: Options { rtol: 1e-11, atol: 1e-13, ..Options::default() },
            tolerance: 1e-10,
            max_iterations: 30,
        }
    }
}

impl AdhesiveOscillator {
    /// The summary and energy accounts of the orbit through (x, s) at τ = 0 over one period.
    pub fn orbit_over_period(&self, x: [f64; 2], s: Contact, options: Options) -> Result<AdhesiveOrbit> {
        let run = self.period_map(x, s, options)?;
        let (mut max, mut min) = (x[0].max(run.end.y[0]), x[0].min(run.end.y[0]));
        for &(_, u) in &run.turning {
            max = max.max(u);
            min = min.min(u);
        }
        let pull_offs = run.switches.iter().filter(|w| w.to == Contact::Detached).count();
        let (wf, d) = (run.end.y[2], run.end.y[3]);
        let h = pull_offs as f64 * self.law.loop_energy();
        let residual = ((run.end.y[0] - x[0]).hypot(run.end.y[1] - x[1])).max(if run.end.contact == s {
            0.0
        } else {
            f64::INFINITY
        });
        Ok(AdhesiveOrbit {
            omega: self.oscillator.omega,
            state: x,
            contact: s,
            max,
            min,
            amplitude: 0.5 * (max - min),
            pull_offs,
            forcing_work: wf,
            viscous_loss: d,
            hysteresis_loss: h,
            energy_residual: if wf != 0.0 { (wf - d - h).abs() / wf.abs() } else { (d + h).abs() },
            max_multiplier: f64::NAN,
            stable: false,
            residual,
            newton_iterations: 0,
            periodic: false,
        })
    }

    fn residual(&self, x: [f64; 2], s: Contact, o: Options) -> Result<[f64; 2]> {
        let run = self.period_map(x, s, o)?;
        Ok([run.end.y[0] - x[0], run.end.y[1] - x[1]])
    }

    /// ∂φ_T/∂x by central differences.
    fn monodromy(&self, x: [f64; 2], s: Contact, o: Options) -> Result<DMatrix<f64>> {
        let mut m = DMatrix::zeros(2, 2);
        for j in 0..2 {
            let h = 1e-7 * (1.0 + x[j].abs());
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (rp, rm) = (self.period_map(xp, s, o)?, self.period_map(xm, s, o)?);
            if rp.end.contact != s || rm.end.contact != s {
                return Err(not_periodic(self.oscillator.omega, "a neighbouring orbit ends on the other branch"));
            }
            for i in 0..2 {
                m[(i, j)] = (rp.end.y[i] - rm.end.y[i]) / (2.0 * h);
            }
        }
        Ok(m)
    }

    /// The periodic orbit near (x0, s0) by Newton's method (module doc).
    pub fn periodic_orbit(&self, x0: [f64; 2], s0: Contact, st: &ShootingSettings) -> Result<AdhesiveOrbit> {
        let o = st.options;
        let mut x = x0;
        let mut r = self.residual(x, s0, o)?;
        let norm = |r: [f64; 2]| r[0].hypot(r[1]);
        let mut it = 0;
        while norm(r) > st.tolerance * (1.0 + norm(x)) {
            if it >= st.max_iterations {
                return Err(not_periodic(
                    self.oscillator.omega,
                    &format!("|R| = {:e} after {it} Newton iterations", norm(r)),
                ));
            }
            it += 1;
            let mut j = self.monodromy(x, s0, o)?;
            j[(0, 0)] -= 1.0;
            j[(1, 1)] -= 1.0;
            let det = j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)];
            if det == 0.0 || !det.is_finite() {
                return Err(not_periodic(self.oscillator.omega, "singular shooting Jacobian (a fold)"));
            }
            let dx = [-(j[(1, 1)] * r[0] - j[(0, 1)] * r[1]) / det, -(-j[(1, 0)] * r[0] + j[(0, 0)] * r[1]) / det];
            let mut lambda = 1.0;
            loop {
                let xt = [x[0] + lambda * dx[0], x[1] + lambda * dx[1]];
                let rt = self.period_map(xt, s0, o).and_then(|run| {
                    if run.end.contact == s0 {
                        Ok([run.end.y[0] - xt[0], run.end.y[1] - xt[1]])
                    } else {
                        Err(not_periodic(self.oscillator.omega, "the orbit ends on the other branch"))
                    }
                });
                match rt {
                    Ok(rt) if norm(rt) < norm(r) || lambda < 1e-6 => {
                        (x, r) = (xt, rt);
                        break;
                    }
                    Err(e) if lambda < 1e-6 => return Err(e),
                    _ => lambda *= 0.5,
                }
            }
        }
        let mut orbit = self.orbit_over_period(x, s0, o)?;
        orbit.residual = norm(r);
        orbit.newton_iterations = it;
        orbit.periodic = true;
        let m = self.monodromy(x, s0, o)?;
        let mu = eigenvalues_2x2(&m).iter().map(|z| z.norm()).fold(0.0, f64::max);
        orbit.max_multiplier = mu;
        orbit.stable = mu < 1.0;
        Ok(orbit)
    }
}

fn not_periodic(omega: f64, detail: &str) -> Error {
    Error::NotConverged { method: "adhesive shooting".into(), detail: format!("at Ω = {omega}: {detail}") }
}
